"""The sweep table on disk: an append-only CSV journal, finished by an atomic rename.

Columns: the swept parameters, ``point`` (position in the sweep's order),
``kind``, ``index``, ``omega``, ``re``, ``im``, ``message``.  Floats are written
with ``repr`` (shortest round-trip form), so a value read back is the value
computed, bit for bit.

Why append-only: each finished point's rows are one ``write(2)`` on an
``O_APPEND`` descriptor, then ``fsync``.  A signal (Ctrl-C, SIGKILL) cannot
split a write to a regular file, so a killed sweep leaves whole points only;
every row is one line (messages are made single-line), so resuming after a
power cut drops at most a final partial line.  Nothing is ever rewritten in
place: when the sweep completes, the rows are sorted into sweep order in a
temporary file in the same folder, fsynced and renamed over the journal
(atomic), so a completed file is the same whatever the executor or how many
times the sweep was interrupted and resumed.  Parquet (no appending) uses
``FILE.parquet.journal.csv`` as the journal and is written by the same
rename at the end.
"""
from __future__ import annotations

import csv
import io
import math
import os
from pathlib import Path

from ..errors import UsageError
from ..io import fsync_dir

FIXED_COLUMNS = ("point", "kind", "index", "omega", "re", "im", "message")
KINDS = ("pole", "zero", "natural", "response", "error")


def columns(names) -> tuple:
    return tuple(names) + FIXED_COLUMNS


def _fmt(x) -> str:
    if isinstance(x, float):
        return "" if math.isnan(x) else repr(x)
    return str(x)


def _float(text) -> float:
    return float(text) if text != "" else math.nan


def encode(names, outcome) -> bytes:
    """The CSV lines of one point (header not included)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    for kind, index, omega, re, im, message in outcome.rows:
        w.writerow([_fmt(float(v)) for v in outcome.values]
                   + [outcome.number, kind, index, _fmt(omega), _fmt(re), _fmt(im), message])
    return buf.getvalue().encode()


def is_parquet(path) -> bool:
    return Path(path).suffix.lower() == ".parquet"


def journal_path(path) -> Path:
    path = Path(path)
    return path.with_name(path.name + ".journal.csv") if is_parquet(path) else path


class Journal:
    """Append-only writer of finished points.

    Parameters
    ----------
    path : path-like
        The output (``.csv``, or ``.parquet`` written at :meth:`finish`).
    names : tuple of str
        Swept parameters (the first columns).
    resume, force : bool
        An existing output is an error unless one of them is given: ``resume``
        keeps its points (they are not computed again), ``force`` discards it.
    """

    def __init__(self, path, names, resume=False, force=False):
        if resume and force:
            raise UsageError("--resume and --force exclude each other")
        self.path = Path(path)
        self.names = tuple(names)
        self.columns = columns(self.names)
        self.journal = journal_path(self.path)
        if is_parquet(self.path):
            _need_pyarrow()
        exists = self.path.exists() or self.journal.exists()
        if exists and not (resume or force):
            raise UsageError(f"{self.path} exists; use --resume to continue that sweep or "
                             "--force to overwrite it")
        self.rows = []                      # rows already on disk (resume)
        if exists and resume:
            self.rows = self._read_existing()
        elif exists and force:
            for p in {self.path, self.journal}:
                if p.exists():
                    p.unlink()
        self.done = {tuple(r[:len(self.names)]) for r in self.rows}
        self.path.parent.mkdir(parents=True, exist_ok=True)
        new = not self.journal.exists()
        self.fd = os.open(self.journal, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        if new:
            self._write((",".join(self.columns) + "\n").encode())

    def _read_existing(self):
        rows = []
        if is_parquet(self.path) and self.path.exists():
            rows += read_table(self.path, self.columns)[1]
        if self.journal.exists():
            _drop_partial_line(self.journal)
            rows += read_table(self.journal, self.columns)[1]
        return rows

    def _write(self, data: bytes):
        view = memoryview(data)
        while view:                          # a regular file takes it whole; loop anyway
            view = view[os.write(self.fd, view):]
        os.fsync(self.fd)

    def append(self, outcome):
        """Write one finished point durably."""
        self._write(encode(self.names, outcome))
        self.done.add(tuple(float(v) for v in outcome.values))

    def close(self):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def finish(self, order):
        """Sort into sweep order and publish atomically (the sweep is complete).

        Parameters
        ----------
        order : list of tuple
            The sweep's points; rows of points not in it keep their file order, after.
        """
        self.close()
        _, rows = read_table(self.journal, self.columns)
        if is_parquet(self.path) and self.path.exists():
            rows = read_table(self.path, self.columns)[1] + rows
        rank = {v: i for i, v in enumerate(order)}
        k = len(self.names)
        rows = sorted(rows, key=lambda r: rank.get(tuple(r[:k]), len(rank)))  # stable
        write_table(self.path, self.columns, rows)
        if self.journal != self.path and self.journal.exists():
            self.journal.unlink()
        return rows


def _drop_partial_line(path):
    """Cut a final line without its newline (a write torn by a power cut)."""
    size = path.stat().st_size
    if size == 0:
        return
    with open(path, "rb+") as f:
        f.seek(size - 1)
        if f.read(1) == b"\n":
            return
        f.seek(0)
        data = f.read()
        f.truncate(data.rfind(b"\n") + 1)


def _need_pyarrow():
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        raise UsageError("a .parquet output needs pyarrow (pip install pyarrow); "
                         "or write .csv") from None


def _typed(row, k):
    """Text cells -> values: floats, point int, kind, index int, floats, message."""
    out = [float(x) for x in row[:k]]
    out += [int(row[k]), row[k + 1], int(row[k + 2]), _float(row[k + 3]), _float(row[k + 4]),
            _float(row[k + 5]), row[k + 6]]
    return tuple(out)


def read_table(path, expected=None):
    """Read a sweep table (CSV or Parquet): ``(columns, rows)``.

    Parameters
    ----------
    path : path-like
    expected : tuple of str, optional
        Required columns (resume): a different layout is a UsageError.

    Returns
    -------
    columns : tuple of str
    rows : list of tuple
        Parameter floats, then point, kind, index, omega, re, im, message.
    """
    path = Path(path)
    if not path.exists():
        raise UsageError(f"{path}: no such file")
    if is_parquet(path):
        _need_pyarrow()
        import pyarrow.parquet as pq
        table = pq.read_table(path)
        cols = tuple(table.column_names)
        _check_columns(path, cols, expected)
        data = table.to_pydict()
        n = table.num_rows
        k = len(cols) - len(FIXED_COLUMNS)
        rows = [tuple(float(data[c][i]) for c in cols[:k])
                + (int(data["point"][i]), data["kind"][i], int(data["index"][i]),
                   _nan(data["omega"][i]), _nan(data["re"][i]), _nan(data["im"][i]),
                   data["message"][i] or "") for i in range(n)]
        return cols, rows
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            cols = tuple(next(reader))
        except StopIteration:
            raise UsageError(f"{path}: empty file, not a sweep table") from None
        _check_columns(path, cols, expected)
        k = len(cols) - len(FIXED_COLUMNS)
        try:
            rows = [_typed(r, k) for r in reader if r]
        except (ValueError, IndexError) as exc:
            raise UsageError(f"{path}: line {reader.line_num}: not a sweep table row "
                             f"({exc})") from None
    return cols, rows


def _nan(x):
    return math.nan if x is None else float(x)


def _check_columns(path, cols, expected):
    if tuple(cols[-len(FIXED_COLUMNS):]) != FIXED_COLUMNS or len(cols) <= len(FIXED_COLUMNS):
        raise UsageError(f"{path}: not a sweep table (columns: {', '.join(cols)})")
    if expected is not None and tuple(cols) != tuple(expected):
        raise UsageError(f"{path} has columns {', '.join(cols)}; this sweep writes "
                         f"{', '.join(expected)} (a different sweep: use another --out "
                         "or --force)")


def write_table(path, cols, rows):
    """Write a whole table atomically (temporary file in the same folder + rename)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        if is_parquet(path):
            _need_pyarrow()
            import pyarrow as pa
            import pyarrow.parquet as pq
            k = len(cols) - len(FIXED_COLUMNS)
            data = {c: [r[i] for r in rows] for i, c in enumerate(cols)}
            types = [pa.float64()] * k + [pa.int64(), pa.string(), pa.int64(), pa.float64(),
                                          pa.float64(), pa.float64(), pa.string()]
            table = pa.table({c: pa.array(data[c], type=t) for c, t in zip(cols, types)})
            pq.write_table(table, tmp)
            with open(tmp, "rb+") as f:
                os.fsync(f.fileno())
        else:
            with open(tmp, "w", newline="") as f:
                f.write(",".join(cols) + "\n")
                w = csv.writer(f, lineterminator="\n")
                for r in rows:
                    w.writerow([_fmt(x) for x in r])
                f.flush()
                os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    fsync_dir(path.parent)


