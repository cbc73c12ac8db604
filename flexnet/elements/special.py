"""Shared numerics of the exact member kernels.

Everything here is vectorised over numpy arrays and *analytic* in its complex
arguments on the computational path: magnitudes and signs are only used to
choose a branch, a series or a scale factor, never inside a formula. This keeps
the complex-step derivative ``Im f(z + i h) / h`` exact for the kernels built on
top of these helpers.

The three tools that the kernels share:

* exact Taylor coefficients (built with :class:`fractions.Fraction` at import
  time) of products of ``sin, cos, sinh, cosh``, and their Horner evaluation,
  used below a threshold where closed forms cancel catastrophically;
* *scaled* trigonometric / hyperbolic functions, multiplied by
  ``exp(-|Im x|)`` / ``exp(-|Re x|)`` and computed from exponentials whose real
  parts are never positive, so that nothing overflows for any finite argument;
* a batched Gaussian elimination with partial pivoting for the tiny (4 x 4)
  boundary matrices, which returns ``inf``/``nan`` instead of raising on an
  exactly singular matrix and also returns the determinant.
"""
from __future__ import annotations

from fractions import Fraction
from math import factorial

import numpy as np

__all__ = [
    "prepare", "finish", "real_only", "horner", "taylor", "mul_series", "z_series",
    "to_float", "fourth_root", "sqrt_residual", "quadratic_residual", "refined_sqrt",
    "refined_fourth_root",
    "scaled_trig", "scaled_hyp", "cosh_sinhc_sq", "sign_logabs", "solve_small",
]


# --------------------------------------------------------------------------
# array plumbing
# --------------------------------------------------------------------------

def prepare(*args):
    """Broadcast the arguments and flatten them to 1-D complex128 arrays.

    Parameters
    ----------
    *args : array_like
        Real or complex inputs (scalars allowed).

    Returns
    -------
    flat : list of ndarray
        The broadcast inputs, flattened, as ``complex128``.
    shape : tuple
        The common broadcast shape.
    is_real : bool
        True when every input is real (so the kernel result is real).
    """
    arrs = [np.asarray(a) for a in args]
    is_real = not any(np.iscomplexobj(a) for a in arrs)
    b = np.broadcast_arrays(*arrs)
    shape = b[0].shape
    flat = [np.array(x, dtype=np.complex128).reshape(-1) for x in b]
    return flat, shape, is_real


def finish(out, shape, is_real):
    """Reshape a flat kernel result to ``shape + tail`` and drop a zero imaginary part.

    For real input the result is real by construction; the imaginary part that
    complex intermediate arithmetic leaves behind is rounding and is dropped.
    """
    out = np.asarray(out)
    out = out.reshape(shape + out.shape[1:])
    if is_real:
        return np.array(out.real)  # copy; also keeps 0-d results 0-d
    return out


def real_only(z, name="z"):
    """Return ``z`` as a float array; complex values must have zero imaginary part.

    Raises
    ------
    ValueError
        If ``z`` has a nonzero imaginary part (counts are defined for real z only).
    """
    z = np.asarray(z)
    if np.iscomplexobj(z):
        if np.any(z.imag != 0):
            raise ValueError(f"{name} must be real to count natural frequencies")
        z = z.real
    return np.asarray(z, dtype=float)


# --------------------------------------------------------------------------
# exact power series
# --------------------------------------------------------------------------

def taylor(kind, nmax):
    """Exact Taylor coefficients of an elementary function about 0.

    Parameters
    ----------
    kind : {'sin', 'cos', 'sinh', 'cosh'}
    nmax : int
        Highest power of x kept.

    Returns
    -------
    list of Fraction
        ``c[k]`` is the coefficient of ``x**k``.
    """
    c = [Fraction(0)] * (nmax + 1)
    for k in range(nmax + 1):
        f = Fraction(1, factorial(k))
        if kind == "sin" and k % 2 == 1:
            c[k] = f * (-1) ** ((k - 1) // 2)
        elif kind == "cos" and k % 2 == 0:
            c[k] = f * (-1) ** (k // 2)
        elif kind == "sinh" and k % 2 == 1:
            c[k] = f
        elif kind == "cosh" and k % 2 == 0:
            c[k] = f
    return c


def mul_series(a, b):
    """Cauchy product of two coefficient lists, truncated to the shorter length."""
    n = min(len(a), len(b))
    return [sum((a[i] * b[k - i] for i in range(k + 1)), Fraction(0)) for k in range(n)]


def z_series(c, offset, step, nterms):
    """Coefficients of ``f(x) / x**offset`` as a series in ``z = x**step``.

    ``c`` are the x-coefficients of ``f``; every coefficient not of the form
    ``offset + step * n`` must vanish (checked, so a wrong combination fails at
    import rather than giving a silently wrong series).
    """
    need = offset + step * nterms
    if len(c) < need:
        raise ValueError("not enough x coefficients for the requested z series")
    for k in range(need):
        if k % step != offset % step or k < offset:
            if c[k] != 0:
                raise ValueError(f"x**{k} coefficient is nonzero: not a series in x**{step}")
    return [c[offset + step * n] for n in range(nterms)]


def to_float(c, scale=Fraction(1)):
    """Exact coefficients (times ``scale``) rounded once to float64."""
    return np.array([float(x * scale) for x in c])


def horner(coeffs, z):
    """Evaluate ``sum(coeffs[n] * z**n)`` elementwise (analytic in z)."""
    out = np.full(np.shape(z), coeffs[-1], dtype=np.result_type(z, float))
    for c in coeffs[-2::-1]:
        out = out * z + c
    return out


# --------------------------------------------------------------------------
# roots and scaled elementary functions
# --------------------------------------------------------------------------

def fourth_root(z):
    """Principal fourth root, ``|arg| <= pi/4`` so that ``Re >= |Im|``.

    Two principal square roots (each correctly rounded by the C library)
    rather than ``z**0.25``.
    """
    return np.sqrt(np.sqrt(z))


_SPLIT = 134217729.0  # 2**27 + 1, Veltkamp splitting of a double


def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _two_prod(a, b):
    p = a * b
    ca = _SPLIT * a
    ah = ca - (ca - a)
    al = a - ah
    cb = _SPLIT * b
    bh = cb - (cb - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def sqrt_residual(w, s):
    """``w - s**2`` for complex arrays, accurate to ``~eps**2 |w|`` (error-free products).

    With ``s`` a rounded square root of ``w``, ``delta = sqrt_residual(w, s) / (2 s)``
    is the correction that makes ``s + delta`` the square root to about twice
    double precision. The kernels use it to move the argument of cos/sin by
    ``delta`` to first order, which removes the ``|lam| * eps`` argument error
    of a rounded root (otherwise the dominant error near the poles at large
    ``|lam|``). In exact arithmetic the residual is 0, so it does not disturb a
    complex-step derivative. Valid for ``|w| < 1e290`` (callers check).
    """
    a, b = s.real, s.imag
    a2, a2e = _two_prod(a, a)
    b2, b2e = _two_prod(b, b)
    ab, abe = _two_prod(a, b)
    t1, e1 = _two_sum(w.real, -a2)
    t2, e2 = _two_sum(t1, b2)
    re = t2 + (((e1 + e2) - a2e) + b2e)
    t3, e3 = _two_sum(w.imag, -2.0 * ab)
    im = t3 + (e3 - 2.0 * abe)
    return re + 1j * im


def quadratic_residual(w, p, z):
    """``w**2 + p w - z`` with the real part accurate to ``~eps**2`` of its terms.

    For (nearly) real arrays stored as complex: the real part is summed
    error-free (two-products and two-sums), the imaginary part (which only
    carries a complex-step perturbation) plainly. Used for one Newton step on
    the characteristic roots ``w = r**2`` of the beam-column.
    """
    wr, pr, zr = w.real, p.real, z.real
    a, ae = _two_prod(wr, wr)
    b, be = _two_prod(pr, wr)
    t1, e1 = _two_sum(a, b)
    t2, e2 = _two_sum(t1, -zr)
    re = t2 + (((e1 + e2) + ae) + be)
    im = (2 * wr + pr) * w.imag + p.imag * wr - z.imag
    return re + 1j * im


def refined_sqrt(w):
    """Principal ``sqrt(w)`` and the correction ``d`` with ``sqrt(w) ~ s + d``."""
    s = np.sqrt(w)
    ok = np.abs(w) < 1e280
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.where(ok, sqrt_residual(np.where(ok, w, 0), np.where(ok, s, 0)) / (2 * s), 0)
    return s, np.where(np.isfinite(d), d, 0)


def refined_fourth_root(z):
    """Principal fourth root ``lam``, its correction ``d`` and ``sqrt(z)``.

    ``lam + d`` is ``z**0.25`` to about twice double precision (see
    :func:`sqrt_residual`).
    """
    s, ds = refined_sqrt(z)
    lam = np.sqrt(s)
    ok = np.abs(s) < 1e280
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.where(ok, (sqrt_residual(np.where(ok, s, 0), np.where(ok, lam, 0)) + ds)
                     / (2 * lam), 0)
    return lam, np.where(np.isfinite(d), d, 0), s


def scaled_trig(x):
    """``cos x``, ``sin x`` times ``exp(-|Im x|)``, and ``exp(-|Im x|)``.

    Both exponentials below have non-positive real parts, so nothing
    overflows; ``|Im x|`` enters only as a common real scale factor, which
    cancels in every ratio a kernel forms (so kernels stay analytic).
    """
    b = np.abs(x.imag)
    e1 = np.exp(1j * x - b)
    e2 = np.exp(-1j * x - b)
    return 0.5 * (e1 + e2), -0.5j * (e1 - e2), np.exp(-b)


def scaled_hyp(x):
    """``cosh x``, ``sinh x`` times ``exp(-|Re x|)``, and ``exp(-|Re x|)``."""
    a = np.abs(x.real)
    e1 = np.exp(x - a)
    e2 = np.exp(-x - a)
    return 0.5 * (e1 + e2), 0.5 * (e1 - e2), np.exp(-a)


_CH = np.array([1.0 / factorial(2 * k) for k in range(14)])
_SHC = np.array([1.0 / factorial(2 * k + 1) for k in range(14)])


def cosh_sinhc_sq(w, t):
    """``cosh(sqrt(w) t)`` and ``sinh(sqrt(w) t) / sqrt(w)`` as entire functions of w.

    Series in ``u = w t**2``; accurate to rounding for ``|u| <= 1.5`` (the
    callers keep ``|u| <= 1``). Being functions of ``w`` they need no square
    root, so they are analytic (complex-step safe) down to ``w = 0``.
    """
    u = w * t * t
    return horner(_CH, u), t * horner(_SHC, u)


def sign_logabs(v, is_real):
    """Split values into (sign, log|v|); the sign is real for real problems.

    Exact zeros give sign 0 and ``-inf``.
    """
    mag = np.abs(v)
    with np.errstate(divide="ignore", invalid="ignore"):
        logabs = np.log(mag)
        if is_real:
            sign = np.sign(v.real)
        else:
            sign = np.where(mag > 0, v / np.where(mag > 0, mag, 1.0), 0.0)
    return sign, logabs


# --------------------------------------------------------------------------
# batched small dense solve
# --------------------------------------------------------------------------

def solve_small(m, r):
    """Solve ``m @ y = r`` for a stack of small square systems.

    Gaussian elimination with partial pivoting (pivot chosen by
    ``|Re| + |Im|``, like LAPACK). For fixed pivots every operation is
    analytic, so complex-step derivatives pass through it. An exactly
    singular matrix gives ``inf``/``nan`` rather than an exception that would
    abort the whole batch.

    Parameters
    ----------
    m : ndarray, shape (N, n, n)
    r : ndarray, shape (N, n, k)

    Returns
    -------
    y : ndarray, shape (N, n, k)
    det : ndarray, shape (N,)
        ``det(m)``.
    """
    m = np.array(m, dtype=np.complex128)
    r = np.array(r, dtype=np.complex128)
    nb, n, _ = m.shape
    idx = np.arange(nb)
    det = np.ones(nb, dtype=np.complex128)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(n):
            col = m[:, k:, k]
            piv = k + np.argmax(np.abs(col.real) + np.abs(col.imag), axis=1)
            swap = piv != k
            if swap.any():
                mk = m[idx, k].copy()
                m[idx, k] = m[idx, piv]
                m[idx, piv] = mk
                rk = r[idx, k].copy()
                r[idx, k] = r[idx, piv]
                r[idx, piv] = rk
                det = np.where(swap, -det, det)
            pivot = m[:, k, k]
            det = det * pivot
            if k + 1 < n:
                lk = m[:, k + 1:, k] / pivot[:, None]
                m[:, k + 1:, k:] -= lk[:, :, None] * m[:, None, k, k:]
                r[:, k + 1:] -= lk[:, :, None] * r[:, None, k]
        y = np.empty_like(r)
        for k in range(n - 1, -1, -1):
            s = r[:, k] - np.einsum("ij,ijk->ik", m[:, k, k + 1:], y[:, k + 1:])
            y[:, k] = s / m[:, k, k][:, None]
    return y, det
