"""The ``sweep:`` block of a spec: the same definition as ``--param``/``--sample``.

::

    sweep:
      parameters:
        P1: 0:2:5                         # as --param P1=0:2:5
        P2: [0.5, 1, 2]                   # a value list
        T: {start: 0.1, stop: 9, n: 20, scale: log}
      sample: lhs                         # optional: random | lhs, with points
      points: 100
      seed: 0
      port: hub                           # optional defaults for --port / --count
      count: 10

Every error names ``file:line:col``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import UsageError
from ..spec.expressions import did_you_mean
from ..spec.yaml_loader import YList, YMap
from .definition import SAMPLES, SweepDefinition, make_axis, parse_axis_body

BLOCK_KEYS = ("parameters", "sample", "points", "seed", "port", "count")
RANGE_KEYS = ("start", "stop", "n", "scale")


@dataclass(frozen=True)
class SweepBlock:
    """A parsed ``sweep:`` block: the definition and the optional port and count."""

    definition: SweepDefinition
    port: str | None = None
    count: int | None = None


def _pos(m, key):
    return m.value_pos.get(key, m.pos)


def _keys(m, allowed, what):
    for key in m:
        if key not in allowed:
            raise m.key_pos[key].error(f"unknown key '{key}' in {what}"
                                       f"{did_you_mean(str(key), allowed)}; allowed: "
                                       f"{', '.join(allowed)}")


def _num(raw, pos, what):
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise pos.error(f"{what} must be a number, got {raw!r}")
    if not math.isfinite(raw):
        raise pos.error(f"{what} must be finite")
    return float(raw)


def _int(raw, pos, what, least=1):
    if isinstance(raw, bool) or not isinstance(raw, int):
        raise pos.error(f"{what} must be a whole number, got {raw!r}")
    if raw < least:
        raise pos.error(f"{what} must be at least {least}, got {raw}")
    return raw


def _axis(name, raw, pos):
    what = f"sweep parameter '{name}'"
    try:
        if isinstance(raw, str):
            return parse_axis_body(name, raw.strip(), what)
        if isinstance(raw, YList):
            values = [_num(v, raw.item_pos[i] if i < len(raw.item_pos) else pos,
                           f"{what}[{i}]") for i, v in enumerate(raw)]
            return make_axis(name, "values", values=values, what=what)
        if isinstance(raw, YMap):
            _keys(raw, RANGE_KEYS, what)
            for key in ("start", "stop"):
                if key not in raw:
                    raise raw.pos.error(f"{what} needs '{key}'")
            start = _num(raw["start"], _pos(raw, "start"), f"{what}: start")
            stop = _num(raw["stop"], _pos(raw, "stop"), f"{what}: stop")
            n = _int(raw["n"], _pos(raw, "n"), f"{what}: n") if "n" in raw else None
            scale = raw.get("scale", "linear")
            if scale not in ("linear", "log"):
                raise _pos(raw, "scale").error(f"{what}: scale must be linear or log, got {scale!r}")
            return make_axis(name, scale, start, stop, n, what=what)
        if isinstance(raw, (int, float)) and not isinstance(raw, bool):
            return make_axis(name, "values", values=[_num(raw, pos, what)], what=what)
    except UsageError as exc:  # the same checks as --param, located in the file
        raise pos.error(str(exc)) from None
    raise pos.error(f"{what} must be START:STOP:N, log:START:STOP:N, a list of values or "
                    "a mapping {start, stop, n, scale}")


def parse_sweep_block(raw, pos, spec) -> SweepBlock:
    """Validate the ``sweep:`` value of a spec tree.

    Parameters
    ----------
    raw : YMap
        The block.
    pos : Pos
        Where it is written.
    spec : flexnet.spec.Spec
        The parsed spec (parameter names and bounds are checked against it).

    Returns
    -------
    SweepBlock

    Raises
    ------
    SpecError
        With the position of the offending text.
    """
    if not isinstance(raw, YMap):
        raise pos.error("sweep must be a mapping with 'parameters' (and optionally sample, "
                        "points, seed, port, count)")
    _keys(raw, BLOCK_KEYS, "sweep")
    if "parameters" not in raw:
        raise raw.pos.error("sweep has no 'parameters'")
    params = raw["parameters"]
    ppos = _pos(raw, "parameters")
    if not isinstance(params, YMap) or not params:
        raise ppos.error("sweep: parameters must be a mapping NAME: range or values")
    table = spec.parameters
    axes = []
    for name, value in params.items():
        if name not in table.parameters:
            hint = did_you_mean(str(name), table.parameters)
            kind = "a derived value" if name in table.derived else "not a parameter of the spec"
            raise params.key_pos[name].error(f"sweep parameter '{name}' is {kind}{hint}; "
                                             f"parameters: {', '.join(table.parameters)}")
        axis = _axis(name, value, _pos(params, name))
        _check_bounds(axis, table.parameters[name], _pos(params, name))
        axes.append(axis)
    sample = raw.get("sample")
    if sample is not None and sample not in SAMPLES:
        raise _pos(raw, "sample").error(f"sweep: sample must be one of {', '.join(SAMPLES)}, "
                                        f"got {sample!r}")
    points = _int(raw["points"], _pos(raw, "points"), "sweep: points") if "points" in raw else None
    seed = _int(raw["seed"], _pos(raw, "seed"), "sweep: seed", 0) if "seed" in raw else 0
    port = raw.get("port")
    if port is not None and not any(p.name == port for p in spec.ports):
        raise _pos(raw, "port").error(f"sweep: unknown port {port!r}; the spec defines: "
                                      f"{', '.join(p.name for p in spec.ports)}")
    count = _int(raw["count"], _pos(raw, "count"), "sweep: count") if "count" in raw else None
    try:
        definition = SweepDefinition(tuple(axes), sample, points, seed)
    except UsageError as exc:
        raise raw.pos.error(f"sweep: {exc}") from None
    return SweepBlock(definition, port, count)


def _outside(axis, pdef):
    """An end of the axis outside the parameter's bounds, or None."""
    ends = axis.values if axis.scale == "values" else (axis.start, axis.stop)
    for x in ends:
        if (pdef.min is not None and x < pdef.min) or (pdef.max is not None and x > pdef.max):
            return x
    return None


def _bounds_text(pdef):
    lo = "-inf" if pdef.min is None else f"{pdef.min:g}"
    hi = "inf" if pdef.max is None else f"{pdef.max:g}"
    return f"[{lo}, {hi}] (defined at {pdef.pos})"


def _check_bounds(axis, pdef, pos):
    x = _outside(axis, pdef)
    if x is not None:
        raise pos.error(f"sweep parameter '{axis.name}': {x:g} is outside its bounds "
                        f"{_bounds_text(pdef)}")


def check_axes(axes, spec, fixed):
    """Check command-line axes against the spec (names, bounds, not also in --set)."""
    table = spec.parameters
    for a in axes:
        if a.name not in table.parameters:
            if a.name in table.derived:
                raise UsageError(f"--param {a.name}: '{a.name}' is derived; sweep the "
                                 "parameters it depends on instead")
            raise UsageError(f"--param {a.name}: unknown parameter '{a.name}'; known "
                             f"parameters: {', '.join(table.parameters)}")
        if a.name in fixed:
            raise UsageError(f"'{a.name}' is both swept (--param) and fixed (--set)")
        x = _outside(a, table.parameters[a.name])
        if x is not None:
            raise UsageError(f"--param {a.name}: {x:g} is outside the parameter's bounds "
                             f"{_bounds_text(table.parameters[a.name])}")
