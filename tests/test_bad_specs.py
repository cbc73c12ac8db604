"""The bad-spec corpus (tests/bad_specs/): every hostile or malformed input is a
SpecError in the library and `file:line:col: message` with exit code 2 from the CLI,
never a traceback, and fails fast within bounded memory."""
from __future__ import annotations

import math
import os
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import pytest
import yaml

import flexnet
from flexnet.cli import main
from flexnet.errors import SpecError
from flexnet.spec.yaml_loader import MAX_NODES

ROOT = Path(__file__).resolve().parents[1]
CORPUS = Path(__file__).resolve().parent / "bad_specs"
EXPECTED = yaml.safe_load((CORPUS / "expected.yaml").read_text())
CASES = sorted(EXPECTED)


def _fragments(case):
    msg = EXPECTED[case]["message"]
    return msg if isinstance(msg, list) else [msg]


def _line(case):
    if case == "billion_laughs":
        # line i of the bomb expands to 10^(i+1) nodes: the alias that trips
        # the limit is on line log10(MAX_NODES)
        return round(math.log10(MAX_NODES))
    return EXPECTED[case]["line"]


def _raise(path, stage):
    model = flexnet.load(path)
    if stage == "analyze":
        flexnet.analyze(model, count=2)
    return model


def test_corpus_is_complete():
    files = {p.stem for p in CORPUS.glob("*.yaml")} - {"expected"}
    assert files == set(EXPECTED), (files ^ set(EXPECTED))
    assert len(files) >= 40


@pytest.mark.parametrize("case", CASES)
def test_library_raises_spec_error_at_position(case):
    exp = EXPECTED[case]
    path = CORPUS / f"{case}.yaml"
    stage = exp.get("stage", "load")
    if stage == "analyze":
        flexnet.load(path)  # the spec itself is well formed; the analysis finds it
    with pytest.raises(SpecError) as info:
        _raise(path, stage)
    err = info.value
    for frag in _fragments(case):
        assert frag in err.message, str(err)
    assert err.file == str(path)
    assert err.line == _line(case), str(err)
    if exp["line"] is not None:
        assert err.col == exp["col"], str(err)


@pytest.mark.parametrize("case", CASES)
def test_cli_prints_file_line_col_and_exits_2(case, capsys):
    exp = EXPECTED[case]
    path = CORPUS / f"{case}.yaml"
    code = main(["analyze", str(path), "--count", "2"])
    out, err = capsys.readouterr()
    assert code == 2, err
    where = f"{path}:{_line(case)}:{exp['col']}: " if exp["line"] is not None else f"{path}: "
    assert err.startswith(where), err
    for frag in _fragments(case):
        assert frag in err
    assert "Traceback" not in err and out == ""


# -- files made here: big, binary, missing, not a file -------------------------
def _made(tmp_path, kind):
    p = tmp_path / f"{kind}.yaml"
    if kind == "missing":
        return p, "no such file", None
    if kind == "directory":
        p.mkdir()
        return p, "is a directory, not a spec file", None
    if kind == "huge":
        with open(p, "w") as fh:
            fh.write("name: big\n" + "# padding padding padding padding\n" * 70_000)
        return p, "file is too large", None
    if kind == "latin1":
        p.write_bytes("name: caf\u00e9\n".encode("latin-1") + b"nodes: {}\n")
        return p, "not valid UTF-8 text (byte 0xe9)", (1, 10)
    if kind == "binary":
        p.write_bytes(b"name: x\n\x00\x01\x02\xff\xfe")
        return p, "not valid UTF-8", (2, 4)
    if kind == "nul_character":
        p.write_bytes(b"name: x\nnodes:\x00 {}\n")
        return p, "character U+0000 is not allowed", (2, 7)
    if kind == "deep_nesting_100k":
        p.write_text("a: " + "[" * 100_000 + "]" * 100_000 + "\n")
        return p, "nesting deeper than 50 levels", (1, 53)  # the top mapping is level 1
    if kind == "wide_bomb":
        # 10 levels of 10-fold aliases: 10^10 nodes if expanded
        lines = ["l0: &l0 [x, x, x, x, x, x, x, x, x, x]"]
        lines += [f"l{i}: &l{i} [" + ", ".join([f"*l{i - 1}"] * 10) + "]" for i in range(1, 11)]
        p.write_text("\n".join(lines) + "\n")
        return p, "possible 'billion laughs' attack", None
    raise AssertionError(kind)


MADE = ["missing", "directory", "huge", "latin1", "binary", "nul_character",
        "deep_nesting_100k", "wide_bomb"]


@pytest.mark.parametrize("kind", MADE)
def test_generated_bad_files(kind, tmp_path, capsys):
    path, message, where = _made(tmp_path, kind)
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(SpecError) as info:
            flexnet.load(path)
        seconds = time.perf_counter() - t0
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    err = info.value
    assert message in err.message, str(err)
    if where is not None:
        assert (err.line, err.col) == where, str(err)
    # fail fast within bounded memory (the inputs are at most a few MB)
    assert seconds < 5.0 and peak < 64e6, (seconds, peak)
    code = main(["analyze", str(path)])
    _, stderr = capsys.readouterr()
    assert code == 2 and stderr.startswith(str(path)) and message in stderr
    assert "Traceback" not in stderr


def test_installed_command_reports_bad_spec_without_traceback():
    """One real process: the console script if installed, else the cli.py shim."""
    bad = CORPUS / "expr_import.yaml"
    exe = Path(sys.executable).with_name("flexnet")
    cmd = [str(exe)] if exe.exists() else [sys.executable, str(ROOT / "cli.py")]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run(cmd + ["analyze", str(bad)], capture_output=True, text=True,
                          env=env, cwd=ROOT, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"{bad}:6:38: attribute access is not allowed")
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_buckling_is_a_spec_error_from_set(capsys):
    """--set pushing the flexible frame's booms past buckling: exit 2 at the load."""
    spec = ROOT / "specs" / "membrane_flexible_frame.yaml"
    code = main(["analyze", str(spec), "--set", "T=10.5"])
    _, err = capsys.readouterr()
    assert code == 2
    assert err.startswith(f"{spec}:27:")       # boom_right_1's compression
    assert "above buckling" in err and "boom_left_2" in err
