"""The spec's structure: nodes, elements, supports, ports; validated with positions.

:func:`parse_spec` turns the YAML tree into a frozen :class:`Spec` whose
numbers may still be expressions of parameters; :meth:`Spec.resolve`
evaluates them (with ``--set`` overrides) into a :class:`ResolvedSpec` and
checks every value as if it had been written literally, naming the
parameters a bad value came from.  Element keys are validated from the
``fields`` each element family declares.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..elements import REGISTRY
from ..elements.base import DOF_NAMES, ROTATIONS, TRANSLATIONS
from .expressions import Expression, did_you_mean, is_number_literal
from .parameters import ParameterTable
from .yaml_loader import Pos, YList, YMap

TOP_KEYS = ("flexnet", "name", "description", "units", "parameters", "derived", "dofs",
            "nodes", "elements", "supports", "ports",
            "sweep")  # validated by flexnet.sweep.block (the sweep command)
PORT_KEYS = ("actuator", "sensor", "description")
TERM_KEYS = ("node", "dof", "rotation", "translation", "weight")
SUPPORT_WORDS = {"fixed": DOF_NAMES, "clamped": DOF_NAMES, "pinned": TRANSLATIONS}
INERTIA_SHAPES = ("sphere", "shell", "box")


# -- values -------------------------------------------------------------------
@dataclass(frozen=True)
class Value:
    """A number written in the spec: a literal or an expression of parameters."""

    pos: Pos
    number: float | None = None
    expr: Expression | None = None

    @property
    def names(self):
        return self.expr.names if self.expr is not None else frozenset()

    def evaluate(self, env) -> float:
        v = self.number if self.expr is None else env.evaluate(self.expr)
        if not math.isfinite(v):
            raise self.pos.error(f"value must be a finite number, got {v}")
        return float(v)


def _pos(container, key):
    if isinstance(container, YMap):
        return container.value_pos.get(key, container.pos)
    if isinstance(container, YList):
        return container.item_pos[key] if key < len(container.item_pos) else container.pos
    return None


def _type_name(v):
    return {dict: "a mapping", YMap: "a mapping", list: "a list", YList: "a list",
            bool: "a boolean", type(None): "nothing (null)", str: "a string"}.get(
        type(v), type(v).__name__)


def _value(raw, pos, what) -> Value:
    if isinstance(raw, bool) or raw is None or isinstance(raw, (YMap, YList, dict, list)):
        raise pos.error(f"{what} must be a number or an expression, got {_type_name(raw)}")
    if isinstance(raw, (int, float)):
        if not math.isfinite(raw):
            raise pos.error(f"{what} must be a finite number, got {raw}")
        return Value(pos, number=float(raw))
    if isinstance(raw, str):
        if is_number_literal(raw):
            raise pos.error(f"{what} is a number written as a string ('{raw}'): "
                            "write numbers without quotes")
        return Value(pos, expr=Expression.parse(raw, pos))
    raise pos.error(f"{what} must be a number or an expression")


def _mapping(raw, pos, what):
    if not isinstance(raw, YMap):
        raise pos.error(f"{what} must be a mapping, got {_type_name(raw)}")
    return raw


def _list(raw, pos, what):
    if not isinstance(raw, YList):
        raise pos.error(f"{what} must be a list, got {_type_name(raw)}")
    return raw


def _check_keys(m: YMap, allowed, what):
    for key in m:
        if key not in allowed:
            hint = did_you_mean(key, allowed)
            raise m.key_pos[key].error(
                f"unknown key '{key}' in {what}{hint}; allowed: {', '.join(allowed)}")


def _name(raw, pos, what, known, kind="node"):
    if not isinstance(raw, str):
        raise pos.error(f"{what} must be a {kind} name, got {_type_name(raw)}")
    if raw not in known:
        raise pos.error(f"unknown {kind} '{raw}' in {what}{did_you_mean(raw, known)}")
    return raw


def _vector(raw, pos, what, n=3) -> tuple:
    lst = _list(raw, pos, what)
    if len(lst) != n:
        raise pos.error(f"{what} must have {n} components, got {len(lst)}")
    return tuple(_value(v, _pos(lst, i), f"{what}[{i}]") for i, v in enumerate(lst))


# -- structure ------------------------------------------------------------------
@dataclass(frozen=True)
class ElementSpec:
    kind: str
    name: str
    pos: Pos
    values: dict           # field name -> parsed (Values inside)
    field_pos: dict


@dataclass(frozen=True)
class PortSpec:
    name: str
    pos: Pos
    actuator: tuple        # of (node, six-vector of Values, weight Value)
    sensor: tuple


@dataclass(frozen=True)
class Spec:
    """A parsed, validated spec; numbers may still depend on parameters.

    Use :meth:`resolve` to evaluate it (with overrides) for analysis.
    """

    file: str
    name: str
    description: str
    units: str
    parameters: ParameterTable
    active: tuple
    nodes: dict            # name -> tuple of Values
    node_pos: dict
    elements: tuple
    supports: dict         # node -> tuple of dof names
    ports: tuple

    def resolve(self, overrides=None, source="--set") -> "ResolvedSpec":
        """Evaluate every value with ``overrides`` applied and check it.

        Raises
        ------
        SpecError
            A value is invalid (the message names the parameters it came from).
        UsageError
            An override names an unknown or derived parameter.
        """
        env = self.parameters.resolve(overrides or {}, source=source)
        nodes = {n: np.array([_checked(v, env, f"coordinate of node '{n}'") for v in xs])
                 for n, xs in self.nodes.items()}
        elements = tuple(_resolve_element(e, env) for e in self.elements)
        ports = tuple(_resolve_port(p, env) for p in self.ports)
        return ResolvedSpec(self.file, self.name, self.active, nodes, self.node_pos, elements,
                            self.supports, ports, env, self)


@dataclass(frozen=True)
class ResolvedElement:
    kind: str
    name: str
    pos: Pos
    values: dict
    field_pos: dict


@dataclass(frozen=True)
class ResolvedPort:
    name: str
    pos: Pos
    actuator: tuple        # of (node, six floats, weight float)
    sensor: tuple


@dataclass(frozen=True)
class ResolvedSpec:
    """All values evaluated; what :class:`flexnet.model.Model` is built from."""

    file: str
    name: str
    active: tuple
    nodes: dict
    node_pos: dict
    elements: tuple
    supports: dict
    ports: tuple
    env: Any
    spec: Spec = field(repr=False)


def _checked(v: Value, env, what, check=None) -> float:
    x = v.evaluate(env)
    bad = (check == "positive" and not x > 0) or (check == "nonnegative" and not x >= 0)
    if bad:
        need = "positive" if check == "positive" else "zero or positive"
        msg = f"{what} must be {need}, got {x:g}"
        if v.names:
            msg += f" ({env.explain(v.names)})"
        raise v.pos.error(msg)
    return x


def _resolve_inertia(raw, env, what, mass, pos):
    if isinstance(raw, Value):
        return np.eye(3) * _checked(raw, env, what, "nonnegative")
    if isinstance(raw, tuple) and raw and raw[0] == "shape":
        _, shape, arg = raw
        if shape == "box":
            a, b, c = (_checked(v, env, f"{what}.box side", "positive") for v in arg)
            if mass is None:
                raise pos.error(f"{what}: the box shorthand needs the body's mass")
            return mass / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
        r = _checked(arg, env, f"{what}.{shape} radius", "nonnegative")
        if mass is None:
            raise pos.error(f"{what}: the {shape} shorthand needs the body's mass")
        return np.eye(3) * (0.4 if shape == "sphere" else 2.0 / 3.0) * mass * r * r
    rows = raw
    if isinstance(rows[0], Value):  # principal moments
        return np.diag([_checked(v, env, what, "nonnegative") for v in rows])
    t = np.array([[v.evaluate(env) for v in row] for row in rows])
    if not np.allclose(t, t.T, rtol=1e-12, atol=0):
        raise pos.error(f"{what} must be a symmetric tensor")
    if np.linalg.eigvalsh(0.5 * (t + t.T)).min() < -1e-12 * max(np.abs(t).max(), 1e-300):
        raise pos.error(f"{what} must be positive semi-definite")
    return 0.5 * (t + t.T)


def _resolve_element(e: ElementSpec, env) -> ResolvedElement:
    cls = REGISTRY[e.kind]
    out = {}
    fields = {f.name: f for f in cls.fields}
    # numbers first, so shorthands (inertia of a sphere) can use the mass
    for key, raw in e.values.items():
        f = fields[key]
        what = f"{e.kind} '{e.name}': {key}"
        if f.kind == "number":
            out[key] = _checked(raw, env, what, f.check)
        elif f.kind == "vector":
            vec = np.array([v.evaluate(env) for v in raw])
            if np.linalg.norm(vec) == 0.0:
                raise e.field_pos[key].error(f"{what} must not be the zero vector")
            out[key] = vec
    for key, raw in e.values.items():
        f = fields[key]
        if f.kind == "inertia":
            out[key] = _resolve_inertia(raw, env, f"{e.kind} '{e.name}': {key}", out.get("mass"),
                                        e.field_pos[key])
        elif f.kind not in ("number", "vector"):
            out[key] = raw
    return ResolvedElement(e.kind, e.name, e.pos, out, e.field_pos)


def _resolve_terms(terms, env):
    out = []
    for node, six, weight in terms:
        out.append((node, np.array([0.0 if v is None else v.evaluate(env) for v in six]),
                    weight.evaluate(env)))
    return tuple(out)


def _resolve_port(p: PortSpec, env) -> ResolvedPort:
    return ResolvedPort(p.name, p.pos, _resolve_terms(p.actuator, env),
                        _resolve_terms(p.sensor, env))


# -- parsing ----------------------------------------------------------------------
def parse_spec(tree: YMap, file: str) -> Spec:
    """Validate a YAML tree (from :func:`load_yaml`) into a :class:`Spec`."""
    _check_keys(tree, TOP_KEYS, "the spec")
    table = ParameterTable.from_yaml(tree.get("parameters"), tree.get("derived"), file)
    known_names = set(table.names) if hasattr(table, "names") else None
    active = _parse_dofs(tree)
    if "nodes" not in tree:
        raise tree.pos.error("the spec has no 'nodes'")
    nodes, node_pos = _parse_nodes(tree)
    if "elements" not in tree:
        raise tree.pos.error("the spec has no 'elements'")
    elements = _parse_elements(tree, nodes, active)
    supports = _parse_supports(tree, nodes, active)
    ports = _parse_ports(tree, nodes, active)
    spec = Spec(file, str(tree.get("name", "")), str(tree.get("description", "")),
                str(tree.get("units", "")), table, active, nodes, node_pos, elements, supports,
                ports)
    _check_names(spec, known_names)
    return spec


def _check_names(spec, known):
    """Unknown parameter names anywhere are errors now, not at first use."""
    if known is None:
        return
    values = [v for xs in spec.nodes.values() for v in xs]
    for e in spec.elements:
        for raw in e.values.values():
            values += [v for v in _walk(raw) if isinstance(v, Value)]
    for p in spec.ports:
        for terms in (p.actuator, p.sensor):
            for _, six, w in terms:
                values += [v for v in six if v is not None] + [w]
    for v in values:
        for n in sorted(v.names - known):
            raise v.pos.error(f"unknown parameter '{n}' in expression '{v.expr.text}'"
                              f"{did_you_mean(n, known)}")


def _walk(raw):
    if isinstance(raw, (tuple, list)):
        for x in raw:
            yield from _walk(x)
    else:
        yield raw


def _parse_dofs(tree):
    if "dofs" not in tree:
        return DOF_NAMES
    pos = tree.value_pos["dofs"]
    lst = _list(tree["dofs"], pos, "dofs")
    if not lst:
        raise pos.error("dofs must list at least one of " + ", ".join(DOF_NAMES))
    seen = []
    for i, d in enumerate(lst):
        p = _pos(lst, i)
        if not isinstance(d, str) or d not in DOF_NAMES:
            raise p.error(f"unknown DOF {d!r}{did_you_mean(str(d), DOF_NAMES)}; "
                          f"DOFs are {', '.join(DOF_NAMES)}")
        if d in seen:
            raise p.error(f"DOF '{d}' is listed twice")
        seen.append(d)
    return tuple(d for d in DOF_NAMES if d in seen)


def _parse_nodes(tree):
    pos = tree.value_pos["nodes"]
    m = _mapping(tree["nodes"], pos, "nodes")
    if not m:
        raise pos.error("nodes must define at least one node")
    nodes, node_pos = {}, {}
    for name, raw in m.items():
        p = m.value_pos[name]
        lst = _list(raw, p, f"node '{name}'")
        if len(lst) not in (2, 3):
            raise p.error(f"node '{name}' needs 2 or 3 coordinates, got {len(lst)}")
        xs = [_value(v, _pos(lst, i), f"coordinate of node '{name}'") for i, v in enumerate(lst)]
        if len(xs) == 2:
            xs.append(Value(p, number=0.0))
        nodes[name] = tuple(xs)
        node_pos[name] = m.key_pos[name]
    return nodes, node_pos


def _parse_elements(tree, nodes, active):
    pos = tree.value_pos["elements"]
    m = _mapping(tree["elements"], pos, "elements")
    if not m:
        raise pos.error("elements must define at least one element")
    out = []
    for name, raw in m.items():
        p = m.value_pos[name]
        em = _mapping(raw, p, f"element '{name}'")
        if "kind" not in em:
            raise em.pos.error(f"element '{name}' has no 'kind'; kinds: {', '.join(REGISTRY)}")
        kind = em["kind"]
        if not isinstance(kind, str) or kind not in REGISTRY:
            raise em.value_pos["kind"].error(
                f"unknown element kind {kind!r}{did_you_mean(str(kind), REGISTRY)}; "
                f"kinds: {', '.join(REGISTRY)}")
        cls = REGISTRY[kind]
        fields = {f.name: f for f in cls.fields}
        _check_keys(em, ("kind",) + tuple(fields), f"{kind} '{name}'")
        for f in cls.fields:
            if f.required and f.name not in em:
                raise em.pos.error(f"{kind} '{name}' is missing '{f.name}' ({f.doc})")
        values, fpos = {}, {}
        for key, rawv in em.items():
            if key == "kind":
                continue
            fp = em.value_pos[key]
            fpos[key] = fp
            values[key] = _parse_field(fields[key], rawv, fp, f"{kind} '{name}': {key}", nodes)
        problem = cls.check_fields(values) if hasattr(cls, "check_fields") else None
        if problem:
            raise em.pos.error(f"{kind} '{name}': {problem}")
        out.append(ElementSpec(kind, name, em.key_pos.get("kind", p), values, fpos))
    return tuple(out)


def _parse_field(f, raw, pos, what, nodes):
    if f.kind == "number":
        return _value(raw, pos, what)
    if f.kind == "node":
        return _name(raw, pos, what, nodes)
    if f.kind in ("nodes", "names"):
        lst = _list(raw, pos, what)
        names = tuple(_name(v, _pos(lst, i), what, nodes) for i, v in enumerate(lst))
        if f.kind == "nodes":
            want = (f.length,) if f.length else (1, 2)
            if len(names) not in want:
                raise pos.error(f"{what} must list {' or '.join(map(str, want))} node(s), "
                                f"got {len(names)}")
            if len(names) == 2 and names[0] == names[1]:
                raise pos.error(f"{what}: both ends are node '{names[0]}'")
        elif len(set(names)) != len(names):
            raise pos.error(f"{what} lists a node twice")
        return names
    if f.kind == "vector":
        return _vector(raw, pos, what)
    if f.kind == "dof":
        allowed = {"translation": TRANSLATIONS, "rotation": ROTATIONS}.get(f.check, DOF_NAMES)
        if not isinstance(raw, str) or raw not in allowed:
            raise pos.error(f"{what} must be one of {', '.join(allowed)}, got {raw!r}")
        return raw
    if f.kind == "release":
        return _parse_release(raw, pos, what)
    if f.kind == "inertia":
        return _parse_inertia(raw, pos, what)
    raise AssertionError(f.kind)


def _parse_release(raw, pos, what):
    m = _mapping(raw, pos, what)
    _check_keys(m, ("start", "end"), what)
    out = {}
    words = ("ball", "pin", "hinge")
    for end, v in m.items():
        p = m.value_pos[end]
        if isinstance(v, str):
            if v not in words:
                raise p.error(f"{what}.{end} must be one of {', '.join(words)} or a list of "
                              f"local rotations rx, ry, rz{did_you_mean(v, words)}")
            out[end] = v
        else:
            lst = _list(v, p, f"{what}.{end}")
            for i, r in enumerate(lst):
                if r not in ("rx", "ry", "rz"):
                    raise _pos(lst, i).error(f"{what}.{end}: {r!r} is not a local rotation "
                                             "(rx, ry, rz)")
            out[end] = tuple(lst)
    return out


def _parse_inertia(raw, pos, what):
    if isinstance(raw, YMap):
        if len(raw) != 1:
            raise pos.error(f"{what} shorthand takes one key: {', '.join(INERTIA_SHAPES)}")
        (shape, arg), = raw.items()
        if shape not in INERTIA_SHAPES:
            raise raw.key_pos[shape].error(f"unknown inertia shorthand '{shape}'"
                                           f"{did_you_mean(shape, INERTIA_SHAPES)}; "
                                           f"use {', '.join(INERTIA_SHAPES)}")
        p = raw.value_pos[shape]
        if shape == "box":
            return ("shape", shape, _vector(arg, p, f"{what}.box"))
        return ("shape", shape, _value(arg, p, f"{what}.{shape}"))
    if isinstance(raw, YList):
        if len(raw) != 3:
            raise pos.error(f"{what} must be a number, [Ixx, Iyy, Izz] or a 3x3 tensor")
        if all(isinstance(r, YList) for r in raw):
            return tuple(_vector(r, _pos(raw, i), f"{what}[{i}]") for i, r in enumerate(raw))
        return _vector(raw, pos, what)
    return _value(raw, pos, what)


def _parse_supports(tree, nodes, active):
    if "supports" not in tree or tree["supports"] is None:
        return {}
    pos = tree.value_pos["supports"]
    m = _mapping(tree["supports"], pos, "supports")
    out = {}
    for node, raw in m.items():
        p = m.value_pos[node]
        _name(node, m.key_pos[node], "supports", nodes)
        if isinstance(raw, str):
            if raw not in SUPPORT_WORDS:
                raise p.error(f"support of node '{node}' must be fixed, clamped, pinned or a "
                              f"list of DOFs{did_you_mean(raw, SUPPORT_WORDS)}")
            dofs = tuple(d for d in SUPPORT_WORDS[raw] if d in active)
        else:
            lst = _list(raw, p, f"support of node '{node}'")
            dofs = []
            for i, d in enumerate(lst):
                if d not in DOF_NAMES:
                    raise _pos(lst, i).error(f"unknown DOF {d!r} in support of node '{node}'"
                                             f"{did_you_mean(str(d), DOF_NAMES)}")
                if d not in active:
                    raise _pos(lst, i).error(f"support of node '{node}' fixes {d}, which is not "
                                             f"an active DOF (dofs: {', '.join(active)})")
                dofs.append(d)
            dofs = tuple(dofs)
        out[node] = dofs
    return out


def _parse_terms(raw, pos, what, nodes):
    items = raw if isinstance(raw, YList) else [raw]
    if not items:
        raise pos.error(f"{what} must not be empty")
    terms = []
    for i, t in enumerate(items):
        tp = _pos(raw, i) if isinstance(raw, YList) else pos
        tm = _mapping(t, tp, what)
        _check_keys(tm, TERM_KEYS, what)
        if "node" not in tm:
            raise tm.pos.error(f"{what} needs a 'node'")
        node = _name(tm["node"], tm.value_pos["node"], what, nodes)
        given = [k for k in ("dof", "rotation", "translation") if k in tm]
        if len(given) != 1:
            raise tm.pos.error(f"{what} needs exactly one of dof, rotation (axis vector) or "
                               "translation (direction vector)")
        key = given[0]
        kp = tm.value_pos[key]
        six = [None] * 6
        if key == "dof":
            d = tm["dof"]
            if d not in DOF_NAMES:
                raise kp.error(f"unknown DOF {d!r} in {what}{did_you_mean(str(d), DOF_NAMES)}")
            six[DOF_NAMES.index(d)] = Value(kp, number=1.0)
        else:
            vec = _vector(tm[key], kp, f"{what}.{key}")
            off = 3 if key == "rotation" else 0
            six[off:off + 3] = vec
        weight = _value(tm["weight"], tm.value_pos["weight"], f"{what}.weight") \
            if "weight" in tm else Value(tm.pos, number=1.0)
        terms.append((node, tuple(six), weight))
    return tuple(terms)


def _parse_ports(tree, nodes, active):
    if "ports" not in tree or tree["ports"] is None:
        return ()
    pos = tree.value_pos["ports"]
    m = _mapping(tree["ports"], pos, "ports")
    out = []
    for name, raw in m.items():
        p = m.value_pos[name]
        pm = _mapping(raw, p, f"port '{name}'")
        _check_keys(pm, PORT_KEYS, f"port '{name}'")
        if "actuator" not in pm:
            raise pm.pos.error(f"port '{name}' needs an 'actuator'")
        act = _parse_terms(pm["actuator"], pm.value_pos["actuator"], f"port '{name}' actuator",
                           nodes)
        sen = act if "sensor" not in pm else _parse_terms(
            pm["sensor"], pm.value_pos["sensor"], f"port '{name}' sensor", nodes)
        out.append(PortSpec(name, m.key_pos[name], act, sen))
    return tuple(out)
