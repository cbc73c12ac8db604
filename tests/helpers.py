"""Small helpers shared by the tests."""
from __future__ import annotations

import textwrap

import numpy as np

import flexnet
from flexnet.model import Model


def model_from(text: str, overrides=None, filename="test.yaml") -> Model:
    """Build a model from an inline YAML spec."""
    spec = flexnet.read_spec_text(textwrap.dedent(text), filename)
    return Model(spec.resolve(overrides))


def omegas(roots):
    """Expand roots/modes with multiplicity into a flat sorted array of omega."""
    out = []
    for r in roots:
        out += [r.omega] * r.multiplicity
    return np.array(out)


def scan_count(system, omega_max, n=4000):
    """Independent brute-force count of roots in (0, omega_max].

    Scans the smooth function F = det K * prod(member characteristic
    functions) on a fine grid and counts sign changes (odd-multiplicity
    roots only); no inertia is used.
    """
    grid = np.linspace(omega_max / n, omega_max, n)
    signs = np.array([system.sample(w * w).sign for w in grid])
    return int(np.sum(signs[1:] != signs[:-1]))
