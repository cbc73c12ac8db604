"""Roots of analytic functions in the complex plane, certified by the argument principle.

The functions here are exact characteristic functions of structures (entire in
``s``, but of exponential growth), so they are handled in logarithmic form: a
function ``f`` is a callable ``s -> (phase, logabs)`` with ``phase = f/|f|``
(a complex unit) and ``logabs = log|f|``; nothing overflows.

* :func:`winding_number`: the number of zeros inside a closed contour,
  ``(1/2 pi) * total change of arg f``, sampled adaptively so that no
  ``2 pi`` jump between samples can be missed (every step's phase change
  is kept below ``MAX_STEP`` and checked once more on the halves).
* :func:`newton`: Newton's method on ``log f`` (step ``-m / (log f)'``,
  multiplicity-aware), with a central-difference derivative.
* :func:`find_roots`: roots in a rectangle by recursive subdivision with
  winding counts (the fallback that finds roots continuation did not bring).
* :class:`Disk` and :class:`Rectangle`: contours.
"""
from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError

MAX_STEP = math.pi / 5      # largest phase change accepted between two contour samples
MIN_PIECE = 1e-11           # smallest contour piece (fraction of the parameter range)
MAX_SAMPLES = 200_000


class ContourError(AnalysisError):
    """The contour passes (numerically) through a zero of the function."""


@dataclass(frozen=True)
class Disk:
    """The circle ``|s - center| = radius``, counter-clockwise."""

    radius: float
    center: complex = 0.0

    def point(self, t):
        return self.center + self.radius * cmath.exp(2j * math.pi * t)

    def contains(self, s) -> bool:
        return abs(s - self.center) < self.radius


@dataclass(frozen=True)
class Rectangle:
    """The boundary of ``x0 <= Re s <= x1, y0 <= Im s <= y1``, counter-clockwise."""

    x0: float
    x1: float
    y0: float
    y1: float

    def point(self, t):
        w, h = self.x1 - self.x0, self.y1 - self.y0
        d = 2 * (w + h) * (t % 1.0)
        if d < w:
            return complex(self.x0 + d, self.y0)
        d -= w
        if d < h:
            return complex(self.x1, self.y0 + d)
        d -= h
        if d < w:
            return complex(self.x1 - d, self.y1)
        return complex(self.x0, self.y1 - (d - w))

    def contains(self, s) -> bool:
        return self.x0 < s.real < self.x1 and self.y0 < s.imag < self.y1

    def split(self):
        """Four children, cut slightly off-centre (so that cuts rarely hit a
        symmetric root, e.g. on the real axis)."""
        xm = self.x0 + 0.5123 * (self.x1 - self.x0)
        ym = self.y0 + 0.4871 * (self.y1 - self.y0)
        return [Rectangle(self.x0, xm, self.y0, ym), Rectangle(xm, self.x1, self.y0, ym),
                Rectangle(self.x0, xm, ym, self.y1), Rectangle(xm, self.x1, ym, self.y1)]

    @property
    def size(self):
        return max(self.x1 - self.x0, self.y1 - self.y0)

    @property
    def center(self):
        return complex(0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))


def _dphase(p, q):
    """Principal phase change from unit p to unit q."""
    return cmath.phase(q / p) if p != 0 and q != 0 else math.nan


def winding_number(f, contour, start_samples=64) -> int:
    """Number of zeros of ``f`` inside ``contour`` (with multiplicity).

    Parameters
    ----------
    f : callable
        ``s -> (phase, logabs)`` of a function analytic inside and on the contour.
    contour : Disk or Rectangle
    start_samples : int
        Initial uniform samples; pieces are halved until the phase changes by
        less than ``MAX_STEP`` on each piece *and* on both of its halves.

    Returns
    -------
    int

    Raises
    ------
    ContourError
        If a piece cannot be resolved (a zero on or extremely near the contour).
    """
    cache = {}

    def phase(t):
        v = cache.get(t)
        if v is None:
            ph, _ = f(contour.point(t))
            if not (ph == ph) or ph == 0:   # nan or exact zero
                raise ContourError(f"zero on the contour at s = {contour.point(t)}")
            v = cache[t] = complex(ph)
        return v

    total = 0.0
    ts = [i / start_samples for i in range(start_samples + 1)]
    stack = [(ts[i], ts[i + 1]) for i in range(start_samples)][::-1]
    while stack:
        a, b = stack.pop()
        pa, pb = phase(a), phase(b % 1.0)
        d = _dphase(pa, pb)
        m = 0.5 * (a + b)
        pm = phase(m)
        d1, d2 = _dphase(pa, pm), _dphase(pm, pb)
        if abs(d) <= MAX_STEP and abs(d1) <= MAX_STEP and abs(d2) <= MAX_STEP \
                and abs(d1 + d2 - d) < 1e-9:
            total += d
            continue
        if b - a < MIN_PIECE or len(cache) > MAX_SAMPLES:
            raise ContourError(f"cannot resolve arg f near s = {contour.point(m)}: "
                               "a zero on or very near the contour")
        stack.append((m, b))
        stack.append((a, m))
    n = total / (2 * math.pi)
    k = round(n)
    if abs(n - k) > 1e-6:  # cannot happen for a closed sampled loop; guard anyway
        raise ContourError(f"winding number {n} is not an integer")
    return int(k)


def log_derivative(f, s, scale):
    """``f'(s)/f(s)`` from the ratio ``f(s + h)/f(s)``.

    A forward difference of ``f`` itself (not of ``log f``, whose phase jumps
    when a zero lies between the two points): exact for a linear ``f``, so
    Newton's method keeps converging when the step falls below ``h``.
    """
    h = 1e-7 * max(abs(s), scale)
    p0, l0 = f(s)
    p1, l1 = f(s + h)
    if l0 == -math.inf:
        return complex("inf")
    if not (p0 == p0 and p1 == p1) or p0 == 0:
        return complex("nan")
    ratio = cmath.exp(l1 - l0) * (p1 / p0)
    return (ratio - 1.0) / h


def newton(f, s0, scale, multiplicity=1, tol=1e-13, maxiter=60, max_step=None):
    """Newton's method on ``log f`` from ``s0``.

    Parameters
    ----------
    f : callable ``s -> (phase, logabs)``
    s0 : complex
        Starting point.
    scale : float
        Typical magnitude of ``s`` (absolute tolerance near ``s = 0``).
    multiplicity : int
        Expected multiplicity ``m`` (step ``-m f/f'``).
    tol : float
        Stop when the step is below ``tol * max(|s|, scale)``.
    max_step : float, optional
        Largest step allowed (keeps the iteration near its start).

    Returns
    -------
    complex or None
        The root, or None if the iteration did not converge.
    """
    s = complex(s0)
    for _ in range(maxiter):
        d = log_derivative(f, s, scale)
        if d == complex("inf"):
            return s  # f(s) == 0 exactly
        if not np.isfinite(d) or d == 0:
            return None
        step = -multiplicity / d
        if max_step is not None and abs(step) > max_step:
            step *= max_step / abs(step)
        s = s + step
        if abs(step) <= tol * max(abs(s), scale):
            return s
    return None


def find_roots(f, box, known, scale, min_size=None, depth=0):
    """Zeros of ``f`` in ``box`` that are not in ``known``, by subdivision.

    Parameters
    ----------
    f : callable ``s -> (phase, logabs)``
    box : Rectangle
    known : list of complex
        Zeros already found, with repetition for multiplicity (conjugates
        included where the function is conjugate-symmetric).
    scale : float
    min_size : float, optional
        Boxes smaller than this are solved by Newton from their centre.

    Returns
    -------
    list of complex
        New zeros (each once per multiplicity).
    """
    min_size = min_size or 1e-3 * box.size
    n = winding_number(f, box)
    inside = [r for r in known if box.contains(r)]
    missing = n - len(inside)
    if missing <= 0:
        return []
    if missing == 1 and not inside:
        r = newton(f, box.center, scale, max_step=box.size)
        if r is not None and box.contains(r):
            return [r]
    if box.size < min_size:
        r = newton(f, box.center, scale, multiplicity=missing, max_step=box.size)
        if r is None:
            raise AnalysisError(f"could not converge to a zero near s = {box.center}")
        return [r] * missing
    out = []
    for child in box.split():
        out += find_roots(f, child, known + out, scale, min_size, depth + 1)
    return out
