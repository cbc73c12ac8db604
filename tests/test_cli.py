"""The command line: output formats, exit codes, errors without tracebacks."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from flexnet.cli import main

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"


def run(args, capsys):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_analyze_json_has_the_fixed_interface(capsys):
    code, out, err = run(["analyze", SPECS / "hub_beams.yaml", "--json", "--count", "4"], capsys)
    assert code == 0, err
    data = json.loads(out)
    for key in ("poles", "zeros", "natural_frequencies"):
        assert isinstance(data[key], list)
    assert len(data["poles"]) == 4 and len(data["zeros"]) == 4
    assert data["poles"][0] == {"omega": 0.0, "multiplicity": 1}
    assert all(set(p) == {"omega", "multiplicity"} for p in data["poles"])
    assert all("participation" in n for n in data["natural_frequencies"])
    omegas = [p["omega"] for p in data["poles"]]
    assert omegas == sorted(omegas)


def test_set_and_port_options(capsys):
    code, out, _ = run(["analyze", SPECS / "hub_beams.yaml", "--json", "--set", "P1=0",
                        "--set", "P2=2", "--port", "hub"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["parameters"]["P1"] == 0.0 and data["parameters"]["P2"] == 2.0


def test_table_output(capsys):
    code, out, _ = run(["analyze", SPECS / "triangle_truss.yaml", "--port", "pitch"], capsys)
    assert code == 0
    assert "pole omega" in out and "zero omega" in out and "factorizations" in out


@pytest.mark.parametrize("args, needle", [
    (["analyze", "SPEC", "--set", "P3=1"], "unknown parameter 'P3'"),
    (["analyze", "SPEC", "--set", "P1=abc"], "'abc' is not a number"),
    (["analyze", "SPEC", "--set", "P1"], "NAME=VALUE"),
    (["analyze", "SPEC", "--port", "nope"], "unknown port 'nope'"),
    (["analyze", "SPEC", "--count", "0"], "at least 1"),
    (["analyze", "SPEC", "--count", "x"], "whole number"),
    (["analyze"], "required"),
    (["frobnicate"], "invalid choice"),
])
def test_usage_errors_exit_2(args, needle, capsys):
    args = [str(SPECS / "hub_beams.yaml") if a == "SPEC" else a for a in args]
    code, out, err = run(args, capsys)
    assert code == 2
    assert needle in err
    assert "Traceback" not in err


def test_negative_radius_from_set_names_the_parameter(capsys):
    code, _, err = run(["analyze", SPECS / "hub_beams.yaml", "--set", "P1=-1"], capsys)
    assert code == 2
    assert "hub_beams.yaml:" in err and "P1 = -1" in err and "radius" in err


def test_spec_error_has_file_line_col(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("nodes:\n  a: [0, 0]\nelements:\n  e: {kind: beem, nodes: [a, a]}\n")
    code, _, err = run(["analyze", bad], capsys)
    assert code == 2
    assert err.startswith(f"{bad}:4:")
    assert "did you mean 'beam'" in err


def test_missing_file(tmp_path, capsys):
    code, _, err = run(["analyze", tmp_path / "nope.yaml"], capsys)
    assert code == 2 and "no such file" in err


def test_console_script_and_shim_run():
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, str(ROOT / "cli.py"), "analyze",
                           str(SPECS / "membrane_rigid_frame.yaml"), "--json", "--count", "2"],
                          capture_output=True, text=True, env=env, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["zeros"][0]["omega"] == pytest.approx(3.141592653589793,
                                                                         rel=1e-12)
