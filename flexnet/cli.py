"""Command line: ``flexnet analyze SPEC [--set NAME=VALUE] [--port P] [--count N] [--json]``.

Thin: parse arguments, call the library, format.  Exit codes: 0 ok, 1 the
analysis failed, 2 bad spec or usage.  Bad input never prints a traceback.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time

from . import __version__
from .errors import AnalysisError, SpecError, UsageError
from .sweep import cli as _sweep_cli
from . import cli_outputs as _outputs
from . import cli_locus as _locus_cli


def _overrides(pairs):
    out = {}
    for item in pairs or ():
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise UsageError(f"--set expects NAME=VALUE, got '{item}'")
        try:
            number = float(value)
        except ValueError:
            raise UsageError(f"--set {item}: '{value}' is not a number") from None
        if not math.isfinite(number):
            raise UsageError(f"--set {item}: the value must be finite")
        if name in out:
            raise UsageError(f"--set {name} is given twice")
        out[name] = number
    return out


def _positive_int(text):
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {n}")
    return n


def _parser():
    p = argparse.ArgumentParser(prog="flexnet", description=(
        "Exact pole-zero models of flexible structures (Wie & Bryson's method for any "
        "structure of beams, strings, beam-columns and rigid bodies)."))
    p.add_argument("--version", action="version", version=f"flexnet {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name, (help_text, add_arguments, _) in COMMANDS.items():
        add_arguments(sub.add_parser(name, help=help_text))
    return p


def add_spec_arguments(a, count_help="how many poles and how many zeros to report (default 10)"):
    """The arguments every spec command shares: SPEC, --set, --port, --count, --json."""
    a.add_argument("spec", help="structure spec (YAML)")
    a.add_argument("--set", action="append", metavar="NAME=VALUE", default=[],
                   help="override a spec parameter (repeatable)")
    a.add_argument("--port", help="port name (default: the spec's first)")
    a.add_argument("--count", type=_positive_int, default=10, help=count_help)
    a.add_argument("--json", action="store_true", help="print one JSON object")


def _fmt(x):
    return "0" if x == 0 else f"{x:.12g}"


def _table(res, model, args, seconds):
    env = model.spec.env
    lines = [f"{model.spec.name or model.file}: port '{res.port}'"]
    params = ", ".join(f"{k} = {env[k]:g}" for k in model.spec.spec.parameters.parameters)
    if params:
        lines.append(f"parameters: {params}")
    lines.append("")
    lines.append(f"{'':>4}  {'pole omega':>20}  {'zero omega':>20}")
    for i in range(max(len(res.poles), len(res.zeros))):
        p = res.poles[i] if i < len(res.poles) else None
        z = res.zeros[i] if i < len(res.zeros) else None

        def cell(m):
            if m is None:
                return ""
            return _fmt(m.omega) + (f" (x{m.multiplicity})" if m.multiplicity > 1 else "")
        lines.append(f"{i + 1:>4}  {cell(p):>20}  {cell(z):>20}")
    lines.append("")
    lines.append("natural frequencies of the free structure:")
    lines.append(f"{'':>4}  {'omega':>20}  {'mult':>4}  {'participation':>14}")
    for i, m in enumerate(res.natural_frequencies):
        note = ""
        if m.cancelled:
            note = ("  cancelled in G" if m.cancelled == m.multiplicity
                    else f"  {m.cancelled} of {m.multiplicity} cancelled in G")
        lines.append(f"{i + 1:>4}  {_fmt(m.omega):>20}  {m.multiplicity:>4}  "
                     f"{m.participation:>14.6g}{note}")
    for w in res.warnings:
        lines.append(f"warning: {w}")
    lines.append("")
    lines.append(f"{res.factorizations} factorizations, {res.factorizations_per_root:.2f} per root, "
                 f"{seconds:.3f} s")
    return "\n".join(lines)


def _add_precision_arguments(a):
    a.add_argument("--precision", choices=("double", "high"), default="double",
                   help="high: decide cancellations and near pole-zero pairs with roots "
                        "computed in mpmath at --dps digits (small models)")
    a.add_argument("--dps", type=_positive_int, default=40,
                   help="digits of --precision high (default 40)")


def _analyze(args):
    import flexnet
    overrides = _overrides(args.set)
    _outputs.check_out(args)
    t0 = time.perf_counter()
    model = flexnet.load(args.spec, overrides)
    if getattr(args, "precision", "double") == "high":
        from .analysis.polezero import pole_zero
        res = pole_zero(model, args.port, args.count, precision="high", dps=args.dps)
    else:
        res = flexnet.analyze(model, port=args.port, count=args.count)
    seconds = time.perf_counter() - t0
    if getattr(args, "out", None):
        _outputs.save_pole_zero(res, args.out, args.force)
    if args.json:
        out = res.as_dict()
        out.update(spec=args.spec, name=model.spec.name,
                   parameters={k: model.spec.env[k] for k in model.spec.spec.parameters.parameters},
                   seconds=seconds)
        print(json.dumps(out, indent=2))
    elif getattr(res, "damped", False):  # complex poles and zeros (flexnet.analysis.damping)
        print(res.table(f"{model.spec.name or model.file}: port '{res.port}' (damped)"))
    else:
        print(_table(res, model, args, seconds))
    return 0


# name -> (help, add_arguments(parser), run(args) -> exit code); a capability
# adds its subcommand here, its code lives in its own module
COMMANDS = {
    "analyze": ("exact poles, zeros and natural frequencies of a port",
                lambda a: (_outputs.add_analyze_arguments(a), _add_precision_arguments(a)),
                _analyze),
    "response": _outputs.RESPONSE_COMMAND,
    "reduce": _outputs.REDUCE_COMMAND,
    "modes": _outputs.MODES_COMMAND,
    "sweep": _sweep_cli.SWEEP_COMMAND,
    "plot": _sweep_cli.PLOT_COMMAND,
    "locus": _locus_cli.LOCUS_COMMAND,
}


def main(argv=None) -> int:
    """Run the command line; returns the exit code."""
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed its usage message
        return int(exc.code or 0)
    try:
        return COMMANDS[args.command][2](args)
    except SpecError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except UsageError as exc:
        parser.print_usage(sys.stderr)
        print(f"flexnet: error: {exc}", file=sys.stderr)
        return 2
    except AnalysisError as exc:
        print(f"flexnet: analysis failed: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("flexnet: interrupted", file=sys.stderr)
        return 130
