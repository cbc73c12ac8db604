"""Tests of the spec infrastructure: YAML loading, expressions, parameters."""
from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping

import pytest

from flexnet.errors import SpecError, UsageError
from flexnet.spec import yaml_loader
from flexnet.spec.expressions import Expression, is_number_literal
from flexnet.spec.parameters import Environment, ParamDef, ParameterTable
from flexnet.spec.yaml_loader import (Pos, YList, YMap, load_yaml,
                                      load_yaml_text)


def yaml_error(text: str, filename: str = "s.yaml") -> str:
    with pytest.raises(SpecError) as info:
        load_yaml_text(text, filename)
    return str(info.value)


# --- YAML loading ------------------------------------------------------------
class TestYamlValues:
    def test_yaml12_floats(self):
        d = load_yaml_text("a: 2.1e11\nb: 1e-3\nc: .5\nd: -3.\ne: +1.5E+3\n")
        assert d == {"a": 2.1e11, "b": 1e-3, "c": 0.5, "d": -3.0, "e": 1500.0}
        assert all(type(v) is float for v in d.values())

    def test_special_floats_are_kept(self):
        d = load_yaml_text("a: .inf\nb: -.inf\nc: .nan\nd: .Inf\n")
        assert d["a"] == math.inf and d["b"] == -math.inf
        assert math.isnan(d["c"]) and d["d"] == math.inf

    def test_ints(self):
        d = load_yaml_text("a: 12\nb: 0x1F\nc: 0o17\nd: -3\ne: +4\n")
        assert d == {"a": 12, "b": 31, "c": 15, "d": -3, "e": 4}
        assert all(type(v) is int for v in d.values())

    def test_only_core_booleans(self):
        d = load_yaml_text("a: true\nb: False\nc: TRUE\nd: yes\ne: no\n"
                           "f: on\ng: off\nh: y\ni: n\n")
        assert d["a"] is True and d["b"] is False and d["c"] is True
        assert [d[k] for k in "defghi"] == ["yes", "no", "on", "off", "y", "n"]

    def test_nulls(self):
        d = load_yaml_text("a: null\nb: Null\nc: NULL\nd: ~\ne:\n")
        assert d == dict.fromkeys("abcde")

    def test_yaml11_forms_are_strings(self):
        d = load_yaml_text("a: 1:30\nb: 0b101\nc: 2001-01-01\nd: 1_000\n")
        assert d == {"a": "1:30", "b": "0b101", "c": "2001-01-01",
                     "d": "1_000"}

    def test_quoted_scalars_are_strings(self):
        d = load_yaml_text("a: '1.0'\nb: \"true\"\nc: 'null'\n")
        assert d == {"a": "1.0", "b": "true", "c": "null"}

    def test_standard_explicit_tags(self):
        d = load_yaml_text("a: !!str 12\nb: !!float 3\nc: !!int '7'\n")
        assert d == {"a": "12", "b": 3.0, "c": 7}
        assert type(d["b"]) is float
        assert "'x' is not a valid !!int" in yaml_error("a: !!int x\n")

    def test_huge_integer_is_an_error_not_a_crash(self):
        assert "number is too long" in yaml_error("a: " + "9" * 5000 + "\n")
        assert load_yaml_text("a: " + "9" * 400 + ".0\n")["a"] == math.inf

    def test_bom_is_ignored(self):
        assert load_yaml_text("\ufeffa: 1\n") == {"a": 1}


class TestPositions:
    def test_map_and_list_positions(self):
        d = load_yaml_text("top:\n  k: 1\n  lst:\n    - x\n    - [1, 2]\n",
                           "f.yaml")
        assert isinstance(d, YMap) and d.pos == Pos("f.yaml", 1, 1)
        inner = d["top"]
        assert isinstance(inner, YMap)
        assert inner.key_pos["k"] == Pos("f.yaml", 2, 3)
        assert inner.value_pos["k"] == Pos("f.yaml", 2, 6)
        lst = inner["lst"]
        assert isinstance(lst, YList) and lst == ["x", [1, 2]]
        assert lst.pos == Pos("f.yaml", 4, 5)
        assert lst.item_pos == [Pos("f.yaml", 4, 7), Pos("f.yaml", 5, 7)]
        assert lst[1].item_pos[1] == Pos("f.yaml", 5, 11)

    def test_pos_error_returns_spec_error(self):
        err = Pos("a.yaml", 3, 4).error("bad")
        assert isinstance(err, SpecError)
        assert str(err) == "a.yaml:3:4: bad"
        assert str(Pos("a.yaml", 3, 4)) == "a.yaml:3:4"

    def test_aliases_give_independent_copies(self):
        d = load_yaml_text("a: &x {k: 1}\nb: *x\n")
        assert d["a"] == d["b"] == {"k": 1}
        d["b"]["k"] = 2
        assert d["a"]["k"] == 1


class TestYamlErrors:
    def test_duplicate_key(self):
        msg = yaml_error("a: 1\nEI: 2\nb: 3\nEI: 4\n")
        assert msg == ("s.yaml:4:1: duplicate key 'EI' (first defined at "
                       "line 2)")

    def test_merge_key(self):
        msg = yaml_error("base: &b {x: 1}\nel:\n  <<: *b\n")
        assert msg.startswith("s.yaml:3:3: merge keys ('<<') are not supported")

    def test_quoted_merge_key_is_a_plain_key(self):
        assert load_yaml_text("'<<': 1\n") == {"<<": 1}

    def test_non_string_keys(self):
        assert yaml_error("a: 1\n1: x\n") == \
            "s.yaml:2:1: mapping keys must be strings, got 1"
        assert "mapping keys must be strings, got null" in yaml_error(
            "null: x\n")
        assert "got a list" in yaml_error("[1]: x\n")

    def test_tab_indentation(self):
        msg = yaml_error("a:\n  b: 1\n\tc: 2\n")
        assert msg == ("s.yaml:3:1: tab character used for indentation; "
                       "YAML allows only spaces")
        assert yaml_error("a:\n  \tb: 1\n").startswith("s.yaml:2:3: tab")

    def test_tab_inside_block_scalar_is_content(self):
        assert load_yaml_text("a: |\n  x\n  \ty\n") == {"a": "x\n\ty\n"}

    def test_malformed_yaml_positions(self):
        assert yaml_error("a: b: c\n") == \
            "s.yaml:1:5: mapping values are not allowed here"
        msg = yaml_error("a: 1\nb: 'open\n")
        assert msg.startswith("s.yaml:3:1: found unexpected end of stream")
        assert "quoted scalar that starts at line 2" in msg
        msg = yaml_error("a: [1, 2\n")
        assert msg.startswith("s.yaml:2:1: expected ',' or ']'")
        assert "the end of the file" in msg and "<stream end>" not in msg

    def test_missing_colon_points_at_the_key(self):
        assert yaml_error("a: 1\nbad\n").startswith(
            "s.yaml:2:1: could not find expected ':'")

    def test_undefined_alias_and_duplicate_anchor(self):
        assert yaml_error("a: *nope\n") == \
            "s.yaml:1:4: found undefined alias 'nope'"
        assert yaml_error("a: &x 1\nb: &x 2\n") == \
            "s.yaml:2:4: duplicate anchor '&x' (first defined at line 1)"

    def test_recursive_alias(self):
        assert "recursive structures are not allowed" in yaml_error(
            "a: &x [1, *x]\n")

    def test_control_character(self):
        assert yaml_error("a: \x01\n").startswith(
            "s.yaml:1:4: character U+0001 is not allowed")

    def test_billion_laughs_fails_fast(self):
        lines = ['l0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol",'
                 '"lol"]']
        for i in range(1, 10):
            lines.append(f"l{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9)
                         + "]")
        start = time.perf_counter()
        msg = yaml_error("\n".join(lines) + "\n")
        assert time.perf_counter() - start < 2.0
        assert "too many nodes through aliases" in msg
        assert "billion laughs" in msg
        # Reported at an alias on the line where the expansion passes 1e5.
        assert msg.startswith("s.yaml:6:")

    def test_moderate_alias_use_is_fine(self):
        text = "a: &x [1, 2, 3]\n" + "".join(f"b{i}: *x\n" for i in range(100))
        assert load_yaml_text(text)["b99"] == [1, 2, 3]

    @pytest.mark.parametrize("text", [
        "a: " + "[" * 100_000 + "]" * 100_000 + "\n",
        "a: " + "{k: " * 100_000 + "\n",
        "- " * 100_000 + "x\n",
    ], ids=["flow-sequence", "flow-mapping", "block-sequence"])
    def test_deep_nesting_fails_fast(self, text):
        start = time.perf_counter()
        with pytest.raises(SpecError) as info:    # not RecursionError
            load_yaml_text(text, "s.yaml")
        assert time.perf_counter() - start < 2.0
        assert "nesting deeper than 50 levels" in str(info.value)

    def test_nesting_limit_boundary(self):
        ok = "a: " + "[" * 49 + "]" * 49 + "\n"       # 50 levels with top map
        assert load_yaml_text(ok)["a"] is not None
        assert "nesting deeper" in yaml_error("a: " + "[" * 50 + "]" * 50)

    @pytest.mark.parametrize("text", ["", "# only\n  # comments\n", "---\n"])
    def test_empty(self, text):
        assert yaml_error(text) == "s.yaml: the spec is empty"

    def test_top_level_must_be_mapping(self):
        assert yaml_error("- a\n- b\n") == (
            "s.yaml:1:1: the top level of a spec must be a mapping of keys "
            "to values, got a list")
        assert "got a string" in yaml_error("just text\n")

    def test_multiple_documents(self):
        msg = yaml_error("a: 1\n---\nb: 2\n")
        assert msg.startswith("s.yaml:2:1: a spec must be a single YAML "
                              "document")

    @pytest.mark.parametrize("tag", ["!!python/object/apply:os.system ['ls']",
                                     "!!python/name:os.system",
                                     "!!python/object:builtins.dict {}"])
    def test_python_tags(self, tag):
        msg = yaml_error(f"a: {tag}\n")
        assert msg.startswith("s.yaml:1:4: Python object tags are not allowed")

    @pytest.mark.parametrize("text", ["a: !foo x\n", "a: !!set {x}\n",
                                      "a: !!timestamp 2001-01-01\n",
                                      "a: !!binary aGk=\n"])
    def test_non_standard_tags(self, text):
        assert "unsupported tag" in yaml_error(text)

    def test_uses_safe_loader(self):
        assert issubclass(yaml_loader._Loader, yaml_loader.yaml.SafeLoader)


class TestFiles:
    def test_good_file(self, tmp_path):
        p = tmp_path / "hub.yaml"
        p.write_text("a: 1\n")
        d = load_yaml(p)
        assert d == {"a": 1} and d.key_pos["a"] == Pos(str(p), 1, 1)

    def test_missing(self, tmp_path):
        p = tmp_path / "nope.yaml"
        with pytest.raises(SpecError) as info:
            load_yaml(p)
        assert str(info.value) == f"{p}: no such file"

    def test_directory(self, tmp_path):
        with pytest.raises(SpecError, match="is a directory, not a spec file"):
            load_yaml(tmp_path)

    def test_too_large_checked_before_reading(self, tmp_path, monkeypatch):
        p = tmp_path / "big.yaml"
        p.write_text("a: 1\n" * 4)                        # 20 bytes

        def no_open(*a, **k):
            raise AssertionError("file was opened")
        monkeypatch.setattr(yaml_loader, "open", no_open, raising=False)
        with pytest.raises(SpecError) as info:
            load_yaml(p, max_bytes=10)
        assert str(info.value) == \
            f"{p}: file is too large: 20 bytes (limit 10)"

    def test_unreadable(self, tmp_path, monkeypatch):
        p = tmp_path / "locked.yaml"
        p.write_text("a: 1\n")

        def denied(*a, **k):
            raise PermissionError(13, "Permission denied")
        monkeypatch.setattr(yaml_loader, "open", denied, raising=False)
        with pytest.raises(SpecError) as info:
            load_yaml(p)
        assert str(info.value) == f"{p}: cannot read file: Permission denied"

    def test_not_utf8(self, tmp_path):
        p = tmp_path / "latin1.yaml"
        p.write_bytes(b"a: 1\nname: caf\xe9\n")
        with pytest.raises(SpecError) as info:
            load_yaml(p)
        assert str(info.value) == \
            f"{p}:2:10: not valid UTF-8 text (byte 0xe9)"

    def test_bom_file(self, tmp_path):
        p = tmp_path / "bom.yaml"
        p.write_bytes(b"\xef\xbb\xbfa: 1\n")
        assert load_yaml(p) == {"a": 1}

    def test_empty_file(self, tmp_path):
        p = tmp_path / "empty.yaml"
        p.write_text("")
        with pytest.raises(SpecError, match="the spec is empty"):
            load_yaml(p)

    def test_error_names_the_file(self, tmp_path):
        p = tmp_path / "bad.yaml"
        p.write_text("a: 1\na: 2\n")
        with pytest.raises(SpecError) as info:
            load_yaml(str(p))
        assert info.value.file == str(p) and info.value.line == 2


# --- expressions -------------------------------------------------------------
P = Pos("e.yaml", 3, 10)


def expr_error(text: str, env=None) -> SpecError:
    with pytest.raises(SpecError) as info:
        Expression.parse(text, P).evaluate(env or {})
    return info.value


class TestExpressionValues:
    @pytest.mark.parametrize("text, env, expected", [
        ("2*P2*sigma*l", {"P2": 1.5, "sigma": 2, "l": 3}, 18.0),
        ("sqrt(3)/2", {}, math.sqrt(3) / 2),
        ("pi**2 * EI / L**2", {"EI": 4.0, "L": 2.0}, math.pi ** 2),
        ("-a + +b - 7 % 4", {"a": 1, "b": 5}, 1.0),
        ("e + tau", {}, math.e + math.tau),
        ("atan2(1, 1) * 4", {}, math.pi),
        ("hypot(3, 4) + min(5, 2, 9) + max(1, 8)", {}, 15.0),
        ("floor(2.5) + ceil(2.5) + abs(-2)", {}, 7.0),
        ("log(8, 2) + log10(100) + log(exp(1))", {}, 6.0),
        ("sinh(0) + cosh(0) + tanh(0) + cos(0) + sin(0) + tan(0)", {}, 2.0),
        ("asin(1) + acos(1) + atan(0)", {}, math.pi / 2),
        ("7 / 2", {}, 3.5),
    ])
    def test_values(self, text, env, expected):
        result = Expression.parse(text, P).evaluate(env)
        assert type(result) is float
        assert result == pytest.approx(expected, rel=1e-15)

    def test_attributes_and_names(self):
        ex = Expression.parse("pi**2 * EI / L**2 + sqrt(EI)", P)
        assert ex.text == "pi**2 * EI / L**2 + sqrt(EI)" and ex.pos == P
        assert ex.names == frozenset({"EI", "L"})
        assert isinstance(ex.names, frozenset)

    def test_immutable(self):
        ex = Expression.parse("a", P)
        with pytest.raises(dataclasses.FrozenInstanceError):
            ex.text = "b"

    def test_leading_space_is_fine(self):
        assert Expression.parse("  1 + 1 ", P).evaluate({}) == 2.0


class TestExpressionForbidden:
    @pytest.mark.parametrize("text, fragment", [
        ("__import__('os')",
         "names starting with '_' are not allowed in expressions: "
         "'__import__'"),
        ("().__class__",
         "attribute access is not allowed in expressions: '().__class__'"),
        ("a.b", "attribute access is not allowed in expressions: 'a.b'"),
        ("os.system('ls')",
         "attribute access is not allowed in expressions: 'os.system'"),
        ("x[0]", "indexing is not allowed in expressions: 'x[0]'"),
        ("open('f')", "function 'open' is not allowed; allowed functions: "
                      "sqrt, exp, log"),
        ("lambda: 1", "lambda functions are not allowed"),
        ("[x for x in y]", "comprehensions are not allowed"),
        ("1 if a else 2", "conditional expressions"),
        ("a < b", "comparisons are not allowed in expressions: 'a < b'"),
        ("a and b", "boolean operators (and/or) are not allowed"),
        ("'s'", "strings are not allowed in expressions"),
        ("f'{a}'", "f-strings are not allowed"),
        ("sqrt(x=1)", "keyword arguments are not allowed"),
        ("sqrt(*a)", "starred arguments are not allowed"),
        ("a // b", "operator '//' is not allowed"),
        ("not a", "operator 'not' is not allowed"),
        ("True", "True is not allowed in expressions"),
        ("1j", "complex numbers are not allowed"),
        ("(1, 2)", "tuples are not allowed"),
        ("_x + 1", "names starting with '_' are not allowed"),
        ("sqrt", "function 'sqrt' must be called"),
        ("pi(2)", "'pi' is a constant, not a function"),
        ("f(1)(2)", "only named functions can be called"),
        ("1e999", "number too large"),
    ])
    def test_rejected_at_parse(self, text, fragment):
        with pytest.raises(SpecError) as info:
            Expression.parse(text, P)
        assert fragment in info.value.message
        assert info.value.file == "e.yaml" and info.value.line == 3

    def test_column_of_offending_part(self):
        with pytest.raises(SpecError) as info:
            Expression.parse("a + b.c", P)
        assert info.value.col == 10 + 4
        with pytest.raises(SpecError) as info:
            Expression.parse(" a + _b", P)
        assert info.value.col == 10 + 5

    def test_no_python_warnings_leak(self, recwarn):
        with pytest.raises(SpecError):
            Expression.parse("1if a else 2", P)
        Expression.parse("1", P)
        assert len(recwarn) == 0

    def test_syntax_error(self):
        with pytest.raises(SpecError) as info:
            Expression.parse("a +", P)
        assert info.value.message.startswith("invalid expression 'a +': ")
        assert str(info.value).startswith("e.yaml:3:")

    @pytest.mark.parametrize("text, fragment", [
        ("sqrt(1, 2)", "function 'sqrt' takes 1 argument, got 2"),
        ("atan2(1)", "function 'atan2' takes 2 arguments, got 1"),
        ("log(1, 2, 3)", "function 'log' takes 1 or 2 arguments, got 3"),
        ("max()", "function 'max' takes at least 1 arguments, got 0"),
    ])
    def test_argument_counts(self, text, fragment):
        with pytest.raises(SpecError, match=fragment.replace("(", r"\(")):
            Expression.parse(text, P)

    def test_length_and_node_limits(self):
        with pytest.raises(SpecError, match="too long .501 characters"):
            Expression.parse("1" * 501, P)
        assert Expression.parse("+".join(["1"] * 100), P).evaluate({}) == 100
        with pytest.raises(SpecError, match="too complex"):
            Expression.parse("+".join(["1"] * 150), P)


class TestExpressionEvaluation:
    def test_division_by_zero(self):
        err = expr_error("a/b", {"a": 1, "b": 0})
        assert str(err).startswith("e.yaml:3:10: division by zero in 'a/b'")
        assert "division by zero" in expr_error("a % 0", {"a": 1}).message
        assert "division by zero" in expr_error("0**-1").message

    def test_domain_error(self):
        err = expr_error("sqrt(x)", {"x": -1})
        assert err.message.startswith("math domain error in 'sqrt(x)'")
        assert "sqrt(-1)" in err.message
        assert "math domain error" in expr_error("(-8)**(1/3)").message
        assert "math domain error" in expr_error("log(0)").message

    def test_huge_power_overflows_quickly(self):
        start = time.perf_counter()
        err = expr_error("9**9**9")
        assert time.perf_counter() - start < 1.0
        assert err.message.startswith("overflow in '9**9**9'")

    def test_overflow(self):
        assert "overflow" in expr_error("exp(1000)").message
        assert "overflow" in expr_error("1e308 * 10").message

    def test_unknown_name_with_suggestion(self):
        err = expr_error("P3*2", {"P2": 2.0, "sigma": 1.0})
        assert str(err) == ("e.yaml:3:10: unknown parameter 'P3' in "
                            "expression 'P3*2'; did you mean 'P2'?")
        err = expr_error("2*ei", {"EI": 2.0, "L": 1.0})
        assert err.message.endswith("did you mean 'EI'?")
        err = expr_error("zzz + 1", {"P2": 2.0})
        assert err.message == "unknown parameter 'zzz' in expression 'zzz + 1'"

    def test_non_finite_input(self):
        assert "not finite" in expr_error("x + 1", {"x": math.inf}).message


@pytest.mark.parametrize("text, expected", [
    ("1.0", True), (" 2e11 ", True), ("-3", True), ("+.5", True),
    ("0x1F", True), ("1.", True), ("a", False), ("1e", False), ("", False),
    ("2*3", False), ("1 2", False), ("pi", False),
])
def test_is_number_literal(text, expected):
    assert is_number_literal(text) is expected


# --- parameters --------------------------------------------------------------
HUB = """\
title: hub
parameters:
  P1: 1.0                 # plain default
  P2: {default: 1.0, min: 0, description: hub mass ratio}
  T:  {default: 2.0, min: 0, max: 9.8696}
  l: 2
derived:
  R: P1 * l
  M: "2*P2"
  Q: R + M
"""


def table(text: str = HUB) -> ParameterTable:
    d = load_yaml_text(text, "hub.yaml")
    return ParameterTable.from_yaml(d.get("parameters"), d.get("derived"),
                                    "hub.yaml")


def table_error(text: str) -> str:
    with pytest.raises(SpecError) as info:
        table(text)
    return str(info.value)


def params(body: str, derived: str = "") -> str:
    text = "parameters:\n" + body
    return text + ("derived:\n" + derived if derived else "")


class TestParameterTable:
    def test_defs(self):
        t = table()
        assert list(t.parameters) == ["P1", "P2", "T", "l"]
        p2 = t.parameters["P2"]
        assert p2 == ParamDef("P2", 1.0, 0.0, None, "hub mass ratio",
                              Pos("hub.yaml", 4, 7))
        assert t.parameters["T"].max == 9.8696
        assert t.parameters["P1"].min is None
        assert type(t.parameters["l"].default) is float
        assert t.derived["R"].text == "P1 * l"
        with pytest.raises(dataclasses.FrozenInstanceError):
            p2.default = 3.0

    def test_defaults(self):
        env = table().resolve()
        assert isinstance(env, Environment) and isinstance(env, Mapping)
        assert dict(env) == {"P1": 1.0, "P2": 1.0, "T": 2.0, "l": 2.0,
                             "R": 2.0, "M": 2.0, "Q": 4.0}
        assert env.overridden == frozenset()

    def test_environment_is_read_only(self):
        env = table().resolve()
        with pytest.raises(TypeError):
            env["P1"] = 3.0
        with pytest.raises(AttributeError):
            env.overridden = frozenset({"P1"})

    def test_overrides(self):
        env = table().resolve({"P1": -1, "T": 9.8696})
        assert env["P1"] == -1.0 and env["R"] == -2.0 and env["Q"] == 0.0
        assert env.overridden == frozenset({"P1", "T"})
        ex = Expression.parse("R * 10 + T", P)
        assert env.evaluate(ex) == pytest.approx(-20 + 9.8696)

    def test_no_sections(self):
        t = ParameterTable.from_yaml(None, None, "x.yaml")
        assert dict(t.resolve()) == {}

    def test_derived_order_independent_of_definition_order(self):
        t = table(params("  a: 3\n", "  c: b * 2\n  b: a + 1\n"))
        assert dict(t.resolve()) == {"a": 3.0, "c": 8.0, "b": 4.0}

    def test_long_derived_chain(self):
        chain = "  d0: a\n" + "".join(f"  d{i}: d{i - 1} + 1\n"
                                      for i in range(1, 1500))
        env = table(params("  a: 0\n", chain)).resolve()
        assert env["d1499"] == 1499.0

    def test_derived_numbers(self):
        env = table(params("  a: 1\n", "  k: 3\n  s: '2.5'\n")).resolve()
        assert env["k"] == 3.0 and env["s"] == 2.5


class TestParameterErrors:
    def test_quoted_number(self):
        assert table_error(params("  a: '1.0'\n")) == (
            "hub.yaml:2:6: parameter 'a' must be a number, got the string "
            "'1.0'; write numbers without quotes")

    def test_quoted_number_in_mapping(self):
        msg = table_error(params("  a: {default: 1, min: '0'}\n"))
        assert msg.startswith("hub.yaml:2:24: 'min' of 'a' must be a number")
        assert "write numbers without quotes" in msg

    def test_bool_is_not_a_number(self):
        assert "must be a number, got a boolean" in table_error(
            params("  a: true\n"))

    @pytest.mark.parametrize("value", [".nan", ".inf", "-.inf"])
    def test_non_finite_default(self, value):
        assert "parameter 'a' must be a finite number" in table_error(
            params(f"  a: {value}\n"))

    def test_unknown_key_suggestion(self):
        msg = table_error(params("  a: {default: 1, mni: 0}\n"))
        assert msg.startswith("hub.yaml:2:19: unknown key 'mni' in parameter "
                              "'a'; did you mean 'min'?")

    def test_missing_default(self):
        assert "parameter 'a' has no 'default'" in table_error(
            params("  a: {min: 0}\n"))

    def test_default_outside_bounds(self):
        assert table_error(params("  a: {default: -1, min: 0}\n")) == (
            "hub.yaml:2:16: default -1 of 'a' is below its minimum 0")
        assert "above its maximum 2" in table_error(
            params("  a: {default: 5, max: 2}\n"))
        assert "is greater than its max" in table_error(
            params("  a: {default: 1, min: 3, max: 2}\n"))

    @pytest.mark.parametrize("name, fragment", [
        ("_a", "must not start with '_'"),
        ("pi", "built-in constant"),
        ("e", "built-in constant"),
        ("sqrt", "built-in function"),
        ("lambda", "reserved word"),
        ("a-b", "is not a valid name"),
    ])
    def test_bad_names(self, name, fragment):
        msg = table_error(params(f"  {name}: 1\n"))
        assert msg.startswith("hub.yaml:2:3: ") and fragment in msg

    def test_defined_twice(self):
        assert table_error(params("  a: 1\n", "  a: 2\n")) == (
            "hub.yaml:4:3: 'a' is defined both under 'parameters' (at "
            "hub.yaml:2:6) and under 'derived'")

    def test_bad_derived_values(self):
        assert "must be a number or an expression string, got a list" in \
            table_error(params("  a: 1\n", "  x: [1]\n"))
        assert "got a boolean" in table_error(params("  a: 1\n", "  x: no\n"
                                                     "  y: true\n"))
        assert "must be a finite number" in table_error(
            params("  a: 1\n", "  x: .inf\n"))

    def test_cycle(self):
        msg = table_error(params("  a: 1\n",
                                 "  x: y + a\n  y: z\n  z: x * 2\n"))
        assert msg == "hub.yaml:4:3: cyclic definition: x -> y -> z -> x"

    def test_cycle_reported_from_first_member(self):
        msg = table_error(params("  a: 1\n",
                                 "  q: b\n  b: c\n  c: b\n"))
        assert msg == "hub.yaml:5:3: cyclic definition: b -> c -> b"

    def test_self_cycle(self):
        assert table_error(params("  a: 1\n", "  x: x + a\n")) == \
            "hub.yaml:4:3: cyclic definition: x -> x"

    def test_unknown_name_in_derived(self):
        assert table_error(params("  P2: 1\n", "  x: P3 + 1\n")) == (
            "hub.yaml:4:6: unknown parameter 'P3' in expression 'P3 + 1'; "
            "did you mean 'P2'?")

    def test_default_evaluation_error_at_build_time(self):
        msg = table_error(params("  a: 0\n", "  x: 1/a\n"))
        assert msg.startswith("hub.yaml:4:6: division by zero in '1/a'")
        assert "a = 0 (default at hub.yaml:2:6)" in msg

    def test_section_must_be_mapping(self):
        assert "'parameters' must be a mapping" in table_error(
            "parameters: [1, 2]\n")


class TestOverrideErrors:
    def test_unknown_override(self):
        with pytest.raises(UsageError) as info:
            table().resolve({"P3": 1.0})
        assert str(info.value).startswith(
            "unknown parameter 'P3' in --set; known parameters: P1, P2, T, l")

    def test_source_is_used(self):
        with pytest.raises(UsageError, match="in sweep.yaml; known"):
            table().resolve({"zz": 1.0}, source="sweep.yaml")

    def test_derived_override(self):
        with pytest.raises(UsageError) as info:
            table().resolve({"R": 1.0})
        assert str(info.value).startswith(
            "'R' is derived (R = P1 * l); set the parameters it depends on "
            "instead")

    @pytest.mark.parametrize("value", [math.inf, -math.inf, math.nan])
    def test_non_finite_override(self, value):
        with pytest.raises(UsageError, match="finite"):
            table().resolve({"P1": value})

    def test_non_number_override(self):
        with pytest.raises(UsageError, match="expected a number"):
            table().resolve({"P1": True})

    def test_bounds(self):
        with pytest.raises(UsageError) as info:
            table().resolve({"T": 10})
        assert str(info.value) == ("--set T=10 is above the maximum 9.8696 of "
                                   "'T' (defined at hub.yaml:5:7)")
        with pytest.raises(UsageError) as info:
            table().resolve({"P2": -0.5})
        assert "below the minimum 0 of 'P2' (defined at hub.yaml:4:7)" in \
            str(info.value)

    def test_evaluation_error_after_override(self):
        t = table(params("  a: 1\n  b: 2\n", "  x: b/a\n"))
        with pytest.raises(SpecError) as info:
            t.resolve({"a": 0})
        msg = str(info.value)
        assert msg.startswith("hub.yaml:5:6: division by zero in 'b/a'")
        assert "a = 0 (set by --set a=0)" in msg
        assert "b = 2 (default at hub.yaml:3:6)" in msg


class TestProvenance:
    def test_derived_from_override(self):
        t = table(params("  P1: 1\n", "  R: P1 * 1\n"))
        env = t.resolve({"P1": -1})
        assert env.explain(["R"]) == "R = -1 from P1 = -1 (set by --set P1=-1)"

    def test_default(self):
        env = table().resolve()
        assert env.explain(["P2"]) == "P2 = 1 (default at hub.yaml:4:7)"

    def test_transitive_bases(self):
        env = table().resolve({"P1": -1})
        assert env.explain(["Q"]) == (
            "Q = 0 from P1 = -1 (set by --set P1=-1), P2 = 1 (default at "
            "hub.yaml:4:7), l = 2 (default at hub.yaml:6:6)")

    def test_several_names_in_definition_order(self):
        env = table().resolve({"T": 3})
        assert env.explain(["M", "T", "M"]) == (
            "T = 3 (set by --set T=3); M = 2 from P2 = 1 (default at "
            "hub.yaml:4:7)")

    def test_with_expression_names(self):
        env = table().resolve()
        ex = Expression.parse("l * sqrt(P1)", P)
        assert env.explain(ex.names) == (
            "P1 = 1 (default at hub.yaml:3:7); l = 2 (default at "
            "hub.yaml:6:6)")

    def test_undefined_name_does_not_raise(self):
        env = table().resolve()
        assert env.explain(["nope", "P1"]) == (
            "P1 = 1 (default at hub.yaml:3:7); nope (not defined)")


def test_objects_pickle_and_copy():
    import copy
    import pickle
    t = table()
    env = t.resolve({"P1": -1})
    for obj in (t, env, Expression.parse("sqrt(P1) * l", P),
                load_yaml_text("a: {b: [1, 2]}\n", "f.yaml")):
        for clone in (pickle.loads(pickle.dumps(obj)), copy.deepcopy(obj)):
            assert type(clone) is type(obj)
    clone = pickle.loads(pickle.dumps(env))
    assert dict(clone) == dict(env) and clone.overridden == {"P1"}
    assert clone.explain(["R"]) == env.explain(["R"])
    tree = pickle.loads(pickle.dumps(load_yaml_text("a: {b: 1}\n", "f.yaml")))
    assert tree["a"].value_pos["b"] == Pos("f.yaml", 1, 8)
    assert pickle.loads(pickle.dumps(t)).resolve()["Q"] == 4.0
