"""Running a sweep: one loop over any :class:`concurrent.futures.Executor`.

The spec is parsed once; each point only resolves it with its overrides and
builds its model (measured: building a hub_beams model is about 3 % of a
point's analysis, and its constraint map depends on the coordinates, which
the swept parameters move, so models are not cached across points).
"""
from __future__ import annotations

from collections.abc import Mapping
from concurrent.futures import FIRST_COMPLETED, Executor, wait

import numpy as np

from ..errors import FlexnetError, UsageError
from .block import check_axes, parse_sweep_block
from .definition import Axis, SweepDefinition, parse_axis, parse_axis_body
from .executors import choose, open_executor
from .point import PointTask
from .progress import make_progress
from .result import SweepResult
from .store import Journal


class SweepIncomplete(FlexnetError, RuntimeError):
    """The executor failed (a worker was lost, the cluster went away).

    Every point finished before is in the output; run again with ``resume``.

    Attributes
    ----------
    result : SweepResult
        The points done so far.
    """

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result


def load_spec(spec):
    """A path or a parsed Spec -> ``(Spec, SweepBlock or None)``; files are parsed once."""
    from ..spec import Spec
    if isinstance(spec, Spec):
        return spec, None
    from ..spec.schema import parse_spec
    from ..spec.yaml_loader import load_yaml
    tree = load_yaml(spec)
    parsed = parse_spec(tree, str(spec))
    block = None
    if "sweep" in tree:
        block = parse_sweep_block(tree["sweep"], tree.value_pos.get("sweep", tree.pos), parsed)
    return parsed, block


def _axes(params):
    if isinstance(params, SweepDefinition):
        return params.axes
    if isinstance(params, str):
        params = [params]
    if isinstance(params, Mapping):
        out = []
        for name, v in params.items():
            if isinstance(v, Axis):
                out.append(v)
            elif isinstance(v, str):
                out.append(parse_axis_body(name, v, f"parameter '{name}'"))
            else:
                out.append(parse_axis_body(name, ",".join(repr(float(x)) for x in v),
                                           f"parameter '{name}'"))
        return tuple(out)
    return tuple(p if isinstance(p, Axis) else parse_axis(p) for p in params)


def _grid(response):
    if response is None:
        return ()
    if isinstance(response, str):
        return tuple(float(w) for w in parse_axis_body("omega", response, "response").grid())
    return tuple(float(w) for w in np.asarray(response, float).ravel())


def sweep(spec, params=None, *, sample=None, points=None, seed=None, fixed=None, port=None,
          count=None, response=None, executor="auto", workers=None, scheduler=None, out=None,
          resume=False, force=False, progress=None) -> SweepResult:
    """Poles, zeros and natural frequencies of a port over a parameter sweep.

    Parameters
    ----------
    spec : path-like or flexnet.spec.Spec
        A spec file (its ``sweep:`` block is used when ``params`` is not given)
        or a parsed spec.
    params : mapping, sequence of str, or SweepDefinition, optional
        The axes: ``{"P1": "0:2:5", "P2": [0.5, 1]}`` or ``["P1=0:2:5", "P2=0.5,1"]``
        (the text of ``--param``).
    sample : {None, "random", "lhs"}
        Draw ``points`` points within the axes' ranges instead of their product.
    points : int, optional
    seed : int, optional
        Sampler seed (default 0, or the block's).
    fixed : mapping, optional
        Overrides of parameters that are not swept (``--set``).
    port : str, optional
        Default: the block's, else the spec's first.
    count : int, optional
        Poles and zeros per point (default: the block's, else 10).
    response : str or sequence of float, optional
        Frequencies for ``G(i omega)`` rows (``"log:0.1:100:50"`` or values).
    executor : {"auto", "serial", "processes", "dask"} or concurrent.futures.Executor
        ``"auto"``: processes for 8 points or more on several cores.  An
        Executor instance is used as it is (and not shut down).
    workers : int, optional
        Processes, or local Dask workers (default: the usable cores).
    scheduler : str, optional
        Address of a running Dask scheduler (with ``executor="dask"``).
    out : path-like, optional
        ``.csv`` or ``.parquet``; rows are written as points finish.
    resume, force : bool
        What to do with an existing ``out`` (otherwise an error): keep its
        points and compute the rest, or overwrite it.
    progress : bool, optional
        Progress on stderr (default: when stderr is a terminal).

    Returns
    -------
    SweepResult

    Raises
    ------
    SweepIncomplete
        The executor failed; the finished points are saved.
    KeyboardInterrupt
        After closing the output, which holds every finished point.
    """
    parsed, block = load_spec(spec)
    fixed = dict(fixed or {})
    if params is None:
        if block is None:
            raise UsageError("no sweep parameters: give --param NAME=... or a 'sweep:' block "
                             "in the spec")
        d = block.definition
        definition = SweepDefinition(d.axes, sample or d.sample,
                                     points if points is not None else d.points,
                                     seed if seed is not None else d.seed)
        check_axes(definition.axes, parsed, fixed)
    else:
        axes = _axes(params)
        check_axes(axes, parsed, fixed)
        definition = SweepDefinition(axes, sample, points, seed or 0)
    if block is not None:
        port = port if port is not None else block.port
        count = count if count is not None else block.count
    count = 10 if count is None else count
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise UsageError(f"count must be a whole number of at least 1, got {count!r}")
    if port is not None and not any(p.name == port for p in parsed.ports):
        raise UsageError(f"unknown port '{port}'; the spec defines: "
                         f"{', '.join(p.name for p in parsed.ports)}")
    for name, value in fixed.items():       # fail before the first point, not in each
        parsed.parameters.resolve({name: value})

    names = definition.names
    order = definition.points_list()
    task = PointTask(parsed, names, fixed, port, count, _grid(response))
    journal = Journal(out, names, resume, force) if out is not None else None
    done = journal.done if journal else set()
    todo = [(i, v) for i, v in enumerate(order) if v not in done]
    outcomes = []

    def run(ex, n_workers):
        # the bar is made after the pool: its monitor thread must not be forked
        bar = make_progress(len(order), len(order) - len(todo), progress)
        try:
            _run(ex, _window(n_workers), task, todo, journal, outcomes, bar)
        finally:
            bar.close()

    try:
        if isinstance(executor, Executor):
            run(executor, workers or 2)
        else:
            kind = choose(executor, workers, len(todo))
            with open_executor(kind, workers, scheduler) as (ex, n):
                run(ex, n)
    except _Lost as exc:
        rows = _rows(journal, outcomes, names)
        raise SweepIncomplete(
            f"the executor failed after {len(order) - len(todo) + len(outcomes)} of "
            f"{len(order)} points ({exc.__cause__!r}); every finished point is saved"
            + (f" in {out}: run again with --resume" if out else ""),
            SweepResult(names, rows, False, out, parsed.name)) from exc.__cause__
    finally:
        if journal:
            journal.close()
    if journal:
        rows = journal.finish(order)
    else:
        rows = _rows(None, sorted(outcomes, key=lambda o: o.number), names)
    return SweepResult(names, rows, True, out, parsed.name)


class _Lost(Exception):
    """Internal: a future failed for a reason that is not the point's own."""


def _window(n_workers):
    # enough in flight to keep every worker busy, few enough that an interrupt
    # abandons little work
    return 2 * n_workers + 2


def _run(executor, window, task, todo, journal, outcomes, bar):
    it = iter(todo)
    pending = set()
    exhausted = False
    try:
        while True:
            while not exhausted and len(pending) < window:
                item = next(it, None)
                if item is None:
                    exhausted = True
                    break
                pending.add(executor.submit(task, *item))
            if not pending:
                return
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in finished:
                try:
                    outcome = f.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker, a broken pool
                    raise _Lost() from exc
                if journal:
                    journal.append(outcome)
                outcomes.append(outcome)
                bar.update(outcome.failed)
    finally:
        for f in pending:
            f.cancel()


def _rows(journal, outcomes, names):
    rows = list(journal.rows) if journal else []
    for o in outcomes:
        for kind, index, omega, re, im, message in o.rows:
            rows.append(tuple(float(v) for v in o.values)
                        + (o.number, kind, index, omega, re, im, message))
    return rows
