"""The paper's four models from specs/, against independent derivations (tests/reference).

The references solve each model's boundary-value problem from its governing
equations (see tests/reference/DERIVATIONS.md); flexnet gets the same numbers
from the general engine.  Parameters are swept over their ranges.
"""
from pathlib import Path

import numpy as np
import pytest

import flexnet
from reference import paper_models as ref

SPECS = Path(__file__).resolve().parents[1] / "specs"
RTOL = 1e-10
N = 6


def analyze(spec, overrides=None, port=None, count=N):
    model = flexnet.load(SPECS / f"{spec}.yaml", overrides)
    return model, flexnet.analyze(model, port=port, count=count)


def flat(modes):
    out = []
    for m in modes:
        out += [m.omega] * m.multiplicity
    return np.array(out)


def expand(pairs):
    out = []
    for w, k in pairs:
        out += [w] * k
    return np.array(out)


def assert_interlaced(res):
    """Colocated: 0 <= p0 < z0 < p1 < z1 ... or z0 < p1 (a rigid pole first)."""
    events = sorted([(m.omega, "p") for m in res.poles] + [(m.omega, "z") for m in res.zeros])
    kinds = [k for _, k in events]
    assert all(a != b for a, b in zip(kinds, kinds[1:])), events


HUB_POINTS = [(1.0, 1.0), (0.0, 1.0), (0.0, 0.0), (0.1, 5.0), (0.5, 0.2), (2.0, 1.0), (3.0, 10.0)]


@pytest.mark.parametrize("P1, P2", HUB_POINTS)
def test_hub_beams(P1, P2):
    model, res = analyze("hub_beams", {"P1": P1, "P2": P2})
    poles = flat(res.poles)
    assert poles[0] == 0.0 and res.poles[0].multiplicity == 1
    np.testing.assert_allclose(poles[1:], ref.hub_beams_poles(P1, P2, N - 1), rtol=RTOL)
    np.testing.assert_allclose(flat(res.zeros), ref.hub_beams_zeros(N), rtol=RTOL)
    # the free structure: rotation and translation at 0, rotation and symmetric modes
    nat = flat(res.natural_frequencies)
    expected = np.sort(np.concatenate([[0.0, 0.0], ref.hub_beams_poles(P1, P2, N),
                                       ref.hub_beams_symmetric(P1, P2, N)]))[:len(nat)]
    np.testing.assert_allclose(nat, expected, rtol=RTOL, atol=0)
    assert_interlaced(res)
    # the rigid rotation's participation is 1 / J_total
    assert res.natural_frequencies[0].participation == pytest.approx(
        1 / ref.hub_beams_J_total(P1, P2), rel=1e-6)


def test_hub_beams_p1_zero_is_the_free_free_beam_of_length_2l():
    # antisymmetric free-free modes of a beam of length 2: tan(mu) = tanh(mu), mu = lambda
    import mpmath as mp
    _, res = analyze("hub_beams", {"P1": 0.0})
    mus = [mp.findroot(lambda x: mp.tan(x) - mp.tanh(x), (4 * k + 1) * mp.pi / 4)
           for k in range(1, N)]
    np.testing.assert_allclose(flat(res.poles)[1:], [float(m**2) for m in mus], rtol=RTOL)


@pytest.mark.parametrize("s", [0.3 + 0.2j, 2.0 + 5.0j, -1.0 + 0.5j, 40j + 3, 0.7])
def test_hub_beams_transfer_function_at_complex_s(s):
    for P1, P2 in [(1.0, 1.0), (0.0, 1.0), (0.4, 3.0)]:
        model = flexnet.load(SPECS / "hub_beams.yaml", {"P1": P1, "P2": P2})
        G = flexnet.TransferFunction(model, "hub")
        assert G(s) == pytest.approx(ref.hub_beams_tf(P1, P2, s), rel=1e-10)


@pytest.mark.parametrize("r", [0.01, 0.1, 1.0, 10.0, 100.0, 1e4])
def test_membrane_rigid_frame(r):
    model, res = analyze("membrane_rigid_frame", {"r": r})
    poles = flat(res.poles)
    assert poles[0] == 0.0
    np.testing.assert_allclose(poles[1:], ref.rigid_frame_poles(r, N - 1), rtol=RTOL)
    np.testing.assert_allclose(flat(res.zeros), ref.rigid_frame_zeros(N), rtol=RTOL)
    nat = flat(res.natural_frequencies)
    expected = np.sort(np.concatenate([[0.0], ref.rigid_frame_poles(r, N),
                                       ref.rigid_frame_symmetric(N)]))[:len(nat)]
    np.testing.assert_allclose(nat, expected, rtol=RTOL)
    # the symmetric membrane modes (k pi) cancel: neither seen nor excited by the roll port
    assert [m.omega for m in res.cancelled][:3] == pytest.approx(ref.rigid_frame_symmetric(3),
                                                                 rel=RTOL)
    assert_interlaced(res)
    G = flexnet.TransferFunction(model, "roll")
    for s in (0.5 + 0.5j, 3j + 0.1, 7.0):
        assert G(s) == pytest.approx(ref.rigid_frame_tf(r, s), rel=1e-10)


def boom_antiphase(sigma, T, omega_max):
    """Frequencies at which the two booms of one side bow in opposite directions.

    The tip bar and the shaft then stay still (the booms' forces and moments on
    them cancel), so each boom is a beam-column clamped at the root and pinned
    at the tip: y'''' + T y'' - sigma T omega^2 y = 0 on [0, 1] (spec units);
    y = A (cosh ax - cos bx) + B (sinh(ax)/a - sin(bx)/b) meets y(0) = y'(0) = 0,
    and y(1) = y''(1) = 0 gives
    (ch - c)(a sh + b s) - (sh/a - s/b)(a^2 ch + b^2 c) = 0.
    Each root is a double natural frequency (one per side), invisible to roll.
    """
    from scipy.optimize import brentq

    def det(w):
        q = np.sqrt(T * T + 4 * sigma * T * w * w)
        a, b = np.sqrt((q - T) / 2), np.sqrt((q + T) / 2)
        ch, sh, c, s = np.cosh(a), np.sinh(a), np.cos(b), np.sin(b)
        return ((ch - c) * (a * sh + b * s) - (sh / a - s / b) * (a * a * ch + b * b * c)) / ch

    grid = np.linspace(1e-3, omega_max, 4000)
    vals = [det(w) for w in grid]
    return [brentq(det, x, y, xtol=1e-15, rtol=1e-15)
            for x, y, u, v in zip(grid, grid[1:], vals, vals[1:]) if u * v < 0]


FLEX_POINTS = [(0.2, 0.2, 2.0), (0.2, 0.2, 0.5), (0.2, 0.2, 9.0), (0.2, 0.2, 9.8),
               (1.0, 0.5, 5.0), (0.05, 2.0, 1.0)]


@pytest.mark.parametrize("m, sigma, T", FLEX_POINTS)
def test_membrane_flexible_frame(m, sigma, T):
    model, res = analyze("membrane_flexible_frame", {"m": m, "sigma": sigma, "T": T})
    poles = flat(res.poles)
    assert poles[0] == 0.0
    np.testing.assert_allclose(poles[1:], ref.flexible_frame_poles(m, sigma, T, N - 1), rtol=RTOL)
    np.testing.assert_allclose(flat(res.zeros), ref.flexible_frame_zeros(m, sigma, T, N),
                               rtol=RTOL)
    # natural frequencies: roll modes, symmetric modes, and the two booms of a side
    # bowing against each other (a double root per side pair)
    nat = flat(res.natural_frequencies)
    anti = boom_antiphase(sigma, T, nat[-1] * 1.01)
    expected = np.sort(np.concatenate([[0.0], ref.flexible_frame_poles(m, sigma, T, N),
                                       ref.flexible_frame_symmetric(m, sigma, T, N),
                                       anti, anti]))[:len(nat)]
    np.testing.assert_allclose(nat, expected, rtol=RTOL)
    assert_interlaced(res)
    G = flexnet.TransferFunction(model, "roll")
    for s in (0.5 + 0.5j, 2j + 0.3):
        assert G(s) == pytest.approx(ref.flexible_frame_tf(m, sigma, T, s), rel=1e-9)


def test_flexible_frame_lowest_roots_approach_the_origin_near_buckling():
    lows = [analyze("membrane_flexible_frame", {"T": T}, count=2)[1] for T in (5.0, 9.0, 9.8)]
    p1 = [r.poles[1].omega for r in lows]
    z1 = [r.zeros[0].omega for r in lows]
    assert p1 == sorted(p1, reverse=True) and z1 == sorted(z1, reverse=True)


def test_flexible_frame_buckled_is_reported():
    # a load above buckling is bad input, located at the booms' compression
    with pytest.raises(flexnet.SpecError, match="above buckling"):
        analyze("membrane_flexible_frame", {"T": 10.5})


@pytest.mark.parametrize("port, poles_ref, zeros_ref", [
    ("roll", ref.triangle_roll_poles, ref.triangle_roll_zeros),
    ("pitch", ref.triangle_pitch_poles, ref.triangle_pitch_zeros),
])
def test_triangle_truss(port, poles_ref, zeros_ref):
    model, res = analyze("triangle_truss", port=port, count=8)
    assert res.poles[0].omega == 0.0 and res.poles[0].multiplicity == 1
    np.testing.assert_allclose(flat(res.poles)[1:], expand(poles_ref(7)), rtol=RTOL)
    np.testing.assert_allclose(flat(res.zeros), expand(zeros_ref(8)), rtol=RTOL)
    # free structure: 3 rigid-body modes, then repeated frequencies from symmetry
    nat = res.natural_frequencies
    assert nat[0].omega == 0.0 and nat[0].multiplicity == ref.triangle_rigid_body_modes()
    want = ref.triangle_natural(len(nat) - 1)
    got = [(m.omega, m.multiplicity) for m in nat[1:]]
    assert [k for _, k in got] == [k for _, k in want]
    np.testing.assert_allclose([w for w, _ in got], [w for w, _ in want], rtol=RTOL)
    assert_interlaced(res)


def test_triangle_transfer_functions_at_complex_s():
    model = flexnet.load(SPECS / "triangle_truss.yaml")
    roll = flexnet.TransferFunction(model, "roll")
    pitch = flexnet.TransferFunction(model, "pitch")
    for s in (0.4 + 0.3j, 1.0 + 6.0j, 2.5):
        assert roll(s) == pytest.approx(ref.triangle_roll_tf(s), rel=1e-10)
        # the spec's pitch port applies unit torques about each side normal and sums the
        # slopes: 3 times the reference's normalised pitch angle / pitch torque
        assert pitch(s) == pytest.approx(3 * ref.triangle_pitch_tf(s), rel=1e-10)


def test_triangle_scales_with_length():
    # omega ~ sqrt(EI / (sigma l^4)): doubling l divides every frequency by 4
    _, a = analyze("triangle_truss", port="roll", count=4)
    _, b = analyze("triangle_truss", {"l": 2.0}, port="roll", count=4)
    np.testing.assert_allclose(flat(b.poles), flat(a.poles) / 4, rtol=1e-11)
    np.testing.assert_allclose(flat(b.zeros), flat(a.zeros) / 4, rtol=1e-11)
