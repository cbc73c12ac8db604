"""Sweep throughput: serial vs processes vs a local Dask cluster, same points, same rows.

    python benchmarks/bench_sweep.py                 # 1000 points of hub_beams, 10 poles + 10 zeros
    python benchmarks/bench_sweep.py --points 200 --workers 2

Prints points per second, the speed-up over serial and the speed-up per worker
(parallel efficiency); checks that every executor wrote the same rows.  Also
measures what a point spends building its Model (the part a cache could save).
"""
from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import flexnet
from flexnet.analysis.polezero import pole_zero
from flexnet.model import Model

HUB = Path(__file__).resolve().parents[1] / "specs" / "hub_beams.yaml"


def grid(points):
    n1 = max(1, int(round(math.sqrt(points * 1.6))))
    n2 = max(1, points // n1)
    return [f"P1=0:2:{n1}", f"P2=log:0.25:4:{n2}"], n1 * n2


def model_share(count, n=20):
    spec = flexnet.read_spec(HUB)
    build = total = 0.0
    for i in range(n):
        t0 = time.perf_counter()
        m = Model(spec.resolve({"P1": 0.1 * i, "P2": 1.0}))
        t1 = time.perf_counter()
        pole_zero(m, None, count)
        build += t1 - t0
        total += time.perf_counter() - t0
    return build / total


def _burn(n):
    s = 0
    for i in range(n):
        s += i * i
    return s


def machine_speedup(workers, n=4_000_000):
    """Speed-up of a pure-CPU task on ``workers`` processes: what this machine allows now
    (other jobs on the cores lower it); the peer the sweep's speed-up is read against."""
    from concurrent.futures import ProcessPoolExecutor
    t0 = time.perf_counter()
    for _ in range(workers):
        _burn(n)
    serial = time.perf_counter() - t0
    with ProcessPoolExecutor(workers) as ex:
        list(ex.map(_burn, [1] * workers))
        t0 = time.perf_counter()
        list(ex.map(_burn, [n] * workers))
        parallel = time.perf_counter() - t0
    return serial / parallel


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=1000)
    ap.add_argument("--count", type=int, default=10)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-dask", action="store_true")
    args = ap.parse_args()
    params, n = grid(args.points)
    print(f"hub_beams, {n} points ({', '.join(params)}), {args.count} poles + {args.count} zeros each")
    print(f"Model construction: {100 * model_share(args.count):.1f} % of a point's time")
    runs = []

    def timed(label, n_workers, **kw):
        t0 = time.perf_counter()
        res = flexnet.sweep(HUB, params, count=args.count, progress=False, **kw)
        dt = time.perf_counter() - t0
        runs.append((label, n_workers, dt, res))
        print(f"  {label}: {dt:.1f} s", flush=True)

    timed("serial", 1, executor="serial")
    timed("processes", args.workers, executor="processes", workers=args.workers)
    if not args.skip_dask:
        from distributed import Client, LocalCluster
        t0 = time.perf_counter()
        with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                          host="127.0.0.1", dashboard_address=None) as cluster, \
                Client(cluster) as client:
            start = time.perf_counter() - t0
            print(f"  local Dask cluster ({args.workers} worker processes) started in {start:.1f} s "
                  "(not counted below)")
            timed("dask (local)", args.workers, executor=client.get_executor(),
                  workers=args.workers)
    base = runs[0][2]
    same = all(r[3].rows == runs[0][3].rows for r in runs)
    print()
    print(f"{'executor':<14} {'workers':>7} {'seconds':>9} {'points/s':>9} {'speed-up':>9} "
          f"{'per worker':>10}")
    for label, w, dt, _ in runs:
        print(f"{label:<14} {w:>7} {dt:>9.1f} {n / dt:>9.2f} {base / dt:>9.2f} {base / dt / w:>10.2f}")
    print(f"\nrows identical across executors: {same}")
    print(f"peer: a pure-CPU task on {args.workers} processes gets a speed-up of "
          f"{machine_speedup(args.workers):.2f} on this machine right now")


if __name__ == "__main__":
    main()
