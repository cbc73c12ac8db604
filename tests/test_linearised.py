"""Frequency estimates from the local linearisation of K (roots/linearised.py).

References: the cantilever's characteristic roots (tests/reference/classical.py)
and the two-span beam's exact symmetric/antisymmetric split, derived below.
"""
from __future__ import annotations

import numpy as np
import pytest

from flexnet.roots.linearised import pencil_estimates
from flexnet.roots.spectrum import Spectrum
from helpers import model_from
from reference import classical


def _estimate(system, omega, k=1):
    sample, K, solve = system.factor(omega * omega)
    est, _, noise = pencil_estimates(system, omega, K, solve, k)
    return est, noise


def test_estimates_converge_quadratically():
    # cantilever with a tip port (the tip stays in K): roots (beta L)^2
    system = model_from("""
    dofs: [uy, rz]
    nodes: {a: [0, 0], b: [1, 0]}
    elements: {beam: {kind: beam, nodes: [a, b], EI: 1, mass: 1}}
    supports: {a: clamped}
    ports: {tip: {actuator: {node: b, dof: uy}}}
    """).system()
    # (the first two only: near the higher ones the shifts below would cross a
    # pole of K, the member's clamped-clamped frequency; the root finder cuts
    # brackets there, see test_member_poles)
    for lam in classical.cantilever(2):
        root = lam * lam
        errors = []
        for d in (1e-2, 1e-3, 1e-4):
            est, noise = _estimate(system, root * (1 + d))
            errors.append(abs(est[0] / root - 1))
            assert noise < 1e-14
        # error ~ C d^2: each tenfold step closer gains a hundredfold
        assert errors[1] < 0.03 * errors[0] and errors[2] < max(0.03 * errors[1], 1e-14)
        assert errors[2] < 100 * 1e-4**2


def test_cluster_estimates_split_a_near_pair():
    # two equal cantilevers with unit tip masses on a very heavy free hub: the
    # symmetric (hub translating) and antisymmetric (hub rotating) first modes
    # both tend to the cantilever-with-tip-mass frequency as the hub's mass and
    # inertia grow, a pair ~1/hub apart (and far from the members' own
    # frequencies, which the tip masses keep in K).  At a shift between them
    # the linearisation gives one estimate per root.
    model = model_from("""
    dofs: [uy, rz]
    nodes: {hub: [0, 0], r: [1, 0], l: [-1, 0]}
    elements:
      body: {kind: rigid_body, node: hub, mass: 1e7, inertia: 3e7}
      right: {kind: beam, nodes: [hub, r], EI: 1, mass: 1}
      left: {kind: beam, nodes: [hub, l], EI: 1, mass: 1}
      mr: {kind: point_mass, node: r, mass: 1}
      ml: {kind: point_mass, node: l, mass: 1}
    """)
    system = model.system()
    roots = [r for r in Spectrum(system).first(4) if r.omega > 0]
    lo, hi = roots[0].omega, roots[1].omega
    limit = classical.tip_mass(1.0, 1, clamped=True)[0] ** 2
    assert 0 < hi / lo - 1 < 1e-6
    assert lo == pytest.approx(limit, rel=1e-6) and hi == pytest.approx(limit, rel=1e-6)
    est, _ = _estimate(system, 0.5 * (lo + hi) * (1 + 1e-6), k=2)
    est = sorted(est[:2])
    np.testing.assert_allclose(est, [lo, hi], rtol=1e-12)
    assert est[0] < 0.5 * (lo + hi) < est[1]


def test_newton_spends_few_factorizations_on_a_frame():
    # a plane portal frame: all roots simple and well separated
    model = model_from("""
    dofs: [ux, uy, rz]
    nodes: {a: [0, 0], b: [0, 1], c: [1, 1], d: [1, 0]}
    elements:
      left: {kind: beam, nodes: [a, b], EI: 1, EA: 1e6, mass: 1}
      top: {kind: beam, nodes: [b, c], EI: 1, EA: 1e6, mass: 1}
      right: {kind: beam, nodes: [c, d], EI: 1, EA: 1e6, mass: 1}
    supports: {a: clamped, d: clamped}
    """)
    spectrum = Spectrum(model.system())
    roots = spectrum.first(12)
    w = [r.omega for r in roots]
    # the reference is axially rigid: EA = 1e6 moves the frequencies by up to ~1e-4
    np.testing.assert_allclose(w[:6], classical.portal_frame(6), rtol=1.5e-4)
    assert spectrum.factorizations / 12 <= 9
