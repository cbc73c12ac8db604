"""Writing result files so that nothing is lost.

Every file flexnet writes goes through :func:`atomic_write`: the data go to a
temporary file in the destination's directory, are flushed to disk, and the
temporary file is renamed over the destination (``os.replace``, atomic on
POSIX and Windows).  A crash, a full disk or Ctrl-C leaves either the old
file or the new one, never a truncated mix, and an existing file is never
replaced unless asked (``force``).  :func:`check_output_path` lets a command
refuse a bad output path *before* a long computation.
"""
from __future__ import annotations

import os
import tempfile

from .errors import UsageError

__all__ = ["check_output_path", "atomic_write", "fsync_dir"]


def check_output_path(path, force: bool = False, option: str = "--force") -> str:
    """Check that ``path`` can be written, before computing anything.

    Parameters
    ----------
    path : str or os.PathLike
        The output file.
    force : bool
        Allow replacing an existing file.
    option : str
        The command-line option that would allow it (for the message).

    Returns
    -------
    str
        The path as a string.

    Raises
    ------
    UsageError
        The directory does not exist or is not writable, the path is a
        directory, or the file exists and ``force`` is false.
    """
    name = os.fspath(path)
    if not isinstance(name, str):
        name = os.fsdecode(name)
    if not name:
        raise UsageError("the output path is empty")
    folder = os.path.dirname(os.path.abspath(name))
    if not os.path.isdir(folder):
        raise UsageError(f"cannot write '{name}': the directory '{folder}' does not exist")
    if os.path.isdir(name):
        raise UsageError(f"cannot write '{name}': it is a directory")
    if os.path.lexists(name) and not force:
        raise UsageError(f"'{name}' already exists; it is never overwritten unless you "
                         f"pass {option}")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"cannot write '{name}': the directory '{folder}' is not writable")
    return name


def atomic_write(path, data, force: bool = False, mode: int = 0o644) -> str:
    """Write ``data`` to ``path`` atomically (temporary file + rename).

    Parameters
    ----------
    path : str or os.PathLike
        Destination file.
    data : str, bytes or callable
        The content; a callable is called with a binary file object to write
        into (e.g. ``lambda fh: numpy.save(fh, a)``).  Text is UTF-8.
    force : bool
        Replace an existing file (otherwise :class:`UsageError`).
    mode : int
        Permission bits of the new file (before the umask).

    Returns
    -------
    str
        The path written.

    Raises
    ------
    UsageError
        See :func:`check_output_path`.
    """
    name = check_output_path(path, force)
    folder = os.path.dirname(os.path.abspath(name))
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(name)}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            if callable(data):
                data(fh)
            else:
                fh.write(data.encode("utf-8") if isinstance(data, str) else bytes(data))
            fh.flush()
            os.fsync(fh.fileno())
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, mode & ~umask)
        if not force and os.path.lexists(name):
            # appeared while we were writing: still never clobber it
            raise UsageError(f"'{name}' already exists; it is never overwritten unless you "
                             "pass --force")
        os.replace(tmp, name)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    fsync_dir(folder)
    return name


def fsync_dir(folder):
    """fsync a directory so a rename in it is durable (not possible everywhere)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
