"""Property-based tests over random valid planar frames (hypothesis, bounded).

Random trees and graphs of beams (bending + axial) with random properties,
grounded springs, point masses, supports and ports.  For each structure:
the Wittrick-Williams count equals an independent converged finite-element
count between exact roots, colocated poles and zeros interlace, and the
spectrum is invariant under renumbering, rigid motions of the coordinates and
consistent changes of units.
"""
from __future__ import annotations

import math

import numpy as np
from hypothesis import HealthCheck, Phase, given, settings, strategies as st

import flexnet
from flexnet.roots.spectrum import Spectrum

from fe_reference import count_below, eigenvalues, frame_matrices

# no shrinking: a failure is reported as found, so CI time stays bounded
SETTINGS = settings(max_examples=12, deadline=None, derandomize=True, database=None,
                    phases=[Phase.explicit, Phase.generate],
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
N_ROOTS = 6


@st.composite
def frames(draw):
    n = draw(st.integers(2, 4))
    pts = draw(st.lists(st.tuples(st.integers(0, 2), st.integers(0, 2)), min_size=n, max_size=n,
                        unique=True))
    names = [f"n{i}" for i in range(n)]
    nodes = {nm: (float(x), float(y)) for nm, (x, y) in zip(names, pts)}
    pairs = []
    for i in range(1, n):                        # a random spanning tree
        pairs.append((names[draw(st.integers(0, i - 1))], names[i]))
    if n > 2 and draw(st.booleans()):            # sometimes one more member: a graph
        a, b = draw(st.sampled_from([(x, y) for x in names for y in names if x < y]))
        if (a, b) not in pairs and (b, a) not in pairs:
            pairs.append((a, b))
    prop = st.floats(0.5, 2.0)
    members = [(a, b, draw(prop), draw(st.floats(5.0, 50.0)), draw(prop)) for a, b in pairs]
    kind = draw(st.sampled_from(["free", "clamped", "pinned", "two_pins"]))
    supports = {"free": {}, "clamped": {names[0]: "clamped"}, "pinned": {names[0]: "pinned"},
                "two_pins": {names[0]: "pinned", names[-1]: "pinned"}}[kind]
    springs, masses = [], []
    if draw(st.booleans()):
        d = draw(st.sampled_from([(1, 0), (0, 1), (1, 1), (2, -1)]))
        springs.append((draw(st.sampled_from(names)), d, draw(st.floats(0.5, 5.0))))
    if draw(st.booleans()):
        masses.append((draw(st.sampled_from(names)), draw(st.floats(0.1, 1.0))))
    free_nodes = [nm for nm in names if supports.get(nm) != "clamped"]
    port = draw(st.sampled_from(free_nodes))
    return dict(nodes=nodes, members=members, supports=supports, springs=springs,
                masses=masses, port=port)


def to_yaml(f, order=None, flip=(), rotate=0.0, shift=(0.0, 0.0), length=1.0, force=1.0):
    """flexnet spec text; optional renumbering, rigid motion and change of units.

    ``length``: lengths are written ``length`` times larger (mass and time
    units kept, so forces scale by ``length`` too); ``force``: forces times
    ``force`` with masses and lengths kept (time scales by 1/sqrt(force)).
    """
    c, s = math.cos(rotate), math.sin(rotate)

    def xy(p):
        x, y = p
        return (length * (c * x - s * y) + shift[0], length * (s * x + c * y) + shift[1])

    names = order or list(f["nodes"])
    lines = ["dofs: [ux, uy, rz]", "nodes:"]
    lines += [f"  {n}: [{xy(f['nodes'][n])[0]!r}, {xy(f['nodes'][n])[1]!r}]" for n in names]
    lines.append("elements:")
    members = list(enumerate(f["members"]))
    if order:
        members = sorted(members, key=lambda im: -im[0])      # element order reversed too
    for i, (a, b, EI, EA, m) in members:
        if i in flip:
            a, b = b, a
        lines.append(f"  m{i}: {{kind: beam, nodes: [{a}, {b}], EI: {EI * force * length**3!r}, "
                     f"EA: {EA * force * length!r}, mass: {m / length!r}}}")
    for i, (node, (dx, dy), k) in enumerate(f["springs"]):
        lines.append(f"  k{i}: {{kind: spring, nodes: [{node}], stiffness: {k * force!r}, "
                     f"direction: [{c * dx - s * dy!r}, {s * dx + c * dy!r}, 0]}}")
    for i, (node, mass) in enumerate(f["masses"]):
        lines.append(f"  p{i}: {{kind: point_mass, node: {node}, mass: {mass!r}}}")
    if f["supports"]:
        lines.append("supports:")
        lines += [f"  {n}: {w}" for n, w in f["supports"].items()]
    lines += ["ports:", f"  p: {{actuator: {{node: {f['port']}, dof: rz}}}}"]
    return "\n".join(lines) + "\n"


def model_of(f, **kw):
    return flexnet.Model(flexnet.read_spec_text(to_yaml(f, **kw), "random.yaml").resolve())


def fe_w2(f, n_el=64):
    sup = {n: ((0, 1, 2) if w == "clamped" else (0, 1)) for n, w in f["supports"].items()}
    K, M = frame_matrices(f["nodes"], f["members"], sup, f["springs"], f["masses"], n_el=n_el)
    return eigenvalues(K, M)


def flat(roots):
    return np.array([r.omega for r in roots for _ in range(r.multiplicity)])


@SETTINGS
@given(frames())
def test_count_equals_finite_element_count(f):
    model = model_of(f)
    spectrum = Spectrum(model.system())
    roots = spectrum.first(N_ROOTS)
    w2 = fe_w2(f)
    exact = flat(roots)
    # FE frequencies converge from above (the linear axial elements slowest:
    # about (n pi h)^2 / 24 relative for the n-th axial mode: 64 elements per
    # member keep the 6th below 3.6e-3)
    fe = np.sqrt(np.clip(w2[:len(exact)], 0, None))
    scale = max(exact.max(), 1e-300)
    assert np.all(fe >= exact - 1e-7 * scale)
    elastic = exact > 0   # FE rigid modes are rounding-level, sqrt'ed
    np.testing.assert_allclose(fe[elastic], exact[elastic], rtol=5e-3)
    distinct = [r.omega for r in roots]
    checked = 0
    for lo, hi in zip(distinct, distinct[1:]):
        if hi - lo > 2e-2 * hi:   # midway between well separated exact roots
            mid = 0.5 * (lo + hi)
            assert spectrum.count(mid) == count_below(w2, mid), (lo, hi)
            checked += 1
    assert checked >= 1


@SETTINGS
@given(frames())
def test_colocated_poles_and_zeros_interlace(f):
    model = model_of(f)
    res = flexnet.analyze(model, port="p", count=4)
    events = sorted([(m.omega, 0, m.multiplicity) for m in res.poles] +
                    [(m.omega, 1, m.multiplicity) for m in res.zeros])
    events = [e for e in events if e[0] <= min(res.poles[-1].omega, res.zeros[-1].omega)]
    assert [e[1] for e in events] == [i % 2 for i in range(len(events))], events
    assert all(e[2] == 1 for e in events), events    # single-input colocated: simple


@SETTINGS
@given(frames(), st.randoms(use_true_random=False))
def test_invariant_under_renumbering(f, rnd):
    base = flat(Spectrum(model_of(f).system()).first(N_ROOTS))
    order = list(f["nodes"])
    rnd.shuffle(order)
    flip = {i for i in range(len(f["members"])) if rnd.random() < 0.5}
    other = flat(Spectrum(model_of(f, order=order, flip=flip).system()).first(N_ROOTS))
    np.testing.assert_allclose(other, base, rtol=1e-9, atol=1e-9 * base.max())


@SETTINGS
@given(frames(), st.floats(0.0, 2 * math.pi), st.floats(-5.0, 5.0), st.floats(-5.0, 5.0))
def test_invariant_under_rigid_motion(f, angle, dx, dy):
    base = flat(Spectrum(model_of(f).system()).first(N_ROOTS))
    moved = flat(Spectrum(model_of(f, rotate=angle, shift=(dx, dy)).system()).first(N_ROOTS))
    np.testing.assert_allclose(moved, base, rtol=1e-9, atol=1e-9 * base.max())


@SETTINGS
@given(frames(), st.sampled_from([1e-3, 0.3, 7.0, 1e3]), st.sampled_from([1e-6, 0.5, 1e4]))
def test_consistent_units(f, length, force):
    """A length unit ``length`` times smaller leaves omega unchanged; forces
    ``force`` times larger (masses, lengths kept) multiply omega by sqrt(force)."""
    base = flat(Spectrum(model_of(f).system()).first(N_ROOTS))
    scaled = flat(Spectrum(model_of(f, length=length, force=force).system()).first(N_ROOTS))
    np.testing.assert_allclose(scaled / math.sqrt(force), base, rtol=1e-9,
                               atol=1e-9 * base.max())


def test_free_free_axial_member_at_its_clamped_frequency():
    # found by test_consistent_units: a free rod end condensed numerically put these
    # roots (exactly at the member's clamped-clamped axial frequencies n pi c / L)
    # ~3e-9 off; the free rod end is now condensed in closed form (-mu tan mu)
    f = {"nodes": {"n0": (0.0, 0.0), "n1": (0.0, 1.0)}, "members": [("n0", "n1", 1.0, 5.0, 1.0)],
         "supports": {}, "springs": [], "masses": [], "port": "n0"}
    roots = Spectrum(model_of(f).system()).first(5)
    axial = [r.omega for r in roots if r.omega > 0][:2]
    np.testing.assert_allclose(axial, [math.pi * math.sqrt(5), 2 * math.pi * math.sqrt(5)],
                               rtol=1e-11)
