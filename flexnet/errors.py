"""Exceptions raised by flexnet.

Every exception subclasses a built-in so callers can catch it the way they
would catch the built-in, and spec errors carry the position of the offending
text so messages read ``file:line:col: message``.
"""
from __future__ import annotations


class FlexnetError(Exception):
    """Base class of all flexnet errors."""


class SpecError(FlexnetError, ValueError):
    """A structure spec (or an override of it) is invalid.

    Parameters
    ----------
    message : str
        What is wrong, in words a user can act on.
    file : str, optional
        Path of the spec file.
    line, col : int, optional
        1-based position of the offending text.
    """

    def __init__(self, message: str, file: str | None = None,
                 line: int | None = None, col: int | None = None):
        self.message = message
        self.file = file
        self.line = line
        self.col = col
        super().__init__(str(self))

    def __str__(self) -> str:
        where = self.file or "<spec>"
        if self.line is not None:
            where += f":{self.line}"
            if self.col is not None:
                where += f":{self.col}"
        return f"{where}: {self.message}"


class UsageError(FlexnetError, ValueError):
    """Bad command-line or API arguments (not a spec problem)."""


class AnalysisError(FlexnetError, RuntimeError):
    """A valid model could not be analysed (e.g. a root could not be refined)."""


class PrecisionWarning(UserWarning):
    """Double precision cannot decide a result (e.g. a near pole-zero cancellation)."""
