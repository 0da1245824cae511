"""Rendering of an evaluated trial: the grasp with E_min, its terms and rs printed on the
picture, and each contact's force drawn as an arrow along its push direction, its length
proportional to the minimising force magnitude f_i (eq. 4)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from ilgm.viz.render import render_trial


def evaluation_caption(ev) -> str:
    e = ev.error
    if e.evaluable:
        terms = (
            f"E_min = {e.value:.3f} (force {e.force:.3f}, torque {e.torque:.3f}, slip {e.slip:.3f})"
        )
    else:
        terms = f"E_min not evaluable: {getattr(e, 'reason', 'fewer than two contacts')}"
    return f"{terms}; rs = {ev.reward:.3f}; {ev.grasp_class}"


def render_evaluation(ev, scene, path: str | Path, *, title: str = "", **kwargs) -> Path:
    """Render a TrialEvaluation (its contacts include the virtual palm, drawn in magenta)."""
    trial = replace(ev.trial, contacts=tuple(ev.contacts))
    forces = np.asarray(ev.error.forces, dtype=float) if ev.error.evaluable else None
    return render_trial(
        trial, scene, path, title=title, annotation=evaluation_caption(ev), forces=forces, **kwargs
    )
