"""Pole-zero map along the imaginary axis, as in Wie & Bryson's Figs. 2, 5, 7, 9."""
from __future__ import annotations

import numpy as np

from . import pyplot


def pole_zero_plot(result, ax=None):
    """Poles (x) and zeros (o) of a PoleZero at s = i omega, omega >= 0.

    Multiplicities above one are written beside the marker; a rigid pole
    (omega = 0, a double pole in s) is drawn at the origin.

    Returns
    -------
    matplotlib Axes
    """
    plt = pyplot()
    if ax is None:
        _, ax = plt.subplots(figsize=(3.2, 6))
    p = np.array([m.omega for m in result.poles])
    z = np.array([m.omega for m in result.zeros])
    ax.plot(np.zeros_like(p), p, "kx", ms=9, mew=1.8, ls="none", label="poles", gid="poles")
    ax.plot(np.zeros_like(z), z, "o", mfc="none", mec="k", ms=8, mew=1.4, ls="none",
            label="zeros", gid="zeros")
    for m in list(result.poles) + list(result.zeros):
        if m.multiplicity > 1:
            ax.annotate(f"x{m.multiplicity}", (0, m.omega), xytext=(8, 0),
                        textcoords="offset points", va="center", fontsize=8)
    top = max(np.max(p, initial=0), np.max(z, initial=0)) * 1.08 or 1.0
    ax.axhline(0, color="0.6", lw=0.8)
    ax.axvline(0, color="0.6", lw=0.8)
    ax.set_xlim(-1, 1)
    ax.set_ylim(-0.04 * top, top)
    ax.set_xticks([])
    ax.set_xlabel("Re s")
    ax.set_ylabel("Im s = omega")
    ax.set_title(f"port '{result.port}'")
    ax.legend(loc="lower right", fontsize=8)
    return ax


def s_plane_markers(ax, poles, zeros, what=""):
    """Complex poles (x) and zeros (o) in the s-plane, with the imaginary axis
    and axis labels; ``what`` prefixes the legend entries ("open-loop ")."""
    p = np.asarray(poles, dtype=complex)
    z = np.asarray(zeros, dtype=complex)
    ax.plot(p.real, p.imag, "x", ms=8, mew=1.5, color="k", label=f"{what}poles")
    ax.plot(z.real, z.imag, "o", ms=7, mfc="none", color="k", label=f"{what}zeros")
    ax.axvline(0.0, color="0.7", lw=0.6)
    ax.set_xlabel("Re s")
    ax.set_ylabel("Im s")
