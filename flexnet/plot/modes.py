"""Deformed structure of each mode, from the exact element fields."""
from __future__ import annotations

import math

import numpy as np

from . import pyplot


def _plane(shapes):
    """The two global axes to draw in: the structure's widest, then the one with the
    most of the rest of geometry and motion (a planar structure: its plane)."""
    pts = np.vstack([m.points for mode in shapes for m in mode.members] or [np.zeros((1, 3))])
    spread = pts.max(axis=0) - pts.min(axis=0)
    motion = np.zeros(3)
    for mode in shapes:
        top = mode.max_displacement() or 1.0
        for m in mode.members:
            motion = np.maximum(motion, np.abs(m.displacement).max(axis=0) / top)
    size = max(spread.max(), 1e-300)
    first = int(np.argmax(spread))
    rest = [k for k in range(3) if k != first]
    second = max(rest, key=lambda k: (spread[k] / size + motion[k], -k))
    return sorted((first, second)), size


def mode_plot(shapes, ax=None, scale=0.15, columns=3):
    """Draw each mode: undeformed (grey) and deformed (coloured) structure.

    The drawn displacement is the mode's, times a factor that makes its
    largest displacement ``scale`` of the structure's size; in-plane
    structures are drawn in their plane.  Line ``gid``s are
    ``"<element>:<mode index>"``.

    Returns
    -------
    list of matplotlib Axes (one per mode)
    """
    plt = pyplot()
    modes = list(shapes)
    if ax is None:
        cols = min(columns, len(modes))
        rows = math.ceil(len(modes) / cols)
        fig, axs = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.6 * rows), squeeze=False)
        axs = list(axs.ravel())
        for extra in axs[len(modes):]:
            extra.set_visible(False)
    else:
        axs = list(np.atleast_1d(ax))
    (i, j), size = _plane(modes)
    names = "xyz"
    for k, (mode, a) in enumerate(zip(modes, axs)):
        top = mode.max_displacement()
        factor = scale * size / top if top > 0 else 0.0
        for m in mode.members:
            a.plot(m.points[:, i], m.points[:, j], color="0.75", lw=1)
            d = m.points + factor * m.displacement
            a.plot(d[:, i], d[:, j], lw=2, gid=f"{m.element}:{k}")
        a.set_title(f"omega = {mode.omega:.6g}" + (f" ({mode.index + 1}/{mode.multiplicity})"
                                                   if mode.multiplicity > 1 else ""), fontsize=9)
        a.set_aspect("equal", adjustable="datalim")
        a.set_xlabel(names[i])
        a.set_ylabel(names[j])
        a.tick_params(labelsize=7)
    if ax is None:
        axs[0].figure.tight_layout()
    return axs[:len(modes)]
