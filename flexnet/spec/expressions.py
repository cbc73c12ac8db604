"""A small, safe arithmetic expression language for spec values.

Expressions such as ``"pi**2 * EI / L**2"`` are parsed with :func:`ast.parse`
and then checked and evaluated by walking the tree here; nothing is ever
passed to ``eval``/``exec``. Only numbers, names, ``+ - * / ** %``, unary
``+ -`` and calls of a fixed set of math functions are accepted, and all
arithmetic is done in floats so huge powers overflow instead of hanging.
"""
from __future__ import annotations

import ast
import difflib
import math
import re
import warnings
from dataclasses import dataclass, field
from collections.abc import Iterable, Mapping

from ..errors import SpecError
from .yaml_loader import Pos

__all__ = ["Expression", "is_number_literal", "did_you_mean", "FUNCTIONS",
           "CONSTANTS", "RESERVED_NAMES", "MAX_LENGTH", "MAX_NODES"]

MAX_LENGTH = 500
MAX_NODES = 200


def _minmax(fn):
    return lambda *args: fn(args)


# name -> (implementation, min args, max args or None for "any")
FUNCTIONS = {
    "sqrt": (math.sqrt, 1, 1), "exp": (math.exp, 1, 1),
    "log": (math.log, 1, 2), "log10": (math.log10, 1, 1),
    "sin": (math.sin, 1, 1), "cos": (math.cos, 1, 1), "tan": (math.tan, 1, 1),
    "asin": (math.asin, 1, 1), "acos": (math.acos, 1, 1),
    "atan": (math.atan, 1, 1), "atan2": (math.atan2, 2, 2),
    "sinh": (math.sinh, 1, 1), "cosh": (math.cosh, 1, 1),
    "tanh": (math.tanh, 1, 1), "abs": (math.fabs, 1, 1),
    "min": (_minmax(min), 1, None), "max": (_minmax(max), 1, None),
    "hypot": (math.hypot, 1, None),
    "floor": (math.floor, 1, 1), "ceil": (math.ceil, 1, 1),
}
CONSTANTS = {"pi": math.pi, "e": math.e, "tau": math.tau}
#: Names a parameter may not take.
RESERVED_NAMES = frozenset(FUNCTIONS) | frozenset(CONSTANTS)

_ALLOWED_FUNCS = ", ".join(FUNCTIONS)
_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/",
           ast.Pow: "**", ast.Mod: "%"}
_OP_SYMBOLS = {ast.FloorDiv: "//", ast.MatMult: "@", ast.LShift: "<<",
               ast.RShift: ">>", ast.BitAnd: "&", ast.BitOr: "|",
               ast.BitXor: "^", ast.Invert: "~", ast.Not: "not"}
# Friendly names for constructs we refuse.
_FORBIDDEN = {
    ast.Attribute: "attribute access is", ast.Subscript: "indexing is",
    ast.Lambda: "lambda functions are", ast.ListComp: "comprehensions are",
    ast.SetComp: "comprehensions are", ast.DictComp: "comprehensions are",
    ast.GeneratorExp: "comprehensions are",
    ast.IfExp: "conditional expressions ('x if c else y') are",
    ast.Compare: "comparisons are",
    ast.BoolOp: "boolean operators (and/or) are",
    ast.JoinedStr: "f-strings are", ast.FormattedValue: "f-strings are",
    ast.List: "lists are", ast.Tuple: "tuples are", ast.Set: "sets are",
    ast.Dict: "dictionaries are", ast.NamedExpr: "assignment expressions are",
    ast.Starred: "starred arguments are", ast.Slice: "slices are",
    ast.Await: "'await' is", ast.Yield: "'yield' is",
    ast.YieldFrom: "'yield' is",
}

_NUMBER_RE = re.compile(
    r"\s*[-+]?(([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][-+]?[0-9]+)?"
    r"|0[xX][0-9a-fA-F]+|0[oO][0-7]+)\s*")


def is_number_literal(text: str) -> bool:
    """Tell whether a string is just a number, such as ``" 2e11 "``.

    Parameters
    ----------
    text : str

    Returns
    -------
    bool
        True for decimal, exponent, hex (``0x``) and octal (``0o``) forms
        with optional sign and surrounding spaces.
    """
    return isinstance(text, str) and _NUMBER_RE.fullmatch(text) is not None


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """Return ``"; did you mean 'x'?"`` for a close candidate, else ``""``.

    Parameters
    ----------
    name : str
        The unknown name.
    candidates : iterable of str
        The names that exist.

    Returns
    -------
    str
    """
    candidates = list(candidates)
    for c in candidates:          # a case slip is the likeliest typo
        if c.lower() == name.lower():
            return f"; did you mean {c!r}?"
    close = difflib.get_close_matches(name, candidates, n=1, cutoff=0.5)
    return f"; did you mean {close[0]!r}?" if close else ""


def _fmt(x: float) -> str:
    s = f"{x:.12g}"
    return s if float(s) == x else repr(x)


@dataclass(frozen=True)
class Expression:
    """A parsed, validated arithmetic expression.

    Create with :meth:`parse`, not directly.

    Attributes
    ----------
    text : str
        The expression as written.
    pos : Pos
        Where it was written (the YAML scalar).
    names : frozenset of str
        Free variable names (functions and constants excluded).
    """

    text: str
    pos: Pos
    names: frozenset
    _tree: ast.Expression = field(repr=False, compare=False)
    _src: str = field(repr=False, compare=False)      # stripped text parsed
    _lead: int = field(repr=False, compare=False)     # chars stripped in front
    _order: tuple = field(repr=False, compare=False)  # names, first use first

    def __str__(self) -> str:
        return self.text

    # -- errors ---------------------------------------------------------------
    def _error(self, message: str, node: ast.AST | None = None) -> SpecError:
        return _error_at(self.pos, message, self._src, self._lead, node)

    def _seg(self, node: ast.AST) -> str:
        return ast.get_source_segment(self._src, node) or ast.unparse(node)

    # -- parsing --------------------------------------------------------------
    @classmethod
    def parse(cls, text: str, pos: Pos) -> "Expression":
        """Parse and validate an expression.

        Parameters
        ----------
        text : str
            The expression, e.g. ``"2*P2*sigma*l"``.
        pos : Pos
            Position of the text in the spec, used for errors.

        Returns
        -------
        Expression

        Raises
        ------
        SpecError
            On a syntax error, a construct outside the language, a wrong
            number of function arguments, or a too long/complex expression.
        """
        if not isinstance(text, str):
            raise _error_at(pos, f"an expression must be a string, got "
                            f"{type(text).__name__}")
        if len(text) > MAX_LENGTH:
            raise _error_at(pos, f"expression is too long ({len(text)} "
                            f"characters; limit {MAX_LENGTH})")
        src = text.strip()
        lead = len(text) - len(text.lstrip())
        if not src:
            raise _error_at(pos, "empty expression")
        try:
            with warnings.catch_warnings():
                # e.g. "2if" warns "invalid decimal literal" on stderr
                warnings.simplefilter("ignore")
                tree = ast.parse(src, mode="eval")
        except SyntaxError as exc:
            off = exc.offset - 1 if exc.offset and exc.lineno == 1 else 0
            raise _error_at(pos, f"invalid expression {text!r}: {exc.msg}",
                            offset=lead + off) from None
        except (ValueError, MemoryError, RecursionError) as exc:
            raise _error_at(pos, f"invalid expression {text!r}: {exc}") \
                from None
        count = sum(isinstance(n, (ast.expr, ast.keyword))
                    for n in ast.walk(tree))
        if count > MAX_NODES:
            raise _error_at(pos, f"expression is too complex ({count} parts; "
                            f"limit {MAX_NODES})")
        order: list[str] = []
        _check(tree.body, src, lead, pos, order)
        return cls(text, pos, frozenset(order), tree, src, lead, tuple(order))

    # -- evaluation -----------------------------------------------------------
    def evaluate(self, env: Mapping[str, float]) -> float:
        """Evaluate in float arithmetic.

        Parameters
        ----------
        env : mapping of str to float
            Values of the free names.

        Returns
        -------
        float
            A finite result.

        Raises
        ------
        SpecError
            For an unknown name, division by zero, a math domain error,
            overflow or a non-finite result, at :attr:`pos`.
        """
        for name in self._order:       # report the first unknown, as written
            if name not in env:
                raise self._error(
                    f"unknown parameter {name!r} in expression {self.text!r}"
                    + did_you_mean(name, env.keys()))
        return self._eval(self._tree.body, env)

    def _what(self, node: ast.AST) -> str:
        seg = self._seg(node)
        return "the result" if seg == self._src else repr(seg)

    def _finite(self, value: float, node: ast.AST, what: str) -> float:
        if math.isinf(value):
            raise self._error(f"overflow in {self.text!r}: {what} is too "
                              "large for a float", node)
        if math.isnan(value):
            raise self._error(f"{what} in {self.text!r} is not a number (NaN)",
                              node)
        return value

    def _eval(self, node: ast.AST, env: Mapping[str, float]) -> float:
        if isinstance(node, ast.Constant):
            return float(node.value)
        if isinstance(node, ast.Name):
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            value = env[node.id]
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise self._error(f"value of {node.id!r} is not a number: "
                                  f"{value!r}", node)
            if not math.isfinite(value):
                raise self._error(f"value of {node.id!r} is not finite: "
                                  f"{value!r}", node)
            return float(value)
        if isinstance(node, ast.UnaryOp):
            v = self._eval(node.operand, env)
            return -v if isinstance(node.op, ast.USub) else v
        if isinstance(node, ast.BinOp):
            a, b = self._eval(node.left, env), self._eval(node.right, env)
            op = type(node.op)
            if op in (ast.Div, ast.Mod) and b == 0.0:
                raise self._error(
                    f"division by zero in {self.text!r} ({self._seg(node.right)!r}"
                    " is 0)", node)
            if op is ast.Pow and a == 0.0 and b < 0.0:
                raise self._error(f"division by zero in {self.text!r} "
                                  f"(0 ** {_fmt(b)})", node)
            try:
                if op is ast.Add:
                    r = a + b
                elif op is ast.Sub:
                    r = a - b
                elif op is ast.Mult:
                    r = a * b
                elif op is ast.Div:
                    r = a / b
                elif op is ast.Mod:
                    r = a % b
                else:
                    r = math.pow(a, b)   # raises instead of going complex
            except ValueError:
                raise self._error(
                    f"math domain error in {self.text!r}: ({_fmt(a)}) ** "
                    f"{_fmt(b)} is not a real number", node) from None
            except OverflowError:
                r = math.inf
            return self._finite(r, node, self._what(node))
        # Only whitelisted calls survive _check.
        fn = FUNCTIONS[node.func.id][0]
        args = [self._eval(a, env) for a in node.args]
        call = f"{node.func.id}({', '.join(_fmt(a) for a in args)})"
        try:
            r = float(fn(*args))
        except ValueError:
            raise self._error(f"math domain error in {self.text!r}: {call} is "
                              "undefined", node) from None
        except OverflowError:
            raise self._error(f"overflow in {self.text!r}: {call} is too large "
                              "for a float", node) from None
        return self._finite(r, node, call)


def _error_at(pos: Pos | None, message: str, src: str = "", lead: int = 0,
              node: ast.AST | None = None, offset: int | None = None):
    """A SpecError at ``pos``, shifted to the offending column if known."""
    if node is not None and getattr(node, "lineno", 0) == 1:
        # col_offset counts UTF-8 bytes; convert to characters.
        offset = lead + len(src.encode()[:node.col_offset].decode(
            errors="ignore"))
    if pos is None:
        return SpecError(message)
    col = pos.col + offset if (offset and pos.col is not None) else pos.col
    return SpecError(message, pos.file, pos.line, col)


def _check(node: ast.AST, src: str, lead: int, pos: Pos,
           names: list[str]) -> None:
    """Reject anything outside the language; collect free names in order."""
    def fail(message):
        return _error_at(pos, message, src, lead, node)

    def seg(n):
        return ast.get_source_segment(src, n) or ast.unparse(n)

    if isinstance(node, ast.Constant):
        v = node.value
        if isinstance(v, bool) or v is None:
            raise fail(f"{v!r} is not allowed in expressions; write a number")
        if isinstance(v, (str, bytes)):
            raise fail(f"strings are not allowed in expressions: {seg(node)}")
        if isinstance(v, complex):
            raise fail(f"complex numbers are not allowed in expressions: "
                       f"{seg(node)}")
        if not isinstance(v, (int, float)):
            raise fail(f"{seg(node)!r} is not allowed in expressions")
        try:
            ok = math.isfinite(float(v))
        except OverflowError:
            ok = False
        if not ok:   # e.g. 1e999, which Python reads as inf
            raise fail(f"number too large for a float: {seg(node)[:30]}")
    elif isinstance(node, ast.Name):
        if node.id.startswith("_"):
            raise fail(f"names starting with '_' are not allowed in "
                       f"expressions: {node.id!r}")
        if node.id in FUNCTIONS:
            raise fail(f"function {node.id!r} must be called, e.g. "
                       f"'{node.id}(x)'")
        if node.id not in CONSTANTS and node.id not in names:
            names.append(node.id)
    elif isinstance(node, ast.UnaryOp):
        if not isinstance(node.op, (ast.UAdd, ast.USub)):
            sym = _OP_SYMBOLS.get(type(node.op), type(node.op).__name__)
            raise fail(f"operator {sym!r} is not allowed in expressions; "
                       "allowed operators: + - * / ** %")
        _check(node.operand, src, lead, pos, names)
    elif isinstance(node, ast.BinOp):
        if type(node.op) not in _BINOPS:
            sym = _OP_SYMBOLS.get(type(node.op), type(node.op).__name__)
            raise fail(f"operator {sym!r} is not allowed in expressions: "
                       f"{seg(node)!r}; allowed operators: + - * / ** %")
        _check(node.left, src, lead, pos, names)
        _check(node.right, src, lead, pos, names)
    elif isinstance(node, ast.Call):
        func = node.func
        if not isinstance(func, ast.Name):
            if isinstance(func, ast.Attribute):
                node = func
                raise fail(f"attribute access is not allowed in expressions: "
                           f"{seg(func)!r}")
            raise fail(f"only named functions can be called: {seg(node)!r}")
        fname = func.id
        if fname.startswith("_"):
            raise fail(f"names starting with '_' are not allowed in "
                       f"expressions: {fname!r}")
        if fname not in FUNCTIONS:
            what = (f"{fname!r} is a constant, not a function"
                    if fname in CONSTANTS else
                    f"function {fname!r} is not allowed")
            raise fail(f"{what}; allowed functions: {_ALLOWED_FUNCS}")
        if node.keywords:
            raise fail(f"keyword arguments are not allowed in expressions: "
                       f"{seg(node)!r}")
        for a in node.args:
            if isinstance(a, ast.Starred):
                raise fail(f"starred arguments are not allowed in "
                           f"expressions: {seg(node)!r}")
        _, lo, hi = FUNCTIONS[fname]
        n = len(node.args)
        if n < lo or (hi is not None and n > hi):
            want = (f"{lo}" if lo == hi else f"{lo} or {hi}" if hi
                    else f"at least {lo}")
            plural = "" if want == "1" else "s"
            raise fail(f"function {fname!r} takes {want} argument{plural}, "
                       f"got {n}: {seg(node)!r}")
        for a in node.args:
            _check(a, src, lead, pos, names)
    else:
        what = _FORBIDDEN.get(type(node), f"'{type(node).__name__}' is")
        raise fail(f"{what} not allowed in expressions: {seg(node)!r}")
