"""The result of a sweep: the long table, grouped by point, savable and plottable."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..errors import UsageError
from .store import FIXED_COLUMNS, columns, read_table, write_table


@dataclass(frozen=True)
class PointResult:
    """One point of a sweep.

    Attributes
    ----------
    number : int
        Position in the sweep's order.
    params : dict
        Swept parameter values.
    poles, zeros, natural : tuple of float
        Omegas, ascending, one entry per root counting multiplicity.
    roots : dict
        kind -> tuple of complex ``s = re + i im`` (upper half plane).
    response : tuple of (omega, complex G(i omega))
    error : str or None
        Why the point could not be analysed.
    """

    number: int
    params: dict
    poles: tuple = ()
    zeros: tuple = ()
    natural: tuple = ()
    roots: dict = field(default_factory=dict)
    response: tuple = ()
    error: str | None = None

    @property
    def failed(self) -> bool:
        return self.error is not None


class SweepResult:
    """Rows of a sweep, as computed or as read from a file.

    Iterating gives :class:`PointResult` objects in table order (sweep order
    for a completed sweep).

    Parameters
    ----------
    names : tuple of str
        Swept parameters.
    rows : list of tuple
        ``(*values, point, kind, index, omega, re, im, message)``.
    complete : bool
        Every point of the definition is in ``rows``.
    path : Path, optional
        Where the rows are stored.
    """

    def __init__(self, names, rows, complete=True, path=None, spec_name=None):
        self.names = tuple(names)
        self.columns = columns(self.names)
        self.rows = list(rows)
        self.complete = complete
        self.path = None if path is None else Path(path)
        self.spec_name = spec_name
        self._points = None

    @classmethod
    def read(cls, path) -> "SweepResult":
        """Load a sweep table written by :func:`flexnet.sweep` (CSV or Parquet)."""
        cols, rows = read_table(path)
        return cls(cols[:len(cols) - len(FIXED_COLUMNS)], rows, path=path)

    @property
    def points(self) -> list:
        """The points, one :class:`PointResult` each."""
        if self._points is None:
            self._points = _group(self.names, self.rows)
        return self._points

    def __iter__(self):
        return iter(self.points)

    def __len__(self):
        return len(self.points)

    @property
    def failed(self) -> list:
        """Points that could not be analysed."""
        return [p for p in self.points if p.failed]

    def save(self, path, force=False):
        """Write the table to ``path`` (``.csv``, or ``.parquet`` with pyarrow), atomically.

        An existing file is kept unless ``force``.
        """
        path = Path(path)
        if path.exists() and not force:
            raise UsageError(f"{path} exists; pass force=True to overwrite it")
        write_table(path, self.columns, self.rows)
        return path

    def plot(self, ax=None, kind="pattern", x=None, by=None, **options):
        """Draw the pole-zero pattern against a swept parameter.

        See :func:`flexnet.sweep.plot.pattern_plot` (``kind="pattern"``) and
        :func:`flexnet.sweep.plot.locus_plot` (``kind="locus"``).
        """
        from . import plot
        if kind == "pattern":
            return plot.pattern_plot(self, ax=ax, x=x, by=by, **options)
        if kind == "locus":
            return plot.locus_plot(self, ax=ax, x=x, by=by, **options)
        raise UsageError(f"unknown plot kind '{kind}' (pattern, locus)")

    def __repr__(self):
        return (f"SweepResult({len(self)} points over {', '.join(self.names)}, "
                f"{len(self.failed)} failed{'' if self.complete else ', incomplete'})")


def _group(names, rows):
    k = len(names)
    order, by_key = [], {}
    for r in rows:
        key = tuple(r[:k])
        if key not in by_key:
            by_key[key] = {"number": r[k], "rows": []}
            order.append(key)
        by_key[key]["rows"].append(r[k + 1:])
    out = []
    for key in order:
        parts = {"pole": [], "zero": [], "natural": [], "response": []}
        error = None
        for kind, index, omega, re, im, message in by_key[key]["rows"]:
            if kind == "error":
                error = message
            elif kind in parts:
                parts[kind].append((index, omega, complex(re, im)))
        for v in parts.values():
            v.sort(key=lambda t: t[0])
        out.append(PointResult(
            number=by_key[key]["number"], params=dict(zip(names, key)),
            poles=tuple(o for _, o, _ in parts["pole"]),
            zeros=tuple(o for _, o, _ in parts["zero"]),
            natural=tuple(o for _, o, _ in parts["natural"]),
            roots={kind: tuple(s for _, _, s in parts[kind]) for kind in ("pole", "zero", "natural")},
            response=tuple((o, s) for _, o, s in parts["response"]),
            error=error))
    return out
