"""Damped structures: complex poles and zeros against closed forms and an
independent derivation.

References (nothing from flexnet's output):

* single DOF m s^2 + c s + k: s = -zeta w +- i w sqrt(1 - zeta^2), w = sqrt(k/m),
  zeta = c / (2 sqrt(k m)) (real roots -zeta w +- w sqrt(zeta^2 - 1) above 1);
* a uniform member with complex modulus E (1 + i eta): its dynamic stiffness is
  (1 + i eta) K_0(w2 / (1 + i eta)), so the whole structure's K scales and every
  undamped root omega_n moves to -s^2 = (1 + i eta) omega_n^2 exactly:
  s = i omega_n sqrt(1 + i eta).  omega_n of the cantilever (1 + cos x cosh x = 0)
  and of the clamped-pinned beam (tan x = tanh x), omega = x^2, by brentq here;
* a rotational dashpot c at the centre of the free-free beam adds c s to the hub
  equation: the same as rate feedback u = -c s theta, so the poles are the roots
  of h(s, c) = 2 lam (sh c - ch s) + c s (1 + c ch) (tests/test_locus.py's
  independent boundary-value derivation); holding the hub rotation disables the
  dashpot, so the zeros stay the undamped cantilever ones.
"""
import json
import math

import mpmath as mp
import numpy as np
import pytest
from scipy.optimize import brentq

import flexnet
from flexnet.analysis.damping import at_damping, damped_pole_zero, is_damped
from flexnet.cli import main
from flexnet.errors import AnalysisError
from test_locus import h as hub_h

SDOF = """
name: sdof
parameters: {m: 2.0, k: 8.0, c: 0.4}
dofs: [ux]
nodes: {a: [0, 0]}
elements:
  mass: {kind: point_mass, node: a, mass: m}
  spring: {kind: spring, nodes: [a], dof: ux, stiffness: k}
  damper: {kind: dashpot, nodes: [a], dof: ux, damping: c}
ports:
  force: {actuator: {node: a, dof: ux}}
"""

CANTILEVER = """
name: cantilever
parameters: {eta: 0.01}
dofs: [uy, rz]
nodes: {root: [0, 0], tip: [1, 0]}
elements:
  b: {kind: beam, nodes: [root, tip], EI: 1, mass: 1, loss_factor: eta}
supports: {root: clamped}
ports:
  tip: {actuator: {node: tip, dof: uy}}
"""


def _hub_spec(extra_element="", beam_extra=""):
    text = open("specs/hub_beams.yaml").read()
    text = text.replace("    mass: sigma\n", "    mass: sigma\n" + beam_extra)
    text = text.replace("  sigma: {default: 1.0", "  eta: 0.0\n  c: 1.0\n  sigma: {default: 1.0")
    text = text.replace("\nports:\n", "\n" + extra_element + "\nports:\n")
    return flexnet.read_spec_text(text, "hub_damped.yaml")


def _model(text, **over):
    return flexnet.Model(flexnet.read_spec_text(text, "t.yaml").resolve(over))


@pytest.mark.parametrize("c", [0.4, 3.0, 12.0])
def test_single_dof_spring_mass_dashpot(c):
    m, k = 2.0, 8.0
    w, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    res = damped_pole_zero(_model(SDOF, c=c), count=4)
    if zeta < 1:
        ref = [complex(-zeta * w, w * math.sqrt(1 - zeta**2))]
    else:
        q = w * math.sqrt(zeta**2 - 1)
        ref = [complex(-zeta * w + q, 0.0), complex(-zeta * w - q, 0.0)]
    got = [r.s for r in res.poles]
    assert len(got) == len(ref) and res.zeros == []
    for a, b in zip(sorted(got, key=abs), sorted(ref, key=abs)):
        assert abs(a - b) <= 1e-12 * w
    if zeta < 1:
        assert abs(res.poles[0].zeta - zeta) < 1e-12
    # the region is the upper half plane (and a sliver below the real axis)
    assert res.certified["free"] == (1 if zeta < 1 else 2)


def _beam_roots(fun, n):
    out, x = [], 1.0
    while len(out) < n:
        if fun(x) * fun(x + 0.01) < 0:
            out.append(brentq(fun, x, x + 0.01, xtol=1e-15, rtol=1e-15))
        x += 0.01
    return [r * r for r in out]


def test_cantilever_complex_modulus_is_exact():
    # scaled forms, no overflow: 1 + cos x cosh x and (tan x - tanh x) cos x
    cantilever = _beam_roots(lambda x: math.exp(-x) + math.cos(x) * 0.5 * (1 + math.exp(-2 * x)), 5)
    pinned = _beam_roots(lambda x: math.sin(x) - math.tanh(x) * math.cos(x), 5)
    for eta in (0.002, 0.05):
        res = damped_pole_zero(_model(CANTILEVER, eta=eta), count=5)
        factor = np.sqrt(1 + 1j * eta)
        for got, w in zip(res.poles, cantilever):
            assert abs(got.s - 1j * w * factor) <= 1e-10 * w
        for got, w in zip(res.zeros, pinned):
            assert abs(got.s - 1j * w * factor) <= 1e-10 * w
        assert len(res.poles) == len(res.zeros) == 5
        # uniform loss factor: every mode has zeta = -Re sqrt(-(1 + i eta)) / |.|
        z = -(1j * factor).real / abs(factor)
        assert all(abs(r.zeta - z) < 1e-11 for r in res.poles + res.zeros)


def test_damped_tends_to_undamped_linearly():
    spec = _hub_spec(beam_extra="    loss_factor: eta\n")
    undamped = flexnet.analyze(flexnet.Model(spec.resolve({"eta": 0.0})), count=4)
    assert not hasattr(undamped, "damped")
    errors = []
    for eta in (1e-2, 5e-3, 2.5e-3, 1.25e-3):
        res = flexnet.analyze(flexnet.Model(spec.resolve({"eta": eta})), count=4)
        flex_p = [r for r in res.poles if r.s != 0]
        ref_p = [m.omega for m in undamped.poles if m.omega > 0]
        e = [abs(r.s - 1j * w) / w for r, w in zip(flex_p, ref_p)]
        e += [abs(r.s - 1j * m.omega) / m.omega for r, m in zip(res.zeros, undamped.zeros)]
        assert len(e) == len(ref_p[:len(flex_p)]) + len(undamped.zeros)
        errors.append(np.array(e))
        # the rigid rotation stays a double root at s = 0
        assert res.poles[0].s == 0 and res.poles[0].multiplicity == 2
    for a, b in zip(errors, errors[1:]):
        ratio = a / b
        assert np.all(np.abs(ratio - 2.0) < 0.01), ratio   # first order in eta
    assert np.all(errors[-1] < 1e-3)


def test_hub_dashpot_equals_rate_feedback_reference():
    damper = ("  damper:\n    kind: rotational_dashpot\n    nodes: [hub]\n"
              "    dof: rz\n    damping: c\n")
    spec = _hub_spec(extra_element=damper)
    c = 3.0
    model = flexnet.Model(spec.resolve({"P1": 0.0, "P2": 0.0, "c": c}))
    res = flexnet.analyze(model, count=5)
    undamped = flexnet.analyze(at_damping(model, 0.0), count=5)
    mp.mp.dps = 30
    poles = [r.s for r in res.poles]
    for r in poles:
        ref = complex(mp.findroot(lambda v: hub_h(v, c), mp.mpc(r), tol=1e-40))
        assert abs(ref - r) <= 1e-8 * max(abs(r), 1.0), (r, ref)
    # completeness: the reference count of h's zeros in |s| < radius, against
    # the poles found (a pair counts twice)
    # (poles are complete and ascending in |s|: a circle between the last two)
    radius = 0.5 * (abs(poles[-2]) + abs(poles[-1]))
    n = 2048
    vals = [hub_h(radius * mp.expjpi(2 * i / n), c) for i in range(n + 1)]
    steps = [float(mp.arg(vals[i + 1] / vals[i])) for i in range(n)]
    assert max(map(abs, steps)) < 0.5
    assert sum(r.multiplicity * (1 if r.s.imag == 0 else 2) for r in res.poles
               if abs(r.s) < radius) == round(sum(steps) / (2 * math.pi))
    # a real root near -c/J (J = 2/3) and the rigid root at s = 0 remain
    assert any(r == 0 for r in poles)
    # zeros: the hub is held, the dashpot does nothing
    for z, m in zip(res.zeros, undamped.zeros):
        assert abs(z.s - 1j * m.omega) <= 1e-10 * m.omega


def test_counting_refuses_damped_models_and_undamped_stay_real():
    model = _model(CANTILEVER, eta=0.01)
    assert is_damped(model) and not is_damped(at_damping(model, 0.0))
    with pytest.raises(AnalysisError):
        model.system().sample(4.0)
    plain = at_damping(model, 0.0).system()
    assert not np.iscomplexobj(plain.matrix(2.0j))
    assert plain.sample(16.0).count == 1   # 3.516 < omega = 4 < 22.03
    # dashpot: K(s) = K_w2(-s^2) + s C
    sd = _model(SDOF, c=0.4).system()
    assert abs(sd.matrix(1.0 + 2.0j)[0, 0] - (2.0 * (1 + 2j) ** 2 + 0.4 * (1 + 2j) + 8.0)) < 1e-13


def test_cli_damped_json_and_table(tmp_path, capsys):
    path = tmp_path / "cantilever.yaml"
    path.write_text(CANTILEVER)
    assert main(["analyze", str(path), "--count", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["poles"]) == 3 and set(out["poles"][0]) == {"s", "omega", "zeta"}
    w1 = _beam_roots(lambda x: math.exp(-x) + math.cos(x) * 0.5 * (1 + math.exp(-2 * x)), 1)[0]
    s1 = 1j * w1 * np.sqrt(1 + 0.01j)
    assert abs(complex(*out["poles"][0]["s"]) - s1) < 1e-10 * w1
    assert out["undamped"]["poles"][0]["multiplicity"] == 1
    assert main(["analyze", str(path), "--count", "3", "--set", "eta=0.02"]) == 0
    text = capsys.readouterr().out
    assert "(damped)" in text and "certified" in text and "zeta" in text
