"""flexnet against PyDynSM (TU Delft dynamic-stiffness code, PyPI ``pydynsm``), side by side.

    OPENBLAS_NUM_THREADS=1 .venv-bench/bin/python benchmarks/bench_pydynsm.py [--quick]

(about 4.5 minutes, 2 of them PyDynSM on the 9-storey frame with N = 50; ``--quick``
skips that case.)

PyDynSM is not a flexnet dependency; the script prints one line and exits 0
when it cannot be imported.  The peers' venv (from the repository root; Python
>= 3.12 for openseespy 3.8, see bench_opensees.py)::

    python3.12 -m venv .venv-bench
    .venv-bench/bin/pip install -e ".[bench]"    # pydynsm 0.2.6, openseespy 3.8

What is compared.  PyDynSM 0.2.6 assembles the exact (transcendental) dynamic
stiffness K(omega) of plane frames of Euler-Bernoulli (also tensioned, on
foundation, Rayleigh) beams, rods and shear beams
(``Assembler.GlobalConstrainedStiffness(omega)``); every element type acts on
local x or on (z, phi_y) only, so there is no torsion or out-of-plane bending
(no 3D frames like the lattice boom).  It has no natural-frequency solver.
Its repository's examples find them by a recipe: evaluate det K on a
uniform frequency grid, take every grid step where the
phase of det K jumps by pi (|d arg det| / pi within 0.1 of 1) as a candidate,
and polish each candidate with ``scipy.optimize.newton`` (secant) on det K.
That recipe is run here unchanged except for one fix: det K overflows on the
9-storey frame (log|det K| ~ 3.6e3), so K is divided by a constant
c = exp(log|det K(omega_hi)| / n) first (the repository's bridge example does
the same with /1e8).

The single beams are given to PyDynSM as one element (like flexnet's one
member) and as two (a midpoint node): with one element every cantilever root
sits next to a pole of det K (the clamped-clamped frequency, relative gap
~e^(-bL)) and every free-free root coincides with one (det K stays finite and
nonzero there), so across a grid step det K changes sign twice or not at all
and the scan cannot see them (Wittrick-Williams counts them through the
member term J0).

For each structure and N: flexnet's first N frequencies (complete by the
Wittrick-Williams count), then PyDynSM's recipe on (omega_hi / n, omega_hi]
with omega_hi halfway between flexnet's N-th and (N+1)-th frequency, so both
are asked for exactly the same N roots.  The grid density (points per
expected root) is the recipe's only knob: two settings are shown.  A PyDynSM
root counts as found when it is within 1e-6 relative of a flexnet root (one
to one); roots in range matching none are spurious.  The cantilever is also
checked against the textbook roots cos(bL) cosh(bL) = -1, omega = (bL)^2.
Times exclude building the models (flexnet: spec -> Model; PyDynSM: nodes,
elements, run_connectivity) and include everything after.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import pathlib
import sys
import time
import warnings

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # 2 shared cores: threads only contend

import numpy as np  # noqa: E402
from scipy.optimize import brentq, newton  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "benchmarks")]
import flexnet  # noqa: E402
import structures  # noqa: E402
from flexnet.roots.spectrum import Spectrum  # noqa: E402

RTOL = 1e-6


def beam(name, free):
    """Single uniform beam, EI = m = L = 1 (as in run_all.py)."""
    return {"name": name, "description": name, "dofs": ["uy", "rz"],
            "nodes": {"a": (0.0, 0.0, 0.0), "b": (1.0, 0.0, 0.0)},
            "members": [{"name": "m", "nodes": ("a", "b")}],
            "parameters": {"EA": 1.0, "EI": 1.0, "m": 1.0}, "derived": {},
            "properties": {"EI": "EI", "mass": "m"},
            "supports": {} if free else {"a": "clamped"}}


# --- flexnet ----------------------------------------------------------------

def flexnet_first(structure, count):
    """First ``count`` elastic frequencies, time, factorizations, certified-complete flag,
    and the (count+1)-th frequency (untimed, to place the common upper limit)."""
    model = flexnet.Model(flexnet.read_spec_text(structures.to_yaml(structure), "b.yaml").resolve())
    t = time.perf_counter()
    system = model.system()
    spec = Spectrum(system)
    roots = spec.first(count + spec.rigid)
    dt = time.perf_counter() - t
    total = sum(r.multiplicity for r in roots)
    complete = spec.count(roots[-1].hi) == total
    w = np.array([r.omega for r in roots for _ in range(r.multiplicity)])
    w = w[w > 0]
    nxt = spec.first(count + spec.rigid + 1)
    wn = np.array([r.omega for r in nxt for _ in range(r.multiplicity)])
    wn = wn[wn > 0]
    return w[:count], wn[count], dt, system.factorizations, complete


# --- PyDynSM ----------------------------------------------------------------

def pydynsm_model(pdm, structure, split=1):
    """The same structure as a PyDynSM assembler (2D, x-z plane; flexnet's y -> PyDynSM's z).

    Beams of ``dofs: [uy, rz]`` (bending only) get PyDynSM nodes with DOFs z, phi_y;
    frames (``ux, uy, rz``) get 2D nodes (x, z, phi_y) and members carrying both an
    'EulerBernoulli Beam' and a 'Rod' section (axial + bending, as in flexnet).
    Units: E*A = EA, E*Ib = EI, rho*A = m with A = 1.  ``split`` > 1 cuts every
    member into that many PyDynSM elements (still exact: only adds nodes).
    """
    v = structures.values(structure)
    m = v["mass"]
    frame = "ux" in structure["dofs"]
    E = v["EA"] if frame else 1.0
    A, rho, Ib = 1.0, m, v["EI"] / E
    dof_config = None if frame else ["z", "phi_y"]
    with contextlib.redirect_stdout(io.StringIO()):  # PyDynSM prints every step
        s = pdm.Assembler(structure["name"])
        nodes = {k: s.CreateNode(x, y, dof_config=dof_config)
                 for k, (x, y, _z) in structure["nodes"].items()}
        for mem in structure["members"]:
            a, b = (structure["nodes"][k] for k in mem["nodes"])
            chain = [nodes[mem["nodes"][0]]]
            for i in range(1, split):
                t = i / split
                chain.append(s.CreateNode(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]),
                                          dof_config=dof_config))
            chain.append(nodes[mem["nodes"][1]])
            for na, nb in zip(chain, chain[1:]):
                e = s.CreateElement([na, nb])
                e.SetSection("EulerBernoulli Beam",
                             {"E": E, "A": A, "rho": rho, "Ib": Ib, "Wb": Ib, "ksi": 0})
                if frame:
                    e.SetSection("Rod", {"E": E, "A": A, "rho": rho, "ksi": 0})
                assert len(e.element_types) == (2 if frame else 1), "SetSection failed"
        for k, kind in structure["supports"].items():
            assert kind == "clamped"
            nodes[k].fix_node(*(["x", "z", "phi_y"] if frame else ["z", "phi_y"]))
        s.run_connectivity()
    return s


class DetScan:
    """The PyDynSM repository's eigenfrequency recipe (det phase jumps + secant)."""

    def __init__(self, assembler, w_ref):
        self.s = assembler
        self.evals = 0
        K = self.s.GlobalConstrainedStiffness(w_ref)
        self.n = K.shape[0]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.overflows = not np.isfinite(np.linalg.det(K))
        self.log_ref = np.linalg.slogdet(K)[1]  # det(K / c) = sign * exp(logabs - log_ref)

    def det(self, w):
        self.evals += 1
        sign, logabs = np.linalg.slogdet(self.s.GlobalConstrainedStiffness(w))
        return sign * np.exp(logabs - self.log_ref)

    def roots(self, w_hi, points):
        omega = np.linspace(w_hi / points, w_hi, points)
        d = np.array([self.det(w) for w in omega])
        cand = omega[np.where(np.isclose(np.abs(np.diff(np.angle(d))) / np.pi, 1, atol=0.1))[0]]
        found, failed = [], 0
        for w0 in cand:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    found.append(newton(self.det, w0).real)
            except (RuntimeError, OverflowError, FloatingPointError):
                failed += 1
        return dedupe(found), len(cand), failed


def dedupe(w, rtol=1e-8):
    out = []
    for x in sorted(w):
        if not out or abs(x - out[-1]) > rtol * abs(x):
            out.append(x)
    return np.array(out)


def compare(exact, got, rtol=RTOL):
    """Greedy one-to-one matching within rtol: (found, missed, spurious, max rel err)."""
    used = np.zeros(len(got), bool)
    errs = []
    for w in exact:
        if not len(got):
            break
        rel = np.abs(got / w - 1)
        rel[used] = np.inf
        j = int(np.argmin(rel))
        if rel[j] <= rtol:
            used[j] = True
            errs.append(rel[j])
    found = len(errs)
    return found, len(exact) - found, int((~used).sum()), (max(errs) if errs else float("nan"))


def _roots(f, centers):
    return np.array([brentq(f, c - 1.0, c + 1.0, xtol=1e-15) for c in centers])


def textbook_cantilever(count):
    """omega_n = (beta_n L)^2 for EI = m = L = 1, roots of cos x + 1/cosh x = 0."""
    return _roots(lambda x: np.cos(x) + 1 / np.cosh(x),
                  [(2 * k - 1) * np.pi / 2 for k in range(1, count + 1)]) ** 2


def clamped_clamped(count):
    """Clamped-clamped (= free-free elastic) (beta L)^2, cos x - 1/cosh x = 0, x > 0.

    They are the poles of a one-element beam's dynamic stiffness."""
    return _roots(lambda x: np.cos(x) - 1 / np.cosh(x),
                  [(2 * k + 1) * np.pi / 2 for k in range(1, count + 1)]) ** 2


def textbook_check(pdm):
    """Both codes on the cantilever against cos(bL) cosh(bL) = -1 (first 10 roots)."""
    tb = textbook_cantilever(11)
    st = beam("cantilever", False)
    wf = flexnet_first(st, 10)[0]
    print("cantilever, textbook bL = " + ", ".join(f"{np.sqrt(w):.4f}" for w in tb[:4])
          + f", ...; max rel err of the first 10: flexnet {np.max(np.abs(wf / tb[:10] - 1)):.1e}")
    # one PyDynSM element: K is exact, but each root sits next to a pole of det K (the
    # clamped-clamped frequency), exponentially close as bL grows
    pole = clamped_clamped(10)
    gap = np.abs(pole[:-1] / tb[1:10] - 1)
    scan = DetScan(pydynsm_model(pdm, st), tb[9])
    errs = []
    for w, g in zip(tb[:10], np.r_[np.inf, gap]):
        if g < 1e-7:
            break
        h = min(0.3 * g, 1e-3) * w
        f = lambda x: scan.det(x).real  # noqa: E731
        errs.append(abs(brentq(f, w - h, w + h, xtol=1e-14 * w) / w - 1))
    print(f"  PyDynSM, 1 element: sign change of det K within the pole gap at roots 1-{len(errs)}, "
          f"max rel err {max(errs):.1e}; relative root-to-pole gap at roots 2..10: "
          + " ".join(f"{g:.0e}" for g in gap))
    scan = DetScan(pydynsm_model(pdm, st, split=2), tb[9])
    got, _, _ = scan.roots(0.5 * (tb[9] + tb[10]), 1000)
    found, missed, spur, err = compare(tb[:10], got)
    print(f"  PyDynSM, 2 elements, recipe with 1000 grid points: {found} of 10 found, "
          f"{spur} spurious, max rel err {err:.1e}")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true",
                    help="skip N = 50 on the 9-storey frame (saves ~2 minutes)")
    args = ap.parse_args(argv)
    try:
        import pydynsm as pdm
        from importlib.metadata import version
        pdm_version = version("pydynsm")
    except ImportError:
        print("bench_pydynsm: pydynsm not importable, skipped (see the module docstring)")
        return 0
    dens = (10, 100)
    # (name, structure, [(N, grid densities)], PyDynSM elements per member)
    cases = [("cantilever", beam("cantilever", False), [(10, dens), (50, dens)], (1, 2)),
             ("free-free beam", beam("free", True), [(10, dens), (50, dens)], (1, 2)),
             ("portal frame", structures.portal_frame(), [(10, dens), (50, dens)], (1,)),
             ("9-storey frame", structures.plane_frame(),
              [(10, (10, 30))] + ([] if args.quick else [(50, (10,))]), (1,))]

    print(f"PyDynSM {pdm_version}: K(omega) from Assembler.GlobalConstrainedStiffness; roots by "
          "its repository's recipe (det phase jumps on a uniform grid + scipy newton)")
    textbook_check(pdm)
    print()
    print(f"First N natural frequencies; PyDynSM scans (w_hi/n, w_hi], w_hi between flexnet's "
          f"N-th and N+1-th; found = within {RTOL:.0e} of flexnet")
    head = (f"{'structure':15s} {'N':>3s} {'fx s':>7s} {'fx fact':>7s} {'complete':>8s} "
            f"{'el/mem':>6s} {'pts/root':>8s} {'grid n':>6s} {'PDM s':>8s} {'K evals':>7s} "
            f"{'cand':>5s} {'found':>5s} {'missed':>6s} {'spur':>4s} {'max err':>8s} "
            f"{'PDM/fx':>7s}")
    print(head)
    print("-" * len(head))
    notes = []
    for name, st, runs, splits in cases:
        assemblers = {k: pydynsm_model(pdm, st, split=k) for k in splits}
        for count, densities in runs:
            w, w_next, dt, fact, complete = flexnet_first(st, count)
            w_hi = 0.5 * (w[-1] + w_next)
            for split in splits:
                for ppr in densities:
                    scan = DetScan(assemblers[split], w_hi)
                    if scan.overflows and not any(n.startswith(name + ": np.") for n in notes):
                        notes.append(f"{name}: np.linalg.det(K) overflows (log|det K| = "
                                     f"{scan.log_ref:.0f} > 709, n = {scan.n}): the recipe "
                                     "without scaling sees a constant phase, finds nothing")
                    t = time.perf_counter()
                    got, ncand, failed = scan.roots(w_hi, ppr * count)
                    pdt = time.perf_counter() - t
                    got = got[(got > 1e-3 * w[0]) & (got <= w_hi)]  # drop rigid (0), beyond range
                    found, missed, spur, err = compare(w, got)
                    if failed:
                        notes.append(f"{name} N={count} {split} el {ppr}/root: {failed} secant "
                                     "runs did not converge")
                    print(f"{name:15s} {count:3d} {dt:7.3f} {fact:7d} {str(complete):>8s} "
                          f"{split:6d} {ppr:8d} {ppr * count:6d} {pdt:8.2f} {scan.evals:7d} "
                          f"{ncand:5d} {found:5d} {missed:6d} {spur:4d} {err:8.1e} "
                          f"{pdt / dt:7.1f}", flush=True)
    for n in notes:
        print("note:", n)
    return 0


if __name__ == "__main__":
    sys.exit(main())
