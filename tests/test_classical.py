"""Whole structures with classical closed-form answers, through the full pipeline."""
import numpy as np
import pytest

from flexnet.roots.spectrum import Spectrum
from helpers import model_from, omegas, scan_count

# lambda_n of classical beams (characteristic roots; omega = lambda^2 for EI = m = L = 1)
CANTILEVER = [1.8751040687119611, 4.6940911329741745, 7.8547574382376126, 10.995540734875467]
CLAMPED_CLAMPED = [4.7300407448627040, 7.8532046240958376, 10.995607838001671, 14.137165491257464]


def beam_spec(supports, n_elements=1, extra="", dofs="[uy, rz]", length=1.0):
    nodes = "\n".join(f"  n{i}: [{length * i / n_elements!r}, 0]" for i in range(n_elements + 1))
    elements = "\n".join(
        f"  e{i}: {{kind: beam, nodes: [n{i}, n{i + 1}], EI: 1, mass: 1}}" for i in range(n_elements))
    return f"""
dofs: {dofs}
nodes:
{nodes}
elements:
{elements}
{extra}
supports:
{supports}
"""


@pytest.mark.parametrize("n_elements", [1, 3])
def test_cantilever(n_elements):
    m = model_from(beam_spec("  n0: fixed", n_elements))
    roots = Spectrum(m.system()).first(4)
    np.testing.assert_allclose(omegas(roots), np.square(CANTILEVER), rtol=1e-12)


def test_free_free_has_two_rigid_modes_then_clamped_clamped_values():
    m = model_from(beam_spec("  {}", 2))
    w = omegas(Spectrum(m.system()).first(5))
    assert list(w[:2]) == [0.0, 0.0]
    np.testing.assert_allclose(w[2:], np.square(CLAMPED_CLAMPED[:3]), rtol=1e-12)


def test_clamped_clamped_single_element_roots_are_member_poles():
    # zero free DOFs: every natural frequency is a member clamped-clamped frequency
    m = model_from(beam_spec("  n0: fixed\n  n1: fixed", 1))
    assert m.system().n == 0
    np.testing.assert_allclose(omegas(Spectrum(m.system()).first(4)), np.square(CLAMPED_CLAMPED),
                               rtol=1e-12)


def test_repeated_roots_at_member_frequencies_have_multiplicity_two():
    # two spans clamped at both ends and in the middle: each span is a clamped-clamped
    # member, so every root is double and lies exactly on a member pole
    m = model_from(beam_spec("  n0: fixed\n  n1: fixed\n  n2: fixed", 2, length=2.0))
    roots = Spectrum(m.system()).first(6)
    assert [r.multiplicity for r in roots] == [2, 2, 2]
    np.testing.assert_allclose([r.omega for r in roots], np.square(CLAMPED_CLAMPED[:3]), rtol=1e-12)


def test_symmetric_double_cantilever_repeated_roots():
    # two identical cantilevers from one clamped node: double roots (symmetry)
    text = """
    dofs: [uy, rz]
    nodes: {c: [0, 0], a: [1, 0], b: [-1, 0]}
    elements:
      ea: {kind: beam, nodes: [c, a], EI: 1, mass: 1}
      eb: {kind: beam, nodes: [c, b], EI: 1, mass: 1}
    supports: {c: fixed}
    """
    roots = Spectrum(model_from(text).system()).first(6)
    assert [r.multiplicity for r in roots] == [2, 2, 2]
    np.testing.assert_allclose([r.omega for r in roots], np.square(CANTILEVER[:3]), rtol=1e-12)


def test_pinned_pinned_beam_column_frequencies():
    # omega_n^2 = (n pi)^4 - p (n pi)^2 for a pinned-pinned beam-column (EI = m = L = 1)
    for p in (-20.0, 0.0, 5.0, 9.0):
        text = beam_spec("  n0: [uy]\n  n2: [uy]", 2).replace(
            "kind: beam,", f"kind: beam_column, compression: {p},")
        w = omegas(Spectrum(model_from(text).system()).first(4))
        n = np.arange(1, 5) * np.pi
        np.testing.assert_allclose(w, np.sqrt(n**4 - p * n**2), rtol=1e-11)


def test_axial_rod_clamped_free():
    text = """
    dofs: [ux]
    nodes: {a: [0, 0], b: [2, 0]}
    elements:
      bar: {kind: beam, nodes: [a, b], EA: 3, EI: 1, mass: 1.5}
    supports: {a: fixed}
    """
    w = omegas(Spectrum(model_from(text).system()).first(3))
    c = np.sqrt(3 / 1.5)
    np.testing.assert_allclose(w, (2 * np.arange(1, 4) - 1) * np.pi / 2 * c / 2, rtol=1e-12)


def test_two_mass_spring_chain():
    text = """
    dofs: [ux]
    nodes: {a: [0, 0], b: [1, 0]}
    elements:
      k1: {kind: spring, nodes: [a], stiffness: 2, dof: ux}
      k2: {kind: spring, nodes: [a, b], stiffness: 1, dof: ux}
      m1: {kind: point_mass, node: a, mass: 1}
      m2: {kind: point_mass, node: b, mass: 1}
    """
    w = omegas(Spectrum(model_from(text).system()).first(2))
    np.testing.assert_allclose(w**2, np.linalg.eigvalsh([[3, -1], [-1, 1]]), rtol=1e-12)


def test_counting_agrees_with_sign_change_scan():
    # free-free beam of 3 elements: all roots simple; the scan of the smooth
    # characteristic function sees each one
    m = model_from(beam_spec("  {}", 3))
    system = m.system()
    spectrum = Spectrum(system)
    top = 200.0
    flexible = [r for r in spectrum.up_to(top) if r.omega > 0]
    assert scan_count(system, top) == sum(r.multiplicity for r in flexible)
