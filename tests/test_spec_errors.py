"""Every class of spec error: a SpecError at file:line:col with a message that says what."""

import pytest

from flexnet.errors import SpecError
from helpers import model_from

BASE_NODES = "nodes:\n  a: [0, 0]\n  b: [1, 0]\n"
BEAM = "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}\n"

CASES = [
    # (spec text, expected message fragment, expected line)
    ("nodez: {}\n" + BASE_NODES + BEAM, "unknown key 'nodez' in the spec; did you mean 'nodes'", 1),
    ("dofs: [uy, rz]\n" + BASE_NODES, "the spec has no 'elements'", 1),
    ("dofs: [uy, rz]\n" + BEAM, "the spec has no 'nodes'", 1),
    ("dofs: [uy, rq]\n" + BASE_NODES + BEAM, "unknown DOF 'rq'", 1),
    ("dofs: [uy, uy]\n" + BASE_NODES + BEAM, "listed twice", 1),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beem, nodes: [a, b]}\n",
     "unknown element kind 'beem'; did you mean 'beam'", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {nodes: [a, b]}\n", "has no 'kind'", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mas: 1}\n",
     "unknown key 'mas' in beam 'e'; did you mean 'mass'", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1}\n",
     "beam 'e' is missing 'mass'", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, c], EI: 1, mass: 1}\n",
     "unknown node 'c'", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a], EI: 1, mass: 1}\n",
     "must list 2 node(s), got 1", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, a], EI: 1, mass: 1}\n",
     "both ends are node 'a'", 6),
    ("dofs: [uy, rz]\nnodes:\n  a: [0, 0]\n  b: [0, 0]\n" + BEAM, "has zero length", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: -1, mass: 1}\n",
     "EI must be positive, got -1", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 0, mass: 1}\n",
     "EI must be positive, got 0", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: '1.0', mass: 1}\n",
     "number written as a string", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: .nan, mass: 1}\n",
     "finite number", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: true, mass: 1}\n",
     "must be a number or an expression, got a boolean", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: k, mass: 1}\n",
     "unknown parameter 'k'", 6),
    ("parameters: {k: -2}\ndofs: [uy, rz]\n" + BASE_NODES +
     "elements:\n  e: {kind: beam, nodes: [a, b], EI: 2*k, mass: 1}\n",
     "EI must be positive, got -4 (", 7),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: point_mass, node: a, mass: 1}\n",
     "node 'b' is not connected to any element", 4),
    ("dofs: [uy, rz]\nnodes:\n  a: [0, 0]\n  b: [1, 0]\n  c: [2, 0]\n  d: [3, 0]\n"
     "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}\n"
     "  f: {kind: beam, nodes: [c, d], EI: 1, mass: 1}\n", "disconnected", 5),
    ("dofs: [ux, uy, rz]\n" + BASE_NODES + BEAM, "needs EA", 6),
    ("dofs: [uy, rz]\nnodes:\n  a: [0, 0]\n  b: [1, 1]\n" + BEAM, "not aligned with the active DOFs", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "supports:\n  c: fixed\n", "unknown node 'c'", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "supports:\n  a: [ux]\n", "not an active DOF", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "supports:\n  a: glued\n", "fixed, clamped, pinned", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "ports:\n  p: {actuator: {node: a, dof: ux}}\n",
     "not an active DOF", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "supports:\n  a: fixed\nports:\n  p: {actuator: {node: a, dof: uy}}\n",
     "acts only on constrained DOFs", 10),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "ports:\n  p: {actuator: {node: z, dof: uy}}\n",
     "unknown node 'z'", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "ports:\n  p: {sensor: {node: a, dof: uy}}\n",
     "needs an 'actuator'", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "ports:\n  p: {actuator: {node: a}}\n",
     "exactly one of dof, rotation", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + BEAM + "ports:\n  p: {actuator: {node: a, rotation: [0, 1]}}\n",
     "must have 3 components", 8),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1, "
     "release: {middle: ball}}\n", "unknown key 'middle'", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1, "
     "release: {end: glue}}\n", "ball, pin, hinge", 6),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}\n"
     "  h: {kind: rigid_body, node: a, mass: 1, inertia: {cube: 1}}\n", "unknown inertia shorthand 'cube'", 7),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}\n"
     "  h: {kind: rigid_body, node: a, mass: 1, inertia: {sphere: -1}}\n", "radius must be zero or positive", 7),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}\n"
     "  k: {kind: spring, nodes: [a], stiffness: 1}\n", "exactly one of 'dof' and 'direction'", 7),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: {kind: beam, nodes: [a, b], EI: 1, mass: 1}\n"
     "  k: {kind: spring, nodes: [a], stiffness: 1, dof: rz}\n", "must be one of ux, uy, uz", 7),
    ("dofs: [uy, rz]\nnodes: [a, b]\n" + BEAM, "nodes must be a mapping, got a list", 2),
    ("dofs: [uy, rz]\nnodes:\n  a: [0, 0, 0, 0]\n  b: [1, 0]\n" + BEAM, "needs 2 or 3 coordinates", 3),
    ("dofs: [uy, rz]\n" + BASE_NODES + "elements:\n  e: [beam]\n", "element 'e' must be a mapping", 6),
]


@pytest.mark.parametrize("text, message, line", CASES)
def test_spec_error(text, message, line):
    with pytest.raises(SpecError) as info:
        model_from(text)
    err = info.value
    assert message in err.message, str(err)
    assert err.file == "test.yaml"
    assert err.line == line, str(err)
    assert err.col is not None and err.col >= 1
    assert str(err).startswith(f"test.yaml:{line}:")


def test_error_is_a_value_error():
    with pytest.raises(ValueError):
        model_from("nodes: {}\n")
