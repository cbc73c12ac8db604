"""Frames with rigid joints against an independent Hermite-cubic FE model,
and the sparse path (assembly, elimination, inertia) against the dense one.

The FE model (``tests/reference/frame_fe.py``) converges from above, as h^2
in the axial (linear) part and h^4 in bending; flexnet must lie within the
FE model's own accuracy, estimated from two meshes: for an h^2 (or faster)
method the finer mesh's error is a third (or less) of the difference, so
flexnet must lie within half the difference of the finer mesh.
"""
from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

import flexnet
from flexnet.assembly import System
from flexnet.roots.spectrum import Spectrum

from helpers import model_from, omegas
from reference import frame_fe

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))
import structures  # noqa: E402


def _check_against_fe(structure, count, meshes=(8, 16)):
    model = flexnet.Model(flexnet.read_spec_text(structures.to_yaml(structure), "t.yaml").resolve())
    exact = omegas(Spectrum(model.system()).first(count))[:count]
    num = dict(structure, properties=structures.values(structure))
    coarse, fine = (frame_fe.frequencies(num, n, count) for n in meshes)
    bound = np.abs(coarse - fine) / 2 + 1e-10 * fine
    assert np.all(fine >= exact * (1 - 1e-10)), "FE (consistent mass) bounds from above"
    assert np.all(np.abs(fine - exact) <= bound), (fine / exact - 1, bound / exact)
    return exact


def test_portal_frame_matches_fe():
    w = _check_against_fe(structures.portal_frame(), 8)
    assert w[0] > 0


def test_space_frame_with_orientation_matches_fe():
    """A 3D 'table' (four legs, four beams) with rectangular members: EIy != EIz,
    so a wrong orientation vector changes the frequencies."""
    nodes = {"a0": (0, 0, 0), "b0": (2, 0, 0), "c0": (2, 1.5, 0), "d0": (0, 1.5, 0),
             "a1": (0, 0, 1), "b1": (2, 0, 1), "c1": (2, 1.5, 1), "d1": (0, 1.5, 1)}
    props = {"EA": 500.0, "EIy": 1.0, "EIz": 4.0, "GJ": 0.8, "mass": 1.0, "polar_mass": 0.05}
    members = []
    for k, (p, q) in enumerate([("a0", "a1"), ("b0", "b1"), ("c0", "c1"), ("d0", "d1")]):
        members.append({"name": f"leg{k}", "nodes": (p, q), "orientation": (1.0, 0.3 * k, 0.0)})
    for k, (p, q) in enumerate([("a1", "b1"), ("b1", "c1"), ("c1", "d1"), ("d1", "a1")]):
        members.append({"name": f"beam{k}", "nodes": (p, q), "orientation": (0.0, 0.0, 1.0)})
    table = {"name": "table", "description": "3D frame", "dofs": list(frame_fe.DOFS),
             "nodes": nodes, "members": members,
             "parameters": props, "derived": {}, "properties": {k: k for k in props},
             "supports": {n: "clamped" for n in ("a0", "b0", "c0", "d0")}}
    _check_against_fe(table, 10)


def test_nine_storey_frame_spec_matches_fe():
    model = flexnet.load(ROOT / "specs" / "frame_9x10.yaml")
    assert model.system().n == 99 * 3
    w = omegas(Spectrum(model.system()).first(5))
    num = dict(structures.plane_frame(), properties=structures.values(structures.plane_frame()))
    coarse, fine = (frame_fe.frequencies(num, n, 5) for n in (4, 8))
    assert np.all(np.abs(fine - w) <= np.abs(coarse - fine) / 2 + 1e-10 * w)
    assert np.all(fine >= w * (1 - 1e-10))


def test_nine_storey_frame_port_analysis_stays_in_its_band():
    # the frame's reference frequency (axial, sqrt(K_ii / M_ii)) lies ~200 modes
    # up; the pole-zero search must stop at the band the count asks for
    model = flexnet.load(ROOT / "specs" / "frame_9x10.yaml")
    res = flexnet.analyze(model, "tip", count=5)
    assert len(res.poles) == 5 and len(res.zeros) == 5
    assert res.roots_found <= 10 * (5 + 1)  # was 431 when the search ran to omega_ref
    w = omegas(Spectrum(model.system()).first(5))
    np.testing.assert_allclose([m.omega for m in res.natural_frequencies][:5], w, rtol=1e-12)


LATTICE = structures.to_yaml(structures.lattice_boom(3))


@pytest.mark.parametrize("omega", [0.5, 30.0, 91.0, 260.0, 800.0])
def test_sparse_and_dense_paths_agree(omega):
    model = model_from(LATTICE)
    free = model.system()
    dense = System(model, free.T, free.labels, dense=True)
    sparse = System(model, free.T, free.labels, dense=False)
    kd, ks = dense.matrix_w2(omega**2), sparse.matrix_w2(omega**2)
    # same matrix up to the bandwidth-reducing permutation of the sparse path
    assert np.allclose(np.sort(np.linalg.eigvalsh(kd)), np.sort(np.linalg.eigvalsh(ks.toarray())),
                       rtol=1e-9, atol=1e-9 * np.abs(kd).max())
    assert abs(ks - ks.T).max() == 0.0  # exactly symmetric by construction
    a, b = dense.sample(omega**2), sparse.sample(omega**2)
    negatives = int(np.sum(np.linalg.eigvalsh(kd) < 0))
    assert a.count == b.count
    assert a.count - negatives == sum(g.count(omega**2) for g in model.groups)
    assert a.sign == b.sign and a.logabs == pytest.approx(b.logabs, rel=1e-10, abs=1e-8)


def test_many_supports_eliminated_sparsely():
    """The 9-storey frame's 11 clamped bases (33 rows) remove exactly their
    DOFs; every kept coordinate is an original DOF."""
    model = flexnet.load(ROOT / "specs" / "frame_9x10.yaml")
    assert model.T.shape == (110 * 3, 99 * 3)
    assert model.T.nnz == 99 * 3
    assert all(not node.startswith("n0_") for node, _ in model.labels)
