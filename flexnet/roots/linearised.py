"""Natural-frequency estimates from a local linearisation of K.

Around a shift w2_0 = omega_0^2, K(w2) ~ K_0 - (w2 - w2_0) M_0 with
M_0 = -dK/dw2 (positive semi-definite: the kinetic-energy form of the
dynamic-stiffness matrix), so the eigenvalues mu of the pencil
K_0 phi = mu M_0 phi nearest zero estimate w2 = w2_0 + mu for every natural
frequency near omega_0, with an error quadratic in the distance (Newton's
method for the nonlinear eigenproblem; repeated or nearly repeated
frequencies come out together, one estimate each).  The factorization that
gave the Wittrick-Williams count at omega_0 provides the solves: a few steps
of block inverse iteration on K_0^-1 M_0 and a Rayleigh-Ritz step; no extra
factorization.  The estimates are only proposals: the root finder accepts a
frequency only where counts certify it.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as la

ITERATIONS = 3  # inverse-iteration steps per estimate (warm-started)
EPS = np.finfo(float).eps


def pencil_estimates(system, omega, K, solve, k, X=None):
    """Estimates of the ``k`` natural frequencies nearest ``omega``.

    Parameters
    ----------
    system : flexnet.assembly.System
    omega : float
        The shift (rad/s), where ``K`` was factorized.
    K, solve
        K(omega) and ``solve(B) = K^-1 B`` from :meth:`System.factor`.
    k : int
        How many estimates.
    X : ndarray, optional
        Basis from the previous call for the same roots (warm start).

    Returns
    -------
    (estimates, X, noise)
        Up to k + 2 omegas, nearest the shift first (fewer where
        w2 + mu < 0; None where the pencil is singular), the basis to warm-start the
        next call, and the estimates' rounding floor relative to omega:
        eps max|K| / (max|M| omega^2).  A stiff structure's low modes (a
        slender lattice: axial stiffness against bending frequencies) have a
        floor far above the counts' resolution there.
    """
    n = system.n
    p = min(n, k + 2)
    M = -system.derivative_w2(omega * omega)
    if np.iscomplexobj(M):
        M = M.real
    if X is None or X.shape != (n, p):
        X = np.random.default_rng(1).standard_normal((n, p))
    for _ in range(ITERATIONS):
        X, _ = np.linalg.qr(solve(M @ X))
    # Rayleigh-Ritz for K^-1 M (eigenvalues 1/mu) in the M inner product:
    # X^T M K^-1 M X comes from the factorization's solve, as accurate as the
    # count; X^T K X would cancel the large stiffness terms of a stiff
    # structure's low modes and lose their last digits
    MX = M @ X
    T = MX.T @ solve(MX)
    G = X.T @ MX
    kmax = abs(K).max()  # dense arrays and sparse matrices alike
    mmax = abs(M).max()
    noise = EPS * kmax / (mmax * omega * omega) if mmax > 0 else np.inf
    try:
        nu = la.eigh(0.5 * (T + T.T), 0.5 * (G + G.T), eigvals_only=True)
    except (np.linalg.LinAlgError, ValueError):
        return None, X, noise  # M singular on the basis (massless directions): no estimates
    nu = nu[nu != 0]
    w2 = omega * omega + 1.0 / nu[np.argsort(-np.abs(nu))]
    return [float(np.sqrt(v)) for v in w2 if v > 0], X, noise
