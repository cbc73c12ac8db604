"""Independent reference solutions for classical beam / string / frame problems.

Everything here is derived from the governing ODEs and boundary conditions
(see DERIVATIONS.md); nothing is taken from flexnet.  Units: EI = sigma = L = 1
for beams (omega = lambda**2 in sqrt(EI/(sigma L^4))), T = rho = L = 1 for
strings (omega = lambda in sqrt(T/(rho L^2))).

The module also holds the small numerical toolkit shared with
``paper_models.py``:

* ``roots_in`` / ``first_roots``: scan a real function on a grid, bracket every
  sign change, refine with ``scipy.optimize.brentq`` (rtol 1e-15) and look for
  hidden root pairs at local minima of |f| (a finer rescan there).
* ``beam_rows``: rows of the general beam solution in the *normalised* basis
  ``[sin lx, cos lx, exp(l(x-L)), exp(-lx)]`` on a segment [0, L].  This spans
  the same space as sin, cos, sinh, cosh (the change of basis has determinant
  2 exp(-lL) > 0, so determinant signs and roots are unchanged) but stays O(1)
  for large l, so determinants of assembled boundary-value matrices are well
  conditioned entire functions.
* ``equilibrated_det``: determinant after scaling every row by 1/max|row|
  (a positive factor: roots and sign changes are unchanged).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

__all__ = [
    "roots_in", "first_roots", "merge_close", "beam_rows", "equilibrated_det", "assemble",
    "cantilever", "free_free", "pinned_pinned", "clamped_clamped", "tip_mass",
    "clamped_pinned", "pinned_free", "string_fixed_fixed_mass",
    "beam_column_pinned", "beam_column_clamped", "beam_column_cantilever",
    "portal_frame", "portal_frame_det",
]

# ----------------------------------------------------------------------------
# root finding
# ----------------------------------------------------------------------------


def _brent(f, a, b):
    return brentq(f, a, b, xtol=1e-300, rtol=1e-15, maxiter=1000)


def merge_close(xs, rtol=1e-11):
    """Sort and merge values that agree to rtol (used to de-duplicate roots)."""
    out = []
    for x in sorted(xs):
        if out and abs(x - out[-1]) <= rtol * max(1.0, abs(x)):
            continue
        out.append(x)
    return out


def roots_in(f, a, b, step, vectorized=False, _depth=0):
    """All roots of the real function f in (a, b].

    Grid scan with spacing <= step, sign-change bracketing + brentq, and a
    finer rescan (step/64) around every local minimum of |f| that shows no
    sign change (a possible pair of close roots)."""
    npts = max(3, int(math.ceil((b - a) / step)) + 1)
    xs = np.linspace(a, b, npts)
    if vectorized:
        fs = np.asarray(f(xs), dtype=float)
    else:
        fs = np.array([float(f(x)) for x in xs])
    roots = []
    for i in range(npts - 1):
        if fs[i] == 0.0 and i > 0:
            roots.append(float(xs[i]))
        elif fs[i] * fs[i + 1] < 0.0:
            roots.append(_brent(f, float(xs[i]), float(xs[i + 1])))
    if fs[-1] == 0.0:
        roots.append(float(xs[-1]))
    if _depth < 2:
        af = np.abs(fs)
        for i in range(1, npts - 1):
            if (fs[i - 1] * fs[i] > 0.0 and fs[i] * fs[i + 1] > 0.0
                    and af[i] < af[i - 1] and af[i] < af[i + 1]):
                roots.extend(roots_in(f, float(xs[i - 1]), float(xs[i + 1]),
                                      (xs[1] - xs[0]) / 64.0, vectorized,
                                      _depth + 1))
    return merge_close(roots)


def first_roots(f, n, start, step, chunk=None, vectorized=False, stop=1e7):
    """First n roots of f larger than ``start`` (scan in chunks)."""
    if chunk is None:
        chunk = 400 * step
    roots = []
    a = start
    while len(roots) < n:
        if a > stop:
            raise RuntimeError("first_roots: not enough roots found")
        b = a + chunk
        roots = merge_close(roots + roots_in(f, a, b, step, vectorized))
        a = b
    return roots[:n]


def equilibrated_det(M):
    """det(M) after scaling each row by 1/max|row| (sign/roots unchanged).
    M may be a stack (..., n, n)."""
    M = np.asarray(M)
    s = np.max(np.abs(M), axis=-1, keepdims=True)
    s = np.where(s == 0, 1.0, s)
    return np.linalg.det(M / s)


def assemble(rows, shape=()):
    """Build a (stack of) matrices from rows given as lists of column blocks.
    A block is an array of shape (k,) + shape (k columns), or a scalar /
    shape-shaped array (one column).  Returns an array (*shape, nrows, ncols)."""
    shape = tuple(shape)
    out = []
    for r in rows:
        parts = []
        for blk in r:
            blk = np.asarray(blk)
            if blk.ndim == 0 or blk.shape == shape:
                blk = np.broadcast_to(blk, shape)[None]
            else:
                blk = np.broadcast_to(blk, (blk.shape[0],) + shape)
            parts.append(blk)
        out.append(np.concatenate(parts, axis=0))
    return np.moveaxis(np.stack(out), [0, 1], [-2, -1])


# ----------------------------------------------------------------------------
# normalised beam basis
# ----------------------------------------------------------------------------


def beam_rows(lam, L, x, k):
    """k-th x-derivative (k = 0..3) of the basis
    [sin(lam x), cos(lam x), exp(lam (x-L)), exp(-lam x)] at local x."""
    sk = lam ** k
    return np.array([
        sk * np.sin(lam * x + k * np.pi / 2),
        sk * np.cos(lam * x + k * np.pi / 2),
        sk * np.exp(lam * (x - L)),
        ((-lam) ** k) * np.exp(-lam * x),
    ])


# ----------------------------------------------------------------------------
# single beams (lambda values; omega = lambda**2)
# ----------------------------------------------------------------------------


def cantilever(n):
    """Clamped-free beam: y(0)=y'(0)=0, y''(1)=y'''(1)=0  =>  1 + cos l cosh l = 0.
    Normalised form used: cos l + sech l = 0.  Returns lambda_1..lambda_n."""
    f = lambda l: np.cos(l) + 1.0 / np.cosh(l)
    return first_roots(f, n, 0.5, 0.05, vectorized=True)


def free_free(n):
    """Free-free beam (flexible modes only): 1 - cos l cosh l = 0
    (cos l - sech l = 0), the double rigid root l = 0 excluded."""
    f = lambda l: np.cos(l) - 1.0 / np.cosh(l)
    return first_roots(f, n, 0.5, 0.05, vectorized=True)


def pinned_pinned(n):
    """Pinned-pinned: sin l = 0  =>  l_k = k pi."""
    return [k * math.pi for k in range(1, n + 1)]


def clamped_clamped(n):
    """Clamped-clamped: 1 - cos l cosh l = 0 (same roots as free-free)."""
    return free_free(n)


def clamped_pinned(n):
    """Clamped-pinned: tan l = tanh l, used as sin l - cos l tanh l = 0 (l > 0)."""
    f = lambda l: np.sin(l) - np.cos(l) * np.tanh(l)
    return first_roots(f, n, 0.5, 0.05, vectorized=True)


def pinned_free(n):
    """Pinned-free (flexible only): y(0)=y''(0)=0, y''(1)=y'''(1)=0 gives
    tan l = tanh l as well; the rigid rotation l = 0 excluded."""
    return clamped_pinned(n)


def tip_mass(M, n, clamped=False):
    """Beam free (or clamped) at x = 0 with a point mass M (in units of the
    beam's mass) at x = 1: y''(1) = 0 and y'''(1) + M l^4 y(1) = 0 (the end
    shear is the mass's inertia force).  Flexible roots only.

    Sign check (test_reference_selfcheck): clamped with M = 1 gives the
    classical 1 + cos l cosh l + M l (cos l sinh l - sin l cosh l) = 0,
    l_1 = 1.24792."""
    def f(l):
        start = (beam_rows(l, 1.0, 0.0, 0), beam_rows(l, 1.0, 0.0, 1)) if clamped else \
            (beam_rows(l, 1.0, 0.0, 2), beam_rows(l, 1.0, 0.0, 3))
        end = (beam_rows(l, 1.0, 1.0, 2),
               beam_rows(l, 1.0, 1.0, 3) + M * l**4 * beam_rows(l, 1.0, 1.0, 0))
        return equilibrated_det(np.array(start + end))
    return first_roots(f, n, 0.3, 0.01)


# ----------------------------------------------------------------------------
# string with a central point mass
# ----------------------------------------------------------------------------


def string_fixed_fixed_mass(mu_ratio, n):
    """Taut string (T = rho = L = 1) fixed at both ends, point mass M = mu_ratio
    at x = 1/2.  z'' + l^2 z = 0, omega = l.
    Antisymmetric modes: node at the mass, sin(l/2) = 0 -> l = 2 k pi.
    Symmetric modes: z = sin(l x) on [0, 1/2]; mass equation
    -M l^2 z(1/2) = -2 z'(1/2)  =>  M l sin(l/2) - 2 cos(l/2) = 0."""
    M = float(mu_ratio)
    f = lambda l: M * l * np.sin(l / 2) - 2.0 * np.cos(l / 2)
    sym = first_roots(f, n, 1e-3, 0.02, vectorized=True)
    anti = [2 * k * math.pi for k in range(1, n + 1)]
    return sorted(sym + anti)[:n]


# ----------------------------------------------------------------------------
# beam-columns (EI = sigma = L = 1, compressive p = P L^2/EI, p < 0: tension)
# y'''' + p y'' - omega^2 y = 0,  y = A sinh(a x) + B cosh(a x) + C sin(b x) + D cos(b x)
# a^2 = (-p + sqrt(p^2 + 4 w^2))/2,  b^2 = (p + sqrt(p^2 + 4 w^2))/2,
# a^2 b^2 = w^2,  b^2 - a^2 = p.
# ----------------------------------------------------------------------------


def _ab(p, w):
    r = np.sqrt(p * p + 4.0 * w * w)
    a2 = np.where(p > 0, 2.0 * w * w / (p + r), (r - p) / 2.0)  # cancellation-free
    b2 = np.where(p < 0, 2.0 * w * w / (r - p), (r + p) / 2.0)
    return np.sqrt(a2), np.sqrt(b2)


def beam_column_pinned(p, n):
    """Pinned-pinned beam-column: y = sin(k pi x) exactly, so
    omega_k^2 = (k pi)^4 - p (k pi)^2  (requires p < pi^2)."""
    if p >= math.pi ** 2:
        raise ValueError("beam_column_pinned: p must be below the buckling load pi^2")
    return [k * math.pi * math.sqrt((k * math.pi) ** 2 - p) for k in range(1, n + 1)]


def beam_column_clamped(p, n):
    """Clamped-clamped beam-column; characteristic equation (derived)
        2 a b (1 - cosh a cos b) + (a^2 - b^2) sinh a sin b = 0
    (p = 0 gives 1 - cos l cosh l = 0).  Solved as
        2 (sech a - cos b) + (a^2 - b^2) (tanh a / a) (sin b / b) = 0
    (divided by a b cosh a > 0, which also removes the trivial root omega = 0).
    Valid for p < 4 pi^2 (buckling).  Returns omega_1..omega_n."""
    if p >= 4 * math.pi ** 2:
        raise ValueError("beam_column_clamped: p must be below 4 pi^2")

    def g(mu):
        w = mu * mu
        a, b = _ab(p, w)
        return (2.0 * (1.0 / np.cosh(a) - np.cos(b))
                + (a * a - b * b) * (np.tanh(a) / a) * (np.sin(b) / b))

    mus = first_roots(g, n, 1e-3, 0.01, vectorized=True)
    return [m * m for m in mus]


def beam_column_cantilever(p, n):
    """Clamped-free beam-column, dead (direction-fixed) compressive tip load.
    Free end: y''(1) = 0 and y'''(1) + p y'(1) = 0 (zero transverse force).
    Characteristic equation (derived):
        2 a^2 b^2 + (a^4 + b^4) cosh a cos b + a b (a^2 - b^2) sinh a sin b = 0
    i.e. 2 w^2 + (p^2 + 2 w^2) cosh a cos b - p w sinh a sin b = 0; p = 0 gives
    1 + cos l cosh l = 0, omega -> 0 at p = pi^2/4.  Solved divided by cosh a."""
    if p >= math.pi ** 2 / 4:
        raise ValueError("beam_column_cantilever: p must be below pi^2/4")

    def g(mu):
        w = mu * mu
        a, b = _ab(p, w)
        return (2.0 * w * w / np.cosh(a) + (p * p + 2.0 * w * w) * np.cos(b)
                - p * w * np.tanh(a) * np.sin(b))

    mus = first_roots(g, n, 1e-3, 0.01, vectorized=True)
    return [m * m for m in mus]


# ----------------------------------------------------------------------------
# portal frame
# ----------------------------------------------------------------------------


def portal_frame_det(lam):
    """Determinant (row-equilibrated, normalised basis) of the portal frame BVP
    (lam may be an array).

    Model: columns 1 (X = 0) and 2 (X = 1), height 1, clamped at Y = 0; beam of
    span 1 along Y = 1, rigidly joined to both column tops.  EI = sigma = 1 for
    all members, members axially rigid, in-plane bending only.
    Column i: v_i(t), t = Y in [0,1], displacement in +X.  Beam: w(xi),
    xi = X in [0,1], displacement in +Y.  Sway unknown u (beam axial / column
    top displacement); beam mass sigma*span = 1 moves with u.
    Conditions (from the energy, rotations counter-clockwise: beam w', column -v'):
      v_i(0) = v_i'(0) = 0;
      corner 1: v1(1) = u, w(0) = 0, w'(0) = -v1'(1), v1''(1) + w''(0) = 0;
      corner 2: v2(1) = u, w(1) = 0, w'(1) = -v2'(1), v2''(1) - w''(1) = 0;
      sway:     -omega^2 u = v1'''(1) + v2'''(1)      (omega = lam^2).
    Unknowns: [c1(4), c2(4), cb(4), u] -> 13 x 13."""
    lam = np.asarray(lam, dtype=float)
    R = lambda x, k: beam_rows(lam, 1.0, x, k)
    z = np.zeros((4,) + lam.shape)
    rows = []

    def row(c1=z, c2=z, cb=z, u=0.0):
        rows.append([c1, c2, cb, u])

    for k in (0, 1):
        row(c1=R(0, k))
        row(c2=R(0, k))
    row(c1=R(1, 0), u=-1.0)
    row(cb=R(0, 0))
    row(c1=R(1, 1), cb=R(0, 1))
    row(c1=R(1, 2), cb=R(0, 2))
    row(c2=R(1, 0), u=-1.0)
    row(cb=R(1, 0))
    row(c2=R(1, 1), cb=R(1, 1))
    row(c2=R(1, 2), cb=-R(1, 2))
    row(c1=R(1, 3), c2=R(1, 3), u=lam ** 4)
    return equilibrated_det(assemble(rows, lam.shape))


def portal_frame(n):
    """First n natural frequencies omega (in sqrt(EI/(sigma L^4))) of the plane
    portal frame described in ``portal_frame_det`` (13 x 13 BVP determinant,
    roots in lam = sqrt(omega))."""
    lams = first_roots(portal_frame_det, n, 0.3, 0.005, vectorized=True)
    return [l * l for l in lams]
