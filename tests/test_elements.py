"""Element families in the assembled model: 3D orientation, releases, preloads, lumped items."""
import numpy as np
import pytest

import flexnet
from flexnet.roots.spectrum import Spectrum
from helpers import model_from, omegas


def frame_stiffness_12(E, G, A, Iy, Iz, J, L):
    """Textbook static 3D frame element stiffness, local DOFs u v w tx ty tz per end."""
    k = np.zeros((12, 12))
    def put(i, j, v):
        k[i, j] = k[j, i] = v
    ea, gj = E * A / L, G * J / L
    put(0, 0, ea); put(6, 6, ea); put(0, 6, -ea)
    put(3, 3, gj); put(9, 9, gj); put(3, 9, -gj)
    for (v, t, EI, s) in ((1, 5, E * Iz, 1.0), (2, 4, E * Iy, -1.0)):
        a, b, c, d = 12 * EI / L**3, 6 * EI / L**2, 4 * EI / L, 2 * EI / L
        put(v, v, a); put(v + 6, v + 6, a); put(v, v + 6, -a)
        put(t, t, c); put(t + 6, t + 6, c); put(t, t + 6, d)
        put(v, t, s * b); put(v, t + 6, s * b); put(v + 6, t, -s * b); put(v + 6, t + 6, -s * b)
    return k


def test_3d_beam_static_stiffness_matches_textbook_frame_element():
    text = """
    nodes: {a: [0.3, -0.2, 0.1], b: [1.5, 0.9, -0.7]}
    elements:
      e: {kind: beam, nodes: [a, b], EA: 7, EIy: 2, EIz: 3, GJ: 1.5, mass: 1, polar_mass: 0.2,
          orientation: [0.2, 0.1, 1]}
    """
    m = model_from(text)
    (g,) = m.groups
    el = g.elements[0]
    k = g.matrices(0.0)[0]
    lam = np.zeros((12, 12))
    for i in range(4):
        lam[3 * i:3 * i + 3, 3 * i:3 * i + 3] = el.rotation
    ref = lam.T @ frame_stiffness_12(1.0, 1.0, 7.0, 2.0, 3.0, 1.5, el.length) @ lam
    np.testing.assert_allclose(k, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    # local z lies in the plane of the member and the orientation vector
    ez = el.rotation[2]
    assert abs(ez @ el.axis) < 1e-14 and ez @ [0.2, 0.1, 1] > 0


def test_dynamic_stiffness_is_symmetric_and_branch_independent():
    text = """
    nodes: {a: [0, 0, 0], b: [1, 1, 0.5]}
    elements:
      e: {kind: beam, nodes: [a, b], EA: 7, EI: 2, GJ: 1.5, mass: 1, polar_mass: 0.2}
    """
    s_sys = model_from(text).system()
    for s in (0.7 + 2.1j, -3.0 + 0.4j, 25j, 4.0):
        k = s_sys.matrix(s)
        np.testing.assert_allclose(k, k.T, rtol=1e-12, atol=1e-12 * np.abs(k).max())
        # K depends on s only through s^2, and K(conj s) = conj K(s)
        np.testing.assert_allclose(s_sys.matrix(-s), k, rtol=1e-12, atol=1e-12 * np.abs(k).max())
        np.testing.assert_allclose(s_sys.matrix(np.conj(s)), np.conj(k), rtol=1e-12,
                                   atol=1e-12 * np.abs(k).max())


def test_released_end_tip_stiffness_is_3EI_over_L3():
    text = """
    dofs: [uy, rz]
    nodes: {a: [0, 0], b: [2, 0]}
    elements:
      e: {kind: beam, nodes: [a, b], EI: 5, mass: 1, release: {end: pin}}
    supports: {a: fixed}
    ports:
      tip: {actuator: {node: b, dof: uy}}   # keeps b a node (not a condensed free end)
    """
    m = model_from(text)
    k = m.system().matrix(0.0)
    assert k.shape == (1, 1)  # the released rotation at b is not a DOF any more
    assert k[0, 0] == pytest.approx(3 * 5 / 2**3, rel=1e-13)


@pytest.mark.parametrize("release, supports, lambdas", [
    # clamped-pinned: roots of tan(lambda) = tanh(lambda) (mpmath, 30 digits)
    ("{end: pin}", "a: fixed\n      b: [uy]", [3.92660231204791878, 7.06858274562873209]),
    ("{start: pin, end: pin}", "a: [uy]\n      b: [uy]", [np.pi, 2 * np.pi, 3 * np.pi]),
])
def test_released_member_counts_match_its_boundary_conditions(release, supports, lambdas):
    # no DOF is left: every frequency comes from the released member's J0
    text = f"""
    dofs: [uy, rz]
    nodes: {{a: [0, 0], b: [1, 0]}}
    elements:
      e: {{kind: beam, nodes: [a, b], EI: 1, mass: 1, release: {release}}}
    supports:
      {supports}
    """
    m = model_from(text)
    w = omegas(Spectrum(m.system()).first(len(lambdas)))
    np.testing.assert_allclose(w, np.square(lambdas), rtol=1e-11)


def test_member_spinning_between_ball_joints_is_a_zero_frequency_mode():
    # torsion of a member with both ends ball-jointed: rigid spin (omega = 0) and the
    # free-free torsion frequencies n pi sqrt(GJ / polar_mass) / L
    text = """
    dofs: [ux, uy, uz, rx, ry, rz]
    nodes: {a: [0, 0, 0], b: [2, 0, 0]}
    elements:
      e: {kind: beam, nodes: [a, b], EA: 1, EI: 1, GJ: 3, mass: 1, polar_mass: 0.5,
          release: {start: ball, end: ball}}
    supports: {a: pinned, b: pinned}
    """
    m = model_from(text)
    sp = Spectrum(m.system())
    assert sp.rigid == 1
    torsion = np.pi * np.arange(1, 3) * np.sqrt(3 / 0.5) / 2
    w = omegas(sp.up_to(torsion[-1] * 1.0001))
    assert w[0] == 0.0
    for t in torsion:
        assert np.min(np.abs(w - t)) < 1e-11 * t


def test_rotational_spring_and_rotary_inertia():
    text = """
    dofs: [rz]
    nodes: {a: [0, 0]}
    elements:
      k: {kind: rotational_spring, nodes: [a], stiffness: 8, dof: rz}
      j: {kind: rotary_inertia, node: a, inertia: 2}
    """
    w = omegas(Spectrum(model_from(text).system()).first(1))
    np.testing.assert_allclose(w, [2.0], rtol=1e-13)


def test_string_preload_through_rigid_offset_cancels_for_rigid_rotation():
    # frame + taut strings: the static torque of a rigid rotation is zero only if the
    # tension's geometric stiffness at the rotated attachments is included
    m = flexnet.load("specs/membrane_rigid_frame.yaml")
    k0 = m.system().matrix(0.0)
    assert k0.shape == (1, 1)
    assert abs(k0[0, 0]) < 1e-13


def test_transfer_function_of_spring_mass_at_complex_s():
    text = """
    dofs: [ux]
    nodes: {a: [0, 0]}
    elements:
      k: {kind: spring, nodes: [a], stiffness: 3, dof: ux}
      m: {kind: point_mass, node: a, mass: 2}
    ports:
      p: {actuator: {node: a, dof: ux}}
    """
    G = flexnet.TransferFunction(model_from(text), "p")
    for s in (0.3 + 1.2j, 2j, -0.5 + 0.1j):
        assert G(s) == pytest.approx(1 / (3 + 2 * s * s), rel=1e-14)
