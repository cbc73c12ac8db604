"""Exact frequency response G(i omega) of a port, accurate through every pole and zero.

G = c^T K(s)^-1 b is evaluated directly, but not naively: K(s) has a pole at
every member's clamped-clamped frequency (an entire rank-one term of size
1/(omega - omega_m)), and rounding that term destroys the regular part of K,
so a plain solve near a member pole is wrong by eps / |omega/omega_m - 1|
(spurious spikes, 1e-2 relative at 1e-15 from a member pole).  G itself is
analytic there, so near a member pole it is taken as the mean of G over a
small circle in the complex s-plane around s (Cauchy's formula: exact for an
analytic function, the trapezoidal rule converging geometrically), whose
points stay well away from the member pole.  Natural frequencies of the
structure inside the circle (poles of G) are divided out first, so the mean
is of an analytic function; at an exact pole the response is ``inf``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import UsageError

_NEAR = 1e-4        # closer than this (relative) to a member pole: use the circle
_RADII = (1e-3, 1e-4, 1e-5)  # circle radii tried (relative to omega)
_POINTS = 24        # trapezoidal points on the circle


def _member_count(model, w2):
    return sum(int(g.count(w2)) for g in model.groups)


class ExactResponse:
    """Evaluator of the exact G(s) of a port, robust at member poles.

    Parameters
    ----------
    model : flexnet.model.Model
    port : str, optional
        Port name (default: the spec's first).
    system : flexnet.assembly.System, optional
        The free system (default: ``model.system()``).
    """

    def __init__(self, model, port=None, system=None):
        self.model = model
        self.port = model.port(port)
        self.system = system or model.system()
        self.b = self.system.reduce(self.port.actuator)
        self.c = self.system.reduce(self.port.sensor)

    # -- plain evaluation -------------------------------------------------
    def direct(self, s):
        """c^T K(s)^-1 b by one solve (inf where K is exactly singular)."""
        if self.system.n == 0:
            return 0j
        k = self.system.matrix(s)
        if self.system.dense:
            if not np.all(np.isfinite(k)):
                return complex(np.nan)
            try:
                x = np.linalg.solve(k, self.b)
            except np.linalg.LinAlgError:
                return complex(np.inf)
        else:
            x = self.system.solve(s, self.b)
        return complex(self.c @ x)

    def _static(self):
        """G(0): infinite when a rigid mode the port sees makes K(0) singular."""
        k = self.system.matrix(0.0)
        k = np.asarray(k.todense() if hasattr(k, "todense") else k, float)
        w, v = np.linalg.eigh(0.5 * (k + k.T))
        top = np.abs(w).max() if w.size else 0.0
        null = np.abs(w) <= 1e-11 * top
        if not null.any():
            return complex(self.c @ np.linalg.solve(k, self.b))
        vn = v[:, null]
        if (np.linalg.norm(vn.T @ self.b) > 1e-9 * np.linalg.norm(self.b)
                or np.linalg.norm(vn.T @ self.c) > 1e-9 * np.linalg.norm(self.c)):
            return complex(np.inf)
        vr, wr = v[:, ~null], w[~null]
        return complex(self.c @ vr @ ((vr.T @ self.b) / wr))

    # -- robust evaluation on the imaginary axis ---------------------------
    def at_omega(self, omega):
        """G(i omega) for real ``omega`` (scalar or array), robust at member poles."""
        om = np.asarray(omega, float)
        out = np.array([self._one_omega(float(w)) for w in om.ravel()], complex)
        return out.reshape(om.shape) if om.shape else complex(out[0])

    def _one_omega(self, omega):
        omega = abs(omega)
        if omega == 0.0:
            return self._static()
        if self.model.groups and self._near_member_pole(omega, _NEAR):
            return self._circle(omega)
        return self.direct(1j * omega)

    def _near_member_pole(self, omega, eta):
        lo, hi = (omega * (1 - eta)) ** 2, (omega * (1 + eta)) ** 2
        return _member_count(self.model, lo) != _member_count(self.model, hi)

    def _circle(self, omega):
        # the circle must hold the near member pole(s) and no other
        for rho in _RADII:
            eta = min(_NEAR, rho / 10)
            near = (_member_count(self.model, (omega * (1 - eta)) ** 2),
                    _member_count(self.model, (omega * (1 + eta)) ** 2))
            wide = (_member_count(self.model, (omega * (1 - 3 * rho)) ** 2),
                    _member_count(self.model, (omega * (1 + 3 * rho)) ** 2))
            if wide == near:
                break
        else:
            return self.direct(1j * omega)  # a tight cluster of member poles: best effort
        r = rho * omega
        poles = self._natural_near(omega, 10 * rho)
        s0 = 1j * omega
        theta = 2 * np.pi * (np.arange(_POINTS) + 0.5) / _POINTS
        pts = s0 + r * np.exp(1j * theta)
        factor = lambda s: np.prod([s * s + w * w for w in poles]) if poles else 1.0  # noqa: E731
        h = np.array([self.direct(p) * factor(p) for p in pts])
        value = complex(np.mean(h))
        if not np.iscomplexobj(self.system.matrix(1j * omega * (1 + 3 * rho))):
            # undamped: G is real on the axis (the circle's points are symmetric
            # about it, the imaginary part is rounding)
            value = complex(value.real)
        f0 = factor(s0)
        if f0 == 0:
            return complex(np.inf)
        return value / f0

    def _natural_near(self, omega, width):
        """Natural frequencies in (omega (1 - width), omega (1 + width)], by bisection on counts."""
        lo, hi = omega * (1 - width), omega * (1 + width)
        try:
            jl, jh = self.system.count(lo), self.system.count(hi)
        except ArithmeticError:
            return []
        out = []

        def split(a, b, ja, jb):
            if ja == jb:
                return
            if b - a <= 4e-16 * b:
                out.extend([0.5 * (a + b)] * (jb - ja))
                return
            m = 0.5 * (a + b)
            try:
                jm = self.system.count(m)
            except ArithmeticError:  # exactly on a member pole: nudge
                m = m * (1 + 1e-15)
                jm = self.system.count(m)
            split(a, m, ja, jm)
            split(m, b, jm, jb)

        split(lo, hi, jl, jh)
        return out


@dataclass(frozen=True)
class FrequencyResponse:
    """Exact frequency response of a port on a grid of real frequencies.

    Attributes
    ----------
    omega : ndarray
        Frequencies (rad/s, or the spec's nondimensional unit), ascending.
    G : ndarray of complex
        G(i omega); ``inf`` at an exact pole.
    port : str
    name : str
        The spec's name (for titles).
    """

    omega: np.ndarray
    G: np.ndarray
    port: str
    name: str = ""
    reduced: tuple = field(default=())  # reduced models to overlay in plots

    def as_dict(self):
        """``{"port", "response": [{"omega", "re", "im"}, ...]}``; an exact pole has
        ``re`` and ``im`` null and ``"pole": true`` (JSON has no infinity)."""
        rows = []
        for w, g in zip(self.omega, self.G):
            if np.isfinite(g):
                rows.append({"omega": float(w), "re": float(g.real), "im": float(g.imag)})
            else:
                rows.append({"omega": float(w), "re": None, "im": None, "pole": True})
        return {"port": self.port, "response": rows}

    @property
    def magnitude(self):
        return np.abs(self.G)

    @property
    def phase_deg(self):
        """Phase in degrees (undamped: 0 or -180 by the sign of G)."""
        ph = np.degrees(np.angle(self.G))
        return np.where(ph > 180 - 1e-9, ph - 360, ph)

    def plot(self, ax=None, reduced=None):
        """Bode magnitude and phase (matplotlib); ``ax`` a pair of Axes or None.

        ``reduced``: reduced-order models (:class:`~flexnet.analysis.reduced.ReducedModel`)
        drawn against the exact response.
        """
        from ..plot.bode import bode_plot
        return bode_plot(self, ax=ax, reduced=reduced if reduced is not None else self.reduced)


def omega_grid(start, stop, n, log=False):
    """A grid of ``n`` frequencies from ``start`` to ``stop`` (log-spaced if ``log``)."""
    if n < 1:
        raise UsageError("the grid needs at least one point")
    if not (np.isfinite(start) and np.isfinite(stop)) or start < 0 or stop < start:
        raise UsageError(f"bad frequency range {start}:{stop} (need 0 <= START <= STOP)")
    if log:
        if start <= 0:
            raise UsageError("a log grid needs START > 0")
        return np.geomspace(start, stop, n)
    return np.linspace(start, stop, n)


def frequency_response(model, port=None, omega=None, **kwargs) -> FrequencyResponse:
    """Exact G(i omega) of a port on the frequencies ``omega``.

    Parameters
    ----------
    model : flexnet.model.Model
    port : str, optional
        Port name (default: the spec's first).
    omega : array_like
        Real frequencies (spec units).

    Returns
    -------
    FrequencyResponse
    """
    if kwargs:
        raise TypeError(f"unexpected keyword argument(s): {', '.join(kwargs)}")
    if omega is None:
        raise UsageError("frequency_response needs omega")
    om = np.atleast_1d(np.asarray(omega, float))
    ev = ExactResponse(model, port)
    return FrequencyResponse(om, ev.at_omega(om), ev.port.name, model.spec.name or "")
