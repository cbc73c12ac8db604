"""Parameter sweeps: definitions, one loop over any Executor, durable tables, pattern plots.

``flexnet.sweep(spec, params, ...)`` runs a sweep (this package is callable:
calling it calls :func:`flexnet.sweep.run.sweep`), and
``flexnet.sweep.read(path)`` loads a saved table.  Command line:
``flexnet sweep SPEC --param NAME=START:STOP:N ... --out FILE``.
"""
from __future__ import annotations

import sys
import types

from .definition import Axis, SweepDefinition, parse_axis
from .result import PointResult, SweepResult
from .run import SweepIncomplete, sweep

read = SweepResult.read

__all__ = ["sweep", "read", "SweepResult", "PointResult", "SweepDefinition", "Axis",
           "parse_axis", "SweepIncomplete"]


class _CallablePackage(types.ModuleType):
    # `flexnet.sweep(...)` is the function and `flexnet.sweep.SweepResult` the
    # package's contents: one name, no shadowing of the subpackage by a function
    def __call__(self, *args, **kwargs):
        return sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallablePackage
