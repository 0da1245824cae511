"""report.html opens in headless Chromium from disk: every image loads, nothing is missing.

Uses Playwright with Debian's chromium (/usr/bin/chromium; `playwright install` is not needed
and not used). Skips, saying why, when either is missing.
"""

from __future__ import annotations

import json
from pathlib import Path

from browser_helpers import ARGS, browser_or_skip, executable


def test_report_loads_in_chromium(tiny_reproduction: Path, tmp_path: Path):
    sync_playwright = browser_or_skip()
    report = (tiny_reproduction / "report.html").resolve()
    failed: list[str] = []
    errors: list[str] = []
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"),  # a fresh user-data-dir
            executable_path=executable(),
            headless=True,
            args=ARGS,
        )
        try:
            page = ctx.new_page()
            page.on("requestfailed", lambda r: failed.append(f"{r.url}: {r.failure}"))
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            response = page.goto(report.as_uri(), wait_until="load")
            assert response is None or response.ok
            images = page.evaluate(
                "() => Array.from(document.images).map(i => ({src: i.getAttribute('src'), "
                "complete: i.complete, w: i.naturalWidth, h: i.naturalHeight}))"
            )
            title = page.title()
            text = page.inner_text("body")
        finally:
            ctx.close()
    assert title == "ILGM reproduction report"
    assert len(images) >= 15
    broken = [i["src"] for i in images if not (i["complete"] and i["w"] > 0 and i["h"] > 0)]
    assert not broken, f"images that did not load: {broken}"
    assert not failed, f"failed requests: {failed}"
    assert not errors, f"console errors: {errors}"
    assert "Where we differ and why" in text
    assert "holds" in text


def test_report_contents_in_chromium(tiny_reproduction: Path, tmp_path: Path):
    """The page opens on its table of contents (a screenshot of the first screen shows it),
    every link of the contents lands on an element of the page, and each experiment's claims
    link into the one claims table."""
    sync_playwright = browser_or_skip()
    report = (tiny_reproduction / "report.html").resolve()
    shot = tmp_path / "report-top.png"
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=executable(), headless=True, args=ARGS
        )
        try:
            page = ctx.new_page()
            page.set_viewport_size({"width": 1280, "height": 1400})
            page.goto(report.as_uri(), wait_until="load")
            nav = page.query_selector("nav#contents").bounding_box()
            page.screenshot(path=str(shot))
            links = page.evaluate(
                "() => Array.from(document.querySelectorAll('nav#contents a')).map(a => "
                "[a.getAttribute('href'), !!document.getElementById(a.getAttribute('href')"
                ".slice(1))])"
            )
            claim_links = page.evaluate(
                "() => Array.from(document.querySelectorAll('ul.claims a')).map(a => "
                "!!document.getElementById(a.getAttribute('href').slice(1)))"
            )
            page.click("nav#contents a[href='#se4']")
            page.wait_for_timeout(200)
            at = page.evaluate("() => document.getElementById('se4').getBoundingClientRect().top")
            tables = page.evaluate("() => document.querySelectorAll('tr[id^=claim-]').length")
        finally:
            ctx.close()
    assert nav["y"] + nav["height"] / 3 < 1400, "the contents are on the first screen"
    assert len(links) >= 12 and all(ok for _, ok in links), [h for h, ok in links if not ok]
    assert claim_links and all(claim_links)
    assert abs(at) < 5, "the link scrolls to its section"
    # one claims table: each claim's row once
    claims = json.loads((tiny_reproduction / "measurements.json").read_text())
    assert tables == len(claims)
    from PIL import Image

    with Image.open(shot) as im:
        assert len(im.convert("RGB").getcolors(1 << 20) or []) > 50  # drawn text, not blank
