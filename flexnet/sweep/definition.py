"""What a sweep visits: parameter axes, their Cartesian product, or a seeded sample.

An axis is written as on the command line (``--param``)::

    P1=0:2:5          5 values, linear from 0 to 2 (both included)
    T=log:0.1:9:20    20 values, geometric from 0.1 to 9
    r=0.1,1,10        exactly these values

Several axes make the Cartesian product, the first axis varying slowest.  With
``sample="random"`` or ``"lhs"`` (Latin hypercube) and ``points=N``, N points are
drawn within the axes' ranges instead (``START:STOP``, the count may be left out;
log axes are sampled uniformly in log), from a seeded generator, so the same
definition always gives the same points.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import UsageError

SAMPLES = ("random", "lhs")


@dataclass(frozen=True)
class Axis:
    """One swept parameter.

    Attributes
    ----------
    name : str
        A base parameter of the spec.
    scale : {"linear", "log", "values"}
    start, stop : float or None
        The range (``linear`` and ``log``).
    n : int or None
        Grid size (``None``: the axis can only be sampled).
    values : tuple of float
        The listed values (``values``).
    """

    name: str
    scale: str
    start: float | None = None
    stop: float | None = None
    n: int | None = None
    values: tuple = ()

    def grid(self) -> tuple:
        """The axis's values on a grid, ascending as written."""
        if self.scale == "values":
            return self.values
        if self.n is None:
            raise UsageError(f"parameter '{self.name}': a grid needs a count "
                             f"(START:STOP:N); without --sample, give N")
        if self.scale == "log":
            return tuple(float(v) for v in np.geomspace(self.start, self.stop, self.n))
        return tuple(float(v) for v in np.linspace(self.start, self.stop, self.n))

    def from_unit(self, u):
        """Map numbers in [0, 1) onto the axis's range (for sampling)."""
        if self.scale == "values":
            raise UsageError(f"parameter '{self.name}': a value list cannot be sampled; "
                             "give a range START:STOP")
        if self.scale == "log":
            a, b = math.log(self.start), math.log(self.stop)
            return np.exp(a + u * (b - a))
        return self.start + u * (self.stop - self.start)


def _number(text, what):
    try:
        x = float(text)
    except ValueError:
        raise UsageError(f"{what}: '{text}' is not a number") from None
    if not math.isfinite(x):
        raise UsageError(f"{what}: the value must be finite, got '{text}'")
    return x


def make_axis(name, scale, start=None, stop=None, n=None, values=(), what=None) -> Axis:
    """Build and check an :class:`Axis` (raises UsageError with ``what`` as context)."""
    what = what or f"parameter '{name}'"
    if scale == "values":
        values = tuple(float(v) for v in values)
        if not values:
            raise UsageError(f"{what}: the value list is empty")
        if len(set(values)) != len(values):
            raise UsageError(f"{what}: a value is listed twice")
        return Axis(name, "values", values=values)
    if scale not in ("linear", "log"):
        raise UsageError(f"{what}: unknown scale '{scale}' (linear, log)")
    if n is not None and n < 1:
        raise UsageError(f"{what}: the count must be at least 1, got {n}")
    if scale == "log" and not (start > 0 and stop > 0):
        raise UsageError(f"{what}: a log range needs positive ends, got {start:g}:{stop:g}")
    if start == stop and n not in (None, 1):
        raise UsageError(f"{what}: the range {start:g}:{stop:g} is empty but {n} values are asked")
    return Axis(name, scale, float(start), float(stop), n)


def parse_axis(text: str, source="--param") -> Axis:
    """Parse ``NAME=START:STOP[:N]``, ``NAME=log:START:STOP[:N]`` or ``NAME=v1,v2,...``."""
    name, sep, body = text.partition("=")
    name, body = name.strip(), body.strip()
    if not sep or not name or not body:
        raise UsageError(f"{source} expects NAME=START:STOP:N, NAME=log:START:STOP:N or "
                         f"NAME=v1,v2,..., got '{text}'")
    return parse_axis_body(name, body, f"{source} {text}")


def parse_axis_body(name, body, what) -> Axis:
    """The part after ``NAME=`` of :func:`parse_axis`."""
    if ":" in body:
        parts = [p.strip() for p in body.split(":")]
        scale = "linear"
        if parts[0].lower() == "log":
            scale, parts = "log", parts[1:]
        if len(parts) not in (2, 3):
            raise UsageError(f"{what}: a range is START:STOP:N (or log:START:STOP:N)")
        start, stop = _number(parts[0], what), _number(parts[1], what)
        n = None
        if len(parts) == 3:
            try:
                n = int(parts[2])
            except ValueError:
                raise UsageError(f"{what}: the count '{parts[2]}' is not a whole number") from None
        return make_axis(name, scale, start, stop, n, what=what)
    values = [_number(v.strip(), what) for v in body.split(",")]
    return make_axis(name, "values", values=values, what=what)


@dataclass(frozen=True)
class SweepDefinition:
    """The points of a sweep.

    Parameters
    ----------
    axes : tuple of Axis
        Distinct parameter names.
    sample : {None, "random", "lhs"}
        ``None``: the Cartesian product of the axes' grids.
    points : int or None
        How many points to draw (with ``sample``).
    seed : int
        Seed of the sampler (the same seed gives the same points).
    """

    axes: tuple
    sample: str | None = None
    points: int | None = None
    seed: int = 0

    def __post_init__(self):
        if not self.axes:
            raise UsageError("a sweep needs at least one parameter (--param NAME=...)")
        names = [a.name for a in self.axes]
        for n in names:
            if names.count(n) > 1:
                raise UsageError(f"parameter '{n}' is swept twice")
        if self.sample is not None:
            if self.sample not in SAMPLES:
                raise UsageError(f"unknown sample '{self.sample}' ({', '.join(SAMPLES)})")
            if not self.points or self.points < 1:
                raise UsageError(f"--sample {self.sample} needs --points N (at least 1)")
            for a in self.axes:
                a.from_unit(0.0)            # a value list cannot be sampled
        elif self.points is not None:
            raise UsageError("--points is for --sample random|lhs; a grid's size is set "
                             "by the axes' counts")

    @property
    def names(self) -> tuple:
        return tuple(a.name for a in self.axes)

    def points_list(self) -> list:
        """The points, in sweep order: a list of tuples of floats (one per axis)."""
        if self.sample is None:
            return [tuple(p) for p in itertools.product(*(a.grid() for a in self.axes))]
        rng = np.random.default_rng(self.seed)
        n, d = self.points, len(self.axes)
        if self.sample == "random":
            u = rng.random((n, d))
        else:  # one point in each of n equal strata of every axis, strata paired at random
            u = np.column_stack([(rng.permutation(n) + rng.random(n)) / n for _ in range(d)])
        cols = [a.from_unit(u[:, k]) for k, a in enumerate(self.axes)]
        return [tuple(float(c[i]) for c in cols) for i in range(n)]
