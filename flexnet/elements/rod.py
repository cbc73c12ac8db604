"""Second-order member kernel: axial bar, torsion shaft, taut string.

Dimensionless problem ``u'' + mu**2 u = 0`` on ``0 <= x <= 1`` with
``z = mu**2 = omega**2 m L**2 / EA`` (``EA = L = 1``; for torsion read GJ and
the polar mass moment, for a string the tension). End displacements
``[u1, u2]``, end forces ``[f1, f2]`` positive in the ``+u`` direction, so
``f1 = -N(0)``, ``f2 = N(1)`` with the axial force ``N = u'``.

Every function accepts real or complex arrays of any shape (scalars too) and is
analytic in ``z``; the results are entire in ``z`` (they depend on ``mu**2``
only), so the branch of ``mu = sqrt(z)`` does not matter. Real input gives
real output, and on the real axis the intermediates are real (or purely
imaginary), so a complex-step derivative ``Im f(z + i h) / h`` is exact.
"""
from __future__ import annotations

import numpy as np

from .special import (finish, horner, prepare, real_only, refined_sqrt, sign_logabs,
                      taylor, to_float, z_series)

__all__ = ["rod_stiffness", "rod_char", "rod_count", "rod_transfer"]

# Below |z| = 2.25 (|mu| = 1.5) use ratios of the entire series of cos(mu) and
# sin(mu)/mu: no 0/0 at z = 0 and analytic there (mu = sqrt(z) is not).
_Z_SERIES = 2.25
_NT = 16
_COS = to_float(z_series(taylor("cos", 2 * _NT + 2), 0, 2, _NT))
_SINC = to_float(z_series(taylor("sin", 2 * _NT + 2), 1, 2, _NT))


def _small(z):
    """Mask of the series region (a magnitude test only chooses the branch)."""
    return np.abs(z) < _Z_SERIES


def _closed(z):
    """Closed forms for ``|z| >= 2.25``: ``d, o, log|Delta|, Delta/|Delta|``.

    ``Delta = sin(mu) / mu``.

    Near the positive axis (``|Im mu| <= 20``) ``cos, sin`` directly (real for
    real ``mu``, as a complex step needs). Elsewhere in terms of
    ``E = exp(2 i s mu)``, ``s = sign(Im mu)``, ``|E| <= 1``::

        cot mu = i s (E + 1) / (E - 1),   1 / sin mu = 2 i s exp(i s mu) / (E - 1)

    which cannot overflow and, unlike ratios of scaled cos/sin, carries a
    complex-step perturbation of ``mu`` without cancellation (a ratio of
    scaled cos/sin loses ``|mu| eps`` of it). The argument error of the
    rounded root (``|mu| eps``, dominant near the poles) is removed to first
    order with the refined root.
    """
    mu, dmu = refined_sqrt(z)
    d = np.empty_like(mu)
    o = np.empty_like(mu)
    logd = np.empty_like(mu)
    phase = np.empty_like(mu)
    near = np.abs(mu.imag) <= 20
    far = ~near
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        m, dm = mu[near], dmu[near]
        c, s = np.cos(m), np.sin(m)
        c, s = c - dm * s, s + dm * c
        d[near] = m * c / s
        o[near] = -m / s
        v = s / m
        logd[near] = np.log(np.abs(v))
        phase[near] = v / np.abs(v)
        m, dm = mu[far], dmu[far]
        sg = np.where(m.imag > 0, 1.0, -1.0)
        e2 = np.exp(2j * sg * m) * (1 + 2j * sg * dm)
        e1 = np.exp(1j * sg * m) * (1 + 1j * sg * dm)
        d[far] = 1j * sg * m * (e2 + 1) / (e2 - 1)
        o[far] = -2j * sg * m * e1 / (e2 - 1)
        # sin mu / mu = s exp(-i s mu) (E - 1) / (2 i mu): |.| without the overflow,
        # the phase as a product so that the root correction dm is not rounded away
        v = sg * (e2 - 1) / (2j * m)
        logd[far] = np.log(np.abs(v)) + sg * m.imag
        phase[far] = (v / np.abs(v) * np.exp(-1j * sg * m.real) * np.exp(-1j * sg * dm.real))
    return d, o, logd.real, phase


def rod_stiffness(z):
    """Exact dynamic stiffness of the uniform second-order member.

    Parameters
    ----------
    z : array_like, real or complex
        ``mu**2 = omega**2 m L**2 / EA`` (for complex frequencies ``-s**2 m L**2/EA``).

    Returns
    -------
    d, o : ndarray, shape ``z.shape``
        Entries of the symmetric matrix ``[[d, o], [o, d]]`` mapping
        ``[u1, u2]`` to ``[f1, f2]`` (unit ``EA / L``): ``d = mu cot mu``,
        ``o = -mu / sin mu``. ``d = 1``, ``o = -1`` exactly at ``z = 0``.
        Poles at the clamped-clamped frequencies ``z = (n pi)**2``.
    """
    (zf,), shape, is_real = prepare(z)
    d = np.empty_like(zf)
    o = np.empty_like(zf)
    small = _small(zf)
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        zs = zf[small]
        sinc = horner(_SINC, zs)
        d[small] = horner(_COS, zs) / sinc
        o[small] = -1.0 / sinc
    if (~small).any():
        d[~small], o[~small], _, _ = _closed(zf[~small])
    return finish(d, shape, is_real), finish(o, shape, is_real)


def rod_char(z):
    """Clamped-clamped characteristic function ``Delta(z) = sin(mu) / mu``.

    Entire in ``z`` with ``Delta(0) = 1``; its zeros ``z = (n pi)**2`` are the
    clamped-clamped natural frequencies (the poles of :func:`rod_stiffness`).

    Parameters
    ----------
    z : array_like, real or complex

    Returns
    -------
    sign : ndarray
        ``Delta / |Delta|``: +-1.0 (float) for real ``z``, a complex unit phase
        for complex ``z``; 0 where ``Delta`` is exactly zero.
    logabs : ndarray (float)
        ``log |Delta|``, finite for all finite ``z`` (no overflow).
    """
    (zf,), shape, is_real = prepare(z)
    small = _small(zf)
    sign = np.empty_like(zf)
    logabs = np.empty(zf.shape)
    v = horner(_SINC, zf[small])
    sign[small], logabs[small] = sign_logabs(v, is_real)
    if (~small).any():
        _, _, la, ph = _closed(zf[~small])
        logabs[~small] = la
        sign[~small] = np.sign(ph.real) if is_real else ph
    return finish(sign, shape, is_real), logabs.reshape(shape)


def rod_count(z):
    """Number of clamped-clamped natural frequencies strictly below ``z``.

    Parameters
    ----------
    z : array_like, real

    Returns
    -------
    ndarray of int
        ``#{n >= 1 : (n pi)**2 < z}`` (0 for ``z <= 0``). Decided from the sign
        of ``sin(mu)`` so it agrees with :func:`rod_char` even where
        ``floor(mu / pi)`` rounds the other way.
    """
    z = real_only(z)
    mu, dmu = refined_sqrt(np.maximum(z, 0.0) + 0j)
    mu, dmu = mu.real, dmu.real
    j = np.floor(mu / np.pi)
    sg = np.sign(np.sin(mu) + dmu * np.cos(mu))
    alt = np.where(j % 2 == 0, 1.0, -1.0)
    count = j - (alt * sg <= 0)
    return np.where(z > 0, count, 0).astype(int)


def rod_transfer(z):
    """Transfer matrix of the state ``[u, N]`` from ``x = 0`` to ``x = 1``.

    ``N = u'`` is the axial force (``EA = 1``, tension positive).

    Parameters
    ----------
    z : array_like, real or complex

    Returns
    -------
    ndarray, shape ``z.shape + (2, 2)``
        ``[[cos mu, sin(mu)/mu], [-mu sin mu, cos mu]]`` (entire in ``z``;
        series near 0). Transfer matrices grow like ``exp(|Im mu|)``: for
        ``|Im mu| > ~700`` the entries overflow to inf (they are genuinely
        not representable); use :func:`rod_stiffness` there.
    """
    (zf,), shape, is_real = prepare(z)
    small = _small(zf)
    c = np.empty_like(zf)
    sc = np.empty_like(zf)
    c[small] = horner(_COS, zf[small])
    sc[small] = horner(_SINC, zf[small])
    mu, dmu = refined_sqrt(zf[~small])
    cm, sm = np.cos(mu), np.sin(mu)
    c[~small] = cm - dmu * sm
    sc[~small] = (sm + dmu * cm) / mu
    t = np.empty(zf.shape + (2, 2), dtype=complex)
    t[:, 0, 0] = c
    t[:, 0, 1] = sc
    t[:, 1, 0] = -zf * sc
    t[:, 1, 1] = c
    return finish(t, shape, is_real)
