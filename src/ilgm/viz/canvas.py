"""What every figure of the reproduction shares: the saving (atomic, with PNG text chunks), the
mark of a figure of rendered grasps (``GRASP_PANELS``, which the report reads), the titles
wrapped to a figure's width, the figure that says why there is nothing to show, and the
outcomes' colours.

Matplotlib only (Agg), so everything runs headless.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

OUTCOME_COLOUR = {"stable": "#1b7837", "lockman": "#e08214", "failed": "#8c8c8c"}


# A PNG text key that marks a figure of rendered grasps (panels naming seed, test log and
# trial): the report says how to draw a panel again only under such figures (issue 24 h).
GRASP_PANELS = "ilgm-grasp-panels"


def has_grasp_panels(path: str | Path) -> bool:
    """Whether the PNG at ``path`` was written with rendered grasps' panels (``GRASP_PANELS``);
    False for a missing or unreadable file."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            return im.info.get(GRASP_PANELS) == "yes"
    except (OSError, ValueError):
        return False


def save_figure(
    fig, path: str | Path, dpi: int = 110, metadata: Mapping[str, str] | None = None
) -> Path:
    """Save and close a figure atomically (a reader never sees half a PNG); ``metadata``: PNG
    text chunks."""
    from ilgm.viz.output import output_file

    path = Path(path)
    try:
        with output_file(path, ".png") as tmp:
            fig.savefig(tmp, dpi=dpi, metadata=dict(metadata) if metadata else None)
    finally:
        plt.close(fig)
    return path


def _wrap(text: str, fig, points: float = 11.0) -> str:
    # Wrap a title to the figure's width (about 0.55 em a character).
    import textwrap

    width = int(fig.get_figwidth() * 72 / (0.55 * points))
    return "\n".join(textwrap.fill(line, width) for line in text.split("\n"))


def write_message_figure(path: str | Path, title: str, message: str) -> Path:
    """A small PNG that says why a figure has nothing to show (e.g. no such grasp in the
    tests), so the report never points at a missing file."""
    fig = plt.figure(figsize=(6.4, 2.2))
    fig.text(0.5, 0.68, title, ha="center", va="center", fontsize=11, weight="bold")
    fig.text(0.5, 0.38, message, ha="center", va="center", fontsize=9, wrap=True)
    return save_figure(fig, path)
