"""Safe YAML loading that keeps source positions.

Specs are read with a :class:`yaml.SafeLoader` subclass that resolves plain
scalars by the YAML 1.2 core schema (so ``2.1e11`` is a float and ``yes`` is a
string), rejects everything a structure spec never needs (Python and other
non-standard tags, merge keys, duplicate keys, recursive aliases) and bounds
the work an adversarial file can cause (size, nesting depth, alias expansion).
Mappings and sequences come back as :class:`YMap` and :class:`YList`, which
remember where each key and value was written so later stages can report
``file:line:col`` errors.
"""
from __future__ import annotations

import os
import re
import stat
from typing import NamedTuple

import yaml
from yaml.events import (AliasEvent, MappingStartEvent, SequenceStartEvent,
                         StreamEndEvent)
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

from ..errors import SpecError

__all__ = ["Pos", "YMap", "YList", "load_yaml", "load_yaml_text",
           "MAX_DEPTH", "MAX_NODES"]

MAX_DEPTH = 50          # nesting levels of mappings/sequences
MAX_NODES = 100_000     # nodes after expanding aliases
MAX_PLAIN_NODES = 1_000_000  # nodes written out (a generated 10,000-member lattice has ~250,000)


class Pos(NamedTuple):
    """A 1-based position in a spec file."""

    file: str
    line: int
    col: int

    def error(self, message: str) -> SpecError:
        """Return (do not raise) a :class:`SpecError` located here.

        Parameters
        ----------
        message : str
            What is wrong.

        Returns
        -------
        SpecError
        """
        return SpecError(message, self.file, self.line, self.col)

    def __str__(self) -> str:
        # Same shape as SpecError locations; unknown parts are left out.
        where = str(self.file)
        if self.line is not None:
            where += f":{self.line}"
            if self.col is not None:
                where += f":{self.col}"
        return where


class YMap(dict):
    """A YAML mapping with string keys and the positions of its parts.

    Attributes
    ----------
    pos : Pos
        Position of the mapping itself.
    key_pos, value_pos : dict of str to Pos
        Position of each key and of its value.
    """

    def __init__(self, data=(), pos: Pos | None = None,
                 key_pos: dict | None = None, value_pos: dict | None = None):
        super().__init__(data)
        self.pos = pos
        self.key_pos = dict(key_pos or {})
        self.value_pos = dict(value_pos or {})


class YList(list):
    """A YAML sequence and the positions of its items.

    Attributes
    ----------
    pos : Pos
        Position of the sequence itself.
    item_pos : list of Pos
        Position of each item.
    """

    def __init__(self, data=(), pos: Pos | None = None,
                 item_pos: list | None = None):
        super().__init__(data)
        self.pos = pos
        self.item_pos = list(item_pos or [])


# --- YAML 1.2 core schema ----------------------------------------------------
_TAG = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_TAG + t for t in
                                    ("str", "int", "float", "bool", "null"))
_SEQ, _MAP = _TAG + "seq", _TAG + "map"

_NULL_RE = re.compile(r"null|Null|NULL|~|")
_BOOL_RE = re.compile(r"true|True|TRUE|false|False|FALSE")
_INT_RE = re.compile(r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+")
_FLOAT_RE = re.compile(
    r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?"
    r"|[-+]?(\.inf|\.Inf|\.INF)|\.nan|\.NaN|\.NAN")


def _core_tag(value: str) -> str:
    for tag, rx in ((_NULL, _NULL_RE), (_BOOL, _BOOL_RE), (_INT, _INT_RE),
                    (_FLOAT, _FLOAT_RE)):
        if rx.fullmatch(value):
            return tag
    return _STR


def _to_int(v: str) -> int:
    if v.startswith(("0x", "0o")):
        return int(v[2:], 16 if v[1] == "x" else 8)
    return int(v)


def _to_float(v: str) -> float:
    low = v.lower()
    if low.endswith(".inf"):
        return float("-inf") if low.startswith("-") else float("inf")
    if low == ".nan":
        return float("nan")
    return float(_to_int(v)) if v.startswith(("0x", "0o")) else float(v)


_SCALAR_CONVERT = {
    _STR: str,
    _NULL: lambda v: None,
    _BOOL: lambda v: v.lower() == "true",
    _INT: _to_int,
    _FLOAT: _to_float,
}
# Which text an explicitly tagged scalar (``!!int "12"``) may have.
_SCALAR_OK = {_NULL: _NULL_RE, _BOOL: _BOOL_RE, _INT: _INT_RE,
              _FLOAT: re.compile(f"{_FLOAT_RE.pattern}|{_INT_RE.pattern}")}


def _short_tag(tag: str) -> str:
    return "!!" + tag[len(_TAG):] if tag.startswith(_TAG) else tag


class _Loader(yaml.SafeLoader):
    """Composer with depth, alias-expansion and anchor checks.

    Only composition is used; nodes are turned into Python values by
    :func:`_convert`, so PyYAML's constructors (and their tag registry) are
    never consulted.
    """

    def __init__(self, text: str, filename: str):
        super().__init__(text)
        self._file = filename
        self._depth = 0
        self._total = 0          # nodes so far, aliases counted expanded
        self._sizes = {}         # id(node) -> expanded size of its subtree

    def _pos(self, mark) -> Pos:
        return Pos(self._file, mark.line + 1, mark.column + 1)

    def resolve(self, kind, value, implicit):
        if kind is ScalarNode and implicit[0]:
            return _core_tag(value)
        return super().resolve(kind, value, implicit)

    def compose_node(self, parent, index):
        if self.check_event(AliasEvent):
            event = self.peek_event()
            node = self.anchors.get(event.anchor)
            if node is not None:
                size = self._sizes.get(id(node))
                if size is None:   # anchor still open: alias inside itself
                    raise self._pos(event.start_mark).error(
                        f"alias '*{event.anchor}' refers to a node that "
                        "contains it; recursive structures are not allowed")
                self._total += size
                if self._total > MAX_NODES:
                    raise self._pos(event.start_mark).error(
                        "document expands to too many nodes through aliases "
                        "(possible 'billion laughs' attack); limit is "
                        f"{MAX_NODES}")
            return super().compose_node(parent, index)   # undefined alias
        event = self.peek_event()
        if event.anchor is not None and event.anchor in self.anchors:
            first = self.anchors[event.anchor].start_mark.line + 1
            raise self._pos(event.start_mark).error(
                f"duplicate anchor '&{event.anchor}' (first defined at line "
                f"{first})")
        collection = isinstance(event, (SequenceStartEvent, MappingStartEvent))
        if collection:
            # Checked before descending, so deep documents fail long before
            # Python's recursion limit (each level costs ~3 frames).
            self._depth += 1
            if self._depth > MAX_DEPTH:
                raise self._pos(event.start_mark).error(
                    f"nesting deeper than {MAX_DEPTH} levels")
        node = super().compose_node(parent, index)
        if collection:
            self._depth -= 1
            children = (node.value if isinstance(node, SequenceNode)
                        else [n for pair in node.value for n in pair])
            size = 1 + sum(self._sizes[id(c)] for c in children)
        else:
            size = 1
        self._sizes[id(node)] = size
        self._total += 1
        if self._total > MAX_PLAIN_NODES:
            raise self._pos(event.start_mark).error(
                f"document has too many nodes (limit {MAX_PLAIN_NODES})")
        return node


def _describe(value) -> str:
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    return "a string"


def _convert(node, file: str):
    """Turn a composed node into YMap/YList/scalars (a fresh copy per alias)."""
    pos = Pos(file, node.start_mark.line + 1, node.start_mark.column + 1)
    tag = node.tag
    if isinstance(node, ScalarNode):
        if tag not in _SCALAR_CONVERT:
            raise pos.error(_bad_tag_message(tag))
        rx = _SCALAR_OK.get(tag)
        if rx is not None and not rx.fullmatch(node.value):
            raise pos.error(f"{node.value!r} is not a valid {_short_tag(tag)}")
        try:
            return _SCALAR_CONVERT[tag](node.value)
        except (ValueError, OverflowError):   # int() refuses > 4300 digits
            raise pos.error(f"number is too long: {node.value[:20]}...") \
                from None
    if isinstance(node, SequenceNode):
        if tag != _SEQ:
            raise pos.error(_bad_tag_message(tag))
        out = YList(pos=pos)
        for item in node.value:
            out.append(_convert(item, file))
            out.item_pos.append(Pos(file, item.start_mark.line + 1,
                                    item.start_mark.column + 1))
        return out
    assert isinstance(node, MappingNode)
    if tag != _MAP:
        raise pos.error(_bad_tag_message(tag))
    out = YMap(pos=pos)
    for knode, vnode in node.value:
        kpos = Pos(file, knode.start_mark.line + 1, knode.start_mark.column + 1)
        if isinstance(knode, ScalarNode) and (
                knode.tag == _TAG + "merge"
                or (knode.value == "<<" and knode.style is None)):
            raise kpos.error("merge keys ('<<') are not supported; "
                             "write the keys out in full")
        key = _convert(knode, file)
        if not isinstance(key, str):
            shown = (knode.value or "null") if isinstance(knode, ScalarNode) \
                else _describe(key)
            raise kpos.error(f"mapping keys must be strings, got {shown}")
        if key in out:
            raise kpos.error(f"duplicate key {key!r} (first defined at line "
                             f"{out.key_pos[key].line})")
        out[key] = _convert(vnode, file)
        out.key_pos[key] = kpos
        out.value_pos[key] = Pos(file, vnode.start_mark.line + 1,
                                 vnode.start_mark.column + 1)
    return out


def _bad_tag_message(tag: str) -> str:
    short = _short_tag(tag)
    if short.startswith("!!python/"):
        return f"Python object tags are not allowed: '{short}'"
    return (f"unsupported tag '{short}'; only the standard tags !!str, !!int, "
            "!!float, !!bool, !!null, !!seq and !!map are allowed")


# PyYAML names tokens like '<block mapping start>'; say what a user would.
_TOKEN_WORDS = {
    "'<stream end>'": "the end of the file",
    "<stream end>": "the end of the file",
    "'<block end>'": "the end of an indented block",
    "<block end>": "the end of an indented block",
    "'<block mapping start>'": "the start of a new mapping",
    "'<block sequence start>'": "the start of a new list",
    "'<document start>'": "the end of the document",
    "'?'": "a new mapping key",
}


def _translate_yaml_error(exc: yaml.YAMLError, text: str, file: str):
    if isinstance(exc, yaml.reader.ReaderError):
        line = text.count("\n", 0, exc.position) + 1
        col = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        return SpecError(f"character U+{exc.character:04X} is not allowed in "
                         "a YAML file", file, line, col)
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark",
                                                         None)
    problem = getattr(exc, "problem", None) or str(exc)
    if mark is None:
        return SpecError(f"invalid YAML: {problem}", file)
    if problem.startswith("could not find expected ':'") and \
            getattr(exc, "context_mark", None) is not None:
        # The problem mark is wherever scanning gave up (often the next
        # line); the key that lacks its ':' is the useful place.
        mark = exc.context_mark
        return SpecError("could not find expected ':' after this key "
                         "(a key needs ': value')", file, mark.line + 1,
                         mark.column + 1)
    line, col = mark.line + 1, mark.column + 1
    lines = text.split("\n")
    here = lines[mark.line] if mark.line < len(lines) else ""
    if "found character '\\t'" in problem and here[mark.column:][:1] == "\t":
        if here[:mark.column].strip(" \t") == "":
            msg = "tab character used for indentation; YAML allows only spaces"
        else:
            msg = "tab character here is not supported; use spaces instead"
        return SpecError(msg, file, line, col)
    msg = " ".join(problem.split())
    for word, plain in _TOKEN_WORDS.items():
        msg = msg.replace(word, plain)
    ctx, cmark = getattr(exc, "context", None), getattr(exc, "context_mark",
                                                        None)
    if ctx and cmark is not None:
        msg += f" ({ctx} that starts at line {cmark.line + 1})"
    return SpecError(msg, file, line, col)


def load_yaml_text(text: str, filename: str = "<string>") -> YMap:
    """Parse spec text into a :class:`YMap`.

    Parameters
    ----------
    text : str
        YAML text (a leading byte-order mark is ignored).
    filename : str
        Name used in error positions.

    Returns
    -------
    YMap
        The top-level mapping.

    Raises
    ------
    SpecError
        For any YAML problem or violated limit; no ``yaml`` exception escapes.
    """
    if text.startswith("\ufeff"):
        text = text[1:]
    loader = None
    try:
        loader = _Loader(text, filename)
        loader.get_event()                     # STREAM-START
        if loader.check_event(StreamEndEvent):
            raise SpecError("the spec is empty", filename)
        root = loader.compose_document()
        if not loader.check_event(StreamEndEvent):
            event = loader.get_event()
            raise loader._pos(event.start_mark).error(
                "a spec must be a single YAML document (found a second "
                "document here)")
        value = _convert(root, filename)
    except yaml.YAMLError as exc:
        raise _translate_yaml_error(exc, text, filename) from None
    except RecursionError:   # belt and braces; the depth limit comes first
        raise SpecError(f"nesting deeper than {MAX_DEPTH} levels",
                        filename) from None
    finally:
        if loader is not None:
            loader.dispose()
    if isinstance(root, ScalarNode) and root.value == "" and value is None:
        raise SpecError("the spec is empty", filename)
    if not isinstance(value, YMap):
        raise Pos(filename, root.start_mark.line + 1,
                  root.start_mark.column + 1).error(
            "the top level of a spec must be a mapping of keys to values, "
            f"got {_describe(value)}")
    return value


def load_yaml(path, *, max_bytes: int = 2_000_000) -> YMap:
    """Read and parse a spec file.

    Parameters
    ----------
    path : str or os.PathLike
        The spec file.
    max_bytes : int
        Files larger than this are refused before being read.

    Returns
    -------
    YMap
        The top-level mapping.

    Raises
    ------
    SpecError
        If the file is missing, unreadable, too large, not UTF-8, or not a
        valid single-document YAML mapping.
    """
    name = os.fspath(path)
    name = name.decode(errors="replace") if isinstance(name, bytes) else name
    try:
        st = os.stat(name)
    except (FileNotFoundError, NotADirectoryError):
        raise SpecError("no such file", name) from None
    except OSError as exc:
        raise SpecError(f"cannot read file: {exc.strerror}", name) from None
    if stat.S_ISDIR(st.st_mode):
        raise SpecError("is a directory, not a spec file", name)
    if not stat.S_ISREG(st.st_mode):
        raise SpecError("is not a regular file", name)
    if st.st_size > max_bytes:
        raise SpecError(f"file is too large: {st.st_size} bytes "
                        f"(limit {max_bytes})", name)
    try:
        with open(name, "rb") as fh:
            data = fh.read(max_bytes + 1)   # bounded even if the file grows
    except OSError as exc:
        raise SpecError(f"cannot read file: {exc.strerror}", name) from None
    if len(data) > max_bytes:
        raise SpecError(f"file is too large: more than {max_bytes} bytes "
                        f"(limit {max_bytes})", name)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        good = data[:exc.start].decode("utf-8")
        line = good.count("\n") + 1
        col = len(good) - (good.rfind("\n") + 1) + 1
        if line == 1 and good.startswith("\ufeff"):
            col -= 1
        raise SpecError(f"not valid UTF-8 text (byte 0x{data[exc.start]:02x})",
                        name, line, col) from None
    return load_yaml_text(text, name)
