"""Bending under a constant axial load (beam-column) kernel.

Dimensionless problem ``y'''' + p y'' - z y = 0`` on ``0 <= x <= 1`` with
``p = P L**2 / EI`` (compression positive, tension negative) and
``z = omega**2 m L**4 / EI`` (``EI = L = 1``).

Conventions are those of :mod:`flexnet.elements.bending`: DOFs
``[v1, theta1, v2, theta2]``, end forces ``[F1, M1, F2, M2]`` positive along
the DOFs. The end shear includes the axial-load term, from the virtual work
of ``int y'' dy'' - p y' dy' - z y dy``::

    F1 = (y''' + p y')(0),  M1 = -y''(0),  F2 = -(y''' + p y')(1),  M2 = y''(1)

so that ``K`` is symmetric and ``K(0, p) = K_static - p K_geo + O(p**2)``.

Numerics. The characteristic roots are ``+-alpha, +-i beta`` with
``alpha**2 = (-p + q)/2``, ``beta**2 = (p + q)/2``, ``q = sqrt(p**2 + 4 z)``
(the small one from ``alpha**2 beta**2 = z``, no cancellation; near the
double root ``q ~ 0`` both from ``q`` so that ``beta**2 - alpha**2 = p``).
``K = A B**-1`` (``B``: end values and slopes of four basis functions, ``A``:
their end forces) in a basis chosen for conditioning:

* all roots small (``max(|alpha|, |beta|) <= 2``): the fundamental
  (initial-value) solutions from the power series of the ODE, entire in
  ``p`` and ``z``;
* real ``(z, p)`` (and complex steps off them) -- only real functions, so
  that ``Im K(z + i h) / h`` is exact:

  - ``p**2 + 4z >= 0``: per root pair ``+-sqrt(w)`` a series pair
    ``cosh(r x), sinh(r x)/r`` (``|w| <= 1``), a trigonometric pair
    (``w < 0``) or real end-scaled exponentials ``exp(r (x - x0))``
    (``w > 0``, modulus <= 1 on ``[0, 1]``), the roots refined by one
    compensated Newton step (their rounding is a phase error that the poles
    amplify at large ``|r|``);
  - ``z < 0`` with complex conjugate roots, or nearly equal real roots
    (tension, ``z ~ -p**2/4``): pairs ``exp(+-m (x - x0)) {cosh(d x),
    sinh(d x)/d}`` with ``m**2 = M = (sqrt(-z) - p/2)/2`` and
    ``d**2 = W = -(sqrt(-z) + p/2)/2`` -- symmetric in the roots, hence
    analytic through the double root where ``q`` is not;
  - compression near the double root (all roots near ``+-i sqrt(p/2)``):
    products ``{cosh, sinh/.}(sqrt(M) x) x {cosh, sinh/.}(sqrt(W) x)``;

* complex ``(z, p)``: one small pair as above, or the roots grouped
  ``(alpha, +-i beta)``, ``(-alpha, -+i beta)`` by the sign of their real
  parts (closest together where they nearly coincide), a close group as a
  divided-difference pair ``exp(m t) cosh(d t)``, ``exp(m t) sinh(d t)/d``,
  a distant one as end-scaled exponentials.

Displacement and force rows are scaled by powers of ``max(1, |alpha|, |beta|)``
and basis columns normalised before a pivoted solve; the result is
symmetrised. Everything is analytic in ``z`` (and ``p``): magnitudes only
select branches. Real ``z`` and ``p`` give real results.
"""
from __future__ import annotations

from math import comb, factorial

import numpy as np

from .special import (cosh_sinhc_sq, finish, prepare, quadratic_residual, real_only,
                      sign_logabs, solve_small, sqrt_residual)

__all__ = ["beam_column_stiffness", "beam_column_char", "beam_column_count",
           "beam_column_transfer"]

_R_SERIES = 2.0   # fundamental series when max(|alpha|, |beta|) <= this
_R_PAIR = 1.0     # a pair (r, -r) or a close pair uses series in (half-distance)**2
_CROSS = 1.0      # minimal distance between roots in different groups
_N_SERIES = 44    # Taylor terms of the fundamental solutions (2**44/44! ~ 1e-41)

_W = np.zeros((4, _N_SERIES + 4))
for _j in range(4):
    for _m in range(_j, _N_SERIES + 4):
        _W[_j, _m] = 1.0 / factorial(_m - _j)


# --------------------------------------------------------------------------
# roots
# --------------------------------------------------------------------------

def _roots(z, p):
    """alpha**2, beta**2 with ``beta**2 - alpha**2 = p``, ``alpha**2 beta**2 = z``."""
    q = np.sqrt(p * p + 4 * z)
    pos = p.real >= 0
    bb = (p + q) / 2          # beta**2 without cancellation when Re p >= 0
    aa = (q - p) / 2          # alpha**2 without cancellation when Re p < 0
    # Near the double root (q ~ 0) keep beta**2 - alpha**2 = p exactly: the
    # product then still equals z to rounding, and the roots solve a nearby
    # equation (alpha**2 = z / beta**2 would perturb p by sqrt(eps)).
    near = np.abs(q) < 0.5 * np.abs(p)
    with np.errstate(divide="ignore", invalid="ignore"):
        a2 = np.where(pos & ~near, z / np.where(bb == 0, 1, bb), aa)
        b2 = np.where(~pos & ~near, z / np.where(aa == 0, 1, aa), bb)
    a2 = np.where(pos & ~near & (bb == 0), 0, a2)
    b2 = np.where(~pos & ~near & (aa == 0), 0, b2)
    return a2, b2


# --------------------------------------------------------------------------
# fundamental solutions by series (all roots small)
# --------------------------------------------------------------------------

def _phi_series(z, p):
    """Transfer of ``[y, y', y'', y''']`` over ``[0, 1]``: ``Phi[j, k] = phi_k^(j)(1)``.

    ``b_n = phi^(n)(0)`` obey ``b_{n+4} = -p b_{n+2} + z b_n``; then
    ``phi^(j)(1) = sum_m b_m / (m - j)!``.
    """
    n = z.shape[0]
    b = np.zeros((n, 4, _N_SERIES + 4), dtype=complex)
    b[:, np.arange(4), np.arange(4)] = 1.0
    zz, pp = z[:, None], p[:, None]
    for m in range(_N_SERIES):
        b[:, :, m + 4] = -pp * b[:, :, m + 2] + zz * b[:, :, m]
    return np.einsum("nkm,jm->njk", b, _W)


def _stiffness_from_phi(phi, p):
    """K = A B**-1 in the fundamental basis (B = [[I, 0], [P, Q]])."""
    n = phi.shape[0]
    a = np.zeros((n, 4, 4), dtype=complex)
    a[:, 0, 1] = p
    a[:, 0, 3] = 1.0
    a[:, 1, 2] = -1.0
    a[:, 2, :] = -(phi[:, 3, :] + p[:, None] * phi[:, 1, :])
    a[:, 3, :] = phi[:, 2, :]
    q = phi[:, 0:2, 2:4]
    delta = q[:, 0, 0] * q[:, 1, 1] - q[:, 0, 1] * q[:, 1, 0]
    qinv = np.empty_like(q)
    with np.errstate(divide="ignore", invalid="ignore"):
        qinv[:, 0, 0] = q[:, 1, 1] / delta
        qinv[:, 1, 1] = q[:, 0, 0] / delta
        qinv[:, 0, 1] = -q[:, 0, 1] / delta
        qinv[:, 1, 0] = -q[:, 1, 0] / delta
        ar_qinv = a[:, :, 2:4] @ qinv
        k = np.empty_like(a)
        k[:, :, 0:2] = a[:, :, 0:2] - ar_qinv @ phi[:, 0:2, 0:2]
        k[:, :, 2:4] = ar_qinv
    return k, delta


# --------------------------------------------------------------------------
# well-conditioned bases for larger roots
# --------------------------------------------------------------------------
#
# A basis is described by flat arrays: ``pair`` (n, 2) tells whether block 0
# (columns 0, 1) / block 1 (columns 2, 3) is a *pair* -- the two functions
# ``exp(m t) cosh(d t)``, ``exp(m t) sinh(d t)/d`` (t = x - x0, w = d**2) that
# span ``exp((m +- d) t)`` -- or two *singles* ``exp(r (x - x0))``; ``m``, ``w``
# (n, 2) per block, ``roots``, ``droots`` and ``x0`` (n, 4) per column, ``dd``
# (n, 2) a first-order correction of ``d``. Shifts x0 in {0, 1} keep every
# exponential at modulus <= 1 on [0, 1].

def _finish_basis(pair, m, w, roots, droots=None, dd=None):
    x0 = (roots.real > 0).astype(float)
    for blk in range(2):
        c = 2 * blk
        shift = (m[:, blk].real > 0).astype(float)
        x0[:, c] = np.where(pair[:, blk], shift, x0[:, c])
        x0[:, c + 1] = np.where(pair[:, blk], shift, x0[:, c + 1])
    if droots is None:
        droots = np.zeros_like(roots)
    if dd is None:
        dd = np.zeros_like(m)
    return dict(pair=pair, m=m, w=w, roots=roots, x0=x0, droots=droots, dd=dd)


def _basis_general(a2, b2):
    """Basis for complex (z, p).

    One root pair small (``|r| <= 1``): ``cosh(r x), sinh(r x)/r`` (series in
    ``r**2``) and end-scaled exponentials for the other pair. Otherwise the
    roots are grouped ``(alpha, s i beta)``, ``(-alpha, -s i beta)`` with real
    parts of equal sign (closest together if the other grouping would split
    two nearly equal roots, ``z ~ -p**2/4``): a close group is a pair, a
    distant one two singles.
    """
    n = a2.shape[0]
    alpha, beta = np.sqrt(a2), np.sqrt(b2)
    ib = 1j * beta
    abs_a, abs_b = np.abs(alpha), np.abs(beta)
    case_a = np.minimum(abs_a, abs_b) <= _R_PAIR

    s = np.where(alpha.real * ib.real >= 0, 1.0, -1.0)
    s = np.where(np.abs(alpha + s * ib) < _CROSS, -s, s)
    r2 = s * ib
    m = (alpha + r2) / 2
    d = (alpha - r2) / 2
    close = np.abs(d) <= _R_PAIR

    a_small = abs_a <= abs_b
    ws = np.where(a_small, a2, -b2)
    rs = np.where(a_small, alpha, ib)
    rl = np.where(a_small, ib, alpha)

    pair0 = case_a | close
    pair1 = ~case_a & close
    m0 = np.where(case_a, 0, m)
    w0 = np.where(case_a, ws, d * d)
    roots = np.empty((n, 4), dtype=complex)
    roots[:, 0] = np.where(case_a, rs, alpha)
    roots[:, 1] = np.where(case_a, -rs, r2)
    roots[:, 2] = np.where(case_a, rl, -alpha)
    roots[:, 3] = np.where(case_a, -rl, -r2)
    return _finish_basis(np.stack([pair0, pair1], 1), np.stack([m0, -m0], 1),
                         np.stack([w0, w0], 1), roots)


def _mw(z, p):
    """``M, W`` with roots ``+-sqrt(M) +- sqrt(W)`` (useful for z < 0).

    ``M = (sqrt(-z) - p/2)/2``, ``W = -(sqrt(-z) + p/2)/2``: symmetric in the
    two root pairs, hence analytic through the double root ``z = -p**2/4``
    where ``sqrt(p**2 + 4 z)`` is not (a complex step there needs this).
    """
    s = np.sqrt(-z)
    return (s - p / 2) / 2, -(s + p / 2) / 2


def _basis_split(z, p, a2, b2):
    """Real (z, p) with real ``w1 = alpha**2``, ``w2 = -beta**2``, roots ``+-sqrt(w)``.

    Per root pair: a series pair (``|w| <= 1``), a trigonometric pair
    ``cos(rho x), sin(rho x)/rho`` (``w = -rho**2``) or real end-scaled
    exponentials (``w > 0``). Only real functions of real arguments, so a
    complex step off the real axis stays exact.
    """
    w1, w2 = a2, -b2
    r1, r2 = np.sqrt(w1), np.sqrt(w2)
    single1 = (np.abs(w1) > _R_PAIR ** 2) & (w1.real > 0)
    single2 = (np.abs(w2) > _R_PAIR ** 2) & (w2.real > 0)
    pair = np.stack([~single1, ~single2], 1)
    m = np.zeros((z.shape[0], 2), dtype=complex)
    w = np.stack([w1, w2], 1)
    roots = np.stack([r1, -r1, r2, -r2], 1)
    # One Newton step on w**2 + p w - z = 0 (residual summed error-free) plus
    # the square root's own rounding: root errors |r| eps are phase errors that
    # the poles amplify at large |r|; removing them makes the kernel as
    # accurate as the closed-form bending one.
    with np.errstate(divide="ignore", invalid="ignore"):
        dr = []
        for wi, ri in ((w1, r1), (w2, r2)):
            fp = 2 * wi + p
            ok = (np.abs(fp) > 1e-3 * (np.abs(wi) + np.abs(p))) & (np.abs(wi) > 0)
            dw = np.where(ok, -quadratic_residual(wi, p, z) / np.where(ok, fp, 1), 0)
            dri = (sqrt_residual(wi, ri) + dw) / (2 * ri)
            dr.append(np.where(ok & np.isfinite(dri), dri, 0))
    droots = np.stack([dr[0], -dr[0], dr[1], -dr[1]], 1)
    return _finish_basis(pair, m, w, roots, droots, np.stack(dr, 1))


def _basis_zpair(z, p):
    """Real z < 0 with roots ``+-(m +- d)``, ``m = sqrt(M) >= 1/2``, ``d**2 = W``.

    Pairs ``exp(+-m (x - x0)) {cosh(d x), sinh(d x)/d}``: complex conjugate
    roots ``+-(a +- i b)`` (``p**2 + 4z < 0``) or two nearly equal real root
    pairs (tension near ``z = -p**2/4``); real for real (z, p).
    """
    mm, ww = _mw(z, p)
    m = np.sqrt(mm)
    d = np.sqrt(ww)
    roots = np.stack([m + d, m - d, -m - d, -m + d], 1)
    pair = np.ones((z.shape[0], 2), dtype=bool)
    return _finish_basis(pair, np.stack([m, -m], 1), np.stack([ww, ww], 1), roots)


def _product_values(mm, ww, x):
    """G for the basis ``{C_M C_W, C_M S_W, S_M C_W, S_M S_W}``.

    ``C_X = cosh(sqrt(X) x)``, ``S_X = sinh(sqrt(X) x)/sqrt(X)``: the roots
    ``+-sqrt(M) +- sqrt(W)`` as products, bounded and well conditioned where
    both root pairs lie near ``+-i sqrt(p/2)`` (compression, ``z ~ -p**2/4``,
    ``|M|`` small), and real for real (z, p).
    """
    def funcs(v):
        c = np.empty(v.shape, dtype=complex)
        s = np.empty(v.shape, dtype=complex)
        small = np.abs(v) <= _R_PAIR ** 2
        c[small], s[small] = cosh_sinhc_sq(v[small], x)
        if (~small).any():
            d = np.sqrt(v[~small])
            c[~small] = np.cosh(d * x)
            s[~small] = np.sinh(d * x) / d
        # derivatives: C' = v S, S' = C
        dc = [c, v * s, v * c, v * v * s]
        ds = [s, c, v * s, v * c]
        return dc, ds

    cm, sm = funcs(mm)
    cw, sw = funcs(ww)
    g = np.empty(mm.shape + (4, 4), dtype=complex)
    for k, (fa, fb) in enumerate(((cm, cw), (cm, sw), (sm, cw), (sm, sw))):
        for j in range(4):
            g[:, j, k] = sum(comb(j, i) * fa[i] * fb[j - i] for i in range(j + 1))
    return g


def _classify(z, p, a2, b2):
    """Evaluation path per point: 0 series, 1 general, 2 split, 3 zpair, 4 product.

    Paths 2-4 (and 0) use real functions only for real (z, p); they are
    chosen for real points and complex steps off them. Near the compression
    double root the split basis degenerates (two trigonometric pairs of
    nearly equal frequency), and the product basis takes over.
    """
    kind = np.ones(z.shape, dtype=np.int8)
    scale = np.abs(z) + np.abs(p) ** 2 + 1.0
    real = ((np.abs(z.imag) <= 1e-8 * scale)
            & (np.abs(p.imag) <= 1e-8 * (np.abs(p) + np.sqrt(np.abs(z)) + 1.0)))
    disc = (p * p + 4 * z).real
    w1, w2 = a2.real, -b2.real
    big1, big2 = np.abs(a2) > _R_PAIR ** 2, np.abs(b2) > _R_PAIR ** 2
    gap = np.abs(np.sqrt(np.abs(w1)) - np.sqrt(np.abs(w2)))
    # tension: real roots r1 ~ r2 (pair half-distance <= 1, W <= 1)
    both_pos = big1 & big2 & (w1 > 0) & (w2 > 0) & (gap <= 2 * _R_PAIR)
    # compression: frequencies rho1 ~ rho2 (|M| = (gap/2)**2 <= 1/4)
    both_trig = big1 & big2 & (w1 < 0) & (w2 < 0) & (gap <= _R_PAIR)
    mm = _mw(z, p)[0].real
    split_ok = (disc >= 0) & ~both_pos & ~both_trig
    zpair = ((disc < 0) & (mm >= 0.25)) | ((disc >= 0) & both_pos)
    product = ((disc < 0) & (mm < 0.25)) | ((disc >= 0) & both_trig)
    kind[real & split_ok] = 2
    kind[real & zpair] = 3
    kind[real & product] = 4
    kind[np.maximum(np.abs(a2), np.abs(b2)) <= _R_SERIES ** 2] = 0
    return kind


def _pair_values(m, w, t, dd=None):
    """Derivatives 0..3 of exp(m t) cosh(d t) and exp(m t) sinh(d t)/d (w = d**2).

    With ``r = m +- d`` the j-th derivatives are binomial sums in m and d; only
    even powers of d survive, so they are analytic in w. ``cosh(d t)`` and
    ``sinh(d t)/d`` come from series in ``w t**2`` for ``|w| <= 1`` and
    directly otherwise (only for bounded, trigonometric pairs, ``d`` nearly
    imaginary); ``dd`` moves ``d`` to first order.
    """
    t = np.broadcast_to(t, m.shape)
    e = np.exp(m * t)
    ch = np.empty(m.shape, dtype=complex)
    shc = np.empty(m.shape, dtype=complex)
    big = np.abs(w) > _R_PAIR ** 2
    ch[~big], shc[~big] = cosh_sinhc_sq(w[~big], t[~big])
    if big.any():
        d = np.sqrt(w[big])
        tb = t[big]
        cb = np.cosh(d * tb)
        sb = np.sinh(d * tb) / d
        if dd is not None:
            e_d = dd[big]
            cb, sb = cb + e_d * tb * d * sb, sb + e_d * (tb * cb - sb) / d
        ch[big], shc[big] = cb, sb
    sh_d = w * shc                       # d sinh(d t)
    g = np.empty((2, 4) + m.shape, dtype=complex)
    for j in range(4):
        g1 = np.zeros(m.shape, dtype=complex)
        g2 = np.zeros(m.shape, dtype=complex)
        for i in range(j + 1):
            cm = comb(j, i) * m ** (j - i)
            wi = w ** (i // 2)
            if i % 2 == 0:
                g1 = g1 + cm * wi * ch
                g2 = g2 + cm * wi * shc
            else:
                g1 = g1 + cm * wi * sh_d
                g2 = g2 + cm * wi * ch
        g[0, j] = e * g1
        g[1, j] = e * g2
    return g


def _values(basis, x):
    """G[n, j, k]: j-th derivative of basis function k at the point x."""
    roots, x0 = basis["roots"], basis["x0"]
    n = roots.shape[0]
    g = np.empty((n, 4, 4), dtype=complex)
    with np.errstate(under="ignore"):
        t = x - x0
        e = np.exp(roots * t) * (1 + basis["droots"] * t)
        for j in range(4):
            g[:, j, :] = roots ** j * e
        for blk in range(2):
            sel = basis["pair"][:, blk]
            if sel.any():
                c = 2 * blk
                pv = _pair_values(basis["m"][sel, blk], basis["w"][sel, blk], x - x0[sel, c],
                                  basis["dd"][sel, blk])
                g[sel, :, c] = pv[0].T
                g[sel, :, c + 1] = pv[1].T
    return g


def _det_initial(basis):
    """log|det| and phase of the basis' initial data ``[g_k^(j)(0)]``.

    Unshifted: the Vandermonde determinant of the roots without the factors
    of paired roots (a pair is ``[e_a, e_b]`` times a matrix of determinant
    ``-1/(r_a - r_b)``); each shift x0 multiplies by ``exp(-r x0)``.
    """
    r = basis["roots"]
    pair = basis["pair"]
    det = np.ones(r.shape[0], dtype=complex)
    for i in range(4):
        for k in range(i + 1, 4):
            f = r[:, k] - r[:, i]
            if (i, k) == (0, 1):
                f = np.where(pair[:, 0], 1, f)
            elif (i, k) == (2, 3):
                f = np.where(pair[:, 1], 1, f)
            det = det * f
    shift = np.sum(r * basis["x0"], axis=1)
    with np.errstate(divide="ignore"):
        return np.log(np.abs(det)) - shift.real, det / np.abs(det) * np.exp(-1j * shift.imag)


def _basis_values(z, p, a2, b2, kind):
    """G(0), G(1) (n, 4, 4) of the chosen basis and log|det|, phase of G(0)."""
    n = z.shape[0]
    g0 = np.empty((n, 4, 4), dtype=complex)
    g1 = np.empty((n, 4, 4), dtype=complex)
    logdc = np.empty(n)
    phdc = np.empty(n, dtype=complex)
    for code in (1, 2, 3):
        sel = kind == code
        if not sel.any():
            continue
        if code == 1:
            basis = _basis_general(a2[sel], b2[sel])
        elif code == 2:
            basis = _basis_split(z[sel], p[sel], a2[sel], b2[sel])
        else:
            basis = _basis_zpair(z[sel], p[sel])
        g0[sel] = _values(basis, 0.0)
        g1[sel] = _values(basis, 1.0)
        logdc[sel], phdc[sel] = _det_initial(basis)
    sel = kind == 4
    if sel.any():
        mm, ww = _mw(z[sel], p[sel])
        g0[sel] = _product_values(mm, ww, 0.0)
        g1[sel] = _product_values(mm, ww, 1.0)
        det = 4 * (mm - ww)                       # = 4 sqrt(-z)
        logdc[sel], phdc[sel] = np.log(np.abs(det)), det / np.abs(det)
    return g0, g1, logdc, phdc


def _sigma(a2, b2):
    return np.maximum(1.0, np.sqrt(np.maximum(np.abs(a2), np.abs(b2))))


def _stiffness_basis(z, p, a2, b2, kind, want_char=False):
    """K = A B**-1 in a conditioned basis, and optionally (phase, log|Delta|)."""
    g0, g1, logdc, phdc = _basis_values(z, p, a2, b2, kind)
    sig = _sigma(a2, b2)
    s1, s2, s3 = sig[:, None], sig[:, None] ** 2, sig[:, None] ** 3
    pp = p[:, None]
    # rows scaled so every entry is O(1): v, theta/sigma, forces/sigma**3, moments/sigma**2
    bmat = np.stack([g0[:, 0], g0[:, 1] / s1, g1[:, 0], g1[:, 1] / s1], 1)
    amat = np.stack([(g0[:, 3] + pp * g0[:, 1]) / s3, -g0[:, 2] / s2,
                     -(g1[:, 3] + pp * g1[:, 1]) / s3, g1[:, 2] / s2], 1)
    nu = np.max(np.abs(bmat), axis=1)            # column norms (real, cancel exactly)
    nu = np.where(nu > 0, nu, 1.0)
    bmat = bmat / nu[:, None, :]
    amat = amat / nu[:, None, :]
    y, det_b = solve_small(np.swapaxes(bmat, 1, 2), np.swapaxes(amat, 1, 2))
    kt = np.swapaxes(y, 1, 2)
    sf = np.stack([sig ** 3, sig ** 2, sig ** 3, sig ** 2], 1)
    sd = np.stack([np.ones_like(sig), 1 / sig, np.ones_like(sig), 1 / sig], 1)
    k = sf[:, :, None] * kt * sd[:, None, :]
    if not want_char:
        return k, None
    # Delta = det B_G / det G(0) (B_G = B_fundamental G(0))
    with np.errstate(divide="ignore", invalid="ignore"):
        logabs = (np.log(np.abs(det_b)) + np.sum(np.log(nu), axis=1) + 2 * np.log(sig)
                  - logdc)
        phase = det_b / np.abs(det_b) / phdc
    return k, (phase, logabs)


def _split(z, p):
    a2, b2 = _roots(z, p)
    return a2, b2, _classify(z, p, a2, b2)


# --------------------------------------------------------------------------
# public kernels
# --------------------------------------------------------------------------

def beam_column_stiffness(z, p):
    """Exact dynamic stiffness of a beam-column (bending with constant axial load).

    Parameters
    ----------
    z : array_like, real or complex
        ``omega**2 m L**4 / EI`` (``-s**2 m L**4 / EI`` for a Laplace variable).
    p : array_like, real (complex accepted)
        ``P L**2 / EI``, compression positive. Broadcast against ``z``.

    Returns
    -------
    ndarray, shape ``broadcast(z, p).shape + (4, 4)``
        Symmetric ``K`` mapping ``[v1, theta1, v2, theta2]`` to
        ``[F1, M1, F2, M2]`` (units ``EI/L**3``, ``EI/L**2``, ``EI/L``).
        Equals :func:`~flexnet.elements.bending.bending_stiffness` at
        ``p = 0`` and the classical stability matrix at ``z = 0``. Poles at
        the clamped-clamped frequencies (zeros of :func:`beam_column_char`).
    """
    (zf, pf), shape, is_real = prepare(z, p)
    a2, b2, kind = _split(zf, pf)
    series = kind == 0
    k = np.empty((zf.shape[0], 4, 4), dtype=complex)
    if series.any():
        k[series] = _stiffness_from_phi(_phi_series(zf[series], pf[series]), pf[series])[0]
    rest = ~series
    if rest.any():
        k[rest] = _stiffness_basis(zf[rest], pf[rest], a2[rest], b2[rest], kind[rest])[0]
    k = 0.5 * (k + np.swapaxes(k, 1, 2))
    return finish(k, shape, is_real)


def beam_column_char(z, p):
    """Clamped-clamped characteristic function of the beam-column.

    ``Delta = phi2(1) phi3'(1) - phi3(1) phi2'(1)`` for the fundamental
    solutions (``phi_k^(j)(0) = delta_jk``): entire in ``z`` and ``p``, basis
    independent, equal to
    :func:`~flexnet.elements.bending.bending_char` at ``p = 0``, and in closed
    form ``[2 a b (1 - cosh a cos b) + (a**2 - b**2) sinh a sin b] /
    (a b (a**2 + b**2)**2)`` with ``a, b = alpha, beta``. Its zeros are the
    clamped-clamped frequencies (and, at ``z = 0``, the buckling loads).

    Parameters
    ----------
    z, p : array_like
        As for :func:`beam_column_stiffness`.

    Returns
    -------
    sign : ndarray
        +-1.0 for real ``z`` and ``p``; a complex unit phase otherwise.
    logabs : ndarray (float)
        ``log |Delta|``, without overflow.
    """
    (zf, pf), shape, is_real = prepare(z, p)
    a2, b2, kind = _split(zf, pf)
    series = kind == 0
    sign = np.empty_like(zf)
    logabs = np.empty(zf.shape)
    if series.any():
        delta = _stiffness_from_phi(_phi_series(zf[series], pf[series]), pf[series])[1]
        sign[series], logabs[series] = sign_logabs(delta, is_real)
    rest = ~series
    if rest.any():
        _, (ph, la) = _stiffness_basis(zf[rest], pf[rest], a2[rest], b2[rest], kind[rest],
                                       True)
        sign[rest] = np.sign(ph.real) if is_real else ph
        logabs[rest] = la
    return finish(sign, shape, is_real), logabs.reshape(shape)


def beam_column_transfer(z, p):
    """Transfer matrix of the state ``[v, theta, M, V]`` from ``x = 0`` to ``x = 1``.

    Conventions: ``theta = v'``, ``M = EI v''``, ``V = -EI (v''' + p v')``
    (the shear including the axial-load term), so the nodal forces of
    :func:`beam_column_stiffness` are ``F1 = -V(0)``, ``M1 = -M(0)``,
    ``F2 = V(1)``, ``M2 = M(1)``; at ``p = 0`` it equals
    :func:`~flexnet.elements.bending.bending_transfer`.

    Parameters
    ----------
    z, p : array_like
        As for :func:`beam_column_stiffness`.

    Returns
    -------
    ndarray, shape ``broadcast(z, p).shape + (4, 4)``
        ``S Phi S`` with ``Phi`` the transfer of ``[y, y', y'', y''']`` and
        ``S = S**-1`` the map to ``[v, theta, M, V]``. Accurate for moderate
        roots (``|alpha|, |beta| <~ 30``); transfer matrices grow like
        ``exp(|Re alpha| + |Im beta|)`` and are ill-conditioned beyond.
    """
    (zf, pf), shape, is_real = prepare(z, p)
    a2, b2, kind = _split(zf, pf)
    series = kind == 0
    n = zf.shape[0]
    phi = np.empty((n, 4, 4), dtype=complex)
    if series.any():
        phi[series] = _phi_series(zf[series], pf[series])
    rest = ~series
    if rest.any():
        g0, g1, _, _ = _basis_values(zf[rest], pf[rest], a2[rest], b2[rest], kind[rest])
        sig = _sigma(a2[rest], b2[rest])
        sj = sig[:, None] ** np.arange(4)[None, :]          # (n, 4)
        g0 = g0 / sj[:, :, None]
        g1 = g1 / sj[:, :, None]
        nu = np.max(np.abs(g0), axis=1)
        nu = np.where(nu > 0, nu, 1.0)
        y, _ = solve_small(np.swapaxes(g0 / nu[:, None, :], 1, 2),
                           np.swapaxes(g1 / nu[:, None, :], 1, 2))
        phi[rest] = sj[:, :, None] * np.swapaxes(y, 1, 2) / sj[:, None, :]
    t = phi.copy()
    # S = [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,-p,0,-1]] (an involution)
    pp = pf[:, None]
    t[:, 3, :] = -(phi[:, 3, :] + pp * phi[:, 1, :])        # S Phi
    t2 = t.copy()
    t2[:, :, 1] = t[:, :, 1] - pp * t[:, :, 3]              # (S Phi) S
    t2[:, :, 3] = -t[:, :, 3]
    return finish(t2, shape, is_real)


def beam_column_count(z, p):
    """Number of clamped-clamped eigenvalues strictly below ``z`` (real z, p).

    Wittrick-Williams applied to the member itself: the pinned-pinned
    beam-column has the exact eigenvalues ``z_n = (n pi)**2 ((n pi)**2 - p)``,
    so ``J0_cc = J_pp - s{K_tt}`` with ``J_pp = #{n >= 1 : z_n < z}`` and
    ``s{K_tt}`` the number of negative eigenvalues of the rotational block
    ``[[k22, k24], [k24, k44]]`` of :func:`beam_column_stiffness`. The count is
    split by symmetry (odd n <-> eigenvector ``[1, -1]``, even n <-> ``[1, 1]``)
    and, within a relative ``1e-9`` of some ``z_n``, ``[z_n < z]`` is decided by
    the same eigenvalue sign, so rounding cannot make the count jump there.

    Parameters
    ----------
    z, p : array_like, real
        ``z`` may be negative: a load above the member's own buckling load
        gives negative eigenvalues, which count as "below" any ``z >= 0``.

    Returns
    -------
    ndarray of int, shape ``broadcast(z, p).shape``
    """
    z = real_only(z)
    p = real_only(p, "p")
    z, p = np.broadcast_arrays(z, p)
    k = beam_column_stiffness(z, p)
    avg = 0.5 * (k[..., 1, 1] + k[..., 3, 3])
    e_even = avg + k[..., 1, 3]      # theta1 = theta2: sin(2 k pi x) modes
    e_odd = avg - k[..., 1, 3]
    disc = p * p + 4 * z
    sq = np.sqrt(np.maximum(disc, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        w_hi = np.where(p >= 0, (p + sq) / 2, -2 * z / (p - sq))
        w_lo = np.where(p >= 0, -2 * z / np.where(p + sq == 0, 1, p + sq), (p - sq) / 2)
    ok = disc > 0
    r_hi = np.sqrt(np.maximum(w_hi, 0.0)) / np.pi
    r_lo = np.sqrt(np.maximum(w_lo, 0.0)) / np.pi
    n_hi = np.where(ok & (w_hi > 0), np.ceil(r_hi) - 1, 0).astype(np.int64)
    n_lo = np.where(ok & (w_lo > 0), np.floor(r_lo), 0).astype(np.int64)
    n_lo = np.minimum(n_lo, n_hi)
    count = {1: (n_hi + 1) // 2 - (n_lo + 1) // 2, 0: n_hi // 2 - n_lo // 2}
    neg = {1: e_odd < 0, 0: e_even < 0}
    # near some z_n the pinned-pinned term and the eigenvalue sign must agree
    seen = []
    for cand in (n_lo, n_lo + 1, n_hi, n_hi + 1):
        fresh = cand >= 1
        for prev in seen:
            fresh &= cand != prev
        seen.append(cand)
        wn = (cand * np.pi) ** 2
        zn = wn * (wn - p)
        near = fresh & (np.abs(z - zn) <= 1e-9 * (wn * wn + np.abs(p) * wn))
        included = (cand > n_lo) & (cand <= n_hi)
        for par in (0, 1):
            sel = near & (cand % 2 == par)
            count[par] = count[par] + np.where(sel, neg[par].astype(int)
                                               - included.astype(int), 0)
    j0 = sum(count[par] - neg[par].astype(int) for par in (0, 1))
    return np.asarray(j0, dtype=int)
