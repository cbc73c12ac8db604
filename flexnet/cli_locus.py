"""``flexnet locus``: the exact root locus of a port (a thin layer over
:func:`flexnet.analysis.locus.root_locus`)."""
from __future__ import annotations

import json
import math
import time

from .errors import UsageError

DEFAULT_COUNT = 6


def _gains(text):
    parts = text.split(":")
    if len(parts) != 3:
        raise UsageError(f"--gains expects START:STOP:N, got '{text}'")
    try:
        a, b, n = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise UsageError(f"--gains expects START:STOP:N (numbers), got '{text}'") from None
    if not (a > 0 and b >= a and math.isfinite(b)) or n < 1:
        raise UsageError("--gains needs 0 < START <= STOP and N >= 1")
    if n == 1:
        return [a]
    return [a * (b / a) ** (i / (n - 1)) for i in range(n)]


def add_arguments(a):
    from .cli import add_spec_arguments
    add_spec_arguments(a, count_help=f"report the N closed-loop roots of smallest modulus "
                                     f"(default {DEFAULT_COUNT} unless --radius is given)")
    a.set_defaults(count=None)
    a.add_argument("--feedback", choices=("rate", "position", "pd", "lead"), default="rate",
                   help="u = -k s y (rate, default), -k y (position), -k (y + a s y) (pd), "
                        "-k (s + z)/(s + p) y (lead)")
    a.add_argument("--rate", type=float, metavar="A", help="pd: the rate weight a")
    a.add_argument("--zero", type=float, metavar="Z", help="lead: zero at s = -Z")
    a.add_argument("--pole", type=float, metavar="P", help="lead: pole at s = -P")
    a.add_argument("--delay", type=float, default=0.0, metavar="TAU",
                   help="pure loop delay exp(-s TAU)")
    g = a.add_mutually_exclusive_group(required=True)
    g.add_argument("--gain", type=float, metavar="K", help="one gain")
    g.add_argument("--gains", metavar="START:STOP:N", help="N gains, logarithmically spaced")
    a.add_argument("--radius", type=float, metavar="R", help="every root with |s| <= R")
    a.add_argument("--out", metavar="FILE", help="plot the locus (file type from the suffix)")
    a.add_argument("--force", action="store_true", help="replace an existing --out file")


def _table(res, model, seconds):
    lines = [f"{model.spec.name or 'structure'}: port '{res.port}', {res.feedback.describe()}"]
    for pt in res.points:
        lines.append("")
        lines.append(f"gain {pt.gain:.6g}: {pt.certified_count} roots (certified, "
                     f"|s| <= {pt.radius:.6g}; pairs once, Im > 0)")
        lines.append(f"{'':>4}  {'Re s':>20}  {'Im s':>20}")
        for i, r in enumerate(pt.roots):
            lines.append(f"{i + 1:>4}  {r.real:>20.12g}  {r.imag:>20.12g}")
    if res.fixed:
        lines.append("")
        lines.append("fixed (modes the port cannot see, s = +-i omega at every gain): " +
                     ", ".join(f"{w:.12g}" + (f" (x{m})" if m > 1 else "") for w, m in res.fixed))
    lines.append("")
    lines.append(f"{res.evaluations} evaluations, {seconds:.3f} s")
    return "\n".join(lines)


def run(args):
    import flexnet
    from .analysis.locus import Feedback, root_locus
    from .cli import _overrides
    gains = [args.gain] if args.gain is not None else _gains(args.gains)
    if args.radius is not None and args.count is not None:
        raise UsageError("give --radius or --count, not both")
    count = args.count if args.radius is None and args.count is not None else None
    if args.radius is None and count is None:
        count = DEFAULT_COUNT
    fb = Feedback(args.feedback, rate=args.rate, zero=args.zero, pole=args.pole,
                  delay=args.delay)
    from .cli_outputs import check_out
    check_out(args)
    t0 = time.perf_counter()
    model = flexnet.load(args.spec, _overrides(args.set))
    res = root_locus(model, args.port, gains, feedback=fb, radius=args.radius, count=count)
    seconds = time.perf_counter() - t0
    if args.out:
        save_plot(res, args.out, args.force)
    if args.json:
        out = res.as_dict()
        out.update(spec=args.spec, seconds=seconds)
        print(json.dumps(out, indent=2))
    else:
        print(_table(res, model, seconds))
    return 0


def save_plot(res, path, force=False):
    """Draw ``res.plot()`` into ``path`` (matplotlib, Agg backend)."""
    try:
        import matplotlib
    except ImportError:
        raise UsageError("--out needs matplotlib: pip install matplotlib") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 6))
    res.plot(ax=ax)
    ax.legend(loc="lower left")
    from .plot import save
    save(fig, path, force=force, bbox_inches=None)


LOCUS_COMMAND = ("exact root locus of a port under rate, position, pd or lead feedback",
                 add_arguments, run)
