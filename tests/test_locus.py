"""Exact root locus against an independent derivation (free-free beam, Fig. 3)
and the qualitative features of the triangle's roll locus (Fig. 10).

Reference (derived here, nothing from flexnet): a free-free beam of length 2
(EI = sigma = 1) with a torque u at its centre and the centre rotation theta.
Only antisymmetric motion responds; on the half beam 0 <= x <= 1,
y'''' = lam^4 y with lam^4 = -s^2, and

    y(0) = 0,  y''(0) = -u/2 (each half takes half the torque),
    y''(1) = y'''(1) = 0 (free tip),  theta = y'(0).

With y = A ch + B sh + C c + D s (of lam x) this is a 4x4 linear system; its
solution is the closed form (checked below, point by point)

    G = theta/u = (1 + c ch) / (2 lam (sh c - ch s))      (paper Eq. 7),

whose limits are right: G -> 1/(J s^2) with J = 2/3 (the beam's moment of
inertia about its centre), poles tan lam = tanh lam (antisymmetric free-free
modes), zeros 1 + c ch = 0 (cantilever).  Rate feedback u = -k s theta
closes the loop at the zeros of the entire function (even in lam, so a
function of lam^4 = -s^2 and independent of the branch of lam)

    h(s) = 2 lam (sh c - ch s) + k s (1 + c ch).

Its roots are found by mpmath.findroot from a grid of starting points, and
their number in |s| < R by our own argument-principle count (mpmath, on a
circle sampled finely enough that the phase step is small).
"""
import math

import mpmath as mp
import numpy as np
import pytest

import flexnet
from flexnet.analysis.locus import Feedback, root_locus
from flexnet.errors import UsageError

RADIUS = 60.0
GAINS = [0.1, 1.0, 3.0, 10.0]


def _lam(s):
    return mp.root(-mp.mpc(s) ** 2, 4)


def g_bvp(s):
    """theta/u from the 4x4 boundary-value problem (u = 1)."""
    lam = _lam(s)
    ch, sh, c, sn = mp.cosh, mp.sinh, mp.cos, mp.sin

    def row(x, d):  # d-th x-derivative of [ch, sh, c, s](lam x)
        v, q = lam * x, lam ** d
        return [q * (ch(v) if d % 2 == 0 else sh(v)), q * (sh(v) if d % 2 == 0 else ch(v)),
                q * c(v + d * mp.pi / 2), q * sn(v + d * mp.pi / 2)]

    a = mp.matrix([row(0, 0), row(0, 2), row(1, 2), row(1, 3)])
    coef = mp.lu_solve(a, mp.matrix([0, -0.5, 0, 0]))
    return sum(v * w for v, w in zip(row(0, 1), coef))


def g_closed(s):
    lam = _lam(s)
    c, s_, ch, sh = mp.cos(lam), mp.sin(lam), mp.cosh(lam), mp.sinh(lam)
    return (1 + c * ch) / (2 * lam * (sh * c - ch * s_))


def h(s, k):
    lam = _lam(s)
    c, s_, ch, sh = mp.cos(lam), mp.sin(lam), mp.cosh(lam), mp.sinh(lam)
    return 2 * lam * (sh * c - ch * s_) + k * s * (1 + c * ch)


def reference_roots(k, radius=RADIUS):
    """Closed-loop roots with Im >= 0 and |s| < radius, and the count of all."""
    mp.mp.dps = 30
    found = []
    for x in np.linspace(-radius, 0.0, 9):
        for y in np.linspace(0.0, radius, 9):
            try:
                r = mp.findroot(lambda v: h(v, k), mp.mpc(x, y), tol=1e-40, maxsteps=60)
            except (ValueError, ZeroDivisionError):
                continue
            r = complex(r)
            if abs(h(r, k)) > 1e-12 * (1 + abs(k * r)) * math.exp(abs(_lam(r).real) + abs(_lam(r).imag)):
                continue
            if abs(r.imag) < 1e-12 * max(abs(r), 1.0):
                r = complex(r.real, 0.0)
            if r.imag < 0 or abs(r) >= radius:
                continue
            if all(abs(r - q) > 1e-8 * max(abs(r), 1.0) for q in found):
                found.append(r)
    # argument principle on |s| = radius, phase steps below 0.5 rad
    n = 4096
    ts = [2 * math.pi * i / n for i in range(n + 1)]
    vals = [h(radius * mp.expjpi(2 * t / (2 * math.pi)), k) for t in ts]
    steps = [float(mp.arg(vals[i + 1] / vals[i])) for i in range(n)]
    assert max(abs(d) for d in steps) < 0.5
    count = round(sum(steps) / (2 * math.pi))
    return sorted(found, key=abs), count


@pytest.fixture(scope="module")
def beam():
    return flexnet.load("specs/hub_beams.yaml", {"P1": 0.0, "P2": 0.0})


@pytest.fixture(scope="module")
def beam_locus(beam):
    return root_locus(beam, gains=GAINS, radius=RADIUS)


def test_reference_transfer_function_is_the_bvp_solution():
    mp.mp.dps = 30
    for s in [0.3j, 2.0 + 5.0j, -7.0 + 1.0j, 40j, -20.0]:
        assert abs(g_bvp(s) - g_closed(s)) <= 1e-20 * abs(g_closed(s))
    # rigid limit 1/(J s^2), J = 2/3
    s = 1e-4j
    assert abs(g_closed(s) * s**2 * 2 / 3 - 1) < 1e-7


def test_flexnet_transfer_function_matches_reference(beam):
    G = flexnet.TransferFunction(beam, "hub")
    for s in [0.3j, 2.0 + 5.0j, -7.0 + 1.0j, 40j, -20.0]:
        ref = complex(g_closed(s))
        assert abs(G(s) - ref) <= 1e-10 * abs(ref)


def test_free_free_beam_locus_matches_independent_roots(beam_locus):
    for pt in beam_locus.points:
        ref, count = reference_roots(pt.gain)
        assert pt.winding_number == count
        assert pt.certified_count == len(pt.roots) == len(ref)
        assert sum(1 if r.imag == 0 else 2 for r in ref) == count
        got = sorted(pt.roots, key=abs)
        for a, b in zip(got, ref):
            assert abs(a - b) <= 1e-8 * max(abs(b), 1.0), (pt.gain, a, b)


def test_rigid_branch_breakaway(beam_locus):
    # below the breakaway the rigid root and a root from infinity are real and
    # distinct, above it they are one complex pair heading for the first zero
    real = {pt.gain: sorted(r.real for r in pt.roots if r.imag == 0 and r.real < -1e-9)
            for pt in beam_locus.points}
    assert len(real[0.1]) == 1 and abs(real[0.1][0] + 1.5 * 0.1) < 0.01  # ~ -k/J
    assert len(real[1.0]) == 2            # rigid root and the one from infinity
    assert len(real[10.0]) == 0           # broke out into a complex pair
    at10 = [r for r in beam_locus.points[-1].roots if r.imag > 0]
    assert abs(min(at10, key=abs) - 3.5160152685j) < 0.5  # toward the first zero
    # the root from infinity is a branch that does not start at an open-loop pole
    br = beam_locus.branches()
    starts = {i for i, v in br.items() if v[0] is not None}
    joined = [i for i, v in br.items() if v[0] is None and v[2] is not None and v[2].imag == 0]
    assert joined and not set(joined) & starts
    # the root at s = 0 stays (rate feedback of a rigid rotation)
    assert all(any(abs(r) < 1e-9 for r in pt.roots) for pt in beam_locus.points)


def test_open_loop_data(beam_locus):
    poles = sorted(p.imag for p in beam_locus.open_loop_poles)
    assert poles[:2] == [0.0, 0.0]
    assert abs(poles[2] - 15.418205716980) < 1e-8
    assert [m for w, m in beam_locus.fixed] == [1, 1, 1]  # hub translation, symmetric modes


def test_other_laws_match_reference(beam):
    """Position, proportional-plus-rate, lead and a delayed rate loop, against the
    same closed form."""
    def href(s, k, law):
        lam = _lam(s)
        c, s_, ch, sh = mp.cos(lam), mp.sin(lam), mp.cosh(lam), mp.sinh(lam)
        d = 2 * lam * (sh * c - ch * s_)
        n = 1 + c * ch
        if law == "position":
            return d + k * n
        if law == "pd":       # u = -k (y + a s y), a = 0.2
            return d + k * (1 + 0.2 * s) * n
        if law == "lead":     # u = -k (s + z)/(s + p) y, z = 0.5, p = 5: the compensator adds a root
            return (s + 5.0) * d + k * (s + 0.5) * n
        return d + k * s * mp.exp(-0.01 * s) * n

    for law, fb in (("position", Feedback("position")),
                    ("pd", Feedback("pd", rate=0.2)),
                    ("lead", Feedback("lead", zero=0.5, pole=5.0)),
                    ("delay", Feedback("rate", delay=0.01))):
        res = root_locus(beam, gains=[3.0], radius=30.0, feedback=fb)
        mp.mp.dps = 30
        for r in res.points[0].roots:
            assert abs(complex(mp.findroot(lambda v: href(v, 3.0, law), r)) - r) \
                <= 1e-8 * max(abs(r), 1.0)
        # the reference count on the circle
        n = 2048
        vals = [href(30.0 * mp.expjpi(2 * i / n), 3.0, law) for i in range(n + 1)]
        steps = [float(mp.arg(vals[i + 1] / vals[i])) for i in range(n)]
        assert max(map(abs, steps)) < 0.5
        assert res.points[0].winding_number == round(sum(steps) / (2 * math.pi))


def test_bad_arguments(beam):
    with pytest.raises(UsageError):
        Feedback("lead", zero=1.0)
    with pytest.raises(UsageError):
        root_locus(beam, gains=[1.0])
    with pytest.raises(UsageError):
        root_locus(beam, gains=[2.0, 1.0], radius=10)
    with pytest.raises(TypeError):
        root_locus(beam, gains=[1.0], radius=10, feedback=Feedback(), delay=1.0)


@pytest.mark.slow  # about 150 s on 2 shared cores: the triangle's f is costlier to evaluate
def test_triangle_roll_locus_third_and_sixth_modes_dominate():
    """Fig. 10: under rate feedback the branches from the 3rd and 6th flexible
    roll poles reach furthest into the left half plane (most damping)."""
    model = flexnet.load("specs/triangle_truss.yaml")
    res = root_locus(model, "roll", gains=list(np.geomspace(0.02, 2.0, 7)), radius=56.0)
    flexible = sorted((p for p in res.open_loop_poles if p.imag > 0), key=lambda p: p.imag)[:6]
    br = res.branches()
    leftmost = []
    for p in flexible:
        ids = [i for i, v in br.items() if v[0] is not None and abs(v[0] - p) < 0.05 * abs(p)]
        assert len(ids) == 1
        leftmost.append(min(r.real for r in br[ids[0]] if r is not None))
    order = np.argsort(leftmost)
    assert sorted(order[:2].tolist()) == [2, 5]
    for pt in res.points:
        assert pt.certified_count == len(pt.roots)


def test_cli_locus_json(tmp_path, beam_locus):
    import json
    from flexnet.cli import main
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = main(["locus", "specs/hub_beams.yaml", "--set", "P1=0", "--set", "P2=0",
                   "--gain", "1", "--radius", "30", "--json"])
    assert rc == 0
    d = json.loads(buf.getvalue())
    assert d["gain"] == 1.0 and d["certified_count"] == len(d["roots"])
    # the library result at gain 1, checked against the reference above
    ref = sorted((r for r in beam_locus.points[1].roots if abs(r) < 30.0), key=abs)
    got = sorted((complex(*r["s"]) for r in d["roots"]), key=abs)
    assert len(got) == len(ref)
    assert all(abs(a - b) <= 1e-8 * max(abs(b), 1.0) for a, b in zip(got, ref))
    with contextlib.redirect_stdout(io.StringIO()):
        assert main(["locus", "specs/hub_beams.yaml", "--gain", "1"]) == 0
        assert main(["locus", "specs/hub_beams.yaml", "--gain", "1", "--feedback", "lead"]) == 2
        assert main(["locus", "specs/hub_beams.yaml", "--gains", "1:2"]) == 2


def test_locus_plot_draws_the_computed_branches(beam_locus):
    """What is drawn is the data computed: every branch line passes through its
    roots at each gain, and the markers are the open-loop poles and zeros."""
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure
    ax = Figure().subplots()
    beam_locus.plot(ax=ax)
    lines = ax.get_lines()
    axis = [l for l in lines if list(l.get_xdata()) == [0.0, 0.0]]  # the Re s = 0 guide
    drawn = [np.asarray(l.get_xdata(), float) + 1j * np.asarray(l.get_ydata(), float)
             for l in lines if l.get_linestyle() == "-" and l not in axis]
    branches = [np.array([np.nan if r is None else r for r in v], dtype=complex)
                for v in beam_locus.branches().values()]
    assert len(drawn) == len(branches)
    for d, b in zip(drawn, branches):
        np.testing.assert_array_equal(np.isnan(d.real), np.isnan(b.real))
        np.testing.assert_allclose(d[~np.isnan(d.real)], b[~np.isnan(b.real)], rtol=0, atol=0)
    # every certified root at every gain is on a drawn branch
    on_lines = np.concatenate([d[~np.isnan(d.real)] for d in drawn])
    for point in beam_locus.points:
        for r in point.roots:
            assert np.min(np.abs(on_lines - r)) <= 1e-12 * max(abs(r), 1.0)
    marks = {l.get_label(): np.asarray(l.get_xdata()) + 1j * np.asarray(l.get_ydata())
             for l in lines if l.get_linestyle() in ("None", "none", "")}
    np.testing.assert_allclose(np.sort_complex(marks["open-loop poles"]),
                               np.sort_complex(np.array(beam_locus.open_loop_poles, complex)))
    np.testing.assert_allclose(np.sort_complex(marks["open-loop zeros"]),
                               np.sort_complex(np.array(beam_locus.open_loop_zeros, complex)))
