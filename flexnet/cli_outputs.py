"""Subcommands ``response``, ``reduce`` and ``modes``: thin layers over
:mod:`flexnet.analysis.response`, :mod:`~flexnet.analysis.reduced` and
:mod:`~flexnet.analysis.modes`."""
from __future__ import annotations

import json

import numpy as np

from .errors import UsageError


def _range(text, what, parts):
    items = text.split(":")
    if len(items) != parts:
        raise UsageError(f"{what} expects {':'.join(['START', 'STOP', 'N'][:parts])}, got '{text}'")
    try:
        vals = [float(x) for x in items[:2]] + [int(x) for x in items[2:]]
    except ValueError:
        raise UsageError(f"{what} {text}: not numbers") from None
    if not all(np.isfinite(vals[:2])):
        raise UsageError(f"{what} {text}: values must be finite")
    return vals


def _common(a, count=False):
    from .cli import _positive_int
    a.add_argument("spec", help="structure spec (YAML)")
    a.add_argument("--set", action="append", metavar="NAME=VALUE", default=[],
                   help="override a spec parameter (repeatable)")
    a.add_argument("--port", help="port name (default: the spec's first)")
    if count:
        a.add_argument("--count", type=_positive_int, default=6, help="how many modes (default 6)")
    a.add_argument("--json", action="store_true", help="print one JSON object")
    a.add_argument("--out", metavar="FILE", help="also draw a picture (type from the suffix: .png, .pdf, .svg)")
    a.add_argument("--force", action="store_true", help="replace an existing --out file")


def check_out(args):
    """Refuse a bad or existing ``--out`` before any computation."""
    if getattr(args, "out", None):
        from .io import check_output_path
        check_output_path(args.out, getattr(args, "force", False))


def _load(args):
    import flexnet
    from .cli import _overrides
    check_out(args)
    return flexnet.load(args.spec, _overrides(args.set))


def _save(draw, path, force=False):
    from .plot import save
    axes = draw()
    first = np.atleast_1d(axes)[0] if not hasattr(axes, "figure") else axes
    save(first.figure, path, force=force)


def _fmt(x):
    return f"{x: .12g}"


# -- response ---------------------------------------------------------------
def add_response_arguments(a):
    _common(a)
    a.add_argument("--omega", required=True, metavar="START:STOP:N", help="frequency grid")
    a.add_argument("--log", action="store_true", help="log-spaced grid")


def run_response(args):
    from .analysis.response import frequency_response, omega_grid
    start, stop, n = _range(args.omega, "--omega", 3)
    grid = omega_grid(start, stop, n, log=args.log)
    model = _load(args)
    res = frequency_response(model, args.port, grid)
    if args.out:
        _save(res.plot, args.out, args.force)
    if args.json:
        print(json.dumps(dict(res.as_dict(), spec=args.spec, name=model.spec.name), indent=2))
        return 0
    print(f"{model.spec.name or args.spec}: port '{res.port}'")
    print(f"{'omega':>20}  {'Re G':>20}  {'Im G':>20}  {'|G|':>12}")
    for w, g in zip(res.omega, res.G):
        if np.isfinite(g):
            print(f"{_fmt(w):>20}  {_fmt(g.real):>20}  {_fmt(g.imag):>20}  {abs(g):12.6g}")
        else:
            print(f"{_fmt(w):>20}  {'pole':>20}  {'':>20}  {'inf':>12}")
    return 0


# -- reduce -----------------------------------------------------------------
def add_reduce_arguments(a):
    from .cli import _positive_int
    _common(a)
    a.add_argument("--modes", type=_positive_int, required=True, help="flexible modes kept (N)")
    a.add_argument("--method", choices=("product", "modal"), default="product")
    a.add_argument("--static-correction", action="store_true",
                   help="modal: add the exact static-correction term")
    a.add_argument("--band", metavar="START:STOP", help="error band (default: first pole/100 .. half the N-th)")


def run_reduce(args):
    from .analysis.reduced import reduce
    from .analysis.response import frequency_response
    band = None
    if args.band:
        lo, hi = _range(args.band, "--band", 2)
        if not 0 <= lo < hi:
            raise UsageError(f"--band {args.band}: need 0 <= START < STOP")
        band = (lo, hi)
    model = _load(args)
    rm = reduce(model, args.port, modes=args.modes, method=args.method, band=band,
                static_correction=args.static_correction)
    if args.out:
        lo, hi = rm.error["band"]
        grid = np.geomspace(max(lo, 1e-6 * hi), 4 * hi, 600)
        exact = frequency_response(model, rm.port, grid)
        _save(lambda: exact.plot(reduced=(rm,)), args.out, args.force)
    if args.json:
        print(json.dumps(dict(rm.as_dict(), spec=args.spec, name=model.spec.name), indent=2))
        return 0
    e = rm.error
    print(f"{model.spec.name or args.spec}: port '{rm.port}', {rm.method} model, N = {rm.modes}"
          + (" + static correction" if rm.static_correction else ""))
    print(f"gain {rm.gain:.12g}, D = {float(rm.D[0, 0]):.12g}, {rm.A.shape[0]} states")
    print(f"{'':>4}  {'pole':>28}  {'zero':>28}")
    for i in range(max(len(rm.poles), len(rm.zeros))):
        cell = lambda v, i: f"{v[i].real:.6g} {v[i].imag:+.12g}j" if i < len(v) else ""  # noqa: E731
        print(f"{i + 1:>4}  {cell(rm.poles, i):>28}  {cell(rm.zeros, i):>28}")
    print(f"error against the exact G on [{e['band'][0]:.6g}, {e['band'][1]:.6g}] ({e['points']} points): "
          f"max relative {e['max_relative']:.3e} (at omega = {e['omega_of_max']:.6g}), "
          f"rms {e['rms_relative']:.3e}")
    return 0


# -- modes ------------------------------------------------------------------
def add_modes_arguments(a):
    _common(a, count=True)
    a.add_argument("--points", type=int, default=41, help="points per element (default 41)")


def run_modes(args):
    from .analysis.modes import mode_shapes
    model = _load(args)
    ms = mode_shapes(model, count=args.count, points=args.points)
    if args.out:
        _save(ms.plot, args.out, args.force)
    if args.json:
        print(json.dumps(dict(ms.as_dict(), spec=args.spec), indent=2))
        return 0
    print(f"{model.spec.name or args.spec}: {len(ms)} modes, {ms.normalisation}")
    print(f"{'':>4}  {'omega':>20}  {'max |u|':>12}  node displacements (translations)")
    for i, m in enumerate(ms):
        top = sorted(m.nodes.items(), key=lambda kv: -np.abs(kv[1]).max())[:3]
        desc = ", ".join(f"{n}: {np.abs(t).max():.4g}" for n, t in top)
        if not m.resolved:
            desc = "at a member's clamped frequency: shape not resolved"
        print(f"{i + 1:>4}  {_fmt(m.omega):>20}  {m.max_displacement():12.6g}  {desc}")
    return 0


# -- analyze --out ----------------------------------------------------------
def add_analyze_arguments(a):
    """``analyze``'s arguments plus ``--out FILE`` (the pole-zero map)."""
    from .cli import add_spec_arguments
    add_spec_arguments(a)
    a.add_argument("--out", metavar="FILE", help="draw the pole-zero map (type from the suffix)")
    a.add_argument("--force", action="store_true", help="replace an existing --out file")


def save_pole_zero(result, path, force=False):
    _save(result.plot, path, force)


RESPONSE_COMMAND = ("exact frequency response G(i omega) of a port", add_response_arguments,
                    run_response)
REDUCE_COMMAND = ("reduced-order model (product expansion or modal truncation) and its error",
                  add_reduce_arguments, run_reduce)
MODES_COMMAND = ("mode shapes from the exact element fields (unit modal mass)",
                 add_modes_arguments, run_modes)
