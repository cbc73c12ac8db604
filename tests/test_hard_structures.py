"""Numerically hard structures against independent references at 1e-9 relative.

References are derived here from the governing equations (boundary-value
determinants in mpmath or numpy, symmetry-class decompositions, closed forms)
or taken from ``tests/reference``; none is flexnet output.
"""
from __future__ import annotations

import math
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest
from scipy.optimize import brentq

import flexnet
from flexnet.roots.spectrum import Spectrum
from helpers import model_from
from reference import classical, paper_models as ref

SPECS = Path(__file__).resolve().parents[1] / "specs"
RTOL = 1e-9


def spectrum(model, n):
    return [(r.omega, r.multiplicity) for r in Spectrum(model.system()).first(n)]


def merge(values, rtol=1e-9):
    """Sorted (value, multiplicity) from a list with repetitions."""
    out = []
    for v in sorted(values):
        if out and abs(v - out[-1][0]) <= rtol * v:
            out[-1] = (out[-1][0], out[-1][1] + 1)
        else:
            out.append((v, 1))
    return out


def assert_same(got, want, rtol=RTOL):
    assert [k for _, k in got] == [k for _, k in want], (got, want)
    np.testing.assert_allclose([w for w, _ in got], [w for w, _ in want], rtol=rtol)


# ---------------------------------------------------------------------------
# repeated frequencies from symmetry
# ---------------------------------------------------------------------------

def test_triangle_truss_repeated_frequencies():
    model = flexnet.load(SPECS / "triangle_truss.yaml")
    got = spectrum(model, 3 + 30)
    assert got[0] == (0.0, ref.triangle_rigid_body_modes())
    want = ref.triangle_natural(len(got) - 1)
    assert_same(got[1:], want)
    assert sum(k == 2 for _, k in want) >= 8  # the E pairs are really there


# Square plane frame: four identical beams (EI = m = 1, EA = 1000, side 2a = 1)
# with rigid corners, free in its plane.  Quarter model by the two mirror
# lines x = 0 and y = 0: half-beam P from the top midpoint (0, a) to the corner
# (a, a) along +x, half-beam Q from the right midpoint (a, 0) to the corner
# along +y, both parametrised s in [0, a] from the midpoint.  Member fields
# u (axial, EA u'' + w^2 m u = 0) and v (transverse, EI v'''' = w^2 m v).
# Mirror classes at a midpoint: S (symmetric): u = v' = v''' = 0;
# A (antisymmetric): v = v'' = u' = 0.  Corner: P's (u, v, v') = Q's
# (-v, u, v'); forces EA u_P' + EI v_Q''' = 0, -EI v_P''' + EA u_Q' = 0,
# EI (v_P'' + v_Q'') = 0.  The (S, A) and (A, S) classes map onto each other
# under the diagonal mirror: their roots are the E pairs (multiplicity 2);
# (S, S) and (A, A) roots are simple.
SQ_EA, SQ_A = 1000.0, 0.5


def _square_rows(w, cls):
    lam = math.sqrt(w)  # l^4 = w^2 m / EI with EI = m = 1
    mu = w / math.sqrt(SQ_EA)  # mu^2 = w^2 m / EA
    a = SQ_A

    def bend(x, k):  # normalised beam basis on [0, a]
        return classical.beam_rows(lam, a, x, k)

    def ax(x, k):  # axial basis cos(mu x), sin(mu x), derivative k
        c, s = math.cos(mu * x), math.sin(mu * x)
        return np.array([[c, s], [-mu * s, mu * c], [-mu * mu * c, -mu * mu * s]][k])

    z2, z4 = np.zeros(2), np.zeros(4)
    rows = []

    def row(uP=z2, vP=z4, uQ=z2, vQ=z4):
        rows.append(np.concatenate([uP, vP, uQ, vQ]))

    for member, c in zip(("P", "Q"), cls):
        if c == "S":
            parts = [dict(u=ax(0, 0)), dict(v=bend(0, 1)), dict(v=bend(0, 3))]
        else:
            parts = [dict(v=bend(0, 0)), dict(v=bend(0, 2)), dict(u=ax(0, 1))]
        for p in parts:
            row(**{k + member: v for k, v in p.items()})
    row(uP=ax(a, 0), vQ=bend(a, 0))
    row(vP=bend(a, 0), uQ=-ax(a, 0))
    row(vP=bend(a, 1), vQ=-bend(a, 1))
    row(uP=SQ_EA * ax(a, 1), vQ=bend(a, 3))
    row(vP=-bend(a, 3), uQ=SQ_EA * ax(a, 1))
    row(vP=bend(a, 2), vQ=bend(a, 2))
    m = np.array(rows)
    m = m / np.abs(m).max(axis=1, keepdims=True)
    return np.linalg.det(m)


def square_frame_reference(w_max):
    roots = []
    for cls in ("SS", "SA", "AS", "AA"):
        grid = np.linspace(0.05, w_max, 6000)
        vals = [_square_rows(w, cls) for w in grid]
        for a, b, fa, fb in zip(grid, grid[1:], vals, vals[1:]):
            if fa * fb < 0:
                roots.append(brentq(lambda w: _square_rows(w, cls), a, b, xtol=1e-300, rtol=1e-15))
    return merge(roots)


SQUARE = f"""
dofs: [ux, uy, rz]
nodes: {{a: [-0.5, -0.5], b: [0.5, -0.5], c: [0.5, 0.5], d: [-0.5, 0.5]}}
elements:
  ab: {{kind: beam, nodes: [a, b], EI: 1, EA: {SQ_EA}, mass: 1}}
  bc: {{kind: beam, nodes: [b, c], EI: 1, EA: {SQ_EA}, mass: 1}}
  cd: {{kind: beam, nodes: [c, d], EI: 1, EA: {SQ_EA}, mass: 1}}
  da: {{kind: beam, nodes: [d, a], EI: 1, EA: {SQ_EA}, mass: 1}}
"""


def test_square_frame_multiplicities():
    model = model_from(SQUARE)
    w_max = 400.0
    want = square_frame_reference(w_max)
    sp = Spectrum(model.system())
    got = [(r.omega, r.multiplicity) for r in sp.up_to(w_max)]
    assert got[0] == (0.0, 3)  # two translations and a rotation in the plane
    assert_same(got[1:], want)
    assert sum(k == 2 for _, k in want) >= 5 and sum(k == 1 for _, k in want) >= 5


# ---------------------------------------------------------------------------
# a natural frequency exactly at a member's clamped-clamped frequency
# ---------------------------------------------------------------------------
# Cross of four identical beams (EI = m = L = 1) from a centre joint, outer
# ends clamped, out-of-plane bending, no torsion.  Modes with the joint at
# rest: amplitudes (1, -1, 1, -1) of the members' clamped-clamped modes
# balance the joint's shear and both moments -> omega = each clamped-clamped
# frequency, multiplicity 1 (3 independent joint equations on 4 amplitudes).
# Joint translating only (A1): k11 = 0, tan l + tanh l = 0 (clamped-sliding);
# joint rotating (E, double): k22 = 0, tan l = tanh l (clamped-pinned).

CROSS = """
dofs: [uz, rx, ry]
nodes: {o: [0, 0], e: [1, 0], n: [0, 1], w: [-1, 0], s: [0, -1]}
elements:
  a: {kind: beam, nodes: [o, e], EI: 1, mass: 1}
  b: {kind: beam, nodes: [o, n], EI: 1, mass: 1}
  c: {kind: beam, nodes: [o, w], EI: 1, mass: 1}
  d: {kind: beam, nodes: [o, s], EI: 1, mass: 1}
supports: {e: clamped, n: clamped, w: clamped, s: clamped}
"""


def test_frequency_at_member_clamped_frequency():
    n = 6
    cc = [l * l for l in _lams(lambda l: 1 - math.cos(l) * math.cosh(l), n)]
    cg = [l * l for l in _lams(lambda l: math.sin(l) * math.cosh(l) + math.cos(l) * math.sinh(l), n)]
    cp = [l * l for l in _lams(lambda l: math.sin(l) * math.cosh(l) - math.cos(l) * math.sinh(l), n)]
    np.testing.assert_allclose(cc, [l * l for l in classical.clamped_clamped(n)], rtol=1e-13)
    want = merge(cc + cg + cp + cp)
    w_max = cc[-1] * 1.0001
    want = [x for x in want if x[0] <= w_max]
    got = [(r.omega, r.multiplicity) for r in Spectrum(model_from(CROSS).system()).up_to(w_max)]
    assert_same(got, want)
    # the clamped-clamped ones are simple and sit exactly on the members' poles
    for w in cc:
        assert [k for x, k in got if abs(x - w) <= RTOL * w] == [1]


def _lams(f, n):
    """First n positive roots of f(l) (normalised by cosh l), l in (0.5, ...)."""
    g = lambda l: f(l) / math.cosh(l)  # noqa: E731
    out, a = [], 0.5
    while len(out) < n:
        b = a + 0.01
        if g(a) * g(b) < 0:
            out.append(brentq(g, a, b, xtol=1e-300, rtol=1e-15))
        a = b
    return out


# ---------------------------------------------------------------------------
# near cancellation: the rigid frame with r = 1e4
# ---------------------------------------------------------------------------

def test_rigid_frame_near_cancellation():
    r, n = 1e4, 8
    model = flexnet.load(SPECS / "membrane_rigid_frame.yaml", {"r": r})
    res = flexnet.analyze(model, count=n + 1)
    poles = [m.omega for m in res.poles]
    assert poles[0] == 0.0 and [m.multiplicity for m in res.poles] == [1] * (n + 1)
    want_p = ref.rigid_frame_poles(r, n)
    want_z = ref.rigid_frame_zeros(n + 1)
    np.testing.assert_allclose(poles[1:], want_p, rtol=RTOL)
    np.testing.assert_allclose([m.omega for m in res.zeros], want_z, rtol=RTOL)
    # not wrongly cancelled: pole and zero 3e-5 ... 5e-7 apart, both reported
    seps = [abs(p - z) / z for p, z in zip(want_p, want_z)]
    assert max(seps) < 4e-5 and min(seps) > 4e-7
    for p, z in zip(poles[1:], want_z):
        assert abs(p - z) / z > 100 * RTOL
    # the symmetric modes at k pi cancel exactly (one of the two held strings' modes)
    np.testing.assert_allclose([m.omega for m in res.cancelled][:n], want_z[:n], rtol=RTOL)


# ---------------------------------------------------------------------------
# two-segment cantilever: contrasts and extreme lambdas
# ---------------------------------------------------------------------------

def _segment(EI, m, L, w):
    """Transfer of [v, v', EI v'', EI v'''] over a uniform Bernoulli-Euler segment."""
    k = mp.root(mp.mpf(w) ** 2 * m / EI, 4)

    def d(x):
        ch, sh, co, si = mp.cosh(k * x), mp.sinh(k * x), mp.cos(k * x), mp.sin(k * x)
        return mp.matrix([[ch, sh, co, si],
                          [k * sh, k * ch, -k * si, k * co],
                          [EI * k**2 * ch, EI * k**2 * sh, -EI * k**2 * co, -EI * k**2 * si],
                          [EI * k**3 * sh, EI * k**3 * ch, EI * k**3 * si, -EI * k**3 * co]])
    return d(L) * mp.inverse(d(0))


def two_segment_char(segments, w):
    """Clamped at x = 0, free at the end: det of the (M, Q) <- (M0, Q0) block.

    The transfer matrices grow like e^(sum k L); the digits are raised to
    cover the cancellation."""
    kl = sum(float((w * w * m / EI) ** 0.25) * L for EI, m, L in segments)
    with mp.workdps(30 + int(0.9 * kl)):
        t = mp.eye(4)
        for EI, m, L in segments:
            t = _segment(mp.mpf(EI), mp.mpf(m), mp.mpf(L), w) * t
        v = t[2, 2] * t[3, 3] - t[2, 3] * t[3, 2]
        return v / mp.exp(kl)


def two_segment_roots(segments, w_lo, w_hi, x_step):
    """Roots in (w_lo, w_hi], scanned in x = sqrt(w) (roots ~ pi / max kL apart)."""
    f = lambda w: two_segment_char(segments, w)  # noqa: E731
    return classical.merge_close(
        _scan(f, np.arange(math.sqrt(w_lo), math.sqrt(w_hi) + x_step, x_step), w_lo, w_hi, 0))


def _scan(f, xs, w_lo, w_hi, depth):
    """Sign changes on the grid, and a finer rescan around local minima of |f|
    without one (two roots closer than the grid: the weakly coupled pairs)."""
    vals = [f(mp.mpf(x) ** 2) for x in xs]
    out = []
    for i, (a, b, fa, fb) in enumerate(zip(xs, xs[1:], vals, vals[1:])):
        if mp.sign(fa) * mp.sign(fb) < 0:
            with mp.workdps(30):
                r = mp.findroot(f, (mp.mpf(a) ** 2, mp.mpf(b) ** 2), solver="anderson")
            if w_lo < r <= w_hi:
                out.append(float(r))
        elif (depth < 4 and 0 < i < len(xs) - 2 and abs(fa) < abs(vals[i - 1])
              and abs(fb) < abs(vals[i + 2])):
            out += _scan(f, np.linspace(xs[i - 1], xs[i + 2], 60), w_lo, w_hi, depth + 1)
    return out


def two_segment_spec(segments):
    nodes = [0.0]
    for _, _, L in segments:
        nodes.append(nodes[-1] + L)
    lines = ["dofs: [uy, rz]", "nodes:"]
    lines += [f"  n{i}: [{x!r}, 0]" for i, x in enumerate(nodes)]
    lines.append("elements:")
    for i, (EI, m, _) in enumerate(segments):
        lines.append(f"  s{i}: {{kind: beam, nodes: [n{i}, n{i + 1}], EI: {EI!r}, mass: {m!r}}}")
    lines.append("supports: {n0: clamped}")
    return model_from("\n".join(lines) + "\n")


def test_stiffness_and_mass_contrast_1e8():
    # a stiff heavy cantilever (EI = m = 1e8) carrying a soft light one (EI = m = 1)
    segs = [(1e8, 1e8, 1.0), (1.0, 1.0, 1.0)]
    w_hi = 250.0
    want = two_segment_roots(segs, 1e-3, w_hi, 0.02)
    got = Spectrum(two_segment_spec(segs).system()).up_to(w_hi)
    assert [r.multiplicity for r in got] == [1] * len(want)
    np.testing.assert_allclose([r.omega for r in got], want, rtol=RTOL)
    assert len(want) >= 10


def test_lambda_1000_and_1e_minus_4_in_one_model():
    # a very short, stiff, light stub (L = 1e-3, EI = 1e8, m = 1e-8) clamped at the
    # root, carrying a soft unit beam: at omega = 1e6 the beam has lambda = 1000 and
    # the stub lambda = 1e-4
    segs = [(1e8, 1e-8, 1e-3), (1.0, 1.0, 1.0)]
    w_lo, w_hi = 0.985e6, 1.0e6
    want = two_segment_roots(segs, w_lo, w_hi, 0.25)
    model = two_segment_spec(segs)
    sp = Spectrum(model.system())
    got = [r for r in sp.up_to(w_hi) if r.omega > w_lo]
    assert [r.multiplicity for r in got] == [1] * len(want) and len(want) >= 2
    np.testing.assert_allclose([r.omega for r in got], want, rtol=RTOL)
    # none missed below: the beam's lambda at the n-th root lies in ((n - 1) pi, n pi)
    below = sp.count(w_lo)
    lam = math.sqrt(got[0].omega)
    assert (below) * math.pi < lam < (below + 1) * math.pi
    stub = 1e-3 * (got[-1].omega ** 2 * 1e-8 / 1e8) ** 0.25
    assert stub <= 1.0001e-4


# ---------------------------------------------------------------------------
# beam-columns at 0.999 of buckling
# ---------------------------------------------------------------------------

def _column(p, support, n_members):
    xs = [i / n_members for i in range(n_members + 1)]
    lines = ["dofs: [uy, rz]", "nodes:"] + [f"  n{i}: [{x!r}, 0]" for i, x in enumerate(xs)]
    lines.append("elements:")
    for i in range(n_members):
        lines.append(f"  c{i}: {{kind: beam_column, nodes: [n{i}, n{i + 1}], EI: 1, mass: 1, "
                     f"compression: {p!r}}}")
    ends = "[uy]" if support == "pinned" else "clamped"
    lines.append(f"supports: {{n0: {ends}, n{n_members}: {ends}}}")
    return model_from("\n".join(lines) + "\n")


@pytest.mark.parametrize("n_members", [1, 3])
def test_pinned_beam_column_at_0999_of_buckling(n_members):
    p = 0.999 * math.pi**2
    want = [k * math.pi * math.sqrt((k * math.pi) ** 2 - p) for k in range(1, 9)]
    got = spectrum(_column(p, "pinned", n_members), 8)
    assert [k for _, k in got] == [1] * 8
    np.testing.assert_allclose([w for w, _ in got], want, rtol=RTOL)
    assert got[0][0] == pytest.approx(math.pi**2 * math.sqrt(0.001), rel=RTOL)


@pytest.mark.parametrize("n_members", [1, 2])
def test_clamped_beam_column_at_0999_of_buckling(n_members):
    p = 0.999 * 4 * math.pi**2
    want = classical.beam_column_clamped(p, 8)
    got = spectrum(_column(p, "clamped", n_members), 8)
    assert [k for _, k in got] == [1] * 8
    np.testing.assert_allclose([w for w, _ in got], want, rtol=RTOL)


# ---------------------------------------------------------------------------
# rigid-body modes and mechanisms
# ---------------------------------------------------------------------------
# Free chain of three beams in space (EA, EI, GJ, polar mass all given, so
# every member is a 6-DOF body with finite frequencies) joined by ball
# joints: 3 x 6 rigid motions minus 2 x 3 translational joint constraints =
# 12 zero-frequency modes: 6 rigid-body modes + 6 mechanisms (3 relative
# rotations per ball joint).  Bent in 3D so no two joints' constraints are
# degenerate.

CHAIN = """
nodes: {a: [0, 0, 0], b: [1, 0, 0], c: [1, 1, 0], d: [1, 1, 1]}
elements:
  ab: {kind: beam, nodes: [a, b], EI: 1, EA: 100, GJ: 0.8, mass: 1, polar_mass: 0.1}
  bc: {kind: beam, nodes: [b, c], EI: 1, EA: 100, GJ: 0.8, mass: 1, polar_mass: 0.1,
       release: {start: ball}}
  cd: {kind: beam, nodes: [c, d], EI: 1, EA: 100, GJ: 0.8, mass: 1, polar_mass: 0.1,
       release: {start: ball}}
"""


def test_free_chain_rigid_and_mechanism_modes():
    sp = Spectrum(model_from(CHAIN).system())
    assert sp.rigid == 12
    first = sp.first(13)
    assert first[0].omega == 0.0 and first[0].multiplicity == 12
    assert first[1].omega > 1e-2  # the first elastic mode is well clear of 0
    # the same chain with rigid joints: only the 6 rigid-body modes
    rigid = Spectrum(model_from(CHAIN.replace("release: {start: ball}", "")).system())
    assert rigid.rigid == 6
