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


def _numerators_scaled(z):
    """Closed forms multiplied by ``exp(-a - |b|)``, ``lam = a + i b``.

    Returns ``lam`` and the scaled (sC + cS), sS, (s + S), (C - c), (sC - cS),
    (S - s), 1 - cC. Every product is scaled by the same real factor, which
    cancels in the ratios, so no entry overflows for any ``|lam|``.
    """
    lam, d, _ = refined_fourth_root(z)
    c, s, eb = scaled_trig(lam)
    ch, sh, ea = scaled_hyp(lam)
    # move the argument by the root's rounding error d (first order suffices)
    c, s, ch, sh = c - d * s, s + d * c, ch + d * sh, sh + d * ch
    return lam, [s * ch + c * sh, s * sh, s * ea + sh * eb, ch * eb - c * ea,
                 s * ch - c * sh, sh * eb - s * ea, ea * eb - c * ch]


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
    n = zf.shape[0]
    ent = np.empty((6, n), dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        n11, n12, n13, n14, n22, n24, dz = _numerators_series(zf[small])
        ent[:, small] = [n11 / dz, n12 / dz, -n13 / dz, n14 / dz, n22 / dz, n24 / dz]
        zb = zf[~small]
        lam, (m11, m12, m13, m14, m22, m24, dd) = _numerators_scaled(zb)
        l2 = np.sqrt(zb)  # lam**2, rounded once
        l3 = l2 * lam
        ent[:, ~small] = [l3 * m11 / dd, l2 * m12 / dd, -l3 * m13 / dd, l2 * m14 / dd,
                          lam * m22 / dd, lam * m24 / dd]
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
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        zs = zf[small]
        n11, n12, n13, n14, n22, n24, dz = _numerators_series(zs)
        den = zs * dz
        # order: g11, g12, g13, g14, g22, g24
        ent[:, small] = [-n22 / den, n12 / den, n24 / den, n14 / den, -n11 / den, -n13 / den]
        zb = zf[~small]
        lam, (m11, m12, m13, m14, m22, m24, dd) = _numerators_scaled(zb)
        l2 = np.sqrt(zb)
        l3 = l2 * lam
        ent[:, ~small] = [-m22 / (l3 * dd), m12 / (l2 * dd), m24 / (l3 * dd),
                          m14 / (l2 * dd), -m11 / (lam * dd), -m13 / (lam * dd)]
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
    with np.errstate(under="ignore"):
        lam, parts = _numerators_scaled(zb)
    dd = parts[-1]
    # Delta = dd * exp(a + |b|) / (2 z)
    sg, la = sign_logabs(dd / zb, is_real)
    sign[~small] = sg
    logabs[~small] = la + lam.real + np.abs(lam.imag) - np.log(2.0)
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
    c, s, ch, sh = np.cos(lam), np.sin(lam), np.cosh(lam), np.sinh(lam)
    c, s, ch, sh = c - d * s, s + d * c, ch + d * sh, sh + d * ch
    u[:, ~small] = [(ch + c) / 2, (sh + s) / (2 * lam), (ch - c) / (2 * l2),
                    (sh - s) / (2 * l2 * lam)]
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
