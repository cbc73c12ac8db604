"""Independent finite-element model of 2D/3D frames (Hermite cubics).

Each member is cut into ``nsub`` equal 3D frame elements: linear axial and
torsion, Hermite-cubic bending in both local planes, consistent mass.  The
element matrices are the textbook ones (Przemieniecki, "Theory of Matrix
Structural Analysis", ch. 5 and 11); nothing is taken from flexnet.  The
eigenvalues of the consistent-mass model bound the exact ones from above
and converge as h^4 in frequency, so a model refined until two meshes agree
gives the exact frequencies to a known accuracy.

A structure is a dict (see ``benchmarks/structures.py``): ``nodes`` {name:
(x, y, z)}, ``members`` [{"nodes": (a, b), "orientation": vector or None,
per-member properties optional}], member ``properties`` (numbers here:
EA, EI or EIy/EIz, GJ, mass, polar_mass), ``supports`` {node: "clamped"},
``dofs`` (active global DOFs, a subset of ux uy uz rx ry rz).
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

DOFS = ("ux", "uy", "uz", "rx", "ry", "rz")


def local_axes(xa, xb, orientation=None):
    """Rows ex, ey, ez: ex along the member, ez = orientation's normal part
    (default global Z, or global Y for a member along Z)."""
    ex = np.asarray(xb, float) - np.asarray(xa, float)
    ex /= np.linalg.norm(ex)
    if orientation is None:
        orientation = (0, 0, 1) if abs(ex[2]) < 0.999 else (0, 1, 0)
    ez = np.asarray(orientation, float)
    ez = ez - ex * (ez @ ex)
    ez /= np.linalg.norm(ez)
    return np.vstack([ex, np.cross(ez, ex), ez])


def element_matrices(L, EA, EIy, EIz, GJ, mass, polar_mass):
    """Local 12x12 stiffness and consistent mass; DOFs u v w tx ty tz per end."""
    k = np.zeros((12, 12))
    m = np.zeros((12, 12))

    def put(mat, idx, block):
        mat[np.ix_(idx, idx)] += block

    bar = np.array([[1.0, -1.0], [-1.0, 1.0]])
    bar_m = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    put(k, [0, 6], EA / L * bar)
    put(m, [0, 6], mass * L * bar_m)
    if GJ:
        put(k, [3, 9], GJ / L * bar)
        put(m, [3, 9], polar_mass * L * bar_m)
    kb = np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                   [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]]) / L**3
    mb = mass * L / 420 * np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                                    [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
    put(k, [1, 5, 7, 11], EIz * kb)  # v, theta_z = dv/dx
    put(m, [1, 5, 7, 11], mb)
    s = np.diag([1.0, -1.0, 1.0, -1.0])  # w, theta_y = -dw/dx
    put(k, [2, 4, 8, 10], EIy * s @ kb @ s)
    put(m, [2, 4, 8, 10], s @ mb @ s)
    return k, m


def assemble(structure, nsub):
    """Sparse global K, M on the free DOFs of a mesh with ``nsub`` elements per member."""
    active = list(structure["dofs"])
    na = len(active)
    sel = np.zeros((6, na))
    for i, d in enumerate(active):
        sel[DOFS.index(d), i] = 1.0
    coords = {n: np.asarray(x, float) for n, x in structure["nodes"].items()}
    index = {n: i for i, n in enumerate(coords)}
    n_nodes = len(coords)
    base = structure.get("properties", {})
    rows, cols, kv, mv = [], [], [], []
    for mem in structure["members"]:
        p = dict(base, **{k: v for k, v in mem.items() if k not in ("name", "nodes", "orientation")})
        EIy = p.get("EIy", p.get("EI"))
        EIz = p.get("EIz", p.get("EI"))
        a, b = mem["nodes"]
        xa, xb = coords[a], coords[b]
        R = local_axes(xa, xb, mem.get("orientation"))
        lam = np.zeros((12, 2 * na))
        lam[:3, :na] = R @ sel[:3]
        lam[3:6, :na] = R @ sel[3:]
        lam[6:9, na:] = R @ sel[:3]
        lam[9:, na:] = R @ sel[3:]
        L = np.linalg.norm(xb - xa) / nsub
        ke, me = element_matrices(L, p.get("EA", 0.0), EIy, EIz, p.get("GJ"), p["mass"],
                                  p.get("polar_mass", 0.0))
        kg, mg = lam.T @ ke @ lam, lam.T @ me @ lam
        chain = [index[a]] + [n_nodes + i for i in range(nsub - 1)] + [index[b]]
        n_nodes += nsub - 1
        for i in range(nsub):
            d = np.concatenate([chain[i] * na + np.arange(na), chain[i + 1] * na + np.arange(na)])
            rows.append(np.repeat(d, 2 * na))
            cols.append(np.tile(d, 2 * na))
            kv.append(kg.ravel())
            mv.append(mg.ravel())
    n = n_nodes * na
    r, c = np.concatenate(rows), np.concatenate(cols)
    K = sp.csr_matrix((np.concatenate(kv), (r, c)), shape=(n, n))
    M = sp.csr_matrix((np.concatenate(mv), (r, c)), shape=(n, n))
    fixed = np.zeros(n, bool)
    for node, how in structure.get("supports", {}).items():
        assert how == "clamped"
        fixed[index[node] * na + np.arange(na)] = True
    # directions with neither stiffness nor mass (e.g. twist of torsion-free members)
    diag = np.abs(K.diagonal()) + np.abs(M.diagonal())
    free = np.flatnonzero(~fixed & (diag > 0))
    return K[free][:, free].tocsc(), M[free][:, free].tocsc()


def frequencies(structure, nsub, count, sigma=None):
    """Lowest ``count`` natural frequencies (rad/s) of the FE model."""
    K, M = assemble(structure, nsub)
    if sigma is None:
        sigma = 0.0
    vals = spla.eigsh(K, k=count, M=M, sigma=sigma, which="LM", return_eigenvectors=False)
    return np.sqrt(np.abs(np.sort(vals)))


def dofs(structure, nsub):
    """Number of free DOFs of the FE model."""
    return assemble(structure, nsub)[0].shape[0]
