"""flexnet against OpenSeesPy (elasticBeamColumn, consistent mass), side by side.

OpenSeesPy 3.8 needs Python >= 3.12 (pip falls back to 3.7.1 on 3.11, whose
wheel cannot load its bundled libblas.so.3 unless libblas3 is installed).  The
peers' venv, from the repository root (on this machine python3.12 is
/root/.pyenv/versions/3.12.1/bin/python3.12)::

    python3.12 -m venv .venv-bench
    .venv-bench/bin/pip install -e ".[bench]"    # openseespy 3.8, pydynsm 0.2.6
    OPENBLAS_NUM_THREADS=1 .venv-bench/bin/python benchmarks/bench_opensees.py [--quick]

Every member is cut into ``nsub`` elasticBeamColumn elements with consistent
mass (``-cMass``): Hermite-cubic bending, linear axial and torsion, the same
element as ``tests/reference/frame_fe.py`` (checked below to ~1e-12), so the
bending frequencies converge from above as h^4 (modes with axial stretching,
as in the frames, only as h^2: linear axial elements).  Properties: E = 1,
A = EA, Iy = Iz = EI, and in 3D Jx = polar_mass * EA / mass (OpenSees'
torsional mass per length is rho * Jx / A), G = GJ / Jx.  geomTransf Linear
takes each member's ``orientation`` as vecxz, so local z is its normal part,
as in flexnet and frame_fe (checked with EIy != EIz).  DOFs absent from a
description (ux of a lone beam) are fixed at every node.

Checks printed first: cantilever at 64 and 256 elements against the textbook
roots of cos(bL) cosh(bL) = -1, and OpenSees against frame_fe on the same
meshes (2D frame, 3D lattice, 3D lattice with unequal bending stiffnesses).

Table: time to the first N natural frequencies at 1e-6 relative.  flexnet:
complete by Wittrick-Williams count, 1e-12 relative brackets.  OpenSees: mesh
refined (1, 2, 4, ... elements per member) until every one of the first N is
within 1e-6 of flexnet's, or a cap ("cap": the accuracy reached is shown), or
until the error grows ("floor": the eigen solver's round-off, the previous
mesh is shown).  "OpenSees s" is model build + eigen of the final mesh,
"ladder s" the whole refinement sequence.  Eigen solver: ``ops.eigen(N)``,
the default (ARPACK, shift-invert about 0, ncv = N + 8, tol = machine
precision, ProfileSPD factorization of K), except for the free-free beam: K
is singular there, and ARPACK then returns garbage without an error (the
shift cannot be set from the eigen command), so it uses ``-symmGenLapack``
(dense symmetric-definite LAPACK, n^3) and drops the two rigid modes.
``-fullGenLapack`` (dense QZ) is 10x slower and from 256 elements on returns
spurious huge negative eigenvalues first.  ARPACK's "Maximum number of
iteration reached" warnings during the final eigen are noted on the row.
``--extra K`` asks for N + K modes (a larger ncv) and keeps the first N.
"""
from __future__ import annotations

import argparse
import math
import os
import pathlib
import sys
import tempfile
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # 2 shared cores: threads only contend

import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT), str(ROOT / "tests"), str(ROOT / "benchmarks")]

try:
    import openseespy.opensees as ops  # noqa: E402
except Exception as exc:  # ImportError, or the wheel's RuntimeError on a missing shared lib
    print(f"bench_opensees: skipped, openseespy not importable ({exc}); see the docstring")
    sys.exit(0)

import structures  # noqa: E402
from reference import frame_fe  # noqa: E402
from run_all import beam, flexnet_first  # noqa: E402

DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")
PLANE = ("ux", "uy", "rz")


def build(structure, nsub):
    """The OpenSees model of ``structure`` with ``nsub`` elements per member; its free DOFs."""
    p = structures.values(structure)
    active = set(structure["dofs"])
    plane = active <= set(PLANE)
    ndf = 3 if plane else 6
    names = PLANE if plane else DOFS
    keep = [d in active for d in names]
    ops.wipe()
    ops.model("basic", "-ndm", 2 if plane else 3, "-ndf", ndf)
    coords = {n: np.asarray(x, float) for n, x in structure["nodes"].items()}
    tag = {n: i + 1 for i, n in enumerate(coords)}
    supports = structure.get("supports", {})

    def node(t, x, clamped=False):
        ops.node(t, *(x[:2] if plane else x))
        fix = [1 if clamped or not k else 0 for k in keep]
        if any(fix):
            ops.fix(t, *fix)
        return sum(1 for f in fix if not f)

    free = sum(node(tag[n], x, supports.get(n) == "clamped") for n, x in coords.items())
    EA, m = p.get("EA", 1.0), p["mass"]
    EIy, EIz = p.get("EIy", p.get("EI")), p.get("EIz", p.get("EI"))
    if not plane:
        Jx = p["polar_mass"] * EA / m  # OpenSees: torsional mass per length = rho * Jx / A
        G = p["GJ"] / Jx
    nxt, ele = len(coords) + 1, 1
    for k, mem in enumerate(structure["members"]):
        a, b = mem["nodes"]
        xa, xb = coords[a], coords[b]
        if plane:
            ops.geomTransf("Linear", k + 1)
        else:
            ez = frame_fe.local_axes(xa, xb, mem.get("orientation"))[2]
            ops.geomTransf("Linear", k + 1, *ez)  # vecxz: local z = its normal part
        chain = [tag[a]]
        for i in range(1, nsub):
            free += node(nxt, xa + (xb - xa) * i / nsub)
            chain.append(nxt)
            nxt += 1
        chain.append(tag[b])
        for i in range(nsub):
            if plane:
                ops.element("elasticBeamColumn", ele, chain[i], chain[i + 1], EA, 1.0, EIz, k + 1,
                            "-mass", m, "-cMass")
            else:
                ops.element("elasticBeamColumn", ele, chain[i], chain[i + 1], EA, 1.0, G, Jx, EIy, EIz,
                            k + 1, "-mass", m, "-cMass")
            ele += 1
    return free


class Log:
    """OpenSees' messages go to a temporary file (not the table); ``news()`` returns the new ones."""

    def __init__(self):
        fd, self.path = tempfile.mkstemp(suffix=".log", prefix="opensees_")
        os.close(fd)
        ops.logFile(self.path, "-noEcho")
        self.seen = 0

    def news(self):
        with open(self.path, errors="replace") as fh:
            fh.seek(self.seen)
            text = fh.read()
        self.seen += len(text.encode())
        return text


LOG = None


def opensees_first(structure, nsub, count, rigid=0, extra=0):
    """First ``count`` elastic frequencies (rad/s) of the OpenSees model, its build + eigen time
    and the number of ARPACK "Maximum number of iteration" warnings; ``extra`` more modes are
    asked of the eigen solver (and dropped)."""
    if LOG:
        LOG.news()
    t = time.perf_counter()
    build(structure, nsub)
    if rigid:
        # Singular K: ARPACK's shift-invert about 0 (the shift is not settable from the eigen
        # command) returns garbage without an error.  Dense symmetric-definite LAPACK copes;
        # its absolute error ~ eps * lambda_max caps the accuracy of the low modes on fine meshes.
        lam = np.asarray(ops.eigen("-symmGenLapack", count + rigid + extra), float)
        lam = np.sort(lam[np.argsort(np.abs(lam))[rigid:]])  # drop the rigid ~0 ones
    else:
        lam = np.sort(np.asarray(ops.eigen(count + extra), float))
    dt = time.perf_counter() - t
    maxit = LOG.news().count("Maximum number of iteration") if LOG else 0
    return np.sqrt(np.abs(lam[:count])), dt, maxit


def dofs(structure, nsub):
    """Free DOFs of the mesh (counted without building it)."""
    active = len(structure["dofs"])
    nodes = len(structure["nodes"]) + (nsub - 1) * len(structure["members"])
    return nodes * active - active * len(structure.get("supports", {}))


def opensees_to_accuracy(structure, exact, rtol=1e-6, cap=256, rigid=0, extra=0):
    """Like run_all.fe_to_accuracy: refine until the first len(exact) are within rtol, or the
    cap, or the error grows (the eigen solver's round-off floor: the previous mesh is kept)."""
    count = len(exact)
    nsub, out, ladder = 1, None, 0.0
    while nsub <= cap:
        n = dofs(structure, nsub)
        if n <= count + rigid + extra + 2:
            nsub *= 2
            continue
        f, dt, maxit = opensees_first(structure, nsub, count, rigid, extra)
        ladder += dt
        err = float(np.max(np.abs(f / exact - 1)))
        if out is not None and err > out[3]:
            out = out[:4] + (ladder, out[5], "floor")
            break
        out = (nsub, n, dt, err, ladder, maxit, "" if err <= rtol else "cap")
        if err <= rtol:
            break
        nsub *= 2
    return out


def cantilever_roots(count):
    """beta L of a clamped-free Euler beam: roots of cos x cosh x + 1 (scaled by exp(-x))."""
    from scipy.optimize import brentq

    def f(x):  # 2 exp(-x) (cos x cosh x + 1)
        return math.cos(x) * (1 + math.exp(-2 * x)) + 2 * math.exp(-x)

    return np.array([brentq(f, (k - 0.5) * math.pi - 0.5, (k - 0.5) * math.pi + 0.5, xtol=1e-15)
                     for k in range(1, count + 1)])


def unequal_bending(structure, EIy, EIz):
    """``structure`` with EIy != EIz: its frequencies then depend on every member's local axes."""
    props = {k: v for k, v in structure["properties"].items() if k != "EI"}
    return dict(structure, parameters=dict(structure["parameters"], EIy=EIy, EIz=EIz),
                properties=dict(props, EIy="EIy", EIz="EIz"))


def checks():
    print("Checks (OpenSees elasticBeamColumn -cMass)")
    beta = cantilever_roots(5)
    for nsub in (64, 256):
        w, _, _ = opensees_first(beam("cantilever", False), nsub, 5)
        print(f"  cantilever, {nsub:3d} elements, vs textbook beta L = "
              f"{', '.join(f'{b:.4f}' for b in beta)}: max rel err {np.max(np.abs(w / beta**2 - 1)):.1e}"
              f" (all from above: {bool(np.all(w >= beta**2))})")
    lattice = structures.lattice_boom(11)
    for name, st, nsub in [("9-storey frame", structures.plane_frame(), 2),
                           ("lattice 99", lattice, 4),
                           ("lattice 99, EIy=20 EIz=5", unequal_bending(lattice, 20.0, 5.0), 2)]:
        w, _, _ = opensees_first(st, nsub, 20)
        ref = frame_fe.frequencies(dict(st, properties=structures.values(st)), nsub, 20)
        print(f"  {name}, {nsub} elements/member, first 20 vs frame_fe on the same mesh: "
              f"max rel diff {np.max(np.abs(w / ref - 1)):.1e}")
    print()


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="skip the 999-member lattice and 50 modes")
    ap.add_argument("--extra", type=int, default=0,
                    help="ask OpenSees' eigen for N + EXTRA modes (ARPACK's ncv = N + 8 is small "
                         "when a multiple root straddles the N-th)")
    args = ap.parse_args(argv)
    global LOG
    LOG = Log()
    checks()
    # (name, structure, rigid modes, mesh cap for N = 10, for N = 50)
    cases = [("cantilever", beam("cantilever", False), 0, 1024, 1024),
             ("free-free beam", beam("free", True), 2, 1024, 1024),  # dense: n^3
             ("portal frame", structures.portal_frame(), 0, 1024, 1024),
             ("9-storey frame", structures.plane_frame(), 0, 64, 64),
             ("lattice 99", structures.lattice_boom(11), 0, 32, 32)]
    if not args.quick:
        cases.append(("lattice 999", structures.lattice_boom(111), 0, 8, 2))
    counts = (10,) if args.quick else (10, 50)
    print("Time to the first N natural frequencies at 1e-6 relative "
          "(flexnet: complete by count, 1e-12 brackets)")
    print(f"{'structure':16s} {'N':>3s} {'flexnet s':>10s} {'OS elems/member':>15s} {'OS dofs':>8s} "
          f"{'OpenSees s':>10s} {'OS err':>9s} {'OS/flexnet':>10s} {'ladder s':>9s}")
    for name, st, rigid, *caps in cases:
        for count, cap in zip(counts, caps):
            w, dt, _, _ = flexnet_first(st, count)
            nsub, n, odt, err, ladder, maxit, mark = opensees_to_accuracy(
                st, w, rigid=rigid, cap=cap, extra=args.extra)
            note = f"ARPACK maxitr x{maxit}" if maxit else ""
            print(f"{name:16s} {count:3d} {dt:10.3f} {nsub:9d} {mark:>5s} {n:8d} {odt:10.3f} "
                  f"{err:9.1e} {odt / dt:10.2f} {ladder:9.3f}  {note}", flush=True)
    ops.wipe()
    os.unlink(LOG.path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
