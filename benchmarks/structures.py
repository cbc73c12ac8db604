"""Frame and lattice structures as plain descriptions, and their flexnet specs.

One description feeds both flexnet (as a YAML spec, :func:`to_yaml`) and the
independent finite-element model (``tests/reference/frame_fe.py``), so both
solve the same structure.

A description is a dict::

    {"name": str, "dofs": [...], "nodes": {name: (x, y, z)},
     "members": [{"name", "nodes": (a, b), "orientation": (x, y, z) or None}],
     "properties": {"EA", "EI", "GJ", "mass", "polar_mass"}  # same for every member
     "parameters": {name: value}, "supports": {node: "clamped"}}

Members are uniform and share one set of properties (given in the spec as
parameter names, so ``--set`` changes every member at once).
"""
from __future__ import annotations

import math


def plane_frame(storeys=9, bays=10, bay=20.0, storey=10.0, E=432000.0, A=3.0, I=1.0, mass=1.0):
    """Plane frame with rigid joints and clamped bases (in-plane motion).

    The defaults are the classic 9-storey, 10-bay frame (bays 20 ft, storeys
    10 ft, E = 432000, A = 3, I = 1, unit mass per length).
    """
    nodes, members = {}, []
    for j in range(storeys + 1):
        for i in range(bays + 1):
            nodes[f"n{j}_{i}"] = (i * bay, j * storey, 0.0)
    for j in range(storeys):
        for i in range(bays + 1):
            members.append({"name": f"c{j}_{i}", "nodes": (f"n{j}_{i}", f"n{j + 1}_{i}")})
        for i in range(bays):
            members.append({"name": f"b{j + 1}_{i}", "nodes": (f"n{j + 1}_{i}", f"n{j + 1}_{i + 1}")})
    return {
        "name": f"frame_{storeys}x{bays}",
        "description": f"plane frame, {storeys} storeys x {bays} bays, rigid joints, clamped bases",
        "dofs": ["ux", "uy", "rz"],
        "nodes": nodes,
        "members": members,
        "parameters": {"E": E, "A": A, "I": I, "m": mass},
        "derived": {"EA": "E * A", "EI": "E * I"},
        "properties": {"EA": "EA", "EI": "EI", "mass": "m"},
        "supports": {f"n0_{i}": "clamped" for i in range(bays + 1)},
    }


def portal_frame(width=2.0, height=1.0, EA=1e4, EI=1.0, mass=1.0):
    """Single-bay plane portal frame, clamped feet, rigid knees."""
    nodes = {"a": (0.0, 0.0, 0.0), "b": (0.0, height, 0.0),
             "c": (width, height, 0.0), "d": (width, 0.0, 0.0)}
    members = [{"name": "left", "nodes": ("a", "b")}, {"name": "beam", "nodes": ("b", "c")},
               {"name": "right", "nodes": ("c", "d")}]
    return {
        "name": "portal_frame", "description": "portal frame, clamped feet, rigid joints",
        "dofs": ["ux", "uy", "rz"], "nodes": nodes, "members": members,
        "parameters": {"EA": EA, "EI": EI, "m": mass}, "derived": {},
        "properties": {"EA": "EA", "EI": "EI", "mass": "m"},
        "supports": {"a": "clamped", "d": "clamped"},
    }


def lattice_boom(bays, bay=1.0, side=1.0, EA=2.0e6, EI=20.0, GJ=15.0, mass=0.1,
                 polar_mass=2.0e-5):
    """3D lattice boom of triangular section, cantilevered, rigid joints.

    ``bays`` bays along global x; each bay has 3 longerons, 3 face
    diagonals and the 3 battens closing it: 9 members per bay (``bays`` =
    11, 111, 1111 give 99, 999, 9999 members).  All six DOFs are active
    (axial, torsion and bending in both planes in every member).  Each
    member's local z axis (``orientation``) points outward from the boom
    axis through the member's midpoint, normal to the member.
    """
    r = side / math.sqrt(3.0)  # circumradius of the section
    ang = [math.pi / 2 + 2 * math.pi * k / 3 for k in range(3)]
    nodes = {}
    for i in range(bays + 1):
        for k in range(3):
            nodes[f"n{i}_{k}"] = (i * bay, r * math.cos(ang[k]), r * math.sin(ang[k]))
    members = []

    def add(name, a, b):
        xa, xb = nodes[a], nodes[b]
        mid = [(p + q) / 2 for p, q in zip(xa, xb)]
        radial = (0.0, mid[1], mid[2])
        d = [q - p for p, q in zip(xa, xb)]
        dd = sum(c * c for c in d)
        dot = sum(u * v for u, v in zip(radial, d))
        o = [u - v * dot / dd for u, v in zip(radial, d)]
        n = math.sqrt(sum(c * c for c in o))
        members.append({"name": name, "nodes": (a, b), "orientation": tuple(c / n for c in o)})

    for i in range(bays):
        for k in range(3):
            add(f"l{i}_{k}", f"n{i}_{k}", f"n{i + 1}_{k}")
            add(f"d{i}_{k}", f"n{i}_{k}", f"n{i + 1}_{(k + 1) % 3}")
            add(f"t{i + 1}_{k}", f"n{i + 1}_{k}", f"n{i + 1}_{(k + 1) % 3}")
    return {
        "name": f"lattice_boom_{9 * bays}",
        "description": f"cantilevered triangular lattice boom, {bays} bays, {9 * bays} members, "
                       "rigid joints",
        "dofs": ["ux", "uy", "uz", "rx", "ry", "rz"],
        "nodes": nodes, "members": members,
        "parameters": {"EA": EA, "EI": EI, "GJ": GJ, "m": mass, "J": polar_mass}, "derived": {},
        "properties": {"EA": "EA", "EI": "EI", "GJ": "GJ", "mass": "m", "polar_mass": "J"},
        "supports": {f"n0_{k}": "clamped" for k in range(3)},
    }


def values(structure):
    """Member properties as numbers (parameters and derived evaluated)."""
    env = dict(structure["parameters"])
    for k, expr in structure.get("derived", {}).items():
        a, op, b = expr.split()
        assert op == "*"
        env[k] = env[a] * env[b]
    return {k: env[v] for k, v in structure["properties"].items()}


def _num(x):
    return repr(float(x))


def to_yaml(structure, port=None):
    """The flexnet spec (YAML text) of a structure description."""
    out = [f"# generated by benchmarks/make_specs.py: {structure['description']}",
           f"name: {structure['name']}", f"description: {structure['description']}", "",
           "parameters:"]
    out += [f"  {k}: {_num(v)}" for k, v in structure["parameters"].items()]
    if structure.get("derived"):
        out += ["", "derived:"] + [f"  {k}: {v}" for k, v in structure["derived"].items()]
    out += ["", f"dofs: [{', '.join(structure['dofs'])}]", "", "nodes:"]
    out += [f"  {n}: [{', '.join(_num(c) for c in x)}]" for n, x in structure["nodes"].items()]
    props = ", ".join(f"{k}: {v}" for k, v in structure["properties"].items())
    out += ["", "elements:"]
    for m in structure["members"]:
        extra = ""
        if m.get("orientation") is not None:
            extra = f", orientation: [{', '.join(_num(c) for c in m['orientation'])}]"
        out.append(f"  {m['name']}: {{kind: beam, nodes: [{m['nodes'][0]}, {m['nodes'][1]}], "
                   f"{props}{extra}}}")
    out += ["", "supports:"] + [f"  {n}: {v}" for n, v in structure["supports"].items()]
    if port is not None:
        node, dof = port
        out += ["", "ports:", "  tip:", f"    actuator: {{node: {node}, dof: {dof}}}"]
    return "\n".join(out) + "\n"
