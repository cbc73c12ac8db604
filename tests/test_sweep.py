"""Parameter sweeps: definitions, executors, durable output, resume, failures, patterns.

Expected values come from `flexnet analyze --set` (the sweep must reproduce it point by
point, whatever the executor), from the independent references in tests/reference (the
drawn patterns), and from the definitions themselves (grids, Latin hypercube strata).
"""
from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import flexnet
from flexnet.cli import main
from flexnet.errors import SpecError, UsageError
from flexnet.sweep import SweepDefinition, parse_axis
from flexnet.sweep.store import read_table
from reference import paper_models as ref

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"
HUB = SPECS / "hub_beams.yaml"
# pictures for a person to look at: $FLEXNET_SWEEP_FIGURES, else a fresh folder per run
FIGURES = Path(os.environ.get("FLEXNET_SWEEP_FIGURES")
               or __import__("tempfile").mkdtemp(prefix="flexnet_sweep_figures_"))
CLI = [sys.executable, "-c", "import sys; from flexnet.cli import main; sys.exit(main(sys.argv[1:]))"]


def run(args, capsys):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


# -- definitions ----------------------------------------------------------------------
def test_axis_forms():
    assert parse_axis("P1=0:2:5").grid() == (0.0, 0.5, 1.0, 1.5, 2.0)
    assert np.allclose(parse_axis("T=log:0.1:10:3").grid(), [0.1, 1.0, 10.0], rtol=1e-15)
    assert parse_axis("r=3,1,2").grid() == (3.0, 1.0, 2.0)
    assert parse_axis("r=2").grid() == (2.0,)


@pytest.mark.parametrize("text, needle", [
    ("P1", "NAME=START:STOP:N"), ("P1=a:2:3", "'a' is not a number"),
    ("P1=0:1:x", "whole number"), ("P1=0:1:0", "at least 1"), ("T=log:0:1:3", "positive"),
    ("r=1,1", "listed twice"), ("r=1,inf", "finite"), ("P1=0:1:2:3", "START:STOP:N"),
])
def test_axis_errors(text, needle):
    with pytest.raises(UsageError, match=needle):
        parse_axis(text)


def test_product_order_first_axis_slowest():
    d = SweepDefinition((parse_axis("a=1,2"), parse_axis("b=10,20,30")))
    assert d.points_list() == [(1, 10), (1, 20), (1, 30), (2, 10), (2, 20), (2, 30)]


def test_lhs_strata_and_reproducibility():
    axes = (parse_axis("a=0:1"), parse_axis("b=log:1:100"))
    d = SweepDefinition(axes, "lhs", 20, seed=7)
    pts = np.array(d.points_list())
    # one point in each of the 20 strata of every axis (log strata for the log axis)
    assert sorted(np.floor(pts[:, 0] * 20).astype(int)) == list(range(20))
    assert sorted(np.floor(np.log10(pts[:, 1]) / 2 * 20).astype(int)) == list(range(20))
    assert d.points_list() == SweepDefinition(axes, "lhs", 20, seed=7).points_list()
    assert d.points_list() != SweepDefinition(axes, "lhs", 20, seed=8).points_list()
    r = np.array(SweepDefinition(axes, "random", 50, seed=1).points_list())
    assert (r[:, 0] >= 0).all() and (r[:, 0] < 1).all() and (r[:, 1] >= 1).all() and (r[:, 1] < 100).all()


def test_definition_errors():
    with pytest.raises(UsageError, match="cannot be sampled"):
        SweepDefinition((parse_axis("a=1,2"),), "lhs", 5)
    with pytest.raises(UsageError, match="needs --points"):
        SweepDefinition((parse_axis("a=0:1"),), "random")
    with pytest.raises(UsageError, match="needs a count"):
        SweepDefinition((parse_axis("a=0:1"),)).points_list()


# -- per point: the same as `flexnet analyze --set`, with every executor ------------------
HUB_POINTS = ["P1=0,1.5", "P2=0.5,2"]
COUNT = 4


def _analyze(capsys, P1, P2):
    code, out, err = run(["analyze", HUB, "--json", "--count", COUNT, "--set", f"P1={P1!r}",
                          "--set", f"P2={P2!r}"], capsys)
    assert code == 0, err
    data = json.loads(out)
    expand = lambda ms: [m["omega"] for m in ms for _ in range(m["multiplicity"])]
    return expand(data["poles"]), expand(data["zeros"])


@pytest.fixture(scope="module")
def serial_hub():
    return flexnet.sweep(HUB, HUB_POINTS, count=COUNT, executor="serial")


def test_sweep_matches_analyze_point_by_point(serial_hub, capsys):
    assert len(serial_hub) == 4 and not serial_hub.failed
    assert [tuple(p.params.values()) for p in serial_hub] == [(0, .5), (0, 2), (1.5, .5), (1.5, 2)]
    for p in serial_hub:
        poles, zeros = _analyze(capsys, p.params["P1"], p.params["P2"])
        assert list(p.poles) == poles and list(p.zeros) == zeros      # bit for bit
        assert all(s.real == 0.0 and s.imag == w for s, w in zip(p.roots["pole"], p.poles))
        assert len(p.natural) >= COUNT


def test_processes_executor_identical(serial_hub):
    res = flexnet.sweep(HUB, HUB_POINTS, count=COUNT, executor="processes", workers=2)
    assert res.rows == serial_hub.rows


@pytest.fixture(scope="module")
def dask_cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        yield cluster


def test_dask_executor_identical(serial_hub, dask_cluster):
    from distributed import Client
    assert dask_cluster.scheduler_address.startswith("tcp://127.0.0.1:")
    with Client(dask_cluster) as client:
        res = flexnet.sweep(HUB, HUB_POINTS, count=COUNT, executor=client.get_executor())
    assert res.rows == serial_hub.rows


def test_cli_dask_scheduler_address(serial_hub, dask_cluster, tmp_path, capsys):
    out = tmp_path / "d.csv"
    code, _, err = run(["sweep", HUB, *sum((["--param", p] for p in HUB_POINTS), []),
                        "--count", COUNT, "--executor", "dask",
                        "--scheduler", dask_cluster.scheduler_address, "--out", out], capsys)
    assert code == 0, err
    assert read_table(out)[1] == serial_hub.rows


# -- output, overwrite protection, parquet -------------------------------------------------
def test_csv_round_trip_and_overwrite_protection(serial_hub, tmp_path, capsys):
    out = tmp_path / "s.csv"
    args = ["sweep", HUB, "--param", "P1=0,1.5", "--param", "P2=0.5,2", "--count", COUNT,
            "--out", out, "--executor", "serial"]
    assert run(args, capsys)[0] == 0
    cols, rows = read_table(out)
    assert cols == ("P1", "P2", "point", "kind", "index", "omega", "re", "im", "message")
    assert rows == serial_hub.rows
    kinds = [r[3] for r in rows if r[2] == 0]
    assert kinds[:2 * COUNT] == ["pole"] * COUNT + ["zero"] * COUNT
    assert [r[4] for r in rows if r[2] == 0 and r[3] == "zero"] == list(range(COUNT))
    before = out.read_bytes()
    code, _, err = run(args, capsys)
    assert code == 2 and "--resume" in err and "--force" in err
    assert out.read_bytes() == before
    assert run(args + ["--force"], capsys)[0] == 0 and out.read_bytes() == before


def test_parquet_output(serial_hub, tmp_path):
    pytest.importorskip("pyarrow")
    res = flexnet.sweep(HUB, HUB_POINTS, count=COUNT, executor="serial",
                        out=tmp_path / "s.parquet")
    assert not (tmp_path / "s.parquet.journal.csv").exists()
    assert flexnet.sweep.read(tmp_path / "s.parquet").rows == serial_hub.rows == res.rows


def test_response_rows_are_G_on_the_grid(tmp_path):
    res = flexnet.sweep(HUB, ["P1=1"], count=2, response="0.5,2,10", executor="serial")
    (p,) = res.points
    G = flexnet.TransferFunction(flexnet.load(HUB, {"P1": 1.0}), "hub")
    assert [w for w, _ in p.response] == [0.5, 2.0, 10.0]
    for w, g in p.response:
        assert g == complex(G(1j * w))


# -- a failing point -----------------------------------------------------------------------
def test_buckled_point_gives_an_error_row_and_the_rest_is_computed(tmp_path, capsys):
    out = tmp_path / "f.csv"
    T_buckled = 1.05 * math.pi ** 2
    code, _, err = run(["sweep", SPECS / "membrane_flexible_frame.yaml", "--param",
                        f"T=2,{T_buckled!r},5", "--count", 2, "--out", out, "--quiet"], capsys)
    assert code == 1
    res = flexnet.sweep.read(out)
    by_T = {p.params["T"]: p for p in res}
    assert by_T[T_buckled].failed and "buckling" in by_T[T_buckled].error
    rows = [r for r in res.rows if r[0] == T_buckled]
    assert [r[2] for r in rows] == ["error"] and math.isnan(rows[0][4])   # (T, point, kind, index, omega, ...)
    for T in (2.0, 5.0):
        assert not by_T[T].failed
        assert np.allclose(by_T[T].poles[1:], ref.flexible_frame_poles(0.2, 0.2, T, 1), rtol=1e-10)
        assert np.allclose(by_T[T].zeros, ref.flexible_frame_zeros(0.2, 0.2, T, 2), rtol=1e-10)


# -- interruption and resume ----------------------------------------------------------------
# enough points that the signal always lands mid-sweep, even on an idle fast machine
RESUME_POINTS = 40
RESUME_ARGS = ["--param", f"P1=0:2:{RESUME_POINTS}", "--count", "4"]


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref") / "full.csv"
    assert main(["sweep", str(HUB), *RESUME_ARGS, "--out", str(out), "--quiet",
                 "--executor", "serial"]) == 0
    return out.read_bytes()


def _points_in(path):
    if not path.exists():
        return 0
    return len({r[1] for r in read_table(path)[1]})      # (P1, point, ...)


@pytest.mark.parametrize("sig, executor", [(signal.SIGKILL, "serial"),
                                           (signal.SIGINT, "processes")])
def test_killed_sweep_resumes_to_the_same_file(sig, executor, uninterrupted, tmp_path):
    out = tmp_path / "k.csv"
    cmd = CLI + ["sweep", str(HUB), *RESUME_ARGS, "--out", str(out), "--quiet",
                 "--executor", executor, "--workers", "2"]
    # a background job of a non-interactive shell (as CI may be) inherits SIGINT
    # ignored, and Python then never raises KeyboardInterrupt: give the child the
    # default disposition, as a terminal would
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 30
        while _points_in(out) < 4 and time.monotonic() < deadline:
            time.sleep(0.05)
        os.kill(proc.pid, sig)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    if sig == signal.SIGINT:
        assert proc.returncode == 130 and b"--resume" in err
    else:
        assert proc.returncode == -signal.SIGKILL
    # what the killed run left: whole lines, whole points, each equal to the reference's
    text = out.read_bytes()
    assert text.endswith(b"\n")
    partial = read_table(out)[1]
    done = {r[1] for r in partial}
    assert 4 <= len(done) < RESUME_POINTS
    reference = [r for r in read_table_bytes(uninterrupted, tmp_path) if r[1] in done]
    assert sorted(partial, key=lambda r: r[1]) == sorted(reference, key=lambda r: r[1])
    # resume computes only the rest and gives the uninterrupted file exactly
    assert main(["sweep", str(HUB), *RESUME_ARGS, "--out", str(out), "--quiet",
                 "--resume", "--executor", "serial"]) == 0
    assert out.read_bytes() == uninterrupted


def read_table_bytes(data, tmp_path):
    p = tmp_path / "ref_copy.csv"
    p.write_bytes(data)
    return read_table(p)[1]


def test_resume_skips_finished_points(tmp_path, monkeypatch):
    out = tmp_path / "r.csv"
    flexnet.sweep(HUB, ["P1=0,1"], count=2, executor="serial", out=out)
    calls = []
    from flexnet.sweep import point
    original = point.PointTask.__call__
    monkeypatch.setattr(point.PointTask, "__call__",
                        lambda self, n, v: calls.append(v) or original(self, n, v))
    res = flexnet.sweep(HUB, ["P1=0,1,2"], count=2, executor="serial", out=out, resume=True)
    assert calls == [(2.0,)] and len(res) == 3
    with pytest.raises(UsageError, match="different sweep"):
        flexnet.sweep(HUB, ["P2=1"], count=2, executor="serial", out=out, resume=True)


def test_truncated_last_line_is_dropped_on_resume(tmp_path):
    out = tmp_path / "t.csv"
    flexnet.sweep(HUB, ["P1=0,1"], count=2, executor="serial", out=out)
    full = out.read_bytes()
    lines = full.splitlines(keepends=True)
    # simulate a torn final write: the last point's rows removed, half a line left
    second = [i for i, l in enumerate(lines) if l.startswith(b"1.0,")][0]
    out.write_bytes(b"".join(lines[:second]) + lines[second][:7])
    flexnet.sweep(HUB, ["P1=0,1"], count=2, executor="serial", out=out, resume=True)
    assert out.read_bytes() == full


# -- the sweep block of a spec ----------------------------------------------------------------
BLOCK = """
sweep:
  parameters:
    P1: [0, 1]
    P2: {start: 0.5, stop: 2, n: 2, scale: log}
  count: 3
"""


def test_sweep_block_has_the_meaning_of_param(tmp_path):
    spec = tmp_path / "hub.yaml"
    spec.write_text(HUB.read_text() + BLOCK)
    a = flexnet.sweep(spec, executor="serial")
    b = flexnet.sweep(spec, ["P1=0,1", "P2=log:0.5:2:2"], count=3, executor="serial")
    assert a.rows == b.rows and len(a) == 4


@pytest.mark.parametrize("block, line, col, needle", [
    ("sweep:\n  parameters:\n    P3: [1, 2]\n", 2, 5, "'P3' is not a parameter"),
    ("sweep:\n  parameters:\n    R: [1, 2]\n", 2, 5, "derived"),
    ("sweep:\n  parameters:\n    P1: 0:1:0\n", 2, 9, "at least 1"),
    ("sweep:\n  parameters:\n    P1: [0, true]\n", 2, 13, "must be a number"),
    ("sweep:\n  parameter:\n    P1: [0]\n", 1, 3, "unknown key 'parameter'"),
    ("sweep:\n  parameters:\n    P1: {start: 0, stop: 1, n: 2, scale: ln}\n", 2, 42, "linear or log"),
    ("sweep:\n  parameters: {P1: [0]}\n  sample: sobol\n", 2, 11, "random, lhs"),
])
def test_sweep_block_errors_name_file_line_col(tmp_path, block, line, col, needle):
    spec = tmp_path / "hub.yaml"
    text = HUB.read_text()
    spec.write_text(text + block)
    first = text.count("\n") + 1              # the block's first line
    with pytest.raises(SpecError, match=needle) as exc:
        flexnet.sweep(spec, executor="serial")
    assert (exc.value.file, exc.value.line, exc.value.col) == (str(spec), first + line, col)


@pytest.mark.parametrize("extra, needle", [
    (["--param", "P9=1,2"], "unknown parameter 'P9'"),
    (["--param", "R=1,2"], "derived"),
    (["--param", "P1=1,2", "--set", "P1=3"], "both swept"),
    (["--param", "P1=0:1"], "needs a count"),
    (["--param", "P1=0:1", "--sample", "lhs"], "needs --points"),
    (["--param", "P1=0:1:2", "--points", "3"], "--points is for --sample"),
    (["--param", "P1=0:1:2", "--port", "nope"], "unknown port"),
    ([], "no sweep parameters"),
])
def test_cli_usage_errors_exit_2(extra, needle, tmp_path, capsys):
    code, _, err = run(["sweep", HUB, *extra, "--out", tmp_path / "u.csv"], capsys)
    assert code == 2 and needle in err and "Traceback" not in err
    assert not (tmp_path / "u.csv").exists()


# -- pattern pictures: the paper's Figs. 2, 5 and 7 -------------------------------------------
def _drawn(ax):
    """gid -> list of (x, omega) drawn as markers."""
    return {c.get_gid(): [tuple(xy) for xy in c.get_offsets()] for c in ax.collections
            if c.get_gid()}


def _check_pattern(ax, res, x, by, reference):
    drawn = _drawn(ax)
    for p in res:
        label = ", ".join(f"{n} = {p.params[n]:g}" for n in by)
        poles, zeros = reference(p.params)
        for kind, expected in (("pole", poles), ("zero", zeros)):
            got = sorted(w for (xv, w) in drawn[f"{kind}|{label}"] if xv == p.params[x])
            assert np.allclose(got, sorted(expected), rtol=1e-9, atol=1e-12), (kind, p.params)


def _figure(res, name, **options):
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure
    fig = Figure(figsize=(7, 5), layout="constrained")
    ax = fig.subplots()
    res.plot(ax=ax, **options)
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURES / name, dpi=100)
    assert (FIGURES / name).stat().st_size > 10_000
    return ax


def test_fig2_hub_beams_pattern_against_P1_and_P2():
    n = 3
    res = flexnet.sweep(HUB, ["P1=0:2:4", "P2=0.5,2"], count=n, executor="processes", workers=2)
    ax = _figure(res, "fig2_hub_beams.png")
    _check_pattern(ax, res, "P1", ("P2",), lambda q: ([0.0] + ref.hub_beams_poles(q["P1"], q["P2"], n - 1),
                                                      ref.hub_beams_zeros(n)))
    assert len(ax.get_lines()) >= 2 * n * 2           # loci: one per root index and P2 value
    _figure(res, "fig2_hub_beams_cases.png", x="point")


def test_fig5_rigid_frame_pattern_against_r(tmp_path, capsys):
    n = 4
    out = tmp_path / "fig5.csv"
    png = FIGURES / "fig5_rigid_frame.png"
    FIGURES.mkdir(parents=True, exist_ok=True)
    pytest.importorskip("matplotlib")
    code, _, err = run(["sweep", SPECS / "membrane_rigid_frame.yaml", "--param", "r=log:0.1:10:5",
                        "--count", n, "--out", out, "--quiet", "--plot", tmp_path / "direct.png"],
                       capsys)
    assert code == 0, err
    assert (tmp_path / "direct.png").exists()
    code, _, err = run(["plot", out, "--out", png, "--force"], capsys)
    assert code == 0, err
    assert png.stat().st_size > 10_000
    res = flexnet.sweep.read(out)
    ax = _figure(res, "fig5_rigid_frame.png")
    _check_pattern(ax, res, "r", (), lambda q: ([0.0] + ref.rigid_frame_poles(q["r"], n - 1),
                                                ref.rigid_frame_zeros(n)))


def test_fig7_flexible_frame_pattern_against_T_near_buckling():
    n = 2
    Ts = "0.5,2,8,9.5"
    res = flexnet.sweep(SPECS / "membrane_flexible_frame.yaml", [f"T={Ts}"], count=n,
                        executor="processes", workers=2)
    ax = _figure(res, "fig7_flexible_frame.png")
    _check_pattern(ax, res, "T", (), lambda q: (
        [0.0] + ref.flexible_frame_poles(0.2, 0.2, q["T"], n - 1),
        ref.flexible_frame_zeros(0.2, 0.2, q["T"], n)))
    low = [p.zeros[0] for p in sorted(res, key=lambda p: p.params["T"])]
    assert all(a > b for a, b in zip(low, low[1:]))  # the lowest zero falls toward 0 near pi^2


def test_locus_plot_of_a_two_parameter_sweep(serial_hub):
    ax = _figure(serial_hub, "locus_hub_beams.png", kind="locus")
    # one line per (P2 value, kind, root index), through the roots s = i omega as P1 varies
    lines = [l for l in ax.get_lines() if l.get_marker() not in (None, "None", "")]
    assert len(lines) == 2 * 2 * COUNT
    expected = {tuple(sorted([p.poles[k] for p in serial_hub if p.params["P2"] == P2]))
                for P2 in (0.5, 2.0) for k in range(COUNT)}
    drawn = {tuple(sorted(l.get_ydata())) for l in lines if l.get_linestyle() == "-"}
    assert drawn == expected
