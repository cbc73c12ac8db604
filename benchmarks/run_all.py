"""flexnet against a Hermite-cubic FE model (scipy.sparse + eigsh), side by side.

    OPENBLAS_NUM_THREADS=1 python benchmarks/run_all.py [--quick] [--big]

Tables printed:
1. time to the first 10 / 50 natural frequencies: flexnet (certified complete by
   Wittrick-Williams counts, 1e-12 relative brackets) vs FE meshed finer (members
   cut into 1, 2, 4, ... elements) until every one of those frequencies is within
   1e-6 relative of flexnet's (or the mesh cap is hit; the accuracy reached is shown);
2. factorizations per root;
3. scaling: time and factorizations for the first 20 frequencies of the lattice
   boom against its number of members, with the fitted exponent.
``--big`` adds the 9,999-member lattice (time and peak memory of its first 20).
"""
from __future__ import annotations

import argparse
import os
import pathlib
import resource
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # 2 shared cores: threads only contend

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests"), str(ROOT / "benchmarks")]
import flexnet  # noqa: E402
import structures  # noqa: E402
from flexnet.roots.spectrum import Spectrum  # noqa: E402
from reference import frame_fe  # noqa: E402


def beam(name, free):
    st = {"name": name, "description": name, "dofs": ["uy", "rz"],
          "nodes": {"a": (0.0, 0.0, 0.0), "b": (1.0, 0.0, 0.0)},
          "members": [{"name": "m", "nodes": ("a", "b")}],
          "parameters": {"EA": 1.0, "EI": 1.0, "m": 1.0}, "derived": {},
          "properties": {"EI": "EI", "mass": "m"},
          "supports": {} if free else {"a": "clamped"}}
    return st


def flexnet_first(structure, count):
    model = flexnet.Model(flexnet.read_spec_text(structures.to_yaml(structure), "b.yaml").resolve())
    t = time.perf_counter()
    system = model.system()
    spec = Spectrum(system)
    roots = spec.first(count + spec.rigid)
    w = np.array([r.omega for r in roots for _ in range(r.multiplicity)])
    w = w[w > 0][:count]
    return w, time.perf_counter() - t, system.factorizations, model


def fe_to_accuracy(structure, exact, rtol=1e-6, cap=64, rigid=0):
    num = dict(structure, properties=structures.values(structure))
    count = len(exact)
    nsub, out = 1, None
    while nsub <= cap:
        try:
            n = frame_fe.dofs(num, nsub)
            if n <= count + rigid + 2:
                nsub *= 2
                continue
            t = time.perf_counter()
            f = frame_fe.frequencies(num, nsub, count + rigid, sigma=-1.0 if rigid else 0.0)
            dt = time.perf_counter() - t
        except MemoryError:
            break
        f = f[rigid:]
        err = float(np.max(np.abs(f / exact - 1)))
        out = (nsub, n, dt, err)
        if err <= rtol:
            break
        nsub *= 2
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="skip the 999-member lattice and 50 modes")
    ap.add_argument("--big", action="store_true", help="add the 9,999-member lattice")
    args = ap.parse_args(argv)
    cases = [("cantilever", beam("cantilever", False), 0), ("free-free beam", beam("free", True), 2),
             ("portal frame", structures.portal_frame(), 0),
             ("9-storey frame", structures.plane_frame(), 0),
             ("lattice 99", structures.lattice_boom(11), 0)]
    if not args.quick:
        cases.append(("lattice 999", structures.lattice_boom(111), 0))
    counts = (10,) if args.quick else (10, 50)
    print("Time to the first N natural frequencies at 1e-6 relative "
          "(flexnet: complete by count, 1e-12 brackets)")
    print(f"{'structure':16s} {'N':>3s} {'flexnet s':>10s} {'fact/root':>9s} "
          f"{'FE elems/member':>15s} {'FE dofs':>8s} {'FE s':>8s} {'FE err':>9s} {'FE/flexnet':>10s}")
    for name, st, rigid in cases:
        for count in counts:
            w, dt, fact, _ = flexnet_first(st, count)
            cap = 8 if st["name"].startswith("lattice") and count > 10 else 256
            fe = fe_to_accuracy(st, w, rigid=rigid, cap=cap)
            nsub, n, fdt, err = fe
            print(f"{name:16s} {count:3d} {dt:10.3f} {fact / (count + rigid):9.2f} "
                  f"{nsub:15d} {n:8d} {fdt:8.3f} {err:9.1e} {fdt / dt:10.2f}", flush=True)
    print()
    print("Scaling: first 20 natural frequencies of the lattice boom")
    print(f"{'members':>8s} {'dofs':>7s} {'build s':>8s} {'solve s':>8s} {'factorizations':>14s} "
          f"{'per root':>8s}")
    bays = [11, 33, 111, 333] + ([1111] if args.big else [])
    ms, ts = [], []
    for b in bays:
        st = structures.lattice_boom(b)
        t = time.perf_counter()
        model = flexnet.Model(flexnet.read_spec_text(structures.to_yaml(st), "b.yaml").resolve())
        build = time.perf_counter() - t
        t = time.perf_counter()
        system = model.system()
        spec = Spectrum(system)
        roots = spec.first(20)
        solve = time.perf_counter() - t
        total = sum(r.multiplicity for r in roots)
        assert total >= 20 and spec.count(roots[-1].hi) == total  # complete by count
        ms.append(9 * b), ts.append(solve)
        print(f"{9 * b:8d} {system.n:7d} {build:8.2f} {solve:8.2f} {system.factorizations:14d} "
              f"{system.factorizations / total:8.2f}", flush=True)
    slope = np.polyfit(np.log(ms), np.log(ts), 1)[0]
    print(f"fitted exponent: solve time ~ members^{slope:.2f}")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"peak memory (this process): {peak:.0f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
