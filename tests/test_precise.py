"""The high-precision path (flexnet.roots.precise) where double precision cannot decide.

Reference: the rigid frame's characteristic equation (derived in
tests/reference/DERIVATIONS.md, Eqs. 8-13 corrected)
(r/3) l^2 sin l + sin l - l cos l = 0 for the poles and sin l = 0 for the
zeros, evaluated in mpmath at 60 digits.
"""
from __future__ import annotations

import json
import warnings
from pathlib import Path

import mpmath as mp
import pytest

import flexnet
from flexnet.analysis.polezero import pole_zero
from flexnet.cli import main
from flexnet.errors import AnalysisError, PrecisionWarning
from flexnet.roots.precise import refine

SPEC = Path(__file__).resolve().parents[1] / "specs" / "membrane_rigid_frame.yaml"


def frame_pole(model, n):
    """The n-th flexible pole at 60 digits, for the frame inertia the model holds."""
    J = next(e for e in model.elements if e.kind == "rigid_body").mass_matrix.max()
    with mp.workdps(60):
        r = 3 * mp.mpf(float(J)) / 2   # J = r * 2/3 (a = rho0 = l = 1)
        f = lambda l: (r / 3) * l * l * mp.sin(l) + mp.sin(l) - l * mp.cos(l)  # noqa: E731
        return mp.findroot(f, n * mp.pi + 3 / (r * n * mp.pi))


def test_double_precision_cannot_decide_r_1e12():
    model = flexnet.load(SPEC, {"r": 1e12})
    # poles at k pi + ~3e-13 relative: in double precision every one cancels
    # against a zero k pi; flexnet says so instead of reporting no poles (or hanging)
    with pytest.raises(AnalysisError, match="high-precision"):
        flexnet.analyze(model, count=2)


def test_high_precision_decides_r_1e12():
    model = flexnet.load(SPEC, {"r": 1e12})
    res = pole_zero(model, count=2, precision="high", dps=40)
    assert [m.omega for m in res.poles][0] == 0.0
    with mp.workdps(60):
        for n, (p, z) in enumerate(zip(res.poles[1:], res.zeros), start=1):
            want = frame_pole(model, n)
            assert abs(mp.mpf(p.omega) - want) / want < 1e-15   # the double of a 40-digit root
            assert z.omega == pytest.approx(float(n * mp.pi), rel=1e-15)
            sep = (want - n * mp.pi) / want
            assert 1e-14 < sep < 1e-12   # distinct, far below double precision's 1e-9 match
    # the 40-digit roots themselves, and the cancellation of the symmetric mode
    ref = refine(model, omega=float(mp.pi), dps=40)
    with mp.workdps(60):
        want = frame_pole(model, 1)
        events = ref.events
        assert [(e.free, e.held) for e in events] == [(1, 2), (1, 0)]
        assert abs(events[0].omega - mp.pi) / mp.pi < mp.mpf(10) ** -35
        assert abs(events[1].omega - want) / want < mp.mpf(10) ** -35
        assert events[0].cancelled == 1 and events[0].zero == 1 and events[1].pole == 1
    assert ref.error < 1e-35


def test_precision_warning_names_the_roots():
    # r = 3e7: first pole ~ 1e-8 relative from pi, inside the warning band (1e-9, 1e-7)
    model = flexnet.load(SPEC, {"r": 3e7})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        flexnet.analyze(model, count=2)
    msgs = [str(w.message) for w in caught if issubclass(w.category, PrecisionWarning)]
    assert msgs and "3.14159265" in msgs[0] and "high-precision" in msgs[0]
    res = pole_zero(model, count=2, precision="high")
    with mp.workdps(60):
        want = frame_pole(model, 1)
        assert abs(mp.mpf(res.poles[1].omega) - want) / want < 1e-15
    assert res.zeros[0].omega == pytest.approx(float(mp.pi), rel=1e-15)


def test_cli_precision_high(capsys):
    assert main(["analyze", str(SPEC), "--set", "r=1e12", "--count", "1", "--json",
                 "--precision", "high", "--dps", "30"]) == 0
    out = json.loads(capsys.readouterr().out)
    poles = [p["omega"] for p in out["poles"]]
    assert poles[0] == 0 and out["zeros"][0]["omega"] == pytest.approx(float(mp.pi), rel=1e-15)
    assert main(["analyze", str(SPEC), "--precision", "quad"]) == 2
