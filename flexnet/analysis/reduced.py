"""Reduced-order models of a colocated port from its exact poles, zeros and residues.

``product``
    The truncated infinite product (Wie & Bryson, Eq. 26)::

        G_N(s) = g s^(2 (z0 - p0)) prod_{i<=N} (1 + s^2/z_i^2) / (1 + s^2/p_i^2)

    with the exact flexible poles p_i and zeros z_i (N pairs each), p0 / z0
    the orders of the pole / zero at s = 0 (a rigid rotation: p0 = 1) and the
    gain g = lim s^(2 (p0 - z0)) G(s) fixed by the exact rigid-body (or
    static) behaviour.  The flexible factor is proper with a direct
    transmission term prod p_i^2 / z_i^2: the reduced model keeps as many
    zeros as flexible poles.
``modal``
    Modal truncation: ``G_N(s) = r_0 / s^2 + sum_{i<=N} r_i / (s^2 + p_i^2)``
    with the exact residues r_i (the port participations), strictly proper;
    optionally plus a static correction ``D`` so that the model's low-frequency
    limit is exact (``D = G(0) - sum r_i / p_i^2``, or its analogue with the
    rigid term removed when a rigid mode makes G(0) infinite).

Both are realised as real state-space models (a series connection of
second-order sections for ``product``, a parallel one for ``modal``) and as
zero-pole-gain data.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import AnalysisError, UsageError
from .polezero import pole_zero
from .response import ExactResponse, FrequencyResponse

METHODS = ("product", "modal")


@dataclass(frozen=True)
class ReducedModel:
    """A reduced-order model of a port.

    Attributes
    ----------
    method : str
        ``"product"`` or ``"modal"``.
    modes : int
        Flexible pole pairs kept (N).
    A, B, C, D : ndarray
        Real state-space realisation, ``G_N(s) = C (sI - A)^-1 B + D``.
    poles, zeros : ndarray of complex
        Zero-pole-gain form: ``G_N(s) = gain * prod(s - zeros) / prod(s - poles)``.
    gain : float
    error : dict
        Relative error against the exact G over a band (see :func:`reduce`).
    static_correction : bool
        Whether a modal model carries the static-correction term ``D``.
    """

    method: str
    modes: int
    port: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    poles: np.ndarray
    zeros: np.ndarray
    gain: float
    error: dict = field(default_factory=dict)
    static_correction: bool = False
    name: str = ""

    def __call__(self, s):
        """G_N(s) from the zero-pole-gain form (any complex s, scalar or array)."""
        s = np.asarray(s, complex)
        num = np.prod(s[..., None] - self.zeros, axis=-1) if self.zeros.size else np.ones_like(s)
        den = np.prod(s[..., None] - self.poles, axis=-1) if self.poles.size else np.ones_like(s)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.gain * num / den
        return out if out.shape else complex(out)

    def state_space_response(self, s):
        """G_N(s) = C (sI - A)^-1 B + D from the state-space form."""
        s = np.atleast_1d(np.asarray(s, complex))
        n = self.A.shape[0]
        out = np.array([(self.C @ np.linalg.solve(v * np.eye(n) - self.A, self.B) + self.D).item()
                        if n else self.D.item() for v in s])
        return out

    def as_dict(self):
        pair = lambda v: [[float(x.real), float(x.imag)] for x in v]  # noqa: E731
        return {
            "method": self.method, "modes": self.modes, "port": self.port,
            "static_correction": self.static_correction,
            "poles": pair(self.poles), "zeros": pair(self.zeros), "gain": float(self.gain),
            "A": self.A.tolist(), "B": self.B.tolist(), "C": self.C.tolist(),
            "D": self.D.tolist(), "error": dict(self.error),
        }

    def plot(self, ax=None, omega=None, exact=None):
        """Bode plot of this model (against ``exact``, a FrequencyResponse, if given)."""
        from ..plot.bode import bode_plot
        if exact is None:
            if omega is None:
                raise UsageError("plot needs omega or an exact FrequencyResponse")
            om = np.asarray(omega, float)
            exact = FrequencyResponse(om, np.full(om.shape, np.nan + 0j), self.port, self.name)
        return bode_plot(exact, ax=ax, reduced=(self,))


# -- realisations -----------------------------------------------------------
def _series(sections):
    """Series connection of SISO (A, B, C, D): the first section's output feeds the next."""
    A = np.zeros((0, 0)); B = np.zeros((0, 1)); C = np.zeros((1, 0)); D = np.ones((1, 1))
    for a, b, c, d in sections:
        n1, n2 = A.shape[0], a.shape[0]
        A = np.block([[A, np.zeros((n1, n2))], [b @ C, a]])
        B = np.vstack([B, b @ D])
        C = np.hstack([d @ C, c])
        D = d @ D
    return A, B, C, D


def _parallel(sections, direct=0.0):
    blocks = [s[0] for s in sections]
    A = _blockdiag(blocks)
    B = np.vstack([s[1] for s in sections]) if sections else np.zeros((0, 1))
    C = np.hstack([s[2] for s in sections]) if sections else np.zeros((1, 0))
    return A, B, C, np.array([[direct]])


def _blockdiag(blocks):
    n = sum(b.shape[0] for b in blocks)
    out = np.zeros((n, n))
    i = 0
    for b in blocks:
        j = i + b.shape[0]
        out[i:j, i:j] = b
        i = j
    return out


def _oscillator(w2, c0, d=0.0):
    """c0 / (s^2 + w2) + d as (A, B, C, D)."""
    return (np.array([[0.0, 1.0], [-w2, 0.0]]), np.array([[0.0], [1.0]]),
            np.array([[c0, 0.0]]), np.array([[d]]))


def _integrator2(g):
    return _oscillator(0.0, g)


def _expand(modes):
    out = []
    for m in modes:
        out += [m.omega] * m.multiplicity
    return out


# -- low-frequency limits -----------------------------------------------------
def _low_limit(ev, order, scale, subtract=None):
    """lim_{s->0} s^(2 order) [G(s) - subtract(s)], by polynomial extrapolation in omega^2.

    ``scale`` is a frequency well below the lowest flexible pole; the samples
    lie in [scale/50, scale/10] where the function is a smooth series in
    omega^2 (radius of convergence >= 100 scale^2 relative), so a degree-5
    fit extrapolates to about 1e-12.
    """
    w = scale * np.linspace(0.02, 0.1, 6)
    s = 1j * w
    g = ev.at_omega(w)
    if subtract is not None:
        g = g - subtract(s)
    y = (s ** (2 * order) * g).real
    coef = np.polyfit(w**2 / scale**2, y, len(w) - 1)
    return float(coef[-1])


# -- the models ---------------------------------------------------------------
def _product(pz, ev, n, low):
    poles = [m for m in pz.poles if m.omega > 0]
    zeros = [m for m in pz.zeros if m.omega > 0]
    p0 = sum(m.multiplicity for m in pz.poles if m.omega == 0)
    z0 = sum(m.multiplicity for m in pz.zeros if m.omega == 0)
    p = _expand(poles)[:n]
    z = _expand(zeros)[:n]
    gain = _low_limit(ev, p0 - z0, low)
    if p0 - z0 < 0:
        raise AnalysisError("zeros at s = 0 outnumber the poles there: product model not supported")
    sections = [_integrator2(1.0) for _ in range(p0 - z0)]
    for pi, zi in zip(p, z):
        d = pi**2 / zi**2
        sections.append(_oscillator(pi**2, pi**2 * (1 - pi**2 / zi**2), d))
    A, B, C, D = _series(sections)
    C, D = gain * C, gain * D
    zp = [complex(0, w) for w in z] + [complex(0, -w) for w in z]
    pp = [0j] * (2 * (p0 - z0)) + [complex(0, w) for w in p] + [complex(0, -w) for w in p]
    k = gain * np.prod([pi**2 for pi in p]) / np.prod([zi**2 for zi in z]) if p else gain
    return A, B, C, D, np.array(pp), np.array(zp), float(k), False


def _modal(pz, ev, n, low, static_correction):
    nat = {m.omega: m for m in pz.natural_frequencies}
    rigid = [m for m in pz.poles if m.omega == 0]
    flex = [m for m in pz.poles if m.omega > 0][:n]
    if any(m.multiplicity > 1 for m in rigid):
        raise AnalysisError("modal truncation: a higher-order pole at s = 0 is not supported")

    def residue(w):
        m = nat.get(w)
        return m.participation if m is not None and m.participation is not None else ev_residue(ev, w)

    r0 = _low_limit(ev, 1, low) if rigid else 0.0
    res = [residue(m.omega) for m in flex]
    sections = ([_integrator2(r0)] if rigid else []) + [
        _oscillator(m.omega**2, r) for m, r in zip(flex, res)]

    def retained(s):
        s = np.asarray(s, complex)
        out = sum(r / (s * s + m.omega**2) for m, r in zip(flex, res))
        return out + (r0 / (s * s) if rigid else 0.0)

    d = _low_limit(ev, 0, low, subtract=retained) if static_correction else 0.0
    A, B, C, D = _parallel(sections, d)
    poles = np.linalg.eigvals(A) if A.size else np.zeros(0, complex)
    poles = np.array(sorted(poles, key=lambda v: (abs(v), v.imag)))
    zeros, gain = _transmission_zeros(A, B, C, D)
    return A, B, C, D, poles, zeros, gain, static_correction


def ev_residue(ev, w, rel=1e-6):
    if w == 0.0:
        raise AnalysisError("no rigid-body residue available")
    w2 = w**2 * np.array([1 - rel, 1 + rel])
    g = ev.at_omega(np.sqrt(w2)).real
    return float(np.mean((w**2 - w2) * g))


def _transmission_zeros(A, B, C, D):
    """Zeros and high-frequency gain of a SISO (A, B, C, D), from the generalised
    eigenvalues of the Rosenbrock pencil."""
    import scipy.linalg as sla
    n = A.shape[0]
    d = float(D[0, 0])
    if d != 0.0:
        z = np.linalg.eigvals(A - B @ C / d) if n else np.zeros(0)
        return np.array(sorted(z, key=lambda v: (abs(v), v.imag))), d
    M = np.block([[A, B], [C, D]])
    N = np.zeros_like(M)
    N[:n, :n] = np.eye(n)
    z = sla.eigvals(M, N)
    z = z[np.isfinite(z) & (np.abs(z) < 1e12)]
    z = np.array(sorted(z, key=lambda v: (abs(v), v.imag)))
    # gain: leading coefficient, from C A^(r-1) B with r the relative degree
    k, Ak = 0.0, np.eye(n)
    for _ in range(n):
        k = float((C @ Ak @ B).item())
        if abs(k) > 1e-14 * max(1.0, np.abs(C).max() * np.abs(B).max()):
            break
        Ak = Ak @ A
    return z, k


def _error(model_fn, ev, band, points=400):
    lo, hi = band
    om = np.geomspace(lo, hi, points) if lo > 0 else np.linspace(lo, hi, points)
    g = ev.at_omega(om)
    gr = model_fn(1j * om)
    ok = np.isfinite(g) & np.isfinite(gr) & (g != 0)
    rel = np.abs(gr[ok] - g[ok]) / np.abs(g[ok])
    return {"band": [float(lo), float(hi)], "points": int(ok.sum()),
            "max_relative": float(rel.max()) if rel.size else None,
            "rms_relative": float(np.sqrt(np.mean(rel**2))) if rel.size else None,
            "omega_of_max": float(om[ok][np.argmax(rel)]) if rel.size else None}


def reduce(model, port=None, modes=4, method="product", band=None, static_correction=False,
           **kwargs) -> ReducedModel:
    """Reduced-order model of a colocated port, with its error against the exact G.

    Parameters
    ----------
    model : flexnet.model.Model
    port : str, optional
        Port name (default: the spec's first).
    modes : int
        N, the flexible pole pairs kept (and, for ``product``, zero pairs).
    method : {"product", "modal"}
    band : (float, float), optional
        Frequency band of the reported error (default: from a hundredth of
        the first flexible pole to half the N-th).
    static_correction : bool
        ``modal`` only: add the exact low-frequency correction term ``D``.

    Returns
    -------
    ReducedModel
    """
    if kwargs:
        raise TypeError(f"unexpected keyword argument(s): {', '.join(kwargs)}")
    if method not in METHODS:
        raise UsageError(f"unknown method '{method}' (choose from {', '.join(METHODS)})")
    if int(modes) != modes or modes < 1:
        raise UsageError(f"modes must be a positive whole number, got {modes}")
    if static_correction and method != "modal":
        raise UsageError("the static correction applies to the modal method only")
    modes = int(modes)
    rigid_extra = 2  # room for poles at s = 0
    pz = pole_zero(model, port, count=modes + rigid_extra)
    ev = ExactResponse(model, pz.port)
    flex_p = _expand([m for m in pz.poles if m.omega > 0])
    flex_z = _expand([m for m in pz.zeros if m.omega > 0])
    if len(flex_p) < modes or len(flex_z) < modes:
        raise AnalysisError(f"the port has fewer than {modes} flexible poles and zeros")
    low = min(flex_p[0], flex_z[0])
    if method == "product":
        parts = _product(pz, ev, modes, low)
    else:
        parts = _modal(pz, ev, modes, low, static_correction)
    A, B, C, D, poles, zeros, gain, sc = parts
    if band is None:
        band = (low / 100, flex_p[modes - 1] / 2)
    rm = ReducedModel(method, modes, pz.port, A, B, C, D, poles, zeros, gain, {}, sc,
                      model.spec.name or "")
    err = _error(rm, ev, band)
    return ReducedModel(method, modes, pz.port, A, B, C, D, poles, zeros, gain, err, sc,
                        model.spec.name or "")
