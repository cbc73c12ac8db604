"""Factorizations per root and time for the 20 lowest poles and zeros of each paper spec.

Run: ``python benchmarks/bench_paper_specs.py [--count 20] [--repeat 3]``.
Prints one row per spec and port; the time is the best of ``--repeat`` runs, and the
peer figure is the same analysis with plain bisection on the count (the textbook
Wittrick-Williams algorithm), so the ratio shows what the refinement buys.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import flexnet
from flexnet.analysis import polezero
from flexnet.roots import spectrum

SPECS = Path(__file__).resolve().parents[1] / "specs"
CASES = [("hub_beams", None), ("membrane_rigid_frame", None), ("membrane_flexible_frame", None),
         ("triangle_truss", "roll"), ("triangle_truss", "pitch")]


def run(name, port, count):
    model = flexnet.load(SPECS / f"{name}.yaml")
    t0 = time.perf_counter()
    res = polezero.pole_zero(model, port, count)
    return time.perf_counter() - t0, res


def bisection_only(self, sample, a, b, ja, jb):
    """Peer method: refine by bisection on the count alone."""
    lo, hi = a, b
    while hi - lo > 2.5 * self.rtol * hi:
        c = 0.5 * (lo + hi)
        jc = sample.count(c)
        if ja < jc < jb:
            raise spectrum._Split(c)
        lo, hi = (c, hi) if jc <= ja else (lo, c)
    return 0.5 * (lo + hi), lo, hi


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print(f"{'spec':<26}{'port':<7}{'fact.':>7}{'per root':>10}{'seconds':>9}"
          f"{'bisect fact.':>14}{'ratio':>7}")
    for name, port in CASES:
        best, res = min((run(name, port, args.count) for _ in range(args.repeat)),
                        key=lambda x: x[0])
        original = spectrum.Spectrum._newton
        spectrum.Spectrum._newton = bisection_only  # the refinement's entry point
        try:
            _, peer = run(name, port, args.count)
        finally:
            spectrum.Spectrum._newton = original
        print(f"{name:<26}{res.port:<7}{res.factorizations:>7}{res.factorizations_per_root:>10.2f}"
              f"{best:>9.3f}{peer.factorizations:>14}{peer.factorizations / res.factorizations:>7.2f}")


if __name__ == "__main__":
    main()
