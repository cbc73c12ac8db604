"""Structure frequencies on, or within rounding of, a member's own frequencies.

There K(omega) has a pole and a zero in one place: factorized as is, it
gives the frequency to only ~sqrt(eps) (a single free-free beam element came
out 6e-9 off, a cantilever of three elements 7e-10 at lambda ~ 27 per
element) and its counts can be wrong next to it.  flexnet refines such
brackets on the model with the member split in two (Model.split).

References: closed forms and boundary-value determinants from
``tests/reference/classical.py`` (derived from the beam equation there).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import flexnet
from flexnet.roots.spectrum import Spectrum
from helpers import model_from, omegas
from reference import classical

TIGHT = 1e-12
SPECS = Path(__file__).resolve().parents[1] / "specs"


def free_beam(extra_nodes="", extra_elements="", ports=""):
    return model_from(f"""
    dofs: [uy, rz]
    nodes: {{a: [0, 0], b: [1, 0]{extra_nodes}}}
    elements:
      beam: {{kind: beam, nodes: [a, b], EI: 1, mass: 1}}
    {extra_elements}
    {ports}
    """)


def test_single_free_free_element_is_exact():
    # every flexible frequency is a clamped-clamped frequency of the member itself
    roots = Spectrum(free_beam().system()).first(14)
    w = omegas(roots)
    assert list(w[:2]) == [0.0, 0.0]
    expected = np.square(classical.free_free(12))
    np.testing.assert_allclose(w[2:], expected, rtol=TIGHT)
    # and the certified brackets hold the true values (to the reference's rounding)
    for r, x in zip(roots[1:], expected):
        assert r.lo * (1 - 1e-14) <= x <= r.hi * (1 + 1e-14) and r.multiplicity == 1


def test_free_free_element_with_an_end_port_poles_and_zeros():
    # the port keeps the end in K (no closed-form condensation); holding the
    # end's translation leaves a pinned-free beam: tan l = tanh l and one rigid
    # rotation about the pin
    # (the rigid rotation about the pin cancels one of the two rigid poles)
    model = free_beam(ports="ports: {tip: {actuator: {node: b, dof: uy}}}")
    pz = flexnet.analyze(model, "tip", count=10)
    poles = [m.omega for m in pz.poles]
    assert poles[0] == 0.0 and pz.poles[0].multiplicity == 1
    assert [(m.omega, m.multiplicity) for m in pz.cancelled] == [(0.0, 1)]
    np.testing.assert_allclose(poles[1:10], np.square(classical.free_free(9)), rtol=TIGHT)
    np.testing.assert_allclose([m.omega for m in pz.zeros[:9]],
                               np.square(classical.pinned_free(9)), rtol=TIGHT)
    # unit-modal-mass free-free modes have phi(end)^2 = 4 / (m L): every mode's
    # participation at the end is 4, rigid translation + rotation included
    # (1 / (m L) + (L / 2)^2 / (m L^3 / 12))
    np.testing.assert_allclose([m.participation for m in pz.natural_frequencies], 4.0, rtol=1e-11)


def test_cantilever_tip_participation():
    # away from member poles too: cantilever modes have phi(tip)^2 = 4 / (m L)
    model = model_from("""
    dofs: [uy, rz]
    nodes: {a: [0, 0], b: [2, 0]}
    elements: {beam: {kind: beam, nodes: [a, b], EI: 3, mass: 0.5}}
    supports: {a: clamped}
    ports: {tip: {actuator: {node: b, dof: uy}}}
    """)
    pz = flexnet.analyze(model, "tip", count=8)
    np.testing.assert_allclose([m.participation for m in pz.natural_frequencies], 4.0,
                               rtol=1e-11)


@pytest.mark.parametrize("mass", [1e-3, 1e-5, 1e-7, 1e-9, 1e-11])
def test_tip_mass_moves_frequencies_off_the_member_poles(mass):
    # a small tip mass moves each free-free frequency by ~ mass from the
    # member's clamped-clamped frequency: the hardest distances to resolve
    model = free_beam(extra_elements=f"  tip: {{kind: point_mass, node: b, mass: {mass!r}}}")
    w = omegas(Spectrum(model.system()).first(10))
    expected = np.square(classical.tip_mass(mass, 8))
    np.testing.assert_allclose(w[2:], expected, rtol=1e-11)
    # the shift is resolved: it has the sign and size the reference gives
    shift = w[2:] / np.square(classical.free_free(8)) - 1
    ref_shift = expected / np.square(classical.free_free(8)) - 1
    np.testing.assert_allclose(shift, ref_shift, rtol=1e-3, atol=3e-13)


@pytest.mark.parametrize("n_elements", [2, 3, 5])
def test_cantilever_of_collinear_elements_at_high_lambda(n_elements):
    # at lambda ~ 15-40 per element the chain's frequencies lie within
    # ~e^-lambda of the elements' own clamped frequencies
    nodes = ", ".join(f"n{i}: [{i / n_elements!r}, 0]" for i in range(n_elements + 1))
    elements = "\n".join(f"      e{i}: {{kind: beam, nodes: [n{i}, n{i + 1}], EI: 1, mass: 1}}"
                         for i in range(n_elements))
    model = model_from(f"""
    dofs: [uy, rz]
    nodes: {{{nodes}}}
    elements:
{elements}
    supports: {{n0: clamped}}
    """)
    count = 13 * n_elements  # up to lambda ~ 40 per element
    w = omegas(Spectrum(model.system()).first(count))
    np.testing.assert_allclose(w, np.square(classical.cantilever(count)), rtol=TIGHT)


def test_free_free_rod_with_end_port():
    # axial: n pi c / L with c = sqrt(EA / m), all on the member's own poles
    model = model_from("""
    dofs: [ux]
    nodes: {a: [0, 0], b: [2, 0]}
    elements: {rod: {kind: beam, nodes: [a, b], EA: 3, mass: 1.5}}
    ports: {end: {actuator: {node: a, dof: ux}}}
    """)
    w = omegas(Spectrum(model.system()).first(9))
    c = math.sqrt(3 / 1.5)
    np.testing.assert_allclose(w, [0.0] + [k * math.pi * c / 2 for k in range(1, 9)],
                               rtol=TIGHT, atol=0)


def test_split_model_has_the_same_frequencies():
    # the split used near poles is an exact re-description of the structure
    model = model_from("""
    dofs: [ux, uy, rz]
    nodes: {a: [0, 0], b: [1, 0.5], c: [2, 0]}
    elements:
      ab: {kind: beam, nodes: [a, b], EI: 1, EA: 100, mass: 1, release: {start: [rz]}}
      bc: {kind: beam, nodes: [b, c], EI: 2, EA: 100, mass: 1}
    supports: {a: pinned, c: clamped}
    """)
    base = omegas(Spectrum(model.system()).first(8))
    for fraction in (0.5, 0.3):
        split = model.split(["ab", "bc"], fraction)
        assert split.system().n == model.system().n + 6
        np.testing.assert_allclose(omegas(Spectrum(split.system()).first(8)), base, rtol=TIGHT)


def test_modes_living_inside_members_have_their_shapes():
    # rigid membrane frame: at omega = k pi (T0 = rho0 = l = 1) each strip
    # vibrates as a string fixed at both ends, z = A sin(k pi x), the frame at
    # rest; both strips move alike (the roll-symmetric partner cancels
    # the frame torque), unit modal mass: 2 * A^2 / 2 = 1
    from flexnet.analysis.modes import mode_shapes
    model = flexnet.load(str(SPECS / "membrane_rigid_frame.yaml"))
    inside = [m for m in mode_shapes(model, count=7, points=33)
              if abs(m.omega / math.pi - round(m.omega / math.pi)) < 1e-12 and m.omega > 0]
    assert [round(m.omega / math.pi) for m in inside] == [1, 2, 3]
    for m in inside:
        k = round(m.omega / math.pi)
        assert m.resolved
        np.testing.assert_allclose(m.nodes["edge_right"], 0.0, atol=1e-12)
        strips = [s for s in m.members if s.kind == "string"]
        assert len(strips) == 2
        for member in strips:
            assert member.points.shape == (33, 3)
            x = np.abs(member.points[:, 0])
            z = member.displacement[:, 1]
            A = z[np.argmax(np.abs(z))] / np.sin(k * math.pi * x[np.argmax(np.abs(z))])
            np.testing.assert_allclose(z, A * np.sin(k * math.pi * x), atol=1e-10)
            assert abs(A) == pytest.approx(1.0, rel=1e-10)
