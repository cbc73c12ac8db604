"""Self-checks of the independent reference solutions in tests/reference/.

Every check here is independent of flexnet: classical table values, limits,
closed forms vs determinants, symmetry decompositions vs each other, and
finite-element models (Hermite cubic beams, linear strings) written below.
"""
import math

import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import brentq

try:
    from reference import classical as C
    from reference import paper_models as P
except ImportError:  # tests/ used as a package
    from tests.reference import classical as C
    from tests.reference import paper_models as P

PI = math.pi


def rel(a, b):
    return abs(a - b) / abs(b)


def assert_interlaced(zeros, poles):
    """0 (rigid pole) < z1 < p1 < z2 < p2 < ..."""
    seq = sorted([(z, "z") for z in zeros] + [(p, "p") for p in poles])
    kinds = [k for _, k in seq]
    n = min(len(zeros), len(poles))
    assert kinds[: 2 * n] == ["z", "p"] * n, seq


# =============================================================================
# finite-element building blocks
# =============================================================================

def hermite_k(h):
    return np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                     [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]) / h ** 3


def hermite_kg(h):
    """geometric stiffness for unit axial tension (int w' dw')."""
    return np.array([[36, 3 * h, -36, 3 * h], [3 * h, 4 * h * h, -3 * h, -h * h],
                     [-36, -3 * h, 36, -3 * h], [3 * h, -h * h, -3 * h, 4 * h * h]]) / (30 * h)


def hermite_m(h):
    return h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                               [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])


class Assembler:
    """Global matrices; element DOFs map to (global index or None, sign)."""

    def __init__(self):
        self.n = 0

    def new(self, k=1):
        i = list(range(self.n, self.n + k))
        self.n += k
        return i[0] if k == 1 else i

    def start(self):
        self.K = np.zeros((self.n, self.n))
        self.M = np.zeros((self.n, self.n))

    def add(self, ke, me, dofs):
        for a, (ia, sa) in enumerate(dofs):
            if ia is None:
                continue
            for b, (ib, sb) in enumerate(dofs):
                if ib is None:
                    continue
                self.K[ia, ib] += sa * sb * ke[a, b]
                self.M[ia, ib] += sa * sb * me[a, b]


def beam_member(asm, ne, L, end0, end1):
    """Create the interior DOFs of a Hermite member; end0/end1 are
    ((w index, sign), (slope index, sign)) with index None = fixed.
    Returns (list of element dof lists, list of node dofs)."""
    nodes = [end0] + [((asm.new(), 1), (asm.new(), 1)) for _ in range(ne - 1)] + [end1]
    return nodes, L / ne


def assemble_member(asm, nodes, h, EI=1.0, sigma=1.0, N=0.0):
    ke = EI * hermite_k(h) - N * hermite_kg(h)      # N > 0: compression
    me = sigma * hermite_m(h)
    for e in range(len(nodes) - 1):
        asm.add(ke, me, [nodes[e][0], nodes[e][1], nodes[e + 1][0], nodes[e + 1][1]])


def assert_h4_convergence(e1, e2, noise=1e-7):
    """relative errors at h and h/2: from above (consistent mass, up to
    eigensolver round-off ~1e-8) and at least ~h^4 rate where above noise."""
    e1, e2 = np.asarray(e1), np.asarray(e2)
    assert np.all(e1 > -noise) and np.all(e2 > -noise)
    big = e1 > 100 * noise
    assert np.all(e2[big] < e1[big] / 10)


def group(vals, rtol=1e-6):
    out = []
    for v in sorted(vals):
        if out and abs(v - out[-1][0]) <= rtol * max(v, 1e-12):
            out[-1][1] += 1
        else:
            out.append([v, 1])
    return [(v, k) for v, k in out]


def port_from_groups(free, cons, rtol=1e-6):
    """k - k' rule on grouped (omega, mult) lists."""
    allv = sorted([(v, k, 0) for v, k in free] + [(v, k, 1) for v, k in cons])
    merged = []
    for v, k, i in allv:
        if merged and abs(v - merged[-1][0]) <= rtol * v:
            merged[-1][1 + i] += k
        else:
            e = [v, 0, 0]
            e[1 + i] += k
            merged.append(e)
    poles = [(v, a - b) for v, a, b in merged if a > b]
    zeros = [(v, b - a) for v, a, b in merged if b > a]
    return poles, zeros


# =============================================================================
# classical
# =============================================================================

def test_classical_table_values():
    assert np.allclose(C.cantilever(3), [1.8751040687, 4.6940911330, 7.8547574382], atol=1e-10)
    assert np.allclose(C.clamped_clamped(2), [4.7300407449, 7.8532046241], atol=1e-10)
    assert np.allclose(C.free_free(2), [4.7300407449, 7.8532046241], atol=1e-10)
    assert np.allclose(C.clamped_pinned(2), [3.9266023120, 7.0685827500], atol=1e-10)
    assert np.allclose(C.pinned_free(2), C.clamped_pinned(2), rtol=0, atol=0)
    assert np.allclose(C.pinned_pinned(3), [PI, 2 * PI, 3 * PI], rtol=1e-15)
    # residuals of the characteristic equations (1e-14 relative roots)
    for l in C.cantilever(12):
        assert abs(1 + math.cos(l) * math.cosh(l)) / math.cosh(l) < 1e-14
    for l in C.free_free(12):
        assert abs(1 - math.cos(l) * math.cosh(l)) / math.cosh(l) < 1e-14
    for l in C.clamped_pinned(12):
        assert abs(math.tan(l) - math.tanh(l)) < 1e-12
    # asymptotics
    assert abs(C.cantilever(20)[-1] - 19.5 * PI) < 1e-12
    assert abs(C.free_free(20)[-1] - 20.5 * PI) < 1e-12


def test_tip_mass_against_the_classical_cantilever_formula():
    for M in (0.1, 1.0, 10.0):
        f = lambda l: 1 + np.cos(l) * np.cosh(l) + M * l * (np.cos(l) * np.sinh(l)
                                                             - np.sin(l) * np.cosh(l))
        expected = [brentq(f, a, b, xtol=1e-15) for a, b in zip(
            np.arange(0.3, 12, 0.01)[:-1], np.arange(0.31, 12, 0.01)) if f(a) * f(b) < 0][:3]
        assert np.allclose(C.tip_mass(M, 3, clamped=True), expected, rtol=1e-12)
    assert abs(C.tip_mass(1.0, 1, clamped=True)[0] - 1.2479174) < 1e-7  # Blevins' table
    # a vanishing mass leaves the free-free beam, a heavy one lowers every frequency
    assert np.allclose(C.tip_mass(1e-12, 4), C.free_free(4), rtol=1e-10)
    assert all(np.array(C.tip_mass(0.5, 4)) < C.free_free(4))


def test_string_with_mass():
    assert np.allclose(C.string_fixed_fixed_mass(0.0, 6), [k * PI for k in range(1, 7)], rtol=1e-14)
    w = C.string_fixed_fixed_mass(1.0, 8)
    sym = [x for x in w if abs(x / (2 * PI) - round(x / (2 * PI))) > 1e-9]
    for l in sym:
        assert abs(math.tan(l / 2) - 2 / l) < 1e-11
    # heavy mass: symmetric frequencies approach the antisymmetric ones 2 k pi
    w = C.string_fixed_fixed_mass(1e6, 4)
    assert rel(w[0], math.sqrt(2 / 1e6 * 2)) < 1e-5      # omega^2 = 4T/(M L)
    assert abs(w[1] - 2 * PI) < 1e-5 and abs(w[2] - 2 * PI) < 1e-5
    # Rayleigh quotient bound-ish: more mass -> lower first frequency
    assert C.string_fixed_fixed_mass(2.0, 1)[0] < C.string_fixed_fixed_mass(1.0, 1)[0]


def test_beam_columns_limits():
    assert np.allclose(C.beam_column_pinned(0.0, 5), [l * l for l in C.pinned_pinned(5)], rtol=1e-14)
    assert np.allclose(C.beam_column_clamped(0.0, 5), [l * l for l in C.clamped_clamped(5)], rtol=1e-13)
    assert np.allclose(C.beam_column_cantilever(0.0, 5), [l * l for l in C.cantilever(5)], rtol=1e-13)
    # buckling: lowest frequency -> 0 like sqrt(p_cr - p)
    for f, pcr in ((C.beam_column_clamped, 4 * PI ** 2), (C.beam_column_cantilever, PI ** 2 / 4),
                   (C.beam_column_pinned, PI ** 2)):
        w1 = f(pcr * (1 - 1e-4), 1)[0]
        w2 = f(pcr * (1 - 4e-4), 1)[0]
        assert w1 < 0.05 * f(0.0, 1)[0]
        assert abs(w2 / w1 - 2.0) < 1e-2
    # tension raises, compression lowers
    for f, p in ((C.beam_column_clamped, 10.0), (C.beam_column_cantilever, 1.0)):
        assert all(a < b < c for a, b, c in zip(f(p, 4), f(0.0, 4), f(-p, 4)))
    # the derived clamped-clamped equation in its printed form
    for p in (-30.0, 15.0, 35.0):
        for w in C.beam_column_clamped(p, 4):
            a, b = C._ab(p, w)
            F = 2 * a * b * (1 - math.cosh(a) * math.cos(b)) + (a * a - b * b) * math.sinh(a) * math.sin(b)
            assert abs(F) / (a * b * math.cosh(a)) < 1e-11


def fe_beam_column(p, bc, ne=60):
    """Hermite FE of a beam-column (EI = sigma = 1, compression p)."""
    asm = Assembler()
    nodes = [((None, 1), (None, 1))]
    for i in range(ne):
        last = i == ne - 1
        if last and bc == "cc":
            nodes.append(((None, 1), (None, 1)))
        else:
            nodes.append(((asm.new(), 1), (asm.new(), 1)))
    asm.start()
    assemble_member(asm, nodes, 1.0 / ne, N=p)
    return np.sqrt(eigh(asm.K, asm.M, eigvals_only=True))


@pytest.mark.parametrize("p", [-20.0, 0.0, 1.5, 30.0])
def test_beam_column_fe(p):
    cases = [("cc", C.beam_column_clamped)]
    if p < PI ** 2 / 4:
        cases.append(("cf", C.beam_column_cantilever))
    for bc, f in cases:
        ref = np.array(f(p, 4))
        w1, w2 = fe_beam_column(p, bc, 30)[:4], fe_beam_column(p, bc, 60)[:4]
        e1, e2 = w1 / ref - 1, w2 / ref - 1
        assert_h4_convergence(e1, e2)
        assert np.allclose((16 * w2 - w1) / 15, ref, rtol=1e-7)


def fe_portal(ne):
    asm = Assembler()
    u, t1, t2 = asm.new(), asm.new(), asm.new()
    c1, h = beam_member(asm, ne, 1.0, ((None, 1), (None, 1)), ((u, 1), (t1, -1)))
    c2, _ = beam_member(asm, ne, 1.0, ((None, 1), (None, 1)), ((u, 1), (t2, -1)))
    bm, _ = beam_member(asm, ne, 1.0, ((None, 1), (t1, 1)), ((None, 1), (t2, 1)))
    asm.start()
    for nodes in (c1, c2, bm):
        assemble_member(asm, nodes, h)
    asm.M[u, u] += 1.0                       # beam mass moving with the sway
    return np.sqrt(eigh(asm.K, asm.M, eigvals_only=True))


def test_portal_frame_fe():
    ref = np.array(C.portal_frame(8))
    w1, w2 = fe_portal(20)[:8], fe_portal(40)[:8]
    e1, e2 = w1 / ref - 1, w2 / ref - 1
    assert_h4_convergence(e1, e2)
    assert np.allclose((16 * w2 - w1) / 15, ref, rtol=1e-7), ((16 * w2 - w1) / 15, ref)


# =============================================================================
# 1. hub + beams
# =============================================================================

def test_hub_free_free_limit():
    ff = C.free_free(12)       # free-free beam of length 2: Lambda = 2 lambda
    for P2 in (0.0, 1.0, 7.0):
        assert np.allclose(P.hub_beams_poles(0.0, P2, 6), [(L / 2) ** 2 for L in ff[1::2]], rtol=1e-13)
        # antisymmetric modes: tan(lambda) = tanh(lambda)
        assert np.allclose(P.hub_beams_poles(0.0, P2, 6), [l * l for l in C.clamped_pinned(6)], rtol=1e-13)
    assert np.allclose(P.hub_beams_symmetric(0.0, 0.0, 6), [(L / 2) ** 2 for L in ff[0::2]], rtol=1e-13)
    assert np.allclose(P.hub_beams_symmetric(3.0, 0.0, 6), P.hub_beams_symmetric(0.0, 0.0, 6), rtol=0)
    # infinitely heavy hub: symmetric modes -> cantilever
    assert np.allclose(P.hub_beams_symmetric(1.0, 1e9, 4), P.hub_beams_zeros(4), rtol=1e-7)
    # Eq. 7 (P1 = 0): theta/u = (1 + c ch) / (2 l (sh c - ch s))
    for s in (0.3 + 2.0j, 5j, 1.0 + 0.1j):
        l = np.sqrt(np.sqrt(-s * s))
        eq7 = (1 + np.cos(l) * np.cosh(l)) / (2 * l * (np.sinh(l) * np.cos(l) - np.cosh(l) * np.sin(l)))
        assert abs(P.hub_beams_tf(0.0, 3.0, s) / eq7 - 1) < 1e-12


@pytest.mark.parametrize("P1,P2", [(1.0, 1.0), (0.0, 1.0), (0.5, 3.0), (2.0, 0.2)])
def test_hub_det_and_limits(P1, P2):
    poles = P.hub_beams_poles(P1, P2, 6)
    sym = P.hub_beams_symmetric(P1, P2, 6)
    zeros = P.hub_beams_zeros(6)
    # second method: BVP determinant
    for cls, ref in ((False, poles), (True, sym)):
        lam = C.first_roots(lambda l: P.hub_beams_det(P1, P2, l, cls), 6, 0.05, 0.01, vectorized=True)
        assert np.allclose([l * l for l in lam], ref, rtol=1e-13)
    # rigid limit
    J = P.hub_beams_J_total(P1, P2)
    for s in (1e-3j, 1e-3 + 1e-3j):
        assert abs(P.hub_beams_tf(P1, P2, s) * J * s * s - 1) < 1e-5
    # tf poles / zeros
    for z in zeros[:4]:
        assert abs(P.hub_beams_tf(P1, P2, 1j * z)) < 1e-10
    for p in poles[:4]:
        assert abs(P.hub_beams_tf(P1, P2, 1j * p)) > 1e8
    assert_interlaced(zeros, poles)
    # printed Eq. 6 (P1 instead of P1^2, bracket closed too early) fails the rigid limit
    if P1 > 0:
        l = 1e-2
        ch, sh, c, s_ = np.cosh(l), np.sinh(l), np.cos(l), np.sin(l)
        D_pr = (2 * l * ((1 + P1 * l * l) * ch * s_ + (P1 * l * l - 1) * sh * c)
                + 2 * P1 * l * sh * s_ + 0.4 * P1 ** 2 * P2 * l ** 3 * (1 + c * ch))
        tf_pr = -(1 + c * ch) / D_pr
        assert abs(tf_pr * J * (1j * l * l) ** 2 - 1) > 0.5
        D_fix = 2 * l * ((1 + P1 ** 2 * l * l) * ch * s_ + (P1 ** 2 * l * l - 1) * sh * c
                         + 2 * P1 * l * sh * s_ + 0.4 * P1 ** 2 * P2 * l ** 3 * (1 + c * ch))
        assert abs(D_fix / P._hub_D(P1, P2, l) - 1) < 1e-12


def test_hub_zeros_independent_of_parameters():
    z = P.hub_beams_zeros(5)
    assert np.allclose(z, [l * l for l in C.cantilever(5)], rtol=0)
    for P1, P2 in ((0.3, 0.1), (4.0, 9.0)):
        for w in z:
            assert abs(P.hub_beams_tf(P1, P2, 1j * w)) < 1e-10


# =============================================================================
# 2. rigid frame + membrane
# =============================================================================

@pytest.mark.parametrize("r", [0.0, 1.0, 10.0])
def test_rigid_frame(r):
    poles, zeros = P.rigid_frame_poles(r, 8), P.rigid_frame_zeros(8)
    assert_interlaced(zeros, poles)
    assert P.rigid_frame_symmetric(8) == zeros
    for l in poles:
        assert abs(math.tan(l) - l / (1 + r * l * l / 3)) < 1e-11
    J = (2.0 / 3.0) * (1 + r)                      # Eq. 13
    for s in (1e-3j, 1e-3 + 2e-3j):
        assert abs(P.rigid_frame_tf(r, s) * J * s * s - 1) < 1e-5
    for p in poles[:4]:
        assert abs(P.rigid_frame_tf(r, 1j * p)) > 1e8
    # printed Eq. 12 (3/2 r, -2(sin + l cos)) does not have the 1/(J s^2) limit
    l = 1e-3
    pr = math.sin(l) / (1.5 * r * l * l * math.sin(l) - 2 * (math.sin(l) + l * math.cos(l)))
    assert abs(pr * J * (1j * l) ** 2 - 1) > 0.5


def test_rigid_frame_large_r():
    for r in (1e3, 1e5):
        poles = P.rigid_frame_poles(r, 5)
        for k, p in enumerate(poles, 1):
            d = p - k * PI
            assert d > 0 and rel(d, 3 / (r * k * PI)) < 30 / r


# =============================================================================
# 3. flexible frame + membrane
# =============================================================================

M0, S0, T0 = 0.2, 0.2, 2.0


def test_flexible_frame_tf_and_eq24():
    J = P.flexible_frame_J(M0, S0)
    for s in (1e-3j, 2e-3 + 1e-3j):
        assert abs(P.flexible_frame_tf(M0, S0, T0, s) * J * s * s - 1) < 1e-4
    poles, zeros = P.flexible_frame_poles(M0, S0, T0, 6), P.flexible_frame_zeros(M0, S0, T0, 6)
    assert_interlaced(zeros, poles)
    assert P.flexible_frame_symmetric(M0, S0, T0, 6) == zeros
    for z in zeros[:3]:
        assert abs(P.flexible_frame_tf(M0, S0, T0, 1j * z)) < 1e-9
    for p in poles[:3]:
        assert abs(P.flexible_frame_tf(M0, S0, T0, 1j * p)) > 1e7
    # corrected Eq. 24 == our TF (paper units: phi/u_p = -(phi/u)/(2T))
    for (m, sg, T) in ((M0, S0, T0), (0.5, 1.3, 7.0), (0.05, 0.4, 0.3)):
        for s in (0.3 + 0.7j, 0.1 + 3.3j, 1.7 + 0.2j):
            a = P.flexible_frame_tf(m, sg, T, s)
            b = P.flexible_frame_tf_eq24(m, sg, T, s, corrected=True)
            c = P.flexible_frame_tf_eq24(m, sg, T, s, corrected=False)
            assert abs(-a / (2 * T) / b - 1) < 1e-10
            assert abs(-a / (2 * T) / c - 1) > 1e-2


def test_flexible_frame_T_limits():
    # T -> 0: rigid booms, rigid frame with r = sigma + 3 m; zeros -> k pi
    rf = P.rigid_frame_poles(S0 + 3 * M0, 4)
    d = []
    for T in (1e-3, 1e-4):
        p = P.flexible_frame_poles(M0, S0, T, 4)
        z = P.flexible_frame_zeros(M0, S0, T, 4)
        d.append(max(rel(a, b) for a, b in zip(p, rf)))
        assert max(rel(a, k * PI) for k, a in enumerate(z, 1)) < T
    assert d[1] < 2e-7 and 8 < d[0] / d[1] < 12               # O(T)
    # T -> pi^2 (buckling of the pinned-pinned booms): lowest pole and zero -> 0
    w = []
    for e in (1e-3, 1e-5):
        T = PI ** 2 * (1 - e)
        w.append((P.flexible_frame_poles(M0, S0, T, 1)[0], P.flexible_frame_zeros(M0, S0, T, 1)[0]))
    assert w[1][0] < 0.03 and w[1][1] < 0.004
    assert abs(w[0][0] / w[1][0] - 10) < 0.05 and abs(w[0][1] / w[1][1] - 10) < 0.05  # ~ sqrt(pi^2 - T)
    with pytest.raises(ValueError):
        P.flexible_frame_poles(M0, S0, PI ** 2, 1)


def fe_flexible_frame(m, sigma, T, root, nb=40, nm=400):
    """One side of the roll model: lumped pair of booms (EI = 1/T, mass sigma,
    compression a T0 = 1), membrane (tension 1, density 1), tip mass m."""
    asm = Assembler()
    tip = asm.new()
    root_slope = (asm.new(), 1) if root == "pinned" else (None, 1)
    boom, hb = beam_member(asm, nb, 1.0, ((None, 1), root_slope), ((tip, 1), (asm.new(), 1)))
    mem = [None] + [asm.new() for _ in range(nm - 1)] + [tip]
    asm.start()
    assemble_member(asm, boom, hb, EI=1.0 / T, sigma=sigma, N=1.0)
    hm = 1.0 / nm
    ks = np.array([[1, -1], [-1, 1]]) / hm
    ms = hm / 6 * np.array([[2, 1], [1, 2]])
    for e in range(nm):
        asm.add(ks, ms, [(mem[e], 1), (mem[e + 1], 1)])
    asm.M[tip, tip] += m
    ev = eigh(asm.K, asm.M, eigvals_only=True)
    return np.sqrt(ev[ev > 1e-4])


def test_flexible_frame_fe():
    n = 6
    for root, ref in (("pinned", P.flexible_frame_poles(M0, S0, T0, n)),
                      ("clamped", P.flexible_frame_zeros(M0, S0, T0, n))):
        w1 = fe_flexible_frame(M0, S0, T0, root, nm=300)[:n]
        w2 = fe_flexible_frame(M0, S0, T0, root, nm=600)[:n]
        e1, e2 = np.abs(w1 / ref - 1), np.abs(w2 / ref - 1)
        assert np.all(e2 < e1 / 3) and np.all(e2 < 5e-5)        # converging (h^2, membrane)
        wr = (4 * w2 - w1) / 3                                  # Richardson in h^2
        assert np.allclose(wr, ref, rtol=2e-7), (wr, ref)


# =============================================================================
# 4. triangle
# =============================================================================

def test_triangle_classes_vs_c3():
    lam_max = 13.0
    c3 = P.triangle_c3_roots(lam_max)
    anti = P._tri_roots("anti", False, lam_max)
    sym = P._tri_roots("sym", False, lam_max)
    assert np.allclose(anti, sorted(c3["A2"] + c3["E"]), rtol=1e-12)
    assert np.allclose(sym, sorted(c3["A1"] + c3["E"]), rtol=1e-12)
    # closed form Eq. 25 D vs the 8x8 determinant, and Eq. 25 N vs the constrained one
    for con in (False, True):
        det = C.roots_in(lambda l: P.triangle_class_det(l, "anti", con), 0.3, lam_max, 0.005, vectorized=True)
        assert np.allclose(det, P._tri_roots("anti", con, lam_max), rtol=1e-12)
    for l in P._tri_roots("anti", True, lam_max):
        assert abs(P.triangle_eq25_N(l)) / math.cosh(l) / math.cosh(2 * l) < 1e-13


def test_triangle_tf_and_paper_statements():
    for s in (1e-3j, 1e-3 + 1e-3j):
        assert abs(P.triangle_roll_tf(s) * 2 * s * s - 1) < 1e-5     # J = 2 sigma l^3
        assert abs(P.triangle_pitch_tf(s) * 2 * s * s - 1) < 1e-5    # same pitch inertia
    for s in (0.4 + 1.3j, 3j + 0.2, 2.0 + 0.5j):
        l = np.sqrt(np.sqrt(-s * s))
        assert abs(P.triangle_roll_tf(s) / (P.triangle_eq25_N(l) / (l * P.triangle_eq25_D(l))) - 1) < 1e-10
    rp, rz = P.triangle_roll_poles(9), P.triangle_roll_zeros(9)
    pp, pz = P.triangle_pitch_poles(7), P.triangle_pitch_zeros(7)
    for lst in (rp, rz, pp, pz):
        assert all(k == 1 for _, k in lst)
    assert_interlaced([w for w, _ in rz], [w for w, _ in rp])
    assert_interlaced([w for w, _ in pz], [w for w, _ in pp])
    # "pitch modes have the same frequencies as roll modes except the 2nd and 5th"
    roll = [w for w, _ in rp[:7]]
    del roll[4], roll[1]
    assert np.allclose([w for w, _ in pp[:5]], roll, rtol=1e-12)
    assert np.allclose([rp[1][0], rp[4][0], rp[7][0]], [PI ** 2, 4 * PI ** 2, 9 * PI ** 2], rtol=1e-12)
    nat = P.triangle_natural(12)
    assert [k for _, k in nat[:6]] == [2, 1, 1, 2, 2, 1]
    assert P.triangle_rigid_body_modes() == 3


def fe_triangle(ne=40, constraint=None):
    """Three Hermite beams of length 2 on an equilateral triangle, corner
    displacement shared, beam-end slopes independent (ball joints, no torsion).
    rear: C1->C2, right side: C2->C3, left side: C3->C1."""
    asm = Assembler()
    cor = [asm.new() for _ in range(3)]
    members = []
    mid = ne // 2
    shared = None
    for b, (i, j) in enumerate(((0, 1), (1, 2), (2, 0))):
        nodes = [((cor[i], 1), (asm.new(), 1))]
        for k in range(1, ne):
            if k == mid and b == 0 and constraint == "roll":
                nodes.append(((asm.new(), 1), (None, 1)))
            elif k == mid and b in (1, 2) and constraint == "pitch":
                if shared is None:
                    shared = asm.new()
                nodes.append(((asm.new(), 1), (shared, 1)))     # theta_R = theta_L
            else:
                nodes.append(((asm.new(), 1), (asm.new(), 1)))
        nodes.append(((cor[j], 1), (asm.new(), 1)))
        members.append(nodes)
    asm.start()
    for nodes in members:
        assemble_member(asm, nodes, 2.0 / ne)
    ev = eigh(asm.K, asm.M, eigvals_only=True)
    return ev


def richardson4(lst1, lst2):
    """h^4 extrapolation of two grouped lists with identical multiplicities."""
    assert [k for _, k in lst1] == [k for _, k in lst2]
    return [((16 * b - a) / 15, k) for (a, k), (b, _) in zip(lst1, lst2)]


def assert_mult_lists(fe, ref, rtol):
    n = len(ref)
    assert [k for _, k in fe[:n]] == [k for _, k in ref], (fe[:n], ref)
    assert np.allclose([v for v, _ in fe[:n]], [v for v, _ in ref], rtol=rtol), (fe[:n], ref)


def test_triangle_fe():
    g_free, rigid = {}, {}
    for ne in (40, 80):
        ev = fe_triangle(ne)
        rigid[ne] = int(np.sum(np.abs(ev) < 1e-6))
        g_free[ne] = group(np.sqrt(ev[rigid[ne]:]))[:12]
    assert rigid[40] == rigid[80] == P.triangle_rigid_body_modes() == 3
    nat = P.triangle_natural(8)
    assert_mult_lists(g_free[40], nat, 2e-5)
    assert_mult_lists(richardson4(g_free[40], g_free[80]), nat, 5e-8)
    for cons, poles_ref, zeros_ref in (("roll", P.triangle_roll_poles(6), P.triangle_roll_zeros(6)),
                                       ("pitch", P.triangle_pitch_poles(5), P.triangle_pitch_zeros(5))):
        res = {}
        for ne in (40, 80):
            evc = fe_triangle(ne, constraint=cons)
            nr = int(np.sum(np.abs(evc) < 1e-6))
            assert nr == 2                              # one rigid rotation removed
            g_c = group(np.sqrt(evc[nr:]))
            res[ne] = port_from_groups(g_free[ne], g_c)
        for i, ref in ((0, poles_ref), (1, zeros_ref)):
            n = len(ref)
            assert_mult_lists(res[40][i], ref, 2e-5)
            assert_mult_lists(richardson4(res[40][i][:n], res[80][i][:n]), ref, 5e-8)


# =============================================================================
# high-precision re-evaluation (mpmath, 30 digits) of the characteristic
# functions, partly in independently reduced forms
# =============================================================================

def _mp_refine(f, x0):
    import mpmath as mp
    return mp.findroot(f, mp.mpf(x0), tol=mp.mpf(10) ** -26)


def test_mpmath_precision():
    import mpmath as mp
    mp.mp.dps = 30
    sin, cos, sinh, cosh = mp.sin, mp.cos, mp.sinh, mp.cosh

    err = []

    def check(ref_omegas, f, to_lam, from_lam, rtol=1e-13):
        for w in ref_omegas:
            lam = _mp_refine(f, to_lam(w))
            err.append(abs(float(from_lam(lam)) / w - 1))
            assert err[-1] < rtol, (w, from_lam(lam))

    sq = (lambda w: math.sqrt(w), lambda l: l * l)      # beams: omega = lambda^2
    idn = (lambda w: w, lambda l: l)                    # strings: omega = lambda

    # hub, P1 = P2 = 1 (J = 4/5)
    R, J, P2 = 1, mp.mpf(4) / 5, 1
    fD = lambda l: (2 * l * ((1 + R * R * l * l) * cosh(l) * sin(l) + (R * R * l * l - 1) * sinh(l) * cos(l)
                             + 2 * R * l * sinh(l) * sin(l)) + J * l ** 4 * (1 + cos(l) * cosh(l)))
    check(P.hub_beams_poles(1, 1, 8), fD, *sq)
    fS = lambda l: P2 * l * (1 + cos(l) * cosh(l)) + cosh(l) * sin(l) + cos(l) * sinh(l)
    check(P.hub_beams_symmetric(1, 1, 8), fS, *sq)
    check(P.hub_beams_zeros(8), lambda l: 1 + cos(l) * cosh(l), *sq)
    # rigid frame r = 1
    check(P.rigid_frame_poles(1, 8), lambda l: l * l * sin(l) / 3 + sin(l) - l * cos(l), *idn)

    # flexible frame via the corrected Eq. 24 (Cramer form, different reduction)
    m, sg, T = mp.mpf(M0), mp.mpf(S0), mp.mpf(T0)

    def eq24(l):
        r = mp.sqrt(T * T + 4 * sg * T * l * l)
        a2, b2 = (r - T) / 2, (r + T) / 2
        al, be = mp.sqrt(a2), mp.sqrt(b2)
        sh, ch, sb, cb, sl, cl = sinh(al), cosh(al), sin(be), cos(be), sin(l), cos(l)
        g = -m * l * l * sl + l * cl
        ab = a2 + b2
        a11, a12 = a2 * sh * ab, -b2 * sb * ab
        a21 = ab * (g * sh - (al ** 3 * ch / T + al * ch) * sl)
        a22 = ab * (g * sb + (be ** 3 * cb / T - be * cb) * sl)
        b1 = -(a2 * ch + b2 * cb) / 4
        bb = (-g * (ch - cb) + (al ** 3 * sh - be ** 3 * sb) * sl / T + (al * sh + be * sb) * sl) / 4
        return al * (b1 * a22 - bb * a12) + be * (bb * a11 - b1 * a21), a11 * a22 - a12 * a21

    check(P.flexible_frame_poles(M0, S0, T0, 8), lambda l: eq24(l)[1], *idn)
    check(P.flexible_frame_zeros(M0, S0, T0, 8), lambda l: eq24(l)[0], *idn)

    # triangle: E class, roll zeros (Eq. 25 N), pitch zeros from a reduced 5x5
    fE = lambda l: (3 * cos(l) * cosh(l) * (sin(l) * cosh(l) - sinh(l) * cos(l))
                    + sin(l) * sinh(l) * (sin(l) * cosh(l) + cos(l) * sinh(l)))
    check([v for v, k in P.triangle_pitch_poles(8)], fE, *sq)

    def fN(l):
        c, s, ch, sh = cos(l), sin(l), cosh(l), sinh(l)
        c2, s2, ch2, sh2 = cos(2 * l), sin(2 * l), cosh(2 * l), sinh(2 * l)
        return (ch2 * s2 - sh2 * c2) * (ch * s - sh * c) - 2 * sh2 * s2 * (1 + ch * c)

    check([v for v, k in P.triangle_roll_zeros(8)], fN, *sq)

    def fpitch(l):
        # unknowns a (rear half, even, moment-free at C2), b (side half C3->mid,
        # free at C3, zero slope at mid), P, U, Q (side half C2->mid,
        # w = P sin + U sinh + Q (cos + cosh): moment-free at C2)
        c, s, ch, sh = cos(l), sin(l), cosh(l), sinh(l)
        A = mp.matrix([
            [0, 0, c, ch, sh - s],                                    # slope 0 at mid
            [2 * c * ch, 0, 0, 0, -2],                                # displacement at C2
            [-(ch * s + c * sh), 0, -1, 1, 0],                        # force at C2
            [0, -2 * (1 + c * ch), s, sh, c + ch],                    # displacement at mid
            [0, 2 * (s * ch + c * sh), -c, ch, s + sh]])              # shear at mid
        return mp.det(A) / cosh(l) ** 3

    check([v for v, k in P.triangle_pitch_zeros(8)], fpitch, *sq)
