"""Export to python-control (optional extra ``control``, python-control >= 0.10).

* :func:`to_frd` - ``control.frd`` of an exact :class:`FrequencyResponse`;
* :func:`to_ss`, :func:`to_zpk` - ``control.ss`` / ``control.zpk`` of a
  :class:`ReducedModel`;
* :func:`to_pole_zero_data` - ``control.PoleZeroData`` of exact poles and
  zeros (a :class:`PoleZero`: each ``omega`` as the pair ``+-i omega`` with its
  multiplicity, a rigid pole as a double pole at 0) or of a reduced model.
"""
from __future__ import annotations

import numpy as np


def _control():
    try:
        import control
    except ImportError:
        from ..errors import UsageError
        raise UsageError("python-control export needs the 'control' package: "
                         "pip install 'flexnet[control]'") from None
    return control


def _name(text):
    return "".join(ch if ch.isalnum() or ch == "_" else "_" for ch in text) or None


def to_frd(response):
    """``control.FrequencyResponseData`` of an exact response (exact poles on the grid
    are dropped: an FRD holds finite values)."""
    ct = _control()
    ok = np.isfinite(response.G)
    return ct.frd(np.asarray(response.G)[ok], np.asarray(response.omega)[ok],
                  name=_name(f"{response.name}_{response.port}"))


def to_ss(reduced):
    """``control.StateSpace`` of a reduced-order model."""
    ct = _control()
    return ct.ss(reduced.A, reduced.B, reduced.C, reduced.D,
                 name=_name(f"{reduced.name}_{reduced.method}{reduced.modes}"))


def to_zpk(reduced):
    """``control.TransferFunction`` built by ``control.zpk`` from the model's zeros,
    poles and gain."""
    ct = _control()
    return ct.zpk(np.asarray(reduced.zeros), np.asarray(reduced.poles), float(reduced.gain),
                  name=_name(f"{reduced.name}_{reduced.method}{reduced.modes}_zpk"))


def _axis_roots(modes):
    out = []
    for m in modes:
        if m.omega == 0.0:
            out += [0j, 0j] * m.multiplicity
        else:
            out += [1j * m.omega, -1j * m.omega] * m.multiplicity
    return np.array(out, complex)


def to_pole_zero_data(result):
    """``control.PoleZeroData`` of exact poles and zeros (a PoleZero) or of a reduced model."""
    ct = _control()
    if hasattr(result, "A"):
        return ct.PoleZeroData(np.asarray(result.poles), np.asarray(result.zeros),
                               sysname=_name(f"{result.name}_{result.method}{result.modes}"))
    return ct.PoleZeroData(_axis_roots(result.poles), _axis_roots(result.zeros),
                           sysname=_name(f"port_{result.port}"))
