"""flexnet: exact pole-zero models of flexible structures.

Typical use::

    import flexnet
    model = flexnet.load("specs/hub_beams.yaml", {"P1": 0.5})
    result = flexnet.analyze(model, port="hub", count=10)
    G = flexnet.TransferFunction(model, "hub")
    G(0.3j)
"""
from __future__ import annotations

from .analysis.polezero import Mode, PoleZero, pole_zero
from .analysis.transfer import TransferFunction
from .errors import AnalysisError, FlexnetError, SpecError, UsageError
from .model import Model
from .roots.spectrum import Spectrum
from .spec import read_spec, read_spec_text
from . import sweep  # callable: flexnet.sweep(spec, params, ...) -> SweepResult

__version__ = "0.1.0"


def load(path, overrides=None) -> Model:
    """Read a spec file, apply parameter ``overrides`` and build the model.

    Parameters
    ----------
    path : str or path-like
        The YAML spec.
    overrides : mapping of str to float, optional
        Parameter values replacing the spec's defaults (like ``--set``).

    Returns
    -------
    Model
    """
    return Model(read_spec(path).resolve(overrides))


def analyze(model: Model, port: str | None = None, count: int = 10) -> PoleZero:
    """Exact poles, zeros and natural frequencies of a colocated port.

    See :func:`flexnet.analysis.polezero.pole_zero`.
    """
    return pole_zero(model, port, count)


def natural_frequencies(model: Model, count: int = 10):
    """The lowest ``count`` natural frequencies of the free structure.

    Returns
    -------
    list of Mode
        Ascending, with multiplicity (rigid-body modes and mechanisms at 0).
    """
    spectrum = Spectrum(model.system())
    return [Mode(r.omega, r.multiplicity) for r in spectrum.first(count)]


__all__ = ["sweep", "load", "analyze", "natural_frequencies", "read_spec", "read_spec_text", "Model",
           "PoleZero", "Mode", "TransferFunction", "Spectrum", "FlexnetError", "SpecError",
           "UsageError", "AnalysisError"]
