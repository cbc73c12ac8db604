"""Bernoulli-Euler bending with one end free, condensed analytically.

Why: at high lambda a cantilever's frequencies lie within ~4 e^-lambda of the
member's clamped-clamped ones, and the free end's 2x2 block of the
clamped-clamped dynamic stiffness is singular only through terms of size
e^-2lambda relative to its entries.  Condensing the free end numerically
therefore loses the cantilever frequencies to ~1e-9 relative around
lambda = 15-35.  The closed form keeps 1 + cos(lambda) cosh(lambda) intact.

Dimensionless like :mod:`flexnet.elements.bending` (EI = L = 1,
z = lambda^4 = omega^2 m L^4 / EI).  DOFs [v, theta] of the held end; for the
member's end 1 held (end 2 free):

    K = -1/(1 + cC) [[l^3 (sC + cS), l^2 sS], [l^2 sS, l (sC - cS)]]

(for end 2 held the off-diagonal changes sign).  K(0) = 0: a free member
moves rigidly.
"""
from __future__ import annotations

from fractions import Fraction
from math import factorial

import numpy as np

SMALL = 1.5  # |lambda| below which the power series in z are used


def _series(terms=14):
    """Taylor coefficients in z of (sC+cS)/l, sS/l^2, (sC-cS)/l^3, 1+cC."""
    n = 4 * terms + 4
    sin = [Fraction(0)] * n
    cos = [Fraction(0)] * n
    sinh = [Fraction(0)] * n
    cosh = [Fraction(0)] * n
    for k in range(n):
        f = Fraction(1, factorial(k))
        if k % 2:
            sin[k] = f * (-1) ** (k // 2)
            sinh[k] = f
        else:
            cos[k] = f * (-1) ** (k // 2)
            cosh[k] = f

    def mul(a, b):
        out = [Fraction(0)] * n
        for i, x in enumerate(a):
            if x:
                for j in range(n - i):
                    out[i + j] += x * b[j]
        return out

    sC, cS, sS, cC = mul(sin, cosh), mul(cos, sinh), mul(sin, sinh), mul(cos, cosh)
    plus = [x + y for x, y in zip(sC, cS)]
    minus = [x - y for x, y in zip(sC, cS)]
    one_cc = [Fraction(1) + cC[0]] + cC[1:]

    def pick(c, offset):
        return np.array([float(c[offset + 4 * k]) for k in range(terms)])
    return pick(plus, 1), pick(sS, 2), pick(minus, 3), pick(one_cc, 0)


_PLUS, _SS, _MINUS, _ONE_CC = _series()


def _horner(coef, z):
    out = np.zeros_like(z)
    for c in coef[::-1]:
        out = out * z + c
    return out


def _scaled(lam):
    """cos, sin scaled by e^-|Im|, cosh, sinh by e^-Re, and E = e^-(Re+|Im|)."""
    a, b = lam.real, np.abs(lam.imag)
    if np.isrealobj(lam):
        e2 = np.exp(-2 * lam)
        return np.cos(lam), np.sin(lam), 0.5 * (1 + e2), 0.5 * (1 - e2), np.exp(-lam)
    # moderate |Im lambda|: cos and sin directly, so a complex-step perturbation
    # survives (in exp(i lam - b) it would sit in a magnitude 1 - 2e-32 that
    # rounds to 1); large: from exponentials with non-positive real parts
    mild = b < 20.0
    ep, em = np.exp(1j * lam - b), np.exp(-1j * lam - b)
    fac = np.exp(-np.where(mild, b, 0.0))
    lam_m = np.where(mild, lam, 0.0)
    c = np.where(mild, np.cos(lam_m) * fac, 0.5 * (ep + em))
    s = np.where(mild, np.sin(lam_m) * fac, (ep - em) / 2j)
    hp, hm = np.exp(lam - a), np.exp(-lam - a)
    return c, s, 0.5 * (hp + hm), 0.5 * (hp - hm), np.exp(-a - b)


def _parts(z):
    """(l^4 (sC+cS)/l, l^2 * l^2 sS/l^2, l^4 (sC-cS)/l^3, 1 + cC), all times one
    common positive factor, plus log of that factor removed."""
    z = np.asarray(z)
    lam = z.astype(complex) ** 0.25 if not np.isrealobj(z) or np.any(z < 0) else z**0.25
    small = np.abs(lam) < SMALL
    dtype = complex if np.iscomplexobj(lam) else float
    p = np.empty(z.shape, dtype)
    q, r, d = np.empty_like(p), np.empty_like(p), np.empty_like(p)
    logscale = np.zeros(z.shape)
    if np.any(small):
        zs = z[small] if dtype is float else z[small].astype(complex)
        p[small] = zs * _horner(_PLUS, zs)
        q[small] = zs * _horner(_SS, zs)
        r[small] = zs * _horner(_MINUS, zs)
        d[small] = _horner(_ONE_CC, zs)
    big = ~small
    if np.any(big):
        lb = lam[big]
        c, s, C, S, E = _scaled(lb)
        p[big] = lb**3 * (s * C + c * S)
        q[big] = lb**2 * s * S
        r[big] = lb * (s * C - c * S)
        d[big] = E + c * C
        logscale[big] = lb.real + np.abs(lb.imag)
    if dtype is complex and np.isrealobj(z):
        p, q, r, d = p.real, q.real, r.real, d.real
    return p, q, r, d, logscale


def free_end_stiffness(z, held_end=0):
    """(..., 2, 2) dynamic stiffness on [v, theta] of the held end.

    Parameters
    ----------
    z : array_like
        lambda^4 (real or complex).
    held_end : int
        0 if the member's start is held (its end free), 1 otherwise.
    """
    p, q, r, d, _ = _parts(z)
    sign = -1.0 if held_end == 0 else 1.0
    k11, k12, k22 = -p / d, sign * q / d, -r / d
    return np.stack([np.stack([k11, k12], -1), np.stack([k12, k22], -1)], -2)


def free_end_char(z):
    """(sign, logabs) of the clamped-free characteristic function (1 + cos cosh)/2."""
    _, _, _, d, logscale = _parts(z)
    if np.isrealobj(d):
        return np.sign(d), np.log(np.abs(d)) + logscale - np.log(2.0)
    return d / np.abs(d), np.log(np.abs(d)) + logscale - np.log(2.0)


def free_end_count(z):
    """Number of cantilever frequencies strictly below (real z).

    One root of 1 + cos cosh lies in each [j pi, (j+1) pi); past it when the
    sign differs from that at j pi, (-1)^j.  Decided from the same scaled
    quantity as the stiffness, so the two agree next to every pole.
    """
    z = np.asarray(z, float)
    lam = np.maximum(z, 0.0) ** 0.25
    j = np.floor(lam / np.pi)
    _, _, _, d, _ = _parts(np.maximum(z, 0.0))
    past = np.sign(d) != np.where(j % 2 == 0, 1.0, -1.0)
    return np.where(z > 0, j + past, 0).astype(int)


# -- a rod (axial bar, torsion shaft, string) with one end free ----------------
# K = -mu tan(mu) (EA = L = 1), poles at the fixed-free frequencies cos(mu) = 0.
# Condensing the free end numerically, d - o^2/d, cancels near the clamped poles
# sin(mu) = 0, which is exactly where a structure's roots sit when the other end
# is free as well (a free-free bar); the closed form has no such cancellation.


def _mu(z):
    z = np.asarray(z)
    if np.isrealobj(z) and np.all(z >= 0):
        return np.sqrt(z)
    return np.sqrt(z.astype(complex))


def rod_free_end_stiffness(z):
    """Dynamic stiffness -mu tan(mu) of the held end of a fixed-free rod."""
    z = np.asarray(z)
    mu = _mu(z)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(mu == 0, 1.0, np.tan(mu) / np.where(mu == 0, 1.0, mu))
    k = -z * ratio
    return k.real if np.isrealobj(z) else k


def rod_free_end_char(z):
    """(sign, logabs) of cos(mu), the fixed-free characteristic function."""
    z = np.asarray(z)
    mu = _mu(z)
    if np.isrealobj(mu):
        c = np.cos(mu)
        return np.sign(c), np.log(np.abs(c))
    a, b = mu.real, mu.imag
    sgn = np.where(b >= 0, 1.0, -1.0)
    # cos(mu) = e^{-i sgn mu} (1 + e^{2 i sgn mu}) / 2, the exponential bounded by 1
    chat = np.exp(-1j * sgn * a) * (1 + np.exp(2j * sgn * mu)) / 2
    logabs = np.abs(b) + np.log(np.abs(chat))
    if np.isrealobj(z):
        return np.sign(chat.real), logabs
    return chat / np.abs(chat), logabs


def rod_free_end_count(z):
    """Fixed-free frequencies below (real z): #{n >= 1: (n - 1/2) pi < mu},
    decided from the sign of cos(mu) so it agrees with the stiffness's poles."""
    z = np.asarray(z, float)
    mu = np.sqrt(np.maximum(z, 0.0))
    k = np.floor(mu / np.pi + 0.5)
    expect = np.where(k % 2 == 0, 1.0, -1.0)
    # a sign at odds with the interval means mu is (numerically) past the nearer zero
    k = k + (np.sign(np.cos(mu)) != expect) * np.sign(mu - k * np.pi)
    return np.where(z > 0, k, 0).astype(int)
