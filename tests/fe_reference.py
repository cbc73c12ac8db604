"""An independent finite-element reference for planar frames (tests only).

Hermite-cubic bending and linear axial elements with consistent masses, point
masses and grounded springs, dense generalized eigenproblem.  FE eigenvalues
converge from above (Rayleigh-Ritz), so with enough elements per member the
count of FE eigenvalues below omega**2 equals the exact count at any omega not
too close to an exact root.  Nothing from flexnet is used.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as la


def frame_matrices(nodes, members, supports=(), springs=(), masses=(), n_el=8):
    """Global K, M of a planar frame (DOFs ux, uy, rz per node).

    nodes: {name: (x, y)}; members: [(a, b, EI, EA, m)]; supports: {name: dofs
    tuple of 0/1/2}; springs: [(node, (dx, dy), k)]; masses: [(node, mass)].
    Returns K, M restricted to the free DOFs.
    """
    names = list(nodes)
    xy = {n: np.asarray(nodes[n], float) for n in names}
    index = {n: i for i, n in enumerate(names)}
    n_dof = 3 * len(names)
    extra = []          # interior nodes of the subdivided members
    for (a, b, *_rest) in members:
        extra.append(n_dof)
        n_dof += 3 * (n_el - 1)
    K = np.zeros((n_dof, n_dof))
    M = np.zeros((n_dof, n_dof))
    for (a, b, EI, EA, m), first in zip(members, extra):
        d = xy[b] - xy[a]
        L = np.hypot(*d) / n_el
        c, s = d / np.hypot(*d)
        R = np.zeros((6, 6))
        r = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
        R[:3, :3] = r
        R[3:, 3:] = r
        kl = np.zeros((6, 6))
        ml = np.zeros((6, 6))
        ax = [0, 3]
        kl[np.ix_(ax, ax)] = EA / L * np.array([[1, -1], [-1, 1]])
        ml[np.ix_(ax, ax)] = m * L / 6 * np.array([[2, 1], [1, 2]])
        bd = [1, 2, 4, 5]
        kl[np.ix_(bd, bd)] = EI / L**3 * np.array(
            [[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
             [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]])
        ml[np.ix_(bd, bd)] = m * L / 420 * np.array(
            [[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
             [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
        kg, mg = R.T @ kl @ R, R.T @ ml @ R
        chain = ([3 * index[a]] + [first + 3 * i for i in range(n_el - 1)] + [3 * index[b]])
        for i in range(n_el):
            dofs = np.r_[chain[i]:chain[i] + 3, chain[i + 1]:chain[i + 1] + 3]
            K[np.ix_(dofs, dofs)] += kg
            M[np.ix_(dofs, dofs)] += mg
    for node, (dx, dy), k in springs:
        v = np.zeros(n_dof)
        v[3 * index[node]:3 * index[node] + 2] = np.array([dx, dy]) / np.hypot(dx, dy)
        K += k * np.outer(v, v)
    for node, mass in masses:
        i = 3 * index[node]
        M[i, i] += mass
        M[i + 1, i + 1] += mass
    fixed = {3 * index[n] + d for n, dofs in dict(supports).items() for d in dofs}
    keep = [i for i in range(n_dof) if i not in fixed]
    return K[np.ix_(keep, keep)], M[np.ix_(keep, keep)]


def eigenvalues(K, M):
    """Ascending omega**2 of K x = omega**2 M x."""
    return la.eigh(K, M, eigvals_only=True)


def count_below(w2s, omega):
    return int(np.sum(w2s < omega * omega))
