"""``flexnet sweep`` and ``flexnet plot``: thin layers over :func:`flexnet.sweep`.

Exit codes of ``flexnet sweep``: 0 every point analysed, 1 some points
failed (their ``error`` rows say why), 2 bad spec or usage, 3 the executor
failed (finished points are saved; run again with ``--resume``), 130
interrupted (Ctrl-C; finished points are saved).
"""
from __future__ import annotations

import sys

EXIT_FAILED_POINTS = 1
EXIT_INCOMPLETE = 3
EXIT_INTERRUPTED = 130


def add_sweep_arguments(a):
    from ..cli import _positive_int  # here: flexnet.cli imports this module
    a.add_argument("spec", help="structure spec (YAML)")
    a.add_argument("--param", action="append", default=[], metavar="NAME=RANGE",
                   help="swept parameter: START:STOP:N, log:START:STOP:N or v1,v2,... "
                        "(repeatable: the Cartesian product); default: the spec's sweep block")
    a.add_argument("--sample", choices=("random", "lhs"),
                   help="draw --points points within the ranges instead of the product")
    a.add_argument("--points", type=_positive_int, help="number of sampled points")
    a.add_argument("--seed", type=int, help="sampler seed (default 0)")
    a.add_argument("--set", action="append", metavar="NAME=VALUE", default=[],
                   help="fix a parameter that is not swept (repeatable)")
    a.add_argument("--port", help="port name (default: the sweep block's, else the spec's first)")
    a.add_argument("--count", type=_positive_int,
                   help="poles and zeros per point (default 10)")
    a.add_argument("--response", metavar="RANGE",
                   help="also write G(i omega) on this grid (START:STOP:N, log:..., or values)")
    a.add_argument("--executor", choices=("auto", "serial", "processes", "dask"),
                   default="auto", help="where points run (default: processes for many points)")
    a.add_argument("--workers", type=_positive_int,
                   help="processes or local Dask workers (default: the usable cores)")
    a.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler (with --executor dask); default: a local cluster")
    a.add_argument("--out", required=True, metavar="FILE",
                   help="output table: .csv, or .parquet (needs pyarrow)")
    g = a.add_mutually_exclusive_group()
    g.add_argument("--resume", action="store_true",
                   help="keep the points already in --out and compute the others")
    g.add_argument("--force", action="store_true", help="overwrite an existing --out")
    a.add_argument("--quiet", action="store_true", help="no progress on stderr")
    a.add_argument("--plot", metavar="FILE", help="also draw the pattern to FILE (needs matplotlib)")


def run_sweep(args) -> int:
    from ..cli import _overrides
    from .plot import _mpl, save_figure
    from .run import SweepIncomplete, sweep
    if args.plot:
        from ..io import check_output_path
        _mpl()                      # fail now, not after an hour of sweeping
        check_output_path(args.plot, args.force)
    try:
        res = sweep(args.spec, args.param or None, sample=args.sample, points=args.points,
                    seed=args.seed, fixed=_overrides(args.set), port=args.port,
                    count=args.count, response=args.response, executor=args.executor,
                    workers=args.workers, scheduler=args.scheduler, out=args.out,
                    resume=args.resume, force=args.force,
                    progress=False if args.quiet else None)
    except SweepIncomplete as exc:
        print(f"flexnet: sweep incomplete: {exc}", file=sys.stderr)
        return EXIT_INCOMPLETE
    except KeyboardInterrupt:
        print(f"flexnet: interrupted; finished points are in {args.out} (continue with "
              "--resume)", file=sys.stderr)
        return EXIT_INTERRUPTED
    failed = res.failed
    if args.plot:
        save_figure(res, args.plot, force=args.force)
    if not args.quiet:
        print(f"{len(res)} points, {len(failed)} failed -> {args.out}", file=sys.stderr)
        for p in failed[:5]:
            values = ", ".join(f"{k} = {v:g}" for k, v in p.params.items())
            print(f"  failed at {values}: {p.error}", file=sys.stderr)
        if len(failed) > 5:
            print(f"  ... and {len(failed) - 5} more (kind = error rows)", file=sys.stderr)
    return EXIT_FAILED_POINTS if failed else 0


def add_plot_arguments(a):
    from ..cli import _positive_int
    a.add_argument("table", help="a sweep table (.csv or .parquet) from flexnet sweep")
    a.add_argument("--out", required=True, metavar="FILE", help="image file (.png, .pdf, .svg)")
    a.add_argument("--force", action="store_true", help="replace an existing --out file")
    a.add_argument("--kind", choices=("pattern", "locus"), default="pattern",
                   help="pattern: omega against the parameter; locus: roots in the s-plane")
    a.add_argument("--x", help="parameter on the horizontal axis, or 'point' (one column each)")
    a.add_argument("--by", action="append", help="parameter(s) giving the colours")
    a.add_argument("--count", type=_positive_int, help="draw only the lowest N of each kind")
    a.add_argument("--ymax", type=float, help="upper omega limit (pattern)")


def run_plot(args) -> int:
    from ..io import check_output_path
    from .plot import save_figure
    from .result import SweepResult
    check_output_path(args.out, args.force)
    res = SweepResult.read(args.table)
    options = {"x": args.x, "by": tuple(args.by) if args.by else None, "count": args.count}
    if args.kind == "pattern":
        options["ymax"] = args.ymax
    save_figure(res, args.out, kind=args.kind, force=args.force, **options)
    return 0


SWEEP_COMMAND = ("poles and zeros over a parameter sweep, to a CSV/Parquet table",
                 add_sweep_arguments, run_sweep)
PLOT_COMMAND = ("draw the pole-zero pattern of a sweep table", add_plot_arguments, run_plot)
