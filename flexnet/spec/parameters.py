"""Spec parameters, derived values and their resolution.

``parameters:`` holds user-settable numbers with defaults and optional bounds;
``derived:`` holds named expressions of parameters and other derived values.
:class:`ParameterTable` validates both sections once, when the spec is read;
:meth:`ParameterTable.resolve` applies overrides (``--set``) and evaluates
everything into an :class:`Environment` that can say where each value came
from.
"""
from __future__ import annotations

import keyword
import math
import re
from dataclasses import dataclass, field
from types import MappingProxyType
from collections.abc import Iterable, Iterator, Mapping

from ..errors import SpecError, UsageError
from .expressions import (CONSTANTS, Expression, FUNCTIONS, did_you_mean,
                          is_number_literal)
from .yaml_loader import Pos

__all__ = ["ParamDef", "ParameterTable", "Environment"]

_NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_PARAM_KEYS = ("default", "min", "max", "description")


def _fmt(x: float) -> str:
    """Short but exact text for a value (``1.0`` -> ``1``)."""
    s = f"{x:.12g}"
    return s if float(s) == x else repr(x)


@dataclass(frozen=True)
class ParamDef:
    """One user-settable parameter.

    Attributes
    ----------
    name : str
    default : float
    min, max : float or None
        Inclusive bounds, if any.
    description : str
    pos : Pos
        Where the parameter's value (number or mapping) is written.
    """

    name: str
    default: float
    min: float | None
    max: float | None
    description: str
    pos: Pos


def _positions(section, name: str, file: str) -> tuple[Pos, Pos]:
    """Key and value positions, tolerating plain dicts (no positions)."""
    fallback = getattr(section, "pos", None) or Pos(file, None, None)
    kpos = getattr(section, "key_pos", {}).get(name, fallback)
    vpos = getattr(section, "value_pos", {}).get(name, kpos)
    return kpos, vpos


def _check_section(section, label: str, file: str):
    if section is None:
        return {}
    if not isinstance(section, dict):
        pos = getattr(section, "pos", None) or Pos(file, None, None)
        kind = "a list" if isinstance(section, list) else repr(section)
        raise pos.error(f"'{label}' must be a mapping of names to values, "
                        f"got {kind}")
    return section


def _check_name(name, pos: Pos, kind: str) -> None:
    if not isinstance(name, str):
        raise pos.error(f"{kind} names must be strings, got {name!r}")
    if name.startswith("_"):
        raise pos.error(f"{kind} names must not start with '_': {name!r}")
    if not _NAME_RE.fullmatch(name):
        raise pos.error(f"{kind} name {name!r} is not a valid name; use "
                        "letters, digits and '_', starting with a letter")
    if keyword.iskeyword(name):
        raise pos.error(f"{name!r} is a reserved word and cannot be a "
                        f"{kind} name")
    if name in FUNCTIONS or name in CONSTANTS:
        what = "function" if name in FUNCTIONS else "constant"
        raise pos.error(f"{name!r} is the name of a built-in {what} and "
                        f"cannot be a {kind} name")


def _number(value, pos: Pos, what: str) -> float:
    """A finite float from a YAML scalar, or a SpecError saying why not."""
    if isinstance(value, bool):
        raise pos.error(f"{what} must be a number, got a boolean "
                        f"({str(value).lower()})")
    if isinstance(value, str):
        if is_number_literal(value):
            raise pos.error(f"{what} must be a number, got the string "
                            f"{value!r}; write numbers without quotes")
        raise pos.error(f"{what} must be a number, got the string {value!r}"
                        "; expressions belong under 'derived:'")
    if not isinstance(value, (int, float)):
        kind = ("null" if value is None else "a list"
                if isinstance(value, list) else "a mapping"
                if isinstance(value, dict) else type(value).__name__)
        raise pos.error(f"{what} must be a number, got {kind}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise pos.error(f"{what} must be a finite number, got {value!r}")
    return x


def _param_def(name: str, value, vpos: Pos) -> ParamDef:
    if not isinstance(value, dict):
        return ParamDef(name, _number(value, vpos, f"parameter {name!r}"),
                        None, None, "", vpos)
    for key in value:
        if key not in _PARAM_KEYS:
            kpos = getattr(value, "key_pos", {}).get(key, vpos)
            raise kpos.error(
                f"unknown key {key!r} in parameter {name!r}"
                + did_you_mean(str(key), _PARAM_KEYS)
                + f" (allowed keys: {', '.join(_PARAM_KEYS)})")
    where = getattr(value, "value_pos", {})
    if "default" not in value:
        raise vpos.error(f"parameter {name!r} has no 'default'")
    nums = {k: _number(value[k], where.get(k, vpos), f"{k!r} of {name!r}")
            for k in ("default", "min", "max")
            if k in value and not (k != "default" and value[k] is None)}
    lo, hi, default = nums.get("min"), nums.get("max"), nums["default"]
    desc = value.get("description") or ""
    if not isinstance(desc, str):
        raise where.get("description", vpos).error(
            f"'description' of {name!r} must be text")
    if lo is not None and hi is not None and lo > hi:
        raise where.get("min", vpos).error(
            f"min {_fmt(lo)} of {name!r} is greater than its max {_fmt(hi)}")
    dpos = where.get("default", vpos)
    if lo is not None and default < lo:
        raise dpos.error(f"default {_fmt(default)} of {name!r} is below its "
                         f"minimum {_fmt(lo)}")
    if hi is not None and default > hi:
        raise dpos.error(f"default {_fmt(default)} of {name!r} is above its "
                         f"maximum {_fmt(hi)}")
    return ParamDef(name, default, lo, hi, desc, vpos)


def _derived_expr(name: str, value, vpos: Pos) -> Expression:
    if isinstance(value, str):
        return Expression.parse(value, vpos)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        x = _number(value, vpos, f"derived value {name!r}")
        return Expression.parse(_fmt(x), vpos)
    kind = ("a boolean" if isinstance(value, bool) else "null"
            if value is None else "a list" if isinstance(value, list)
            else "a mapping" if isinstance(value, dict)
            else type(value).__name__)
    raise vpos.error(f"derived value {name!r} must be a number or an "
                     f"expression string, got {kind}")


def _evaluation_order(derived: Mapping[str, Expression],
                      key_pos: Mapping[str, Pos]) -> tuple[str, ...]:
    """Topological order of derived names; SpecError on a cycle."""
    deps = {d: [n for n in e._order if n in derived]
            for d, e in derived.items()}
    rank = {d: i for i, d in enumerate(derived)}
    state: dict[str, int] = {}          # 1 = on the DFS stack, 2 = done
    order: list[str] = []
    for root in derived:                 # iterative: long chains are fine
        if root in state:
            continue
        stack = [(root, iter(deps[root]))]
        state[root] = 1
        while stack:
            node, it = stack[-1]
            child = next(it, None)
            if child is None:
                stack.pop()
                state[node] = 2
                order.append(node)
            elif state.get(child) == 1:
                path = [n for n, _ in stack]
                cycle = path[path.index(child):]
                first = min(cycle, key=rank.__getitem__)
                i = cycle.index(first)
                cycle = cycle[i:] + cycle[:i] + [first]
                raise key_pos[first].error(
                    "cyclic definition: " + " -> ".join(cycle))
            elif child not in state:
                state[child] = 1
                stack.append((child, iter(deps[child])))
    return tuple(order)


@dataclass(frozen=True, eq=False)
class ParameterTable:
    """Validated ``parameters:`` and ``derived:`` sections.

    Build with :meth:`from_yaml`.

    Attributes
    ----------
    parameters : mapping of str to ParamDef
        In definition order.
    derived : mapping of str to Expression
        In definition order.
    file : str
    """

    parameters: Mapping[str, ParamDef]
    derived: Mapping[str, Expression]
    file: str
    # Derived names, dependencies first; base parameters of each derived.
    _order: tuple = field(default=(), repr=False)
    _bases: Mapping[str, tuple] = field(
        default_factory=lambda: MappingProxyType({}), repr=False)

    @classmethod
    def from_yaml(cls, params, derived, file: str) -> "ParameterTable":
        """Validate the two sections of a spec.

        Parameters
        ----------
        params : YMap or None
            The ``parameters:`` mapping.
        derived : YMap or None
            The ``derived:`` mapping.
        file : str
            Spec file name, for errors where no position is known.

        Returns
        -------
        ParameterTable

        Raises
        ------
        SpecError
            For bad names, values, bounds, unknown keys or names, cycles, or
            a derived value that cannot be evaluated with the defaults.
        """
        params = _check_section(params, "parameters", file)
        derived = _check_section(derived, "derived", file)
        defs: dict[str, ParamDef] = {}
        for name, value in params.items():
            kpos, vpos = _positions(params, name, file)
            _check_name(name, kpos, "parameter")
            defs[name] = _param_def(name, value, vpos)
        exprs: dict[str, Expression] = {}
        dkey_pos: dict[str, Pos] = {}
        for name, value in derived.items():
            kpos, vpos = _positions(derived, name, file)
            _check_name(name, kpos, "derived value")
            if name in defs:
                raise kpos.error(f"{name!r} is defined both under "
                                 f"'parameters' (at {defs[name].pos}) and "
                                 "under 'derived'")
            exprs[name] = _derived_expr(name, value, vpos)
            dkey_pos[name] = kpos
        known = list(defs) + list(exprs)
        for name, expr in exprs.items():
            for n in expr._order:
                if n not in defs and n not in exprs:
                    raise expr.pos.error(
                        f"unknown parameter {n!r} in expression "
                        f"{expr.text!r}" + did_you_mean(n, known))
        order = _evaluation_order(exprs, dkey_pos)
        rank = {p: i for i, p in enumerate(defs)}
        bases: dict[str, tuple] = {}
        for d in order:                   # dependencies are already done
            found = set()
            for n in exprs[d]._order:
                found.update(bases[n] if n in exprs else (n,))
            bases[d] = tuple(sorted(found, key=rank.__getitem__))
        table = cls(MappingProxyType(defs), MappingProxyType(exprs), file,
                    order, MappingProxyType(bases))
        table.resolve()       # defaults must evaluate: fail at load time
        return table

    def __reduce__(self):
        # mappingproxy cannot be pickled or deep-copied; rebuild from dicts
        # so specs can be sent to worker processes.
        return (_rebuild_table, (dict(self.parameters), dict(self.derived),
                                 self.file, self._order, dict(self._bases)))

    @property
    def names(self) -> tuple[str, ...]:
        """All parameter and derived names, in definition order."""
        return tuple(self.parameters) + tuple(self.derived)

    def resolve(self, overrides: Mapping[str, float] | None = None,
                source: str = "--set") -> "Environment":
        """Apply overrides and evaluate all values.

        Parameters
        ----------
        overrides : mapping of str to float, optional
            New values for (base) parameters.
        source : str
            How the overrides were given, for messages (e.g. ``"--set"``).

        Returns
        -------
        Environment

        Raises
        ------
        UsageError
            For an unknown or derived name, a non-numeric or non-finite value,
            or a value outside the parameter's bounds.
        SpecError
            If a derived value cannot be evaluated (e.g. division by zero),
            at the derived expression, naming the values it came from.
        """
        given: dict[str, float] = {}
        for name, value in (overrides or {}).items():
            given[name] = self._check_override(name, value, source)
        values = {n: given.get(n, p.default)
                  for n, p in self.parameters.items()}
        env = Environment(values, frozenset(given), source, self)
        for d in self._order:
            expr = self.derived[d]
            try:
                values[d] = expr.evaluate(values)
            except SpecError as exc:
                why = env.explain(self._bases[d])
                raise SpecError(exc.message + (f"; with {why}" if why else ""),
                                exc.file, exc.line, exc.col) from None
        # Present values in definition order, not evaluation order.
        ordered = {n: values[n] for n in self.names}
        values.clear()
        values.update(ordered)
        return env

    def _check_override(self, name, value, source: str) -> float:
        if name in self.derived:
            deps, expr = self._bases[name], self.derived[name]
            if not deps:
                raise UsageError(
                    f"{name!r} is derived ({name} = {expr.text}), a fixed "
                    f"value defined at {expr.pos}; it cannot be set")
            raise UsageError(
                f"{name!r} is derived ({name} = {expr.text}); set the "
                f"parameters it depends on instead ({', '.join(deps)})")
        if name not in self.parameters:
            known = ", ".join(self.parameters) or "(none)"
            close = did_you_mean(str(name), self.parameters)
            hint = f" ({close[2:]})" if close else ""   # drop the "; "
            raise UsageError(f"unknown parameter {name!r} in {source}; known "
                             f"parameters: {known}{hint}")
        p = self.parameters[name]
        if isinstance(value, str):      # tolerate text straight from a CLI
            try:
                value = float(value)
            except ValueError:
                raise UsageError(f"{source} {name}={value}: not a number") \
                    from None
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise UsageError(f"{source} {name}: expected a number, got "
                             f"{value!r}")
        try:
            x = float(value)
        except OverflowError:
            x = math.inf
        if not math.isfinite(x):
            raise UsageError(f"{source} {name}={value}: the value must be a "
                             "finite number")
        if p.min is not None and x < p.min:
            raise UsageError(f"{source} {name}={_fmt(x)} is below the minimum "
                             f"{_fmt(p.min)} of {name!r} (defined at {p.pos})")
        if p.max is not None and x > p.max:
            raise UsageError(f"{source} {name}={_fmt(x)} is above the maximum "
                             f"{_fmt(p.max)} of {name!r} (defined at {p.pos})")
        return x


def _rebuild_table(params, derived, file, order, bases) -> ParameterTable:
    return ParameterTable(MappingProxyType(params), MappingProxyType(derived),
                          file, order, MappingProxyType(bases))


class Environment(Mapping):
    """Resolved values of all parameters and derived values (read-only).

    Attributes
    ----------
    overridden : frozenset of str
        Parameters whose value came from an override.
    """

    __slots__ = ("_values", "_overridden", "_source", "_table")

    def __init__(self, values: dict, overridden: frozenset, source: str,
                 table: ParameterTable):
        # Built by ParameterTable.resolve, which fills ``values`` in place.
        self._values = values
        self._overridden = overridden
        self._source = source
        self._table = table

    @property
    def overridden(self) -> frozenset:
        return self._overridden

    def __getitem__(self, name: str) -> float:
        return self._values[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        inner = ", ".join(f"{k}={_fmt(v)}" for k, v in self._values.items())
        return f"Environment({inner})"

    def evaluate(self, expr: Expression) -> float:
        """Evaluate an expression with these values.

        Parameters
        ----------
        expr : Expression

        Returns
        -------
        float
        """
        return expr.evaluate(self)

    def _base(self, name: str) -> str:
        value = _fmt(self._values[name])
        if name in self._overridden:
            return f"{name} = {value} (set by {self._source} {name}={value})"
        return f"{name} = {value} (default at {self._table.parameters[name].pos})"

    def explain(self, names: Iterable[str]) -> str:
        """Say where values came from, in terms of base parameters.

        Parameters
        ----------
        names : iterable of str
            Parameter or derived names (e.g. ``expr.names``).

        Returns
        -------
        str
            E.g. ``"R = -1 from P1 = -1 (set by --set P1=-1)"``; parts for
            several names are joined by ``"; "`` in definition order (so a
            set such as ``expr.names`` gives a stable message). Names that
            are not defined are reported as such rather than raising, since
            this is used while composing error messages.
        """
        table, parts = self._table, []
        rank = {n: i for i, n in enumerate(table.names)}
        for name in sorted(set(names),
                           key=lambda n: (rank.get(n, len(rank)), str(n))):
            if name in table.parameters:
                parts.append(self._base(name))
            elif name in table.derived and name in self._values:
                text = f"{name} = {_fmt(self._values[name])}"
                bases = table._bases[name]
                if bases:
                    text += " from " + ", ".join(self._base(b) for b in bases)
                else:
                    text += f" (defined at {table.derived[name].pos})"
                parts.append(text)
            else:
                parts.append(f"{name} (not defined)")
        return "; ".join(parts)
