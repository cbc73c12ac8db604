"""Frequency response, reduced-order models, mode shapes, plots and python-control export.

Expected values come from the independent references (tests/reference) and
closed forms written out here; nothing is flexnet output pasted back.
"""
import json
import math
from pathlib import Path

import numpy as np
import pytest

import flexnet
from flexnet.analysis.modes import mode_shapes
from flexnet.analysis.reduced import reduce
from flexnet.analysis.response import ExactResponse, frequency_response
from flexnet.cli import main
from helpers import model_from
from reference import paper_models as ref
from reference.classical import cantilever, clamped_clamped, free_free

SPECS = Path(__file__).resolve().parents[1] / "specs"

# hub_beams with each arm split at 0.4 from the root: the inner members have
# clamped-clamped frequencies (4.730/0.4)^2..., the outer (condensed free end)
# cantilever ones (1.875/0.6)^2...: member poles of K that are neither poles
# nor zeros of G, which hub_beams_tf gives exactly
HUB_SPLIT = """
dofs: [uy, rz]
nodes: {hub: [0, 0], rr: [1, 0], mr: [1.4, 0], tr: [2, 0], rl: [-1, 0], ml: [-1.4, 0], tl: [-2, 0]}
elements:
  hub: {kind: rigid_body, node: hub, mass: 2, inertia: {sphere: 1}, attach: [rr, rl]}
  r1: {kind: beam, nodes: [rr, mr], EI: 1, mass: 1}
  r2: {kind: beam, nodes: [mr, tr], EI: 1, mass: 1}
  l1: {kind: beam, nodes: [rl, ml], EI: 1, mass: 1}
  l2: {kind: beam, nodes: [ml, tl], EI: 1, mass: 1}
ports: {hub: {actuator: {node: hub, dof: rz}}}
"""

# the rigid membrane frame with each strip split at 0.3: string member poles
# at k pi / 0.3 and k pi / 0.7, not poles or zeros of rigid_frame_tf
FRAME_SPLIT = """
dofs: [uy, rz]
nodes: {shaft: [0, 0], mr: [0.3, 0], er: [1, 0], ml: [-0.3, 0], el: [-1, 0]}
elements:
  frame: {kind: rigid_body, node: shaft, mass: 0, inertia: 0.6666666666666666, attach: [er, el]}
  r1: {kind: string, nodes: [shaft, mr], tension: 1, mass: 1}
  r2: {kind: string, nodes: [mr, er], tension: 1, mass: 1}
  l1: {kind: string, nodes: [shaft, ml], tension: 1, mass: 1}
  l2: {kind: string, nodes: [ml, el], tension: 1, mass: 1}
supports: {shaft: [uy]}
ports: {roll: {actuator: {node: shaft, dof: rz}}}
"""

OFFSETS = [1e-3, 1e-5, 1e-8, 1e-11, 1e-13, 1e-15, 0.0, -1e-14, -1e-9, -1e-6]


# -- frequency response --------------------------------------------------------
@pytest.mark.parametrize("spec, port, member_poles, reference, spikes", [
    (HUB_SPLIT, "hub", [(lam / 0.4) ** 2 for lam in clamped_clamped(3)]
     + [(lam / 0.6) ** 2 for lam in cantilever(3)], lambda s: ref.hub_beams_tf(1.0, 1.0, s), True),
    (FRAME_SPLIT, "roll", [k * math.pi / 0.3 for k in (1, 2)] + [k * math.pi / 0.7 for k in (1, 2, 3)],
     lambda s: ref.rigid_frame_tf(1.0, s), False),
])
def test_response_through_member_poles(spec, port, member_poles, reference, spikes):
    model = model_from(spec)
    om = np.array([w * (1 + e) for w in member_poles for e in OFFSETS])
    res = frequency_response(model, port, om)
    exact = reference(1j * om)
    np.testing.assert_allclose(res.G.real, exact.real, rtol=1e-11, atol=0)
    assert np.all(res.G.imag == 0)
    if spikes:  # the plain solve really does spike there (what the robust path avoids)
        ev = ExactResponse(model, port)
        w = member_poles[0] * (1 + 1e-15)
        assert abs(ev.direct(1j * w) / reference(1j * w) - 1) > 1e-6


def test_response_poles_zeros_and_grid():
    model = flexnet.load(SPECS / "hub_beams.yaml")
    zeros = ref.hub_beams_zeros(3)
    om = np.concatenate([[0.0], np.geomspace(0.01, 300, 60), zeros])
    res = frequency_response(model, "hub", om)
    assert np.isinf(res.G[0])                       # rigid pole at s = 0
    np.testing.assert_allclose(res.G[1:61], ref.hub_beams_tf(1, 1, 1j * om[1:61]), rtol=1e-10)
    # at the zeros (which are also the condensed members' poles) G is ~0
    assert np.all(np.abs(res.G[61:]) < 1e-12 * np.abs(res.G[1:61]).max())
    d = res.as_dict()
    assert d["response"][0] == {"omega": 0.0, "re": None, "im": None, "pole": True}
    with pytest.raises(TypeError):
        frequency_response(model, "hub", om, colour="red")


def test_response_cli_json(capsys):
    assert main(["response", str(SPECS / "membrane_rigid_frame.yaml"), "--omega", "0.5:20:9",
                 "--log", "--json", "--set", "r=2"]) == 0
    out = json.loads(capsys.readouterr().out)
    om = np.array([r["omega"] for r in out["response"]])
    np.testing.assert_allclose(om, np.geomspace(0.5, 20, 9))
    g = np.array([r["re"] + 1j * r["im"] for r in out["response"]])
    np.testing.assert_allclose(g, ref.rigid_frame_tf(2.0, 1j * om), rtol=1e-10)
    assert main(["response", str(SPECS / "hub_beams.yaml"), "--omega", "1:2"]) == 2
    assert main(["response", str(SPECS / "hub_beams.yaml"), "--omega", "0:2:5", "--log"]) == 2


# -- reduced-order models --------------------------------------------------------
@pytest.fixture(scope="module")
def hub():
    return flexnet.load(SPECS / "hub_beams.yaml")


@pytest.mark.parametrize("N", [2, 4])
def test_product_model_is_eq26_with_exact_poles_zeros(hub, N):
    rm = reduce(hub, "hub", modes=N, method="product")
    p, z = np.array(ref.hub_beams_poles(1, 1, N)), np.array(ref.hub_beams_zeros(N))
    J = ref.hub_beams_J_total(1, 1)
    # poles and zeros: exactly the reference ones (and the A matrix has them)
    flex = np.sort(rm.poles[rm.poles.imag > 0].imag)
    np.testing.assert_allclose(flex, p, rtol=1e-11)
    np.testing.assert_allclose(np.sort(rm.zeros[rm.zeros.imag > 0].imag), z, rtol=1e-11)
    assert np.sum(np.abs(rm.poles) == 0) == 2
    eig = np.sort(np.abs(np.linalg.eigvals(rm.A)))
    np.testing.assert_allclose(eig[2:], np.sort(np.concatenate([p, p])), rtol=1e-9)
    # G_N = 1/(J s^2) prod (1 + s^2/z^2)/(1 + s^2/p^2), from the reference alone
    s = 1j * np.geomspace(0.05, 2 * p[-1], 50)
    eq26 = 1 / (J * s**2) * np.prod([(1 + s**2 / zi**2) / (1 + s**2 / pi**2)
                                     for pi, zi in zip(p, z)], axis=0)
    np.testing.assert_allclose(rm(s), eq26, rtol=1e-9)
    np.testing.assert_allclose(rm.state_space_response(s), eq26, rtol=1e-8)
    # accuracy against the exact G: 1e-3 below p_N / 8 (the neglected tail grows as
    # omega^2; see the report for the band below p_N / 2)
    band = reduce(hub, "hub", modes=N, method="product", band=(p[0] / 100, p[-1] / 8))
    assert band.error["max_relative"] < 1e-3
    om = np.geomspace(p[0] / 100, p[-1] / 8, 200)
    exact = ref.hub_beams_tf(1, 1, 1j * om)
    assert np.max(np.abs(rm(1j * om) / exact - 1)) < 1e-3


def test_modal_model_beside_product(hub):
    N = 3
    prod = reduce(hub, "hub", modes=N, method="product")
    modal = reduce(hub, "hub", modes=N, method="modal")
    corrected = reduce(hub, "hub", modes=N, method="modal", static_correction=True)
    p = np.array(ref.hub_beams_poles(1, 1, N))
    J = ref.hub_beams_J_total(1, 1)
    # strictly proper, the same poles, exact rigid residue 1/J
    assert modal.D[0, 0] == 0 and len(modal.zeros) < len(modal.poles)
    np.testing.assert_allclose(np.sort(modal.poles[modal.poles.imag > 0].imag), p, rtol=1e-11)
    s = 1e-3j
    assert abs(modal(s) * s**2 * J - 1) < 1e-6
    # the static correction makes the low-frequency residual exact:
    # G - 1/(J s^2) - sum r_i/(s^2 + p_i^2) -> D as s -> 0
    g = ref.hub_beams_tf(1, 1, 0.02j)
    assert abs(corrected(0.02j) / g - 1) < 1e-9
    # modal truncation misplaces the zeros: its error beside the product's
    assert modal.error["max_relative"] > 10 * prod.error["max_relative"]
    for r in (prod, modal, corrected):
        d = r.as_dict()
        assert set(d) >= {"poles", "zeros", "gain", "A", "B", "C", "D", "error"}


def test_reduce_cli(capsys):
    assert main(["reduce", str(SPECS / "hub_beams.yaml"), "--modes", "2", "--method", "modal",
                 "--static-correction", "--json", "--band", "0.1:5"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["method"] == "modal" and d["error"]["band"] == [0.1, 5.0]
    A, B, C, D = (np.array(d[k]) for k in "ABCD")
    s = 2.0j
    g = (C @ np.linalg.solve(s * np.eye(len(A)) - A, B) + D).item()
    assert abs(g / ref.hub_beams_tf(1, 1, s) - 1) < 0.05
    assert main(["reduce", str(SPECS / "hub_beams.yaml"), "--modes", "2",
                 "--static-correction"]) == 2


# -- mode shapes ---------------------------------------------------------------
def _norm(phi, mu, length):
    phi = phi / math.sqrt(mu * length)
    return phi if phi[np.argmax(np.abs(phi))] > 0 else -phi


def test_cantilever_mode_shapes():
    # a cantilever of length 2 in two members (split at 1.2); the tip is a free end
    # nothing else touches, so the outer member condenses it analytically
    L, EI, mu = 2.0, 3.0, 0.5
    model = model_from("""
    dofs: [uy, rz]
    nodes: {a: [0, 0], m: [1.2, 0], b: [2, 0]}
    elements:
      inner: {kind: beam, nodes: [a, m], EI: 3, mass: 0.5}
      outer: {kind: beam, nodes: [m, b], EI: 3, mass: 0.5}
    supports: {a: clamped}
    ports: {p: {actuator: {node: m, dof: uy}}}
    """)
    ms = mode_shapes(model, count=4)
    for mode, lam in zip(ms, cantilever(4)):
        assert mode.omega == pytest.approx(lam**2 / L**2 * math.sqrt(EI / mu), rel=1e-11)
        b = lam / L
        sig = (math.cosh(lam) + math.cos(lam)) / (math.sinh(lam) + math.sin(lam))
        shape = lambda x: (np.cosh(b * x) - np.cos(b * x)  # noqa: E731
                           - sig * (np.sinh(b * x) - np.sin(b * x))) / math.sqrt(mu * L)
        x_all = np.linspace(0, L, 201)
        sign = 1.0 if shape(x_all)[np.argmax(np.abs(shape(x_all)))] > 0 else -1.0
        for m in mode.members:
            x = m.points[:, 0]
            np.testing.assert_allclose(m.displacement[:, 1], sign * shape(x), atol=1e-10)
        assert mode.nodes["b"][1] == pytest.approx(sign * shape(L), rel=1e-10)  # the free tip


def test_free_free_beam_and_rigid_modes():
    L, mu = 1.5, 2.0
    model = model_from("""
    dofs: [uy, rz]
    nodes: {a: [0, 0], b: [1.5, 0]}
    elements: {beam: {kind: beam, nodes: [a, b], EI: 1, mass: 2}}
    ports: {p: {actuator: {node: a, dof: uy}}}
    """)
    ms = mode_shapes(model, count=4)
    assert [m.omega for m in ms[:2]] == [0.0, 0.0]
    # rigid modes: mass-orthonormal and rigid (straight lines)
    for m in ms[:2]:
        y = m.members[0].displacement[:, 1]
        x = m.members[0].points[:, 0]
        np.testing.assert_allclose(np.polyval(np.polyfit(x, y, 1), x), y, atol=1e-12)
        from scipy.integrate import simpson
        assert simpson(mu * y**2, x=x) == pytest.approx(1.0, rel=1e-12)
    for mode, lam in zip(ms[2:], free_free(2)):
        x = mode.members[0].points[:, 0]
        b = lam / L
        sig = (math.cosh(lam) - math.cos(lam)) / (math.sinh(lam) - math.sin(lam))
        phi = _norm(np.cosh(b * x) + np.cos(b * x) - sig * (np.sinh(b * x) + np.sin(b * x)), mu, L)
        np.testing.assert_allclose(mode.members[0].displacement[:, 1], phi, atol=1e-10)


def test_string_with_central_mass():
    # fixed-fixed string of length 2 (tension 4, density 1), mass M at the centre;
    # symmetric modes y = A sin(k x) on each half, M w^2 sin k = 2 T k cos k
    T, rho, M = 4.0, 1.0, 0.7
    model = model_from("""
    dofs: [uy]
    nodes: {a: [0, 0], c: [1, 0], b: [2, 0]}
    elements:
      s1: {kind: string, nodes: [a, c], tension: 4, mass: 1}
      s2: {kind: string, nodes: [c, b], tension: 4, mass: 1}
      m: {kind: point_mass, node: c, mass: 0.7}
    supports: {a: [uy], b: [uy]}
    ports: {p: {actuator: {node: c, dof: uy}}}
    """)
    from scipy.optimize import brentq
    k1 = brentq(lambda k: M * (k * 2) ** 2 * math.sin(k) - 2 * T * k * math.cos(k), 0.1, math.pi / 2)
    mode = mode_shapes(model, count=1)[0]
    assert mode.omega == pytest.approx(k1 * math.sqrt(T / rho), rel=1e-11)
    # unit modal mass: rho int y^2 + M y_c^2 = 1 with y = A sin(k x)
    A = 1 / math.sqrt(2 * rho * (0.5 - math.sin(2 * k1) / (4 * k1)) + M * math.sin(k1) ** 2)
    s1 = next(m for m in mode.members if m.element == "s1")
    x = s1.points[:, 0]
    np.testing.assert_allclose(s1.displacement[:, 1], A * np.sin(k1 * x), atol=1e-12)
    assert mode.nodes["c"][1] == pytest.approx(A * math.sin(k1), rel=1e-12)


def test_modes_cli(capsys, tmp_path):
    out = tmp_path / "modes.json"
    assert main(["modes", str(SPECS / "hub_beams.yaml"), "--count", "3", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["normalisation"] == "unit modal mass" and len(d["modes"]) == 3
    assert d["modes"][2]["omega"] == pytest.approx(ref.hub_beams_symmetric(1, 1, 1)[0], rel=1e-10)
    assert main(["modes", str(SPECS / "hub_beams.yaml"), "--count", "0"]) == 2
    assert not out.exists()


# -- plots: drawn from specs, and what is drawn is the data computed -----------
mpl = pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def pictures(tmp_path_factory):
    """Where the pictures go: $FLEXNET_PICTURES (for a person to look at) or a
    fresh temporary folder, so runs never collide with earlier output."""
    import os
    if os.environ.get("FLEXNET_PICTURES"):
        folder = Path(os.environ["FLEXNET_PICTURES"]) / "outputs"
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.glob("*.png"):
            old.unlink()
        return folder
    return tmp_path_factory.mktemp("pictures")


def _line(ax, gid):
    return next(l for l in ax.get_lines() if l.get_gid() == gid)


def test_pole_zero_plot(pictures):
    model = flexnet.load(SPECS / "triangle_truss.yaml")
    res = flexnet.analyze(model, port="pitch", count=6)
    ax = res.plot()
    np.testing.assert_array_equal(_line(ax, "poles").get_ydata(), [m.omega for m in res.poles])
    np.testing.assert_array_equal(_line(ax, "zeros").get_ydata(), [m.omega for m in res.zeros])
    from flexnet.plot import save
    save(ax.figure, pictures / "polezero_triangle_pitch.png")
    path = pictures / "polezero_hub_beams.png"
    assert main(["analyze", str(SPECS / "hub_beams.yaml"), "--count", "6", "--out", str(path)]) == 0
    assert path.stat().st_size > 0
    assert main(["analyze", str(SPECS / "hub_beams.yaml"), "--out", str(pictures / "x.nope")]) == 2


def test_bode_plot_exact_against_reduced(pictures):
    model = flexnet.load(SPECS / "hub_beams.yaml")
    om = np.geomspace(0.05, 150, 400)
    exact = frequency_response(model, "hub", om)
    models = (reduce(model, "hub", modes=3, method="product"),
              reduce(model, "hub", modes=3, method="modal"))
    mag, ph = exact.plot(reduced=models)
    line = _line(mag, "exact")
    np.testing.assert_array_equal(line.get_xdata(), om)
    np.testing.assert_allclose(line.get_ydata(), np.abs(ref.hub_beams_tf(1, 1, 1j * om)), rtol=1e-9)
    np.testing.assert_allclose(_line(ph, "exact").get_ydata(), exact.phase_deg)
    assert set(np.round(_line(ph, "exact").get_ydata())) <= {0.0, -180.0}
    np.testing.assert_allclose(_line(mag, "product N=3").get_ydata(), np.abs(models[0](1j * om)))
    np.testing.assert_allclose(_line(mag, "modal N=3").get_ydata(), np.abs(models[1](1j * om)))
    from flexnet.plot import save
    save(mag.figure, pictures / "bode_hub_beams.png")
    assert main(["reduce", str(SPECS / "membrane_flexible_frame.yaml"), "--modes", "3",
                 "--out", str(pictures / "bode_flexible_frame_product.png")]) == 0


def test_mode_plot(pictures):
    model = flexnet.load(SPECS / "hub_beams.yaml")
    ms = mode_shapes(model, count=6)
    axes = ms.plot()
    for k, (mode, ax) in enumerate(zip(ms, axes)):
        factor = 0.15 * 4.0 / mode.max_displacement()   # structure spans x in [-2, 2]
        for m in mode.members:
            line = _line(ax, f"{m.element}:{k}")
            np.testing.assert_allclose(line.get_xdata(), m.points[:, 0] + factor * m.displacement[:, 0])
            np.testing.assert_allclose(line.get_ydata(), m.points[:, 1] + factor * m.displacement[:, 1])
    from flexnet.plot import save
    save(axes[0].figure, pictures / "modes_hub_beams.png")
    assert main(["modes", str(SPECS / "triangle_truss.yaml"), "--count", "6",
                 "--out", str(pictures / "modes_triangle_truss.png")]) == 0


# -- python-control ------------------------------------------------------------
def test_python_control_round_trip():
    ct = pytest.importorskip("control")
    from flexnet.interop import control as fc
    model = flexnet.load(SPECS / "hub_beams.yaml")
    res = flexnet.analyze(model, port="hub", count=4)
    pzd = fc.to_pole_zero_data(res)
    p = np.array(ref.hub_beams_poles(1, 1, 3))
    z = np.array(ref.hub_beams_zeros(4))
    np.testing.assert_allclose(np.sort(pzd.poles[pzd.poles.imag > 0].imag), p, rtol=1e-10)
    np.testing.assert_allclose(np.sort(pzd.zeros[pzd.zeros.imag > 0].imag), z, rtol=1e-10)
    assert np.sum(pzd.poles == 0) == 2
    rm = reduce(model, "hub", modes=3, method="product")
    sys_ss, sys_zpk = fc.to_ss(rm), fc.to_zpk(rm)
    for sys in (sys_ss, sys_zpk):
        np.testing.assert_allclose(np.sort(np.abs(sys.poles())), np.sort(np.abs(rm.poles)),
                                   rtol=1e-8, atol=1e-8)
    zs = ct.zeros(sys_ss)
    np.testing.assert_allclose(np.sort(zs[zs.imag > 0].imag), z[:3], rtol=1e-8)
    np.testing.assert_allclose(complex(sys_ss(2.5j)), rm(2.5j), rtol=1e-10)
    om = np.geomspace(0.1, 50, 30)
    frd = fc.to_frd(frequency_response(model, "hub", om))
    np.testing.assert_allclose(np.squeeze(frd.frdata), ref.hub_beams_tf(1, 1, 1j * om), rtol=1e-10)
    np.testing.assert_allclose(np.squeeze(frd.omega), om)


def test_product_model_error_at_half_the_nth_pole_is_the_dropped_tail():
    """Below p_N/2 the truncated product is off by exactly the dropped factor
    prod_{i>N} (1 - w^2/z_i^2)/(1 - w^2/p_i^2), computed here from 150 independent
    reference roots: it decays only like 1/N (the gaps p_i - z_i tend to a constant)."""
    from reference import paper_models as ref
    from flexnet.analysis.reduced import reduce
    hub = flexnet.load(SPECS / "hub_beams.yaml")
    p = np.array(ref.hub_beams_poles(1.0, 1.0, 150))
    z = np.array(ref.hub_beams_zeros(150))
    tails = []
    for N in (2, 6):
        w = p[N - 1] / 2
        tail = np.prod((1 - w**2 / z[N:] ** 2) / (1 - w**2 / p[N:] ** 2))
        rm = reduce(hub, "hub", modes=N, method="product")
        exact = flexnet.TransferFunction(hub, "hub")(1j * w)
        assert abs(rm(1j * w) / exact - 1 / tail) < 1e-3 * abs(1 - tail)
        tails.append(abs(1 - tail))
    assert 5e-3 < tails[1] < tails[0] < 1e-2
