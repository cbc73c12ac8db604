"""Tests of the dimensionless member kernels (rod, bending, beam-column).

References are independent of the implementation: closed forms evaluated
with unscaled mpmath functions at high precision (50 digits, more where the
unscaled forms cancel), the classical static and stability matrices, and
properties (symmetry, poles, counts, reciprocity of transfer / stiffness /
admittance forms, limits).
"""
from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest

from flexnet.elements import axial_load, bending, rod
from flexnet.elements.special import solve_small

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

LAMS = [1e-4, 1e-2, 0.5, 1.4, 1.6, 3.0, 10.0, 50.0, 200.0, 700.0, 1000.0]
THETAS = [0.0, 0.4, np.pi / 2, 2.0, np.pi, 3 * np.pi / 2, 5.5]   # z = lam**4 exp(i theta)
TOL = 1e-12

HERMITE = np.array([[12, 6, -12, 6], [6, 4, -6, 2], [-12, -6, 12, -6], [6, 2, -6, 4]], float)
MASS = np.array([[156, 22, 54, -13], [22, 4, 13, -3],
                 [54, 13, 156, -22], [-13, -3, -22, 4]], float) / 420
KGEO = np.array([[36, 3, -36, 3], [3, 4, -3, -1], [-36, -3, 36, -3], [3, -1, -3, 4]], float) / 30


def relerr(a, b):
    """Relative error in the 2-norm (max over a stack of matrices; max-norm for vectors)."""
    a, b = np.asarray(a), np.asarray(b)
    if a.ndim < 2:
        return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))
    if a.ndim > 2:
        return max(relerr(x, y) for x, y in zip(a.reshape((-1,) + a.shape[-2:]),
                                                   b.reshape((-1,) + b.shape[-2:])))
    return float(np.linalg.norm(a - b, 2) / np.linalg.norm(b, 2))


def zpoint(lam, theta):
    """z = lam**4 exp(i theta); real (float) when theta = 0 or pi."""
    if theta == 0.0:
        return lam ** 4
    if theta == np.pi:
        return -lam ** 4
    return lam ** 4 * np.exp(1j * theta)


def to_np(m):
    return np.array([[complex(m[i, j]) for j in range(m.cols)] for i in range(m.rows)])


# --------------------------------------------------------------------------
# mpmath references (closed forms with unscaled functions)
# --------------------------------------------------------------------------

def mp_rod(z, branch=1):
    with mp.workdps(50):
        mu = branch * mp.sqrt(mp.mpc(z))
        return complex(mu * mp.cot(mu)), complex(-mu / mp.sin(mu))


def mp_bending_parts(z, k=0):
    """lam = i**k z**(1/4); returns lam and c, s, C, S, D."""
    lam = mp.mpc(z) ** mp.mpf(0.25) * mp.mpc(0, 1) ** k
    c, s, ch, sh = mp.cos(lam), mp.sin(lam), mp.cosh(lam), mp.sinh(lam)
    return lam, c, s, ch, sh, 1 - c * ch


def mp_bending(z, k=0):
    with mp.workdps(50):
        lam, c, s, C, S, D = mp_bending_parts(z, k)
        k11, k12 = lam ** 3 * (s * C + c * S) / D, lam ** 2 * s * S / D
        k13, k14 = -lam ** 3 * (s + S) / D, lam ** 2 * (C - c) / D
        k22, k24 = lam * (s * C - c * S) / D, lam * (S - s) / D
        return to_np(mp.matrix([[k11, k12, k13, k14], [k12, k22, -k14, k24],
                                [k13, -k14, k11, -k12], [k14, k24, -k12, k22]]))


def mp_bending_admittance(z):
    """Paper appendix A5 (K1..K6 over 1 - cC), in the DOF order v1, th1, v2, th2."""
    with mp.workdps(50):
        lam, c, s, C, S, D = mp_bending_parts(z)
        K1, K2, K3, K4, K5, K6 = s * C + c * S, -(s + S), s * S, C - c, s * C - c * S, S - s
        l1, l2, l3 = lam, lam ** 2, lam ** 3
        g = mp.matrix([[-K5 / l3, K3 / l2, K6 / l3, K4 / l2],
                       [K3 / l2, -K1 / l1, -K4 / l2, K2 / l1],
                       [K6 / l3, -K4 / l2, -K5 / l3, -K3 / l2],
                       [K4 / l2, K2 / l1, -K3 / l2, -K1 / l1]]) / D
        return to_np(g)


def mp_bending_char(z):
    """(phase, log|Delta|) of Delta = (1 - cC) / (2 lam**4)."""
    with mp.workdps(50):
        lam, c, s, C, S, D = mp_bending_parts(z)
        d = D / (2 * lam ** 4)
        return complex(d / abs(d)), float(mp.log(abs(d)))


def mp_bending_transfer(z):
    with mp.workdps(50):
        zz = mp.mpc(z)
        lam, c, s, C, S, D = mp_bending_parts(z)
        u0, u1 = (C + c) / 2, (S + s) / (2 * lam)
        u2, u3 = (C - c) / (2 * lam ** 2), (S - s) / (2 * lam ** 3)
        phi = mp.matrix([[u0, u1, u2, u3], [zz * u3, u0, u1, u2],
                         [zz * u2, zz * u3, u0, u1], [zz * u1, zz * u2, zz * u3, u0]])
        sgn = mp.diag([1, 1, 1, -1])
        return to_np(sgn * phi * sgn)


def _mp_roots(z, p, sa=1, sb=1):
    q = mp.sqrt(p * p + 4 * z)
    return sa * mp.sqrt((-p + q) / 2), sb * mp.sqrt((p + q) / 2)


def mp_beam_column(z, p, sa=1, sb=1, rel=0, extra=0, raw=False):
    """K = A B**-1 with the basis cosh(a x), sinh(a x)/a, cos(b x), sin(b x)/b.

    The unscaled basis loses up to ~0.87 * 2 max(|Re a| + |Im b|) <= 1.23 (|a| + |b|)
    digits to cancellation; the working precision is raised accordingly.
    ``rel`` shifts z by a relative
    amount inside mpmath (to step off the exact double root a = i b, where
    this basis is singular).
    """
    zz, pp = mp.mpc(z), mp.mpc(p)
    with mp.workdps(30):
        a0, b0 = (abs(x) for x in _mp_roots(zz, pp))
    with mp.workdps(int(60 + extra + 1.3 * float(a0 + b0))):
        zz = zz * (1 + mp.mpf(rel))
        a, b = _mp_roots(zz, pp, sa, sb)

        def derivs(x):
            ca, sa_, cb, sb_ = mp.cosh(a * x), mp.sinh(a * x), mp.cos(b * x), mp.sin(b * x)
            sha = sa_ / a if a != 0 else x
            shb = sb_ / b if b != 0 else x
            return [[ca, a * sa_, a ** 2 * ca, a ** 3 * sa_],
                    [sha, ca, a * sa_, a ** 2 * ca],
                    [cb, -b * sb_, -b ** 2 * cb, b ** 3 * sb_],
                    [shb, cb, -b * sb_, -b ** 2 * cb]]

        g0, g1 = derivs(mp.mpf(0)), derivs(mp.mpf(1))
        bm, am = mp.matrix(4, 4), mp.matrix(4, 4)
        for k in range(4):
            bm[0, k], bm[1, k], bm[2, k], bm[3, k] = g0[k][0], g0[k][1], g1[k][0], g1[k][1]
            am[0, k] = g0[k][3] + pp * g0[k][1]
            am[1, k] = -g0[k][2]
            am[2, k] = -(g1[k][3] + pp * g1[k][1])
            am[3, k] = g1[k][2]
        kk = am * mp.inverse(bm)
        return kk if raw else to_np(kk)


def mp_beam_column_char(z, p, rel=0):
    """[2ab(1 - cosh a cos b) + (a^2 - b^2) sinh a sin b] / (a b (a^2 + b^2)^2)."""
    zz, pp = mp.mpc(z), mp.mpc(p)
    with mp.workdps(30):
        a0, b0 = (abs(x) for x in _mp_roots(zz, pp))
    with mp.workdps(int(80 + 1.8 * float(a0 + b0))):
        zz = zz * (1 + mp.mpf(rel))
        a, b = _mp_roots(zz, pp)
        num = 2 * a * b * (1 - mp.cosh(a) * mp.cos(b)) + (a * a - b * b) * mp.sinh(a) * mp.sin(b)
        d = num / (a * b * (a * a + b * b) ** 2)
        return complex(d / abs(d)), float(mp.log(abs(d)))


def stability_matrix(p):
    """Classical static stability matrix (Livesley), psi = sqrt(p) (compression).

    For tension (p < 0) the same formulas hold with psi imaginary.
    """
    with mp.workdps(40):
        psi = mp.sqrt(mp.mpc(p))
        dc = 2 - 2 * mp.cos(psi) - psi * mp.sin(psi)
        k11 = psi ** 3 * mp.sin(psi) / dc
        k12 = psi ** 2 * (1 - mp.cos(psi)) / dc
        k22 = psi * (mp.sin(psi) - psi * mp.cos(psi)) / dc
        k24 = psi * (psi - mp.sin(psi)) / dc
        k = mp.matrix([[k11, k12, -k11, k12], [k12, k22, -k12, k24],
                       [-k11, -k12, k11, -k12], [k12, k24, -k12, k22]])
        return to_np(k).real


def stiffness_from_transfer(t):
    """K from a transfer matrix of [v, theta, M, V] (F1 = -V0, M1 = -M0, F2 = V1, M2 = M1)."""
    tdd, tdf, tfd, tff = t[:2, :2], t[:2, 2:], t[2:, :2], t[2:, 2:]
    x = np.linalg.inv(tdf)
    f0 = np.hstack([-x @ tdd, x])                       # [M0, V0] from [v1, th1, v2, th2]
    f1 = np.hstack([tfd, np.zeros((2, 2))]) + tff @ f0  # [M1, V1]
    return np.array([-f0[1], -f0[0], f1[1], f1[0]])


def clamped_roots_bending(n):
    with mp.workdps(40):
        return [float(mp.findroot(lambda x: 1 - mp.cos(x) * mp.cosh(x), (k + 0.5) * mp.pi))
                for k in range(1, n + 1)]


# --------------------------------------------------------------------------
# static limits and small-z expansions
# --------------------------------------------------------------------------

def test_static_limits_exact():
    d, o = rod.rod_stiffness(0.0)
    assert d == 1.0 and o == -1.0
    assert np.array_equal(bending.bending_stiffness(0.0), HERMITE)
    assert relerr(axial_load.beam_column_stiffness(0.0, 0.0), HERMITE) < 1e-14
    assert rod.rod_char(0.0)[1] == 0.0
    assert abs(np.exp(bending.bending_char(0.0)[1]) - 1 / 12) < 1e-16
    assert abs(np.exp(axial_load.beam_column_char(0.0, 0.0)[1]) - 1 / 12) < 1e-15


@pytest.mark.parametrize("p", [np.pi ** 2, 1.0, 20.0, 39.0, -1.0, -50.0, -1e4])
def test_static_stability_matrix(p):
    k = axial_load.beam_column_stiffness(0.0, p)
    ref = stability_matrix(p)
    assert relerr(k, ref) < 1e-12
    if p == np.pi ** 2:  # kL = pi: sway stiffness vanishes, k22 = k24 = pi^2/4
        assert abs(k[0, 0]) < 1e-13 and abs(k[1, 1] - np.pi ** 2 / 4) < 1e-13
        assert abs(k[1, 3] - np.pi ** 2 / 4) < 1e-13 and abs(k[0, 1] - np.pi ** 2 / 2) < 1e-13


def _second_order(f, h):
    """|f(h)| / |f(h/10)| -> 100 for a remainder that is O(h**2)."""
    return np.max(np.abs(f(h))) / np.max(np.abs(f(h / 10)))


def test_small_z_expansions():
    kstat = np.array([[1.0, -1.0], [-1.0, 1.0]])
    mbar = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6

    def rod_rem(z):
        d, o = rod.rod_stiffness(z)
        return np.array([[d, o], [o, d]]) - (kstat - z * mbar)

    def bend_rem(z):
        return bending.bending_stiffness(z) - (HERMITE - z * MASS)

    def bc_rem_p(p):
        return axial_load.beam_column_stiffness(0.0, p) - (HERMITE - p * KGEO)

    def bc_rem_zp(h):
        return axial_load.beam_column_stiffness(h, 0.7 * h) - (HERMITE - h * MASS - 0.7 * h * KGEO)

    for f in (rod_rem, bend_rem, bc_rem_p, bc_rem_zp):
        ratio = _second_order(f, 1e-2)
        assert 95 < ratio < 105, (f.__name__, ratio)
        assert np.max(np.abs(f(1e-3))) < 1e-5


def test_small_z_series_against_closed_forms():
    # the series path (|lam| < 1.5) and the closed forms agree at the switch
    for lam in (1.45, 1.499, 1.501, 1.55):
        for th in (0.0, 1.0, np.pi, 2.2):
            z = zpoint(lam, th)
            assert relerr(bending.bending_stiffness(z), mp_bending(z)) < 1e-14
            d, o = rod.rod_stiffness(z / lam ** 2 * 1.0)
            rd, ro = mp_rod(z / lam ** 2 * 1.0)
            assert relerr([d, o], [rd, ro]) < 1e-14


# --------------------------------------------------------------------------
# symmetry, dtype, shapes, overflow
# --------------------------------------------------------------------------

def test_symmetry_and_shapes():
    rng = np.random.default_rng(0)
    z = (10 ** rng.uniform(-3, 12, (3, 5))) * np.exp(1j * rng.uniform(0, 2 * np.pi, (3, 5)))
    p = rng.uniform(-100, 39, (3, 1))
    for k in (bending.bending_stiffness(z), bending.bending_admittance(z),
              axial_load.beam_column_stiffness(z, p)):
        assert k.shape == (3, 5, 4, 4)
        assert np.allclose(k, np.swapaxes(k, -1, -2), rtol=1e-13, atol=0)
    kb = bending.bending_stiffness(z)
    # mirror symmetry of a uniform member: k33 = k11, k44 = k22, k34 = -k12, k23 = -k14
    assert np.allclose(kb[..., 2, 2], kb[..., 0, 0], rtol=1e-14)
    assert np.allclose(kb[..., 2, 3], -kb[..., 0, 1], rtol=1e-14)
    kc = axial_load.beam_column_stiffness(z, p)
    assert np.allclose(kc[..., 3, 3], kc[..., 1, 1], rtol=1e-11)
    assert np.allclose(kc[..., 2, 1], -kc[..., 0, 3], rtol=1e-11)
    d, o = rod.rod_stiffness(z)
    assert d.shape == (3, 5)
    assert rod.rod_transfer(z / 1e10).shape == (3, 5, 2, 2)


def test_real_in_real_out():
    for z in (0.0, 3.0, -7.0, np.array([1e-6, 50.0, -1e4, 1e5])):
        for out in (bending.bending_stiffness(z), bending.bending_admittance(z + 1.0),
                    bending.bending_transfer(z), rod.rod_transfer(z), rod.rod_stiffness(z)[0],
                    axial_load.beam_column_stiffness(z, 12.0),
                    axial_load.beam_column_transfer(z, -3.0),
                    bending.bending_char(z)[0], axial_load.beam_column_char(z, 5.0)[0]):
            assert not np.iscomplexobj(out)
    assert np.iscomplexobj(bending.bending_stiffness(1.0 + 0j))
    assert np.iscomplexobj(axial_load.beam_column_stiffness(1.0, 2.0 + 0j))
    assert np.iscomplexobj(rod.rod_char(1.0 + 1j)[0])


def test_finite_everywhere():
    lams = np.array([1e-8, 1e-4, 1.5, 40.0, 710.0, 1000.0, 3000.0])
    th = np.linspace(0, 2 * np.pi, 17)
    z = (lams[:, None] ** 4 * np.exp(1j * th[None, :])).ravel()
    for f in (bending.bending_stiffness, bending.bending_admittance):
        assert np.all(np.isfinite(f(z)))
    for p in (0.0, 39.0, -1e6, 300.0):
        assert np.all(np.isfinite(axial_load.beam_column_stiffness(z, p)))
        assert np.all(np.isfinite(axial_load.beam_column_char(z, p)[1]))
    assert np.all(np.isfinite(bending.bending_char(z)[1]))
    zr = (lams[:, None] ** 2 * np.exp(1j * th[None, :])).ravel()
    assert np.all(np.isfinite(rod.rod_stiffness(zr))) and np.all(np.isfinite(rod.rod_char(zr)[1]))
    # no 0/0 at z = 0 (the admittance is the rigid-body pole there)
    assert np.all(np.isfinite(axial_load.beam_column_stiffness(0.0, [0.0, 4.0, 30.0, -1e6])))


# --------------------------------------------------------------------------
# accuracy against mpmath
# --------------------------------------------------------------------------

@pytest.mark.parametrize("lam", LAMS)
def test_rod_accuracy(lam):
    for th in THETAS:
        z = zpoint(lam, th)
        d, o = rod.rod_stiffness(z)
        rd, ro = mp_rod(z)
        assert relerr(np.array([[d, o], [o, d]]), np.array([[rd, ro], [ro, rd]])) < TOL
        sg, la = rod.rod_char(z)
        with mp.workdps(50):
            mu = mp.sqrt(mp.mpc(z))
            ref = mp.sin(mu) / mu if mu != 0 else mp.mpf(1)
        assert abs(la - float(mp.log(abs(ref)))) < 1e-13 * max(1.0, abs(la))
        assert abs(sg - complex(ref / abs(ref))) < 1e-12


@pytest.mark.parametrize("lam", LAMS)
def test_bending_accuracy(lam):
    for th in THETAS:
        z = zpoint(lam, th)
        assert relerr(bending.bending_stiffness(z), mp_bending(z)) < TOL
        assert relerr(bending.bending_admittance(z), mp_bending_admittance(z)) < TOL
        rs, rl = mp_bending_char(z)
        sg, la = bending.bending_char(z)
        assert abs(la - rl) < 1e-13 * max(1.0, abs(la))
        assert abs(sg - rs) < 1e-12


def test_bending_accuracy_random_near_poles():
    # the root of z is refined, so large-lam accuracy does not degrade near poles
    rng = np.random.default_rng(1)
    for lam in rng.uniform(100, 1000, 40):
        z = lam ** 4
        assert relerr(bending.bending_stiffness(z), mp_bending(z)) < 1e-13
        d, o = rod.rod_stiffness(lam ** 2)
        rd, ro = mp_rod(lam ** 2)
        assert relerr([d, o], [rd, ro]) < 1e-13


@pytest.mark.parametrize("p", [5.0, 30.0, 39.0, 60.0, -10.0, -1e3, -1e6])
def test_beam_column_accuracy(p):
    for lam in LAMS:
        ths = {0.5: THETAS, 3.0: (0.0, 2.0, np.pi, 5.5), 50.0: THETAS, 1000.0: (0.0, 2.0, np.pi)}
        for th in ths.get(lam, (0.0, np.pi)):
            z = zpoint(lam, th)
            k = axial_load.beam_column_stiffness(z, p)
            assert relerr(k, mp_beam_column(z, p)) < TOL, (lam, th)
            if lam in (0.5, 50.0, 1000.0):
                sg, la = axial_load.beam_column_char(z, p)
                rs, rl = mp_beam_column_char(z, p)
                assert abs(la - rl) < 1e-13 * max(1.0, abs(la)) and abs(sg - rs) < 1e-12


@pytest.mark.parametrize("p", [5.0, 30.0, 39.0, 100.0, -10.0, -1e3, -1e6])
def test_beam_column_double_root(p):
    """z near -p**2/4, where the roots alpha and i beta coincide."""
    zc = -p * p / 4
    offs = (0.0, 1e-12, -1e-12, 1e-6, -1e-6, 3e-2, -3e-2) if abs(p) < 1e4 else (0.0, -1e-9, 3e-2)
    for off in offs:
        for z in (zc * (1 + off), zc * (1 + off) * (1 + 1e-3j)):
            rel = "1e-45" if off == 0 else 0
            k = axial_load.beam_column_stiffness(z, p)
            assert relerr(k, mp_beam_column(z, p, rel=rel, extra=40)) < TOL, (off, z)
            sg, la = axial_load.beam_column_char(z, p)
            rs, rl = mp_beam_column_char(z, p, rel=rel)
            assert abs(la - rl) < 1e-12 * max(1.0, abs(la)) and abs(sg - rs) < 1e-10


def test_beam_column_equals_bending_at_p0():
    for lam in LAMS:
        for th in THETAS:
            z = zpoint(lam, th)
            assert relerr(axial_load.beam_column_stiffness(z, 0.0),
                          bending.bending_stiffness(z)) < TOL
            s1, l1 = axial_load.beam_column_char(z, 0.0)
            s2, l2 = bending.bending_char(z)
            assert abs(l1 - l2) < 1e-12 * max(1, abs(l2)) and abs(s1 - s2) < 1e-10
    z = np.linspace(0.0, 2e4, 301)
    zt = z[:60]
    assert relerr(axial_load.beam_column_transfer(zt, 0.0), bending.bending_transfer(zt)) < 1e-12


def test_branch_independence_of_references():
    """The closed forms do not depend on which root lam (mu, alpha, beta) is used."""
    for z in (3.7 ** 4, 25.0 ** 4 * np.exp(0.9j), -11.0 ** 4, 7.0 ** 4 * np.exp(-2.5j)):
        refs = [mp_bending(z, k) for k in range(4)]
        for r in refs[1:]:
            assert relerr(r, refs[0]) < 1e-30
        assert relerr(bending.bending_stiffness(z), refs[2]) < TOL
        r1, r2 = mp_rod(z ** 0.5, 1), mp_rod(z ** 0.5, -1)
        assert abs(r1[0] - r2[0]) <= 1e-30 * abs(r1[0]) and abs(r1[1] - r2[1]) <= 1e-30 * abs(r1[1])
    for z, p in ((500.0, 20.0), (-800.0, 10.0), (3e4 * np.exp(2j), -300.0)):
        refs = [mp_beam_column(z, p, sa, sb) for sa in (1, -1) for sb in (1, -1)]
        for r in refs[1:]:
            assert relerr(r, refs[0]) < 1e-30
        assert relerr(axial_load.beam_column_stiffness(z, p), refs[3]) < TOL


def test_solve_small_against_numpy():
    rng = np.random.default_rng(3)
    m = rng.standard_normal((20, 4, 4)) + 1j * rng.standard_normal((20, 4, 4))
    r = rng.standard_normal((20, 4, 3))
    y, det = solve_small(m, r)
    assert np.allclose(y, np.linalg.solve(m, r), rtol=1e-12, atol=1e-12)
    assert np.allclose(det, np.linalg.det(m), rtol=1e-12)
    y, det = solve_small(np.zeros((1, 4, 4)), np.ones((1, 4, 1)))  # singular: no exception
    assert not np.all(np.isfinite(y))


# --------------------------------------------------------------------------
# complex-step derivatives
# --------------------------------------------------------------------------

H = 1e-30


def mp_derivative(fun, z, eps):
    """Central difference at 120 digits (truncation ~ eps**2, far below 1e-16)."""
    with mp.workdps(120):
        zz = mp.mpf(z)
        return (fun(zz + eps) - fun(zz - eps)) / (2 * eps)


@pytest.mark.parametrize("z", [0.0, 1e-6, -1e-6, 0.5, -2.0, 6.0, 80.0, -300.0,
                               1e4, -1e4, 3e8, -3e8, 1e12, -1e12])
def test_complex_step_rod_bending(z):
    eps = mp.mpf(10) ** -40 * max(abs(z), 1)

    def mp_b(zz):
        lam = mp.mpc(zz) ** mp.mpf(0.25)
        c, s, C, S = mp.cos(lam), mp.sin(lam), mp.cosh(lam), mp.sinh(lam)
        D = 1 - c * C
        return mp.matrix([[lam ** 3 * (s * C + c * S) / D, lam ** 2 * s * S / D],
                          [-lam ** 3 * (s + S) / D, lam * (S - s) / D]])

    def mp_r(zz):
        mu = mp.sqrt(mp.mpc(zz))
        return mp.matrix([[mu * mp.cot(mu), -mu / mp.sin(mu)]])

    cs = bending.bending_stiffness(z + 1j * H).imag / H
    ref = to_np(mp_derivative(mp_b, z, eps)).real
    got = np.array([[cs[0, 0], cs[0, 1]], [cs[0, 2], cs[1, 3]]])
    assert relerr(got, ref) < 1e-12
    csr = np.array(rod.rod_stiffness(z + 1j * H)).imag / H
    refr = to_np(mp_derivative(mp_r, z, eps)).real[0]
    assert relerr(csr, refr) < 1e-12
    # the admittance and transfer forms too (against a finite difference)
    dz = 1e-7 * max(abs(z), 1.0)
    if abs(z) > 1e-3:
        ga = bending.bending_admittance(z + 1j * H).imag / H
        fd = (bending.bending_admittance(z + dz) - bending.bending_admittance(z - dz)) / (2 * dz)
        assert relerr(ga, fd) < 1e-6
    if abs(z) < 1e5:
        ta = bending.bending_transfer(z + 1j * H).imag / H
        fd = (bending.bending_transfer(z + dz) - bending.bending_transfer(z - dz)) / (2 * dz)
        assert relerr(ta, fd) < 1e-6


BC_CS_POINTS = [(z, p) for p in (5.0, 30.0, 39.0, -10.0, -1e3, -1e6)
                for z in (0.0, 1e-6, -0.5, 5.0, 80.0, -80.0, 1e4, -1e4, 3e8, -3e8)]
BC_CS_POINTS += [(3e11, 30.0), (-3e11, 30.0), (3e11, -1e6), (-3e11, -1e6)]
BC_CS_POINTS += [(-p * p / 4 * (1 + off), p) for p in (30.0, 60.0, -10.0, -1e3)
                 for off in (0.0, 1e-6, -1e-2)]


@pytest.mark.parametrize("z,p", BC_CS_POINTS)
def test_complex_step_beam_column(z, p):
    cs = axial_load.beam_column_stiffness(z + 1j * H, p).imag / H
    eps = mp.mpf(10) ** -22 * max(abs(z), p * p, 1.0)
    rel = "1e-45" if z != 0 and abs(z + p * p / 4) < 1e-10 * abs(z) else 0
    ref = to_np(mp_derivative(lambda zz: mp_beam_column(zz, p, rel=rel, extra=80, raw=True),
                              z, eps)).real
    assert relerr(cs, ref) < 1e-12
    if z not in (0.0, -0.5, 80.0, -1e4, 3e8) and abs(z + p * p / 4) > 1e-3 * abs(z):
        return
    # and with respect to p
    csp = axial_load.beam_column_stiffness(z, p + 1j * H).imag / H
    epsp = mp.mpf(10) ** -22 * max(abs(p), 1.0)
    refp = to_np(mp_derivative(lambda pp: mp_beam_column(z, pp, rel=rel, extra=80, raw=True),
                               p, epsp)).real
    assert relerr(csp, refp) < 1e-12


# --------------------------------------------------------------------------
# poles, characteristic functions and counts
# --------------------------------------------------------------------------

def test_bending_poles_and_counts():
    roots = clamped_roots_bending(6)
    assert abs(roots[0] - 4.730040744862704) < 1e-12 and abs(roots[1] - 7.853204624095838) < 1e-12
    for n, lam in enumerate(roots):
        z = lam ** 4
        # Delta(z_n) = 0 within rounding of z_n (|dDelta/dz| * |z| eps)
        s, la = bending.bending_char(z)
        s_lo, la_lo = bending.bending_char(z * (1 - 1e-9))
        s_hi, la_hi = bending.bending_char(z * (1 + 1e-9))
        assert la < la_lo - 8 and la < la_hi - 8
        assert s_lo == -s_hi
        # entries blow up
        assert np.max(np.abs(bending.bending_stiffness(z * (1 + 1e-10)))) > 1e9 * z ** 0.75
        # counts jump by one across the root
        assert bending.bending_count(z * (1 - 1e-12)) == n
        assert bending.bending_count(z * (1 + 1e-12)) == n + 1
    assert bending.bending_count(4.7299 ** 4) == 0 and bending.bending_count(4.7301 ** 4) == 1
    assert bending.bending_count(7.8531 ** 4) == 1 and bending.bending_count(7.8533 ** 4) == 2
    assert np.all(bending.bending_count(np.array([-5.0, 0.0])) == 0)


def test_rod_poles_and_counts():
    for n in range(1, 6):
        z = (n * np.pi) ** 2
        assert rod.rod_count(z * (1 - 1e-12)) == n - 1 and rod.rod_count(z * (1 + 1e-12)) == n
        assert abs(rod.rod_stiffness(z * (1 + 1e-11))[1]) > 1e9
        assert rod.rod_char(z)[1] < rod.rod_char(z * 1.001)[1] - 10
    assert np.all(rod.rod_count(np.array([-1.0, 0.0, 9.8])) == 0)
    with pytest.raises(ValueError):
        rod.rod_count(1.0 + 1j)


def _sign_change_count(char, zs):
    s = np.real(char(zs)[0])
    return np.concatenate([[0], np.cumsum(s[1:] != s[:-1])])


def test_counts_against_characteristic_functions():
    lam = np.linspace(1e-3, 200, 40001)
    z = lam ** 4
    ref = _sign_change_count(bending.bending_char, z)
    assert np.array_equal(bending.bending_count(z), ref)
    # closed-form frequencies: (n + 1/2) pi asymptotically
    assert bending.bending_count(200.0 ** 4) == int(200 / np.pi - 0.5)
    mu = np.linspace(1e-3, 300, 40001)
    assert np.array_equal(rod.rod_count(mu ** 2), _sign_change_count(rod.rod_char, mu ** 2))
    zc = z[::10]
    assert np.array_equal(axial_load.beam_column_count(zc, 0.0), bending.bending_count(zc))


@pytest.mark.parametrize("p", [5.0, 30.0, 39.0, 39.6, 60.0, 85.0, -10.0, -1e3, -1e5])
def test_beam_column_count(p):
    zs = np.sort(np.concatenate([-np.logspace(5, -4, 3000) * (p * p / 4 + 50),
                                 np.logspace(-4, 8, 6000)]))
    cnt = axial_load.beam_column_count(zs, p)
    assert cnt[0] == 0
    assert np.array_equal(cnt, _sign_change_count(lambda z: axial_load.beam_column_char(z, p), zs))
    # negative eigenvalues above the clamped-clamped buckling loads 4 pi^2, 8.18 pi^2
    buckled = int(p > 4 * np.pi ** 2) + int(p > 8.183 * np.pi ** 2)
    assert axial_load.beam_column_count(0.0, p) == buckled


def test_beam_column_poles_by_bisection():
    """Locate clamped-clamped roots of the closed-form Delta, check K and counts there."""
    for p in (20.0, -200.0):
        def f(z):
            zz, pp = mp.mpf(z), mp.mpf(p)
            a, b = _mp_roots(zz, pp)
            return (2 * a * b * (1 - mp.cosh(a) * mp.cos(b))
                    + (a * a - b * b) * mp.sinh(a) * mp.sin(b)).real
        with mp.workdps(40):
            zs = np.linspace(1.0, 6e4, 600)
            vals = [f(z) for z in zs]
            roots = [float(mp.findroot(f, (zs[i], zs[i + 1]), solver="anderson"))
                     for i in range(len(zs) - 1) if vals[i] * vals[i + 1] < 0]
        assert len(roots) >= 3
        for n, zn in enumerate(roots):
            assert axial_load.beam_column_count(zn * (1 - 1e-11), p) == n
            assert axial_load.beam_column_count(zn * (1 + 1e-11), p) == n + 1
            assert np.max(np.abs(axial_load.beam_column_stiffness(zn * (1 + 1e-10), p))) > 1e7
            s1 = axial_load.beam_column_char(zn * (1 - 1e-10), p)[0]
            s2 = axial_load.beam_column_char(zn * (1 + 1e-10), p)[0]
            assert s1 == -s2


@pytest.mark.parametrize("p", [0.0, 10.0, 30.0, -40.0, 60.0])
def test_beam_column_pinned_pinned(p):
    """Pinned-pinned frequencies z_n = (n pi)^2 ((n pi)^2 - p) make K_theta_theta singular."""
    for n in range(1, 5):
        w = (n * np.pi) ** 2
        zn = w * (w - p)
        kt = axial_load.beam_column_stiffness(zn, p)[np.ix_([1, 3], [1, 3])]
        ev = np.linalg.eigvalsh(kt)
        assert np.min(np.abs(ev)) < 1e-11 * np.max(np.abs(ev)) * max(1, w / 10)
        vec = np.array([1.0, (-1.0) ** n])       # theta2 = cos(n pi) theta1
        assert np.linalg.norm(kt @ vec) < 1e-10 * np.linalg.norm(kt)
        # the count is continuous through z_n (no rounding glitch)
        c = axial_load.beam_column_count(zn * (1 + np.array([-1e-9, -1e-15, 0, 1e-15, 1e-9])), p)
        assert np.all(c == c[0])


# --------------------------------------------------------------------------
# transfer / stiffness / admittance consistency, limits
# --------------------------------------------------------------------------

@pytest.mark.parametrize("z", [0.0, 1e-4, 2.0, 5.0, 300.0, 3e4, 8e5, -50.0, -3e4,
                               400 + 900j, -2e5j])
def test_transfer_consistency(z):
    lam = abs(z) ** 0.25
    tb = bending.bending_transfer(z)
    ref = mp_bending_transfer(z) if z != 0 else np.array(
        [[1, 1, 0.5, -1 / 6], [0, 1, 1, -0.5], [0, 0, 1, -1], [0, 0, 0, 1.0]])
    assert relerr(tb, ref) < 1e-13
    tol = 1e-15 * np.exp(2 * lam) * 100 + 1e-13      # transfer -> stiffness loses exp(2 lam)
    assert relerr(stiffness_from_transfer(tb), bending.bending_stiffness(z)) < tol
    for p in (7.0, -20.0, 35.0):
        tc = axial_load.beam_column_transfer(z, p)
        assert relerr(stiffness_from_transfer(tc), axial_load.beam_column_stiffness(z, p)) < tol
    mu2 = z ** 0.5 if z != 0 else 0.0
    tr = rod.rod_transfer(mu2)
    d, o = rod.rod_stiffness(mu2)
    # f1 = -N(0), f2 = N(1) with N(0) = (u2 - t00 u1)/t01
    n0 = np.array([-tr[0, 0], 1.0]) / tr[0, 1]
    n1 = np.array([tr[1, 0], 0.0]) + tr[1, 1] * n0
    assert relerr(np.array([-n0, n1]), np.array([[d, o], [o, d]])) < tol


def test_admittance_times_stiffness():
    for lam in (0.05, 1.0, 1.6, 3.0, 10.0, 100.0, 1000.0):
        for th in (0.0, 0.7, np.pi, 4.0):
            z = zpoint(lam, th)
            g = bending.bending_admittance(z)
            k = bending.bending_stiffness(z)
            cond = np.linalg.norm(g, 2) * np.linalg.norm(k, 2)
            assert np.linalg.norm(g @ k - np.eye(4), 2) < 1e-14 * cond
    # rigid-body pole at z = 0: z G -> -(translation + rotation) projector
    z = 1e-9
    t = np.array([1, 0, 1, 0.0])
    r = np.array([-0.5, 1, 0.5, 1.0])
    assert relerr(z * bending.bending_admittance(z), -(np.outer(t, t) + 12 * np.outer(r, r))) < 1e-8


def test_taut_string_limit():
    """Strong tension: the transverse DOFs behave as a string of tension T = -p.

    The bending boundary layers (width 1/sqrt(T)) make the error O(1/sqrt(T))
    and the rotational stiffness ~ sqrt(T).
    """
    for mu in (0.5, 2.5, 5.0):
        d, o = rod.rod_stiffness(mu ** 2)
        errs = []
        for t_ in (1e4, 1e6, 1e8, 1e10):
            k = axial_load.beam_column_stiffness(t_ * mu ** 2, -t_)
            errs.append(relerr(k[np.ix_([0, 2], [0, 2])] / t_, np.array([[d, o], [o, d]])))
            assert errs[-1] < 10 / np.sqrt(t_)
            assert abs(k[1, 1] / np.sqrt(t_) - 1) < 5 / np.sqrt(t_)
        ratios = np.array(errs[:-1]) / np.array(errs[1:])
        assert np.all((ratios > 8) & (ratios < 12)), ratios   # 1/sqrt(T) convergence


def test_branch_switch_continuity():
    """Points straddling every internal switch agree with the reference."""
    pts = []
    for p in (0.0, 3.0, 30.0, -3.0):
        for r in (0.99, 1.01, 1.99, 2.01, 4.99, 5.01):  # |alpha|, |beta| thresholds
            b2 = r * r
            z = b2 * (b2 - p)                       # beta = r exactly
            if z > 0:
                pts.append((z, p))
            a2 = r * r
            pts.append((a2 * (a2 + p), p))          # alpha = r
    for z, p in pts:
        assert relerr(axial_load.beam_column_stiffness(z, p), mp_beam_column(z, p)) < TOL, (z, p)
