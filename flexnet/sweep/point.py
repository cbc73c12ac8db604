"""The work of one sweep point, as a picklable callable for any Executor.

A point's result is a tuple of rows ``(kind, index, omega, re, im, message)``:

* ``pole``, ``zero``, ``natural``: one row per root counting multiplicity
  (``index`` 0-based within the kind); the root is ``s = re + i im`` in the
  upper half plane and ``omega = |s|``.  Undamped models have ``re = 0`` and
  ``im = omega`` exactly (a damped engine fills ``re < 0``).
* ``response``: ``G(i omega)`` on the requested grid, ``re``/``im`` its parts.
* ``error``: the point could not be analysed; ``message`` says why.
"""
from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

NAN = float("nan")


@dataclass(frozen=True)
class PointOutcome:
    """What a worker sends back for one point."""

    number: int                 # position in the sweep's order
    values: tuple               # the swept parameters' values
    rows: tuple                 # of (kind, index, omega, re, im, message)
    seconds: float

    @property
    def failed(self) -> bool:
        return any(r[0] == "error" for r in self.rows)


def _root_rows(kind, modes):
    rows, k = [], 0
    for m in modes:
        for _ in range(m.multiplicity):
            s = getattr(m, "s", None)      # complex root of a damped model, when there is one
            re, im = (0.0, float(m.omega)) if s is None else (float(s.real), float(s.imag))
            rows.append((kind, k, float(m.omega), re, im, ""))
            k += 1
    return rows


@dataclass(frozen=True)
class PointTask:
    """Analyse one point: resolve the (already parsed) spec, build, find roots.

    Parameters
    ----------
    spec : flexnet.spec.Spec
        Parsed once by the caller; frozen, so every point shares it safely.
    names : tuple of str
        The swept parameters, in the order of a point's values.
    fixed : dict
        Overrides common to all points (``--set``).
    port : str or None
    count : int
        Poles and zeros per point.
    response : tuple of float
        Frequencies at which to evaluate ``G(i omega)`` (may be empty).
    """

    spec: object
    names: tuple
    fixed: dict = field(default_factory=dict)
    port: str | None = None
    count: int = 10
    response: tuple = ()

    def __call__(self, number: int, values: tuple) -> PointOutcome:
        from ..analysis.polezero import pole_zero
        from ..analysis.transfer import TransferFunction
        from ..model import Model
        t0 = time.perf_counter()
        overrides = dict(self.fixed)
        overrides.update(zip(self.names, values))
        try:
            with warnings.catch_warnings():
                # a near cancellation is reported by `flexnet analyze` at that point;
                # thousands of worker warnings would bury the progress line
                warnings.simplefilter("ignore")
                model = Model(self.spec.resolve(overrides, source="--param"))
                res = pole_zero(model, self.port, self.count)
                rows = (_root_rows("pole", res.poles) + _root_rows("zero", res.zeros)
                        + _root_rows("natural", res.natural_frequencies))
                if self.response:
                    rows += self._response_rows(TransferFunction(model, res.port))
        except Exception as exc:  # noqa: BLE001 - any failure is this point's, the sweep goes on
            rows = [("error", 0, NAN, NAN, NAN, _message(exc))]
        return PointOutcome(number, tuple(values), tuple(rows), time.perf_counter() - t0)

    def _response_rows(self, G):
        rows = []
        for k, omega in enumerate(self.response):
            try:
                g = complex(G(1j * omega))
            except (ArithmeticError, ValueError, RuntimeError):  # singular at a pole
                g = complex(NAN, NAN)
            rows.append(("response", k, float(omega), g.real, g.imag, ""))
        return rows


def _message(exc) -> str:
    from ..errors import FlexnetError
    text = str(exc) if isinstance(exc, FlexnetError) else f"{type(exc).__name__}: {exc}"
    return " ".join(text.split())        # one line: every row of the table is one line
