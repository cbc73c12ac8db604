"""Reading structure specs: YAML with positions, parameters, schema."""
from __future__ import annotations

from .schema import ResolvedSpec, Spec, parse_spec
from .yaml_loader import load_yaml, load_yaml_text


def read_spec(path) -> Spec:
    """Load and validate a spec file (values may depend on parameters)."""
    return parse_spec(load_yaml(path), str(path))


def read_spec_text(text: str, filename: str = "<string>") -> Spec:
    """Like :func:`read_spec`, from a string."""
    return parse_spec(load_yaml_text(text, filename), filename)


__all__ = ["Spec", "ResolvedSpec", "read_spec", "read_spec_text"]
