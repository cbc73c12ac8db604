"""Properties every element kind must have, checked on a small model of each kind.

Symmetry, the static limit at s = 0, dK/ds against finite differences,
independence of the branch (K depends on s only through s^2), K(conj s) =
conj K(s), and a count that agrees with a sign-change scan of the smooth
characteristic function.
"""
import numpy as np
import pytest

from flexnet.elements import REGISTRY
from flexnet.roots.spectrum import Spectrum
from helpers import model_from, scan_count

# one small, fully 3D model per kind; each is supported so that K(s) is regular
MODELS = {
    "beam": """
      nodes: {a: [0, 0, 0], b: [1.3, 0.4, -0.2]}
      elements:
        e: {kind: beam, nodes: [a, b], EA: 50, EIy: 2, EIz: 3, GJ: 1.5, mass: 1.2, polar_mass: 0.3}
      supports: {a: fixed}
      ports: {p: {actuator: {node: b, dof: uy}}}
    """,
    "beam_column": """
      nodes: {a: [0, 0, 0], b: [1.3, 0.4, -0.2]}
      elements:
        e: {kind: beam_column, nodes: [a, b], EA: 50, EI: 2, GJ: 1.5, mass: 1.2, polar_mass: 0.3,
            compression: 0.8}
      supports: {a: fixed}
      ports: {p: {actuator: {node: b, dof: uy}}}
    """,
    "string": """
      dofs: [uy, uz]
      nodes: {a: [0, 0, 0], b: [2, 0, 0], c: [3, 0, 0]}
      elements:
        e: {kind: string, nodes: [a, b], tension: 3, mass: 0.7}
        f: {kind: string, nodes: [b, c], tension: 3, mass: 0.7}
      supports: {a: fixed, c: fixed}
      ports: {p: {actuator: {node: b, dof: uy}}}
    """,
    "rigid_body": """
      dofs: [uy, rz]
      nodes: {c: [0, 0], a: [0.5, 0], t: [1.5, 0]}
      elements:
        hub: {kind: rigid_body, node: c, mass: 2, inertia: 0.4, attach: [a]}
        arm: {kind: beam, nodes: [a, t], EI: 1, mass: 1}
      supports: {c: [uy]}
      ports: {p: {actuator: {node: c, dof: rz}}}
    """,
    "point_mass": """
      dofs: [ux, uy]
      nodes: {a: [0, 0]}
      elements:
        m: {kind: point_mass, node: a, mass: 2}
        k: {kind: spring, nodes: [a], stiffness: 5, direction: [1, 1, 0]}
        l: {kind: spring, nodes: [a], stiffness: 2, dof: uy}
      ports: {p: {actuator: {node: a, dof: ux}}}
    """,
    "rotary_inertia": """
      dofs: [rz]
      nodes: {a: [0, 0], b: [1, 0]}
      elements:
        j: {kind: rotary_inertia, node: a, inertia: 2}
        i: {kind: rotary_inertia, node: b, inertia: 1}
        k: {kind: rotational_spring, nodes: [a, b], stiffness: 5, dof: rz}
        g: {kind: rotational_spring, nodes: [a], stiffness: 1, dof: rz}
      ports: {p: {actuator: {node: a, dof: rz}}}
    """,
}
MODELS["spring"] = MODELS["point_mass"]
MODELS["rotational_spring"] = MODELS["rotary_inertia"]
MODELS["dashpot"] = """
      dofs: [ux, uy]
      nodes: {a: [0, 0], b: [1, 0]}
      elements:
        m: {kind: point_mass, node: a, mass: 2}
        n: {kind: point_mass, node: b, mass: 1}
        k: {kind: spring, nodes: [a, b], stiffness: 5, direction: [1, 1, 0]}
        g: {kind: spring, nodes: [a], stiffness: 2, dof: ux}
        h: {kind: spring, nodes: [b], stiffness: 2, dof: uy}
        l: {kind: spring, nodes: [a], stiffness: 3, dof: uy}
        o: {kind: spring, nodes: [b], stiffness: 1, dof: ux}
        c: {kind: dashpot, nodes: [a, b], damping: 0.3, dof: ux}
      ports: {p: {actuator: {node: a, dof: ux}}}
    """
MODELS["rotational_dashpot"] = """
      dofs: [rz]
      nodes: {a: [0, 0]}
      elements:
        j: {kind: rotary_inertia, node: a, inertia: 2}
        k: {kind: rotational_spring, nodes: [a], stiffness: 5, dof: rz}
        c: {kind: rotational_dashpot, nodes: [a], damping: 0.4, dof: rz}
      ports: {p: {actuator: {node: a, dof: rz}}}
    """
# viscous damping makes K depend on s, not on s^2 alone, and counting (real
# symmetric K on the imaginary axis) applies to undamped models only
DAMPED = {"dashpot", "rotational_dashpot"}


def test_every_kind_is_covered():
    assert set(MODELS) == set(REGISTRY)


@pytest.fixture(params=sorted(MODELS))
def system(request):
    sy = model_from(MODELS[request.param]).system()
    sy.kind = request.param
    return sy


def undamped_only(system):
    if system.kind in DAMPED:
        pytest.skip("viscous damping: K depends on s itself and is not counted")


S_VALUES = [0.6 + 1.7j, -2.0 + 0.3j, 9j, 1.5, 0.02 + 30j]


def test_symmetric(system):
    for s in S_VALUES:
        k = system.matrix(s)
        np.testing.assert_allclose(k, k.T, rtol=0, atol=1e-12 * np.abs(k).max())


def test_branch_independence_and_conjugation(system):
    undamped_only(system)
    for s in S_VALUES:
        k = system.matrix(s)
        tol = 1e-12 * np.abs(k).max()
        np.testing.assert_allclose(system.matrix(-s), k, rtol=0, atol=tol)
        np.testing.assert_allclose(system.matrix(np.conj(s)), np.conj(k), rtol=0, atol=tol)


def test_static_limit_is_continuous(system):
    undamped_only(system)
    # K(i eps) = K(0) - eps^2 M0 + O(eps^4): no 0/0 or series seam at s = 0
    k0 = system.matrix(0.0)
    assert np.isrealobj(k0) and np.all(np.isfinite(k0))
    m0 = -system.derivative_w2(0.0)
    for eps in (1e-2, 1e-4, 1e-6):
        np.testing.assert_allclose(system.matrix(1j * eps), k0 - eps**2 * m0, rtol=0,
                                   atol=1e-13 * np.abs(k0).max() + eps**4 * np.abs(m0).max())


def test_conjugation_of_damped_kinds(system):
    if system.kind not in DAMPED:
        pytest.skip("undamped kinds: covered with branch independence")
    for s in S_VALUES:
        k = system.matrix(s)
        np.testing.assert_allclose(system.matrix(np.conj(s)), np.conj(k), rtol=0,
                                   atol=1e-12 * np.abs(k).max())


def test_derivative_against_finite_differences(system):
    for s in S_VALUES[:3]:
        h = 1e-5 * abs(s)
        fd = (system.matrix(s + h) - system.matrix(s - h)) / (2 * h)
        d = system.derivative(s)
        np.testing.assert_allclose(d, fd, rtol=0, atol=1e-6 * np.abs(d).max())


def test_mass_from_derivative_is_positive_semidefinite(system):
    undamped_only(system)
    # -dK/dw2 at w2 = 0 is the static mass matrix: symmetric, PSD
    m0 = -system.derivative_w2(0.0)
    w = np.linalg.eigvalsh(0.5 * (m0 + m0.T))
    assert w.min() > -1e-12 * max(w.max(), 1e-300)


def test_count_agrees_with_scan(system):
    undamped_only(system)
    spectrum = Spectrum(system)
    roots = spectrum.first(3)
    top = 1.2 * roots[-1].omega
    flexible = [r for r in spectrum.up_to(top) if r.omega > 0]
    assert scan_count(system, top, n=500) == sum(r.multiplicity % 2 for r in flexible)
