"""Bernoulli-Euler bending kernel.

Dimensionless problem ``y'''' - lam**4 y = 0`` on ``0 <= x <= 1`` with
``z = lam**4 = omega**2 m L**4 / EI`` (``EI = L = 1``).

Conventions (the usual finite-element ones):

* DOF order ``[v1, theta1, v2, theta2]`` with ``theta = dv/dx``;
* end forces ``[F1, M1, F2, M2]`` positive in the ``+v`` / ``+theta``
  directions, i.e. ``F1 = v'''(0)``, ``M1 = -v''(0)``, ``F2 = -v'''(1)``,
  ``M2 = v''(1)`` (from the virtual work of ``int v'' dv'' - z v dv``);
* units: forces ``EI/L**3``, moments ``EI/L**2`` (the lead scales).

With ``c, s = cos lam, sin lam``, ``C, S = cosh lam, sinh lam`` and
``D = 1 - c C``::

    k11 =  lam**3 (s C + c S) / D      k12 =  lam**2 s S / D
    k13 = -lam**3 (s + S) / D          k14 =  lam**2 (C - c) / D
    k22 =  lam (s C - c S) / D         k24 =  lam (S - s) / D
    k33 = k11, k34 = -k12, k23 = -k14, k44 = k22

Static limit: the Hermite matrix; ``K = K_static - z M_consistent + O(z**2)``.
All functions depend on ``z`` only (``lam -> i lam`` leaves them unchanged),
so they are entire in ``z`` apart from the poles, and analytic on the
computational path (complex-step safe). Real input gives real output.
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np

from .special import (finish, horner, mul_series, prepare, real_only, refined_fourth_root,
                      scaled_hyp, scaled_trig, sign_logabs, taylor, to_float, z_series)

__all__ = ["bending_stiffness", "bending_char", "bending_count", "bending_transfer",
           "bending_admittance"]

# Below |lam| = 1.5 every entry is a ratio of power series in z (1 - cC loses
# all digits at lam = 1e-4, and lam = z**0.25 is not analytic at z = 0).
_Z_SERIES = 1.5 ** 4
_NT = 14


def _build_series():
    nx = 4 * _NT + 8
    s, c, sh, ch = (taylor(k, nx) for k in ("sin", "cos", "sinh", "cosh"))
    sC, cS, sS, cC = mul_series(s, ch), mul_series(c, sh), mul_series(s, sh), mul_series(c, ch)
    add = lambda a, b: [x + y for x, y in zip(a, b)]  # noqa: E731
    sub = lambda a, b: [x - y for x, y in zip(a, b)]  # noqa: E731
    one = [Fraction(1)] + [Fraction(0)] * nx
    raw = {
        "n11": z_series(add(sC, cS), 1, 4, _NT),   # (sC + cS) / lam
        "n12": z_series(sS, 2, 4, _NT),            # sS / lam^2
        "n13": z_series(add(s, sh), 1, 4, _NT),    # (s + S) / lam
        "n14": z_series(sub(ch, c), 2, 4, _NT),    # (C - c) / lam^2
        "n22": z_series(sub(sC, cS), 3, 4, _NT),   # (sC - cS) / lam^3
        "n24": z_series(sub(sh, s), 3, 4, _NT),    # (S - s) / lam^3
        "dz": z_series(sub(one, cC), 4, 4, _NT),   # (1 - cC) / lam^4
    }
    # Normalise by the constant term of (1 - cC)/lam^4 (= 1/6) so that z = 0
    # reproduces the Hermite integers exactly after one rounding each.
    norm = 1 / raw["dz"][0]
    out = {k: to_float(v, norm) for k, v in raw.items()}
    # transfer functions U0..U3 = (cosh +- cos)/2, (sinh +- sin)/2 over powers of lam
    for k, (f, g, sgn, off) in {"u0": (ch, c, 1, 0), "u1": (sh, s, 1, 1),
                                "u2": (ch, c, -1, 2), "u3": (sh, s, -1, 3)}.items():
        out[k] = to_float(z_series([(a + sgn * b) / 2 for a, b in zip(f, g)], off, 4, _NT))
    out["char"] = to_float(raw["dz"], Fraction(1, 2))  # Delta = (1 - cC) / (2 lam^4)
    return out


_S = _build_series()


def _small(z):
    return np.abs(z) < _Z_SERIES


def _numerators_series(z):
    """Series values (n11, n12, n13, n14, n22, n24, dz), all times 6."""
    return [horner(_S[k], z) for k in ("n11", "n12", "n13", "n14", "n22", "n24", "dz")]


def _entries_closed(z):
    """Closed-form entries for ``|z| >= 1.5**4``, by branch.

    Returns ``(k, g, dd, logscale)``: the six independent stiffness entries
    ``k11, k12, k13, k14, k22, k24``, the six flexibility entries
    ``g11, g12, g13, g14, g22, g24``, the scaled ``1 - cC`` and the log of
    the scale, ``1 - cC = dd * exp(logscale)``.

    Every product is multiplied by one common scale factor (it cancels in
    all ratios), so nothing overflows. Branches:

    * near the negative real axis (``|Im u| <= 1``): ``lam = u (1 + i)``,
      ``u = (-z/4)**0.25``, with every entry written as a *real* function of
      ``u`` (scaled by ``exp(-2u)``);
    * near the positive real axis (``|Im lam| <= 20``): ``cos, sin`` of
      ``lam = z**0.25`` unscaled, ``cosh, sinh`` scaled by ``exp(-lam)``;
    * elsewhere: all four functions scaled by ``exp(-|Re lam| - |Im lam|)``.

    On the real axis the first two branches use real intermediates only
    (no ``exp(+-i lam)`` pair whose imaginary parts cancel): that is what
    keeps a complex-step derivative ``Im K(z + i h) / h`` exact there.
    """
    n = z.shape[0]
    k = np.empty((6, n), dtype=complex)
    g = np.empty((6, n), dtype=complex)
    dd = np.empty(n, dtype=complex)
    logscale = np.empty(n, dtype=complex)
    lam, d, l2 = refined_fourth_root(z)
    u, du, u2 = refined_fourth_root(-z / 4)  # exact division by 4
    # |Im u| <= 1: the real-u formulas combine c**2, s**2 ~ exp(2 |Im u|)
    neg = (z.real < 0) & (np.abs(u.imag) <= 1)
    pos = ~neg & (np.abs(lam.imag) <= 20)
    gen = ~pos & ~neg
    with np.errstate(under="ignore", divide="ignore", invalid="ignore"):
        for sel, branch in ((pos, "pos"), (gen, "gen")):
            if not sel.any():
                continue
            la, dl, q2 = lam[sel], d[sel], l2[sel]
            if branch == "pos":
                c, s = np.cos(la), np.sin(la)
                e = np.exp(-la)
                ch, sh, ea, eb = 0.5 * (1 + e * e), 0.5 * (1 - e * e), e, 1.0
                logscale[sel] = la
            else:
                c, s, eb = scaled_trig(la)
                ch, sh, ea = scaled_hyp(la)
                logscale[sel] = la.real + np.abs(la.imag)
            # move the argument by the root's rounding error dl (first order suffices)
            c, s, ch, sh = c - dl * s, s + dl * c, ch + dl * sh, sh + dl * ch
            n11, n12, n13 = s * ch + c * sh, s * sh, s * ea + sh * eb
            n14, n22, n24 = ch * eb - c * ea, s * ch - c * sh, sh * eb - s * ea
            dd[sel] = den = ea * eb - c * ch
            q3 = q2 * la
            k[:, sel] = [q3 * n11 / den, q2 * n12 / den, -q3 * n13 / den,
                         q2 * n14 / den, la * n22 / den, la * n24 / den]
            g[:, sel] = [-n22 / (q3 * den), n12 / (q2 * den), n24 / (q3 * den),
                         n14 / (q2 * den), -n11 / (la * den), -n13 / (la * den)]
        if neg.any():
            # cos(lam) = cC - i sS, sin = sC + i cS, cosh = cC + i sS,
            # sinh = cS + i sC (c, s, C, S of u); lam**2 = 2 i u**2.
            uu, dv, q2 = u[neg], du[neg], u2[neg]
            c, s = np.cos(uu), np.sin(uu)
            e = np.exp(-uu)
            ch, sh = 0.5 * (1 + e * e), 0.5 * (1 - e * e)   # cosh, sinh * exp(-u)
            c, s, ch, sh = c - dv * s, s + dv * c, ch + dv * sh, sh + dv * ch
            e2 = e * e                                    # scale exp(-2u)
            logscale[neg] = 2 * uu
            den = e2 - (c * c * ch * ch + s * s * sh * sh)  # 1 - cos(lam) cosh(lam)
            dd[neg] = den
            a1 = s * c * e2 + ch * sh          # (sc + CS)
            a2 = s * s * ch * ch + c * c * sh * sh
            a3 = (s * ch + c * sh) * e         # (sC + cS)
            a4 = s * sh * e                    # sS
            a5 = s * c * e2 - ch * sh          # (sc - CS)
            a6 = (c * sh - s * ch) * e         # (cS - sC)
            q3 = q2 * uu
            k[:, neg] = [-4 * q3 * a1 / den, -2 * q2 * a2 / den, 4 * q3 * a3 / den,
                         -4 * q2 * a4 / den, 2 * uu * a5 / den, 2 * uu * a6 / den]
            g[:, neg] = [a5 / (2 * q3 * den), a2 / (2 * q2 * den), -a6 / (2 * q3 * den),
                         a4 / (q2 * den), -a1 / (uu * den), -a3 / (uu * den)]
    return k, g, dd, logscale


def _assemble(k11, k12, k13, k14, k22, k24):
    n = k11.shape[0]
    k = np.empty((n, 4, 4), dtype=complex)
    rows = [[k11, k12, k13, k14],
            [k12, k22, -k14, k24],
            [k13, -k14, k11, -k12],
            [k14, k24, -k12, k22]]
    for i in range(4):
        for j in range(4):
            k[:, i, j] = rows[i][j]
    return k


def bending_stiffness(z):
    """Exact dynamic stiffness of the Bernoulli-Euler member.

    Parameters
    ----------
    z : array_like, real or complex
        ``lam**4 = omega**2 m L**4 / EI`` (``-s**2 m L**4 / EI`` for a
        Laplace variable ``s``).

    Returns
    -------
    ndarray, shape ``z.shape + (4, 4)``
        Symmetric ``K`` mapping ``[v1, theta1, v2, theta2]`` to
        ``[F1, M1, F2, M2]`` (see the module docstring). Exactly the Hermite
        matrix at ``z = 0``; poles at the clamped-clamped frequencies
        ``cos lam cosh lam = 1``. No overflow for any finite ``z``.
    """
    (zf,), shape, is_real = prepare(z)
    small = _small(zf)
    ent = np.empty((6, zf.shape[0]), dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        n11, n12, n13, n14, n22, n24, dz = _numerators_series(zf[small])
        ent[:, small] = [n11 / dz, n12 / dz, -n13 / dz, n14 / dz, n22 / dz, n24 / dz]
    if (~small).any():
        ent[:, ~small] = _entries_closed(zf[~small])[0]
    return finish(_assemble(*ent), shape, is_real)


def bending_admittance(z):
    """Exact dynamic flexibility (free-free admittance) ``K**-1``.

    Parameters
    ----------
    z : array_like, real or complex

    Returns
    -------
    ndarray, shape ``z.shape + (4, 4)``
        ``G`` with ``[v1, theta1, v2, theta2] = G [F1, M1, F2, M2]``, same
        conventions as :func:`bending_stiffness`. In the paper's notation
        (``K1 = sC + cS``, ``K2 = -(s + S)``, ``K3 = sS``, ``K4 = C - c``,
        ``K5 = sC - cS``, ``K6 = S - s``)::

            G = 1/(1 - cC) [[-K5/l^3,  K3/l^2,  K6/l^3,  K4/l^2],
                            [ K3/l^2, -K1/l,   -K4/l^2,  K2/l  ],
                            [ K6/l^3, -K4/l^2, -K5/l^3, -K3/l^2],
                            [ K4/l^2,  K2/l,   -K3/l^2, -K1/l  ]]

        Poles at the free-free frequencies: the elastic ones coincide with
        the clamped-clamped ones, and ``z = 0`` is the (rigid-body) pole,
        where the result is infinite. Evaluated as series ratios times
        ``1/z`` for small ``|z|`` and with scaled functions otherwise.
    """
    (zf,), shape, is_real = prepare(z)
    small = _small(zf)
    n = zf.shape[0]
    ent = np.empty((6, n), dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        zs = zf[small]
        n11, n12, n13, n14, n22, n24, dz = _numerators_series(zs)
        den = zs * dz
        # order: g11, g12, g13, g14, g22, g24
        ent[:, small] = [-n22 / den, n12 / den, n24 / den, n14 / den, -n11 / den, -n13 / den]
    if (~small).any():
        ent[:, ~small] = _entries_closed(zf[~small])[1]
    g11, g12, g13, g14, g22, g24 = ent
    g = np.empty((n, 4, 4), dtype=complex)
    rows = [[g11, g12, g13, g14],
            [g12, g22, -g14, g24],
            [g13, -g14, g11, -g12],
            [g14, g24, -g12, g22]]
    for i in range(4):
        for j in range(4):
            g[:, i, j] = rows[i][j]
    return finish(g, shape, is_real)


def bending_char(z):
    """Clamped-clamped characteristic function ``(1 - cos lam cosh lam) / (2 lam**4)``.

    Entire in ``z``, ``Delta(0) = 1/12``; simple zeros exactly at the
    clamped-clamped frequencies (the poles of :func:`bending_stiffness`). It
    equals ``phi2(1) phi3'(1) - phi3(1) phi2'(1)`` for the fundamental
    solutions, the normalisation shared with ``beam_column_char``.

    Parameters
    ----------
    z : array_like, real or complex

    Returns
    -------
    sign : ndarray
        +-1.0 for real ``z``; a complex unit phase for complex ``z``.
    logabs : ndarray (float)
        ``log |Delta|``, without overflow for any finite ``z``.
    """
    (zf,), shape, is_real = prepare(z)
    small = _small(zf)
    sign = np.empty_like(zf)
    logabs = np.empty(zf.shape)
    sign[small], logabs[small] = sign_logabs(horner(_S["char"], zf[small]), is_real)
    zb = zf[~small]
    if zb.size:
        _, _, dd, logscale = _entries_closed(zb)
        # Delta = dd * exp(logscale) / (2 z)
        v = dd / zb
        if not is_real:
            v = v * np.exp(1j * logscale.imag)
        sg, la = sign_logabs(v, is_real)
        sign[~small] = sg
        logabs[~small] = la + logscale.real - np.log(2.0)
    return finish(sign, shape, is_real), logabs.reshape(shape)


def bending_count(z):
    """Number of clamped-clamped bending frequencies strictly below ``z``.

    Parameters
    ----------
    z : array_like, real

    Returns
    -------
    ndarray of int
        ``J0 = j - (1 - (-1)**j sgn(1 - cos lam cosh lam)) / 2`` with
        ``j = floor(lam / pi)``, ``lam = z**0.25`` (0 for ``z <= 0``): 0 below
        ``lam = 4.7300``, 1 up to ``7.8532``, ... The sign is taken from the
        scaled ``1 - cC`` (no overflow) and is consistent with
        :func:`bending_char`.
    """
    z = real_only(z)
    lam, d, _ = refined_fourth_root(np.maximum(z, 0.0) + 0j)
    lam, d = lam.real, d.real
    j = np.floor(lam / np.pi)
    with np.errstate(under="ignore"):
        e = np.exp(-lam)
        cc = 0.5 * (1.0 + e * e)             # cosh(lam) exp(-lam)
        ss = 0.5 * (1.0 - e * e)
        cl = np.cos(lam) - d * np.sin(lam)   # cos at the refined root
        dd = e - cl * (cc + d * ss)          # (1 - cC) exp(-lam)
    sg = np.where(lam < 1.5, 1.0, np.sign(dd))  # 1 - cC > 0 on (0, 4.73)
    alt = np.where(j % 2 == 0, 1.0, -1.0)
    count = j - (alt * sg <= 0)
    return np.where(z > 0, count, 0).astype(int)


def bending_transfer(z):
    """Transfer matrix of the state ``[v, theta, M, V]`` from ``x = 0`` to ``x = 1``.

    Conventions: ``theta = v'``, bending moment ``M = EI v''`` and shear
    ``V = -EI v'''`` (``EI = 1``). The nodal forces of
    :func:`bending_stiffness` are then ``F1 = -V(0)``, ``M1 = -M(0)``,
    ``F2 = V(1)``, ``M2 = M(1)``.

    Parameters
    ----------
    z : array_like, real or complex

    Returns
    -------
    ndarray, shape ``z.shape + (4, 4)``
        ``S Phi S`` with ``S = diag(1, 1, 1, -1)`` and ``Phi`` the transfer of
        ``[y, y', y'', y''']``::

            Phi = [[U0,   U1,   U2,   U3],
                   [z U3, U0,   U1,   U2],
                   [z U2, z U3, U0,   U1],
                   [z U1, z U2, z U3, U0]]

        ``U0 = (C + c)/2``, ``U1 = (S + s)/(2 lam)``, ``U2 = (C - c)/(2 lam**2)``,
        ``U3 = (S - s)/(2 lam**3)`` (the paper's T1..T4 with powers of lam),
        entire in ``z`` and summed as series for ``|lam| < 1.5``. Transfer
        matrices are inherently ill-conditioned for large ``|lam|`` (entries
        ``~ exp(|lam|)``, overflow beyond ~700): use the stiffness there.
    """
    (zf,), shape, is_real = prepare(z)
    small = _small(zf)
    u = np.empty((4, zf.shape[0]), dtype=complex)
    u[:, small] = [horner(_S[k], zf[small]) for k in ("u0", "u1", "u2", "u3")]
    zb = zf[~small]
    lam, d, l2 = refined_fourth_root(zb)
    r, dr, r2 = refined_fourth_root(-zb / 4)
    # on the negative axis lam = r (1 + i): write the U's as real functions of r
    neg = (zb.real < 0) & (np.abs(r.imag) <= 1)
    x = np.where(neg, r, lam)
    dx = np.where(neg, dr, d)
    c, s, ch, sh = np.cos(x), np.sin(x), np.cosh(x), np.sinh(x)
    c, s, ch, sh = c - dx * s, s + dx * c, ch + dx * sh, sh + dx * ch
    u[:, ~small] = np.where(
        neg, [c * ch, (c * sh + s * ch) / (2 * r), s * sh / (2 * r2),
              (s * ch - c * sh) / (4 * r2 * r)],
        [(ch + c) / 2, (sh + s) / (2 * lam), (ch - c) / (2 * l2),
         (sh - s) / (2 * l2 * lam)])
    u0, u1, u2, u3 = u
    phi = np.empty((zf.shape[0], 4, 4), dtype=complex)
    rows = [[u0, u1, u2, u3],
            [zf * u3, u0, u1, u2],
            [zf * u2, zf * u3, u0, u1],
            [zf * u1, zf * u2, zf * u3, u0]]
    sgn = np.array([1.0, 1.0, 1.0, -1.0])
    for i in range(4):
        for j in range(4):
            phi[:, i, j] = rows[i][j] * sgn[i] * sgn[j]
    return finish(phi, shape, is_real)
