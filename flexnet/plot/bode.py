"""Bode magnitude and phase of an exact response, against reduced-order models."""
from __future__ import annotations

import numpy as np

from . import pyplot


def phase_deg(g):
    """Phase in degrees in (-180, 180), with -180 for a negative real value (whatever
    the sign of its zero imaginary part)."""
    ph = np.degrees(np.angle(np.asarray(g, complex)))
    return np.where(ph > 180 - 1e-9, ph - 360, ph)


def bode_plot(response, ax=None, reduced=()):
    """Draw |G| (log-log) and phase (degrees) of a FrequencyResponse.

    Parameters
    ----------
    response : flexnet.analysis.response.FrequencyResponse
    ax : pair of matplotlib Axes, optional
        (magnitude, phase); a new figure if omitted.
    reduced : sequence of ReducedModel
        Drawn dashed over the exact curve.

    Returns
    -------
    (Axes, Axes)
    """
    plt = pyplot()
    if ax is None:
        fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    mag_ax, ph_ax = ax
    om = np.asarray(response.omega, float)
    g = np.asarray(response.G, complex)
    if np.isfinite(g).any() or not reduced:
        mag_ax.loglog(om, np.abs(g), "k-", lw=1.5, label="exact", gid="exact")
        ph_ax.semilogx(om, phase_deg(g), "k-", lw=1.5, label="exact", gid="exact")
    for rm in reduced:
        gr = rm(1j * om)
        label = f"{rm.method} N={rm.modes}" + (" + static" if rm.static_correction else "")
        mag_ax.loglog(om, np.abs(gr), "--", lw=1.2, label=label, gid=label)
        ph_ax.semilogx(om, phase_deg(gr), "--", lw=1.2, label=label, gid=label)
    mag_ax.set_ylabel("|G(i omega)|")
    ph_ax.set_ylabel("phase (deg)")
    ph_ax.set_xlabel("omega")
    ph_ax.set_yticks([-180, -90, 0, 90, 180])
    mag_ax.set_title(f"{response.name}: port '{response.port}'".strip(": "))
    mag_ax.grid(True, which="both", alpha=0.3)
    ph_ax.grid(True, alpha=0.3)
    if reduced:
        mag_ax.legend(fontsize=8)
    return mag_ax, ph_ax
