"""Pole-zero patterns against a swept parameter (the paper's Figs. 2, 5 and 7).

matplotlib is imported only here and only when a plot is asked for.

* :func:`pattern_plot`: omega of each pole (x) and zero (o) against a swept
  parameter, one colour per value of the other parameters; the k-th pole (and
  zero) of consecutive points is joined, so a two-parameter sweep shows the
  loci of the roots against the parameter.  ``x="point"`` puts each point in
  its own column, labelled by its values (Fig. 2's layout).
* :func:`locus_plot`: the roots in the s-plane, joined along the swept parameter
  (root loci; informative once damping moves roots off the imaginary axis).
"""
from __future__ import annotations

from ..errors import UsageError

MARKERS = {"pole": "x", "zero": "o", "natural": "+"}
LINESTYLES = {"pole": "-", "zero": "--", "natural": ":"}


def _mpl():
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise UsageError("plotting needs matplotlib: pip install 'flexnet[plot]'") from None


def _axes(ax):
    _mpl()
    if ax is None:
        import matplotlib.pyplot as plt
        ax = plt.gca()
    return ax


def _choose(result, x, by):
    names = result.names
    varying = [n for n in names if len({p.params[n] for p in result.points}) > 1] or list(names)
    if x is None:
        x = varying[0]
    if x != "point" and x not in names:
        raise UsageError(f"x = '{x}' is not a swept parameter ({', '.join(names)}) nor 'point'")
    if by is None:
        by = tuple(n for n in varying if n != x) if x != "point" else ()
    elif isinstance(by, str):
        by = (by,)
    for n in by:
        if n not in names:
            raise UsageError(f"by = '{n}' is not a swept parameter ({', '.join(names)})")
    return x, tuple(by)


def groups(result, x=None, by=None):
    """Points grouped for plotting: ``(x, by, [(by_values, [points sorted by x])])``."""
    x, by = _choose(result, x, by)
    out = {}
    for p in result.points:
        out.setdefault(tuple(p.params[n] for n in by), []).append(p)
    if x != "point":
        for pts in out.values():
            pts.sort(key=lambda p: p.params[x])
    return x, by, sorted(out.items())


def _label(by, key):
    return ", ".join(f"{n} = {v:g}" for n, v in zip(by, key))


def pattern_plot(result, ax=None, x=None, by=None, kinds=("pole", "zero"), count=None,
                 lines=True, ymax=None):
    """Omega of each point's poles and zeros against a swept parameter.

    Parameters
    ----------
    result : SweepResult
    ax : matplotlib Axes, optional
        Default: the current axes.
    x : str, optional
        Swept parameter on the horizontal axis (default: the first that varies),
        or ``"point"`` for one column per point.
    by : str or tuple of str, optional
        Parameters whose values make the colours (default: the other varying ones).
    kinds : tuple of {"pole", "zero", "natural"}
    count : int, optional
        Draw only the lowest ``count`` roots of each kind.
    lines : bool
        Join the k-th root of consecutive points (loci against ``x``).
    ymax : float, optional
        Upper limit of omega.

    Returns
    -------
    matplotlib Axes
        Each drawn set of markers has gid ``"<kind>|<group label>"``; its offsets
        are the plotted (x, omega) pairs.
    """
    ax = _axes(ax)
    x, by, grouped = groups(result, x, by)
    colours = _colours(len(grouped))
    for g, (key, pts) in enumerate(grouped):
        label = _label(by, key)
        xs_of = (lambda p: p.number) if x == "point" else (lambda p: p.params[x])
        for kind in kinds:
            xs, ys = [], []
            per_index = {}
            for p in pts:
                if p.failed:
                    continue
                roots = {"pole": p.poles, "zero": p.zeros, "natural": p.natural}[kind]
                roots = roots[:count] if count else roots
                for k, w in enumerate(roots):
                    xs.append(xs_of(p))
                    ys.append(w)
                    per_index.setdefault(k, []).append((xs_of(p), w))
            if not xs:
                continue
            style = ({"facecolors": "none", "edgecolors": [colours[g]]} if kind == "zero"
                     else {"color": [colours[g]]})
            sc = ax.scatter(xs, ys, marker=MARKERS[kind], s=28, zorder=3,
                            label=f"{kind}s" + (f", {label}" if label else ""), **style)
            sc.set_gid(f"{kind}|{label}")
            if lines and x != "point":
                for seq in per_index.values():
                    if len(seq) > 1:
                        ax.plot(*zip(*seq), LINESTYLES[kind], color=colours[g], lw=0.7,
                                alpha=0.6, zorder=2)
        for p in pts:
            if p.failed:
                ax.axvline(xs_of(p), color="0.6", ls=":", lw=1.0, zorder=1)
    if x == "point":
        pts = sorted(result.points, key=lambda p: p.number)
        ax.set_xticks([p.number for p in pts])
        ax.set_xticklabels(["\n".join(f"{n}={v:g}" for n, v in p.params.items()) for p in pts],
                           fontsize="small")
        ax.set_xlabel("point")
    else:
        ax.set_xlabel(x)
    ax.set_ylabel("omega = Im(s) of the poles (x) and zeros (o)")
    if ymax is not None:
        ax.set_ylim(top=ymax)
    ax.set_ylim(bottom=min(0.0, ax.get_ylim()[0]))
    if result.spec_name:
        ax.set_title(f"{result.spec_name}: pole-zero pattern")
    ax.legend(fontsize="small", loc="best")
    return ax


def locus_plot(result, ax=None, x=None, by=None, kinds=("pole", "zero"), count=None):
    """Root loci in the s-plane as a swept parameter varies.

    Parameters are those of :func:`pattern_plot`; the k-th root of each kind is
    joined across the points of a group in the order of ``x``.

    Returns
    -------
    matplotlib Axes
    """
    ax = _axes(ax)
    x, by, grouped = groups(result, x, by)
    colours = _colours(len(grouped))
    for g, (key, pts) in enumerate(grouped):
        label = _label(by, key)
        for kind in kinds:
            per_index = {}
            for p in pts:
                roots = p.roots.get(kind, ())
                for k, s in enumerate(roots[:count] if count else roots):
                    per_index.setdefault(k, []).append(s)
            first = True
            for seq in per_index.values():
                ax.plot([s.real for s in seq], [s.imag for s in seq], LINESTYLES[kind],
                        marker=MARKERS[kind], mfc="none", color=colours[g], lw=0.8, ms=5,
                        label=(f"{kind}s" + (f", {label}" if label else "")) if first else None)
                first = False
    ax.axvline(0.0, color="0.7", lw=0.8)
    ax.set_xlabel("Re(s)")
    ax.set_ylabel("Im(s)")
    ax.set_title(f"root loci against {x}")
    ax.legend(fontsize="small", loc="best")
    return ax


def _colours(n):
    from matplotlib import colormaps
    cmap = colormaps["viridis" if n > 10 else "tab10"]
    return [cmap(i / max(n - 1, 1)) if n > 10 else cmap(i) for i in range(max(n, 1))]


def save_figure(result, path, kind="pattern", size=(7.0, 5.0), dpi=120, force=False, **options):
    """Draw ``result`` on a new figure (no pyplot state) and save it to ``path``."""
    _mpl()
    from matplotlib.figure import Figure
    fig = Figure(figsize=size, layout="constrained")
    ax = fig.subplots()
    result.plot(ax=ax, kind=kind, **options)
    from ..io import atomic_write
    fmt = str(path).rsplit(".", 1)[-1].lower()
    atomic_write(path, lambda fh: fig.savefig(fh, format=fmt, dpi=dpi), force=force)
    return fig
