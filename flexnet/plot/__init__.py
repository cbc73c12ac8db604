"""Plots (optional extra ``plot``: matplotlib).  Compute modules never import this
package; each result object's ``.plot(ax=None)`` calls into it lazily."""
from __future__ import annotations


def pyplot():
    """matplotlib.pyplot on the Agg backend, or a clear error if matplotlib is missing."""
    try:
        import matplotlib
    except ImportError:  # pragma: no cover - exercised without the extra
        from ..errors import UsageError
        raise UsageError("plotting needs matplotlib: pip install 'flexnet[plot]'") from None
    if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path, force=False, **savefig_options):
    """Save a figure, atomically; the file type comes from the suffix of ``path``.

    An existing file is replaced only with ``force`` (see :mod:`flexnet.io`).
    """
    from pathlib import Path
    from ..errors import UsageError
    from ..io import atomic_write
    suffix = Path(path).suffix.lower().lstrip(".")
    plt = pyplot()
    if suffix not in fig.canvas.get_supported_filetypes():
        raise UsageError(f"--out {path}: unknown picture type '.{suffix}' "
                         f"(use one of: {', '.join(sorted(fig.canvas.get_supported_filetypes()))})")
    options = {"dpi": 120, "bbox_inches": "tight", **savefig_options}
    atomic_write(path, lambda fh: fig.savefig(fh, format=suffix, **options), force=force)
    plt.close(fig)
