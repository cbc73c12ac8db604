"""Nothing lost: atomic writes, output paths checked before work, the spec never
modified; CLI argument errors are usage errors with exit code 2."""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import pytest

from flexnet.cli import main
from flexnet.errors import UsageError
from flexnet.io import atomic_write, check_output_path

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"


# -- the atomic writer -----------------------------------------------------------
def test_atomic_write_text_bytes_and_callable(tmp_path):
    p = tmp_path / "out.txt"
    assert atomic_write(p, "omega = 1\n") == str(p)
    assert p.read_text() == "omega = 1\n"
    atomic_write(p, b"\x00\x01", force=True)
    assert p.read_bytes() == b"\x00\x01"
    atomic_write(p, lambda fh: fh.write(b"abc"), force=True)
    assert p.read_bytes() == b"abc"
    assert sorted(os.listdir(tmp_path)) == ["out.txt"]   # no temporary left behind


def test_existing_file_is_never_overwritten_without_force(tmp_path):
    p = tmp_path / "result.json"
    p.write_text("precious")
    with pytest.raises(UsageError, match="already exists.*--force"):
        atomic_write(p, "new")
    assert p.read_text() == "precious"
    with pytest.raises(UsageError, match="--resume"):
        check_output_path(p, force=False, option="--force or --resume")


def test_missing_directory_and_directory_target(tmp_path):
    with pytest.raises(UsageError, match="does not exist"):
        check_output_path(tmp_path / "no" / "such" / "out.csv")
    with pytest.raises(UsageError, match="is a directory"):
        check_output_path(tmp_path, force=True)
    with pytest.raises(UsageError, match="empty"):
        check_output_path("")


def test_failure_while_writing_keeps_the_old_file(tmp_path):
    p = tmp_path / "table.csv"
    p.write_text("old,complete\n")

    def boom(fh):
        fh.write(b"half a ")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(p, boom, force=True)
    assert p.read_text() == "old,complete\n"
    assert sorted(os.listdir(tmp_path)) == ["table.csv"]


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="root ignores permissions")
def test_unwritable_directory(tmp_path):
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o500)
    try:
        with pytest.raises(UsageError, match="not writable"):
            check_output_path(d / "x.txt")
    finally:
        d.chmod(0o700)


# -- the spec is never modified ----------------------------------------------------
def test_spec_file_is_never_modified(tmp_path, capsys):
    spec = tmp_path / "hub.yaml"
    spec.write_bytes((SPECS / "hub_beams.yaml").read_bytes())
    before = hashlib.sha256(spec.read_bytes()).hexdigest()
    mtime = spec.stat().st_mtime_ns
    assert main(["analyze", str(spec), "--count", "3", "--set", "P1=0.5", "--json"]) == 0
    assert main(["analyze", str(spec), "--set", "P1=-1"]) == 2
    capsys.readouterr()
    assert hashlib.sha256(spec.read_bytes()).hexdigest() == before
    assert spec.stat().st_mtime_ns == mtime
    assert sorted(os.listdir(tmp_path)) == ["hub.yaml"]   # and nothing written beside it


# -- CLI argument errors -------------------------------------------------------------
RANGED = """\
parameters:
  k: {default: 1.0, min: 0.5, max: 2}
dofs: [uy, rz]
nodes:
  a: [0, 0]
  b: [1, 0]
elements:
  e: {kind: beam, nodes: [a, b], EI: k, mass: 1}
supports:
  a: clamped
ports:
  tip: {actuator: {node: b, dof: uy}}
"""


@pytest.mark.parametrize("extra, needle", [
    (["--set", "kk=1"], "unknown parameter 'kk'"),
    (["--set", "k=one"], "'one' is not a number"),
    (["--set", "k=nan"], "must be finite"),
    (["--set", "k=inf"], "must be finite"),
    (["--set", "k=1", "--set", "k=1.5"], "given twice"),
    (["--set", "=1"], "NAME=VALUE"),
    (["--set", "k=3"], "above the maximum 2"),
    (["--set", "k=0.1"], "below the minimum 0.5"),
    (["--port", "tipp"], "unknown port 'tipp'; the spec defines: tip"),
    (["--count", "-3"], "at least 1"),
    (["--count", "1e3"], "whole number"),
    (["--bogus"], "unrecognized arguments"),
])
def test_bad_arguments_are_usage_errors(extra, needle, tmp_path, capsys):
    spec = tmp_path / "ranged.yaml"
    spec.write_text(RANGED)
    code = main(["analyze", str(spec)] + extra)
    out, err = capsys.readouterr()
    assert code == 2, err
    assert needle in err
    assert "usage:" in err and "Traceback" not in err and out == ""
