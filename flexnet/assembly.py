"""Global dynamic stiffness K(s) = T^T K_full(s) T and its factorization.

One interface, :class:`System`, with a dense path (LAPACK Bunch-Kaufman
LDL^T) for small models and a sparse one (SuperLU without off-diagonal
pivoting on a bandwidth-reducing order) for large ones.  A factorization
gives, at once, the inertia (negative eigenvalue count, Sylvester) and the
determinant's sign and log-magnitude; both feed the root finder.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg.lapack as lapack
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
import scipy.sparse.linalg as spla

DENSE_LIMIT = 400  # reduced DOFs up to which the dense path is used
# Within this relative distance of a member's own frequency (a pole of K),
# evaluations go to a variant with the member split (System.split_near)
POLE_MARGIN = 1e-3
SPLIT_FRACTIONS = (0.5, 0.381966011250105, 0.4142135623730950)


@dataclass(frozen=True)
class Sample:
    """One factorization at ``w2 = omega**2`` (real).

    ``count`` is the Wittrick-Williams J: the number of natural frequencies
    strictly below omega.  ``sign``/``logabs`` describe the smooth function
    F = det K * prod(member characteristic functions), whose zeros are
    exactly the natural frequencies (with multiplicity).
    """

    w2: float
    count: int
    sign: float
    logabs: float


def _dense_inertia(a):
    """(negatives, sign of det, log|det|, solve) of a real symmetric matrix;
    ``solve(B)`` solves a X = B with the same LDL^T."""
    n = a.shape[0]
    if n == 0:
        return 0, 1.0, 0.0, None
    lu, piv, info = lapack.dsytrf(a, lower=1)
    if info < 0:
        raise ValueError("dsytrf failed")

    def solve(b):
        x, info = lapack.dsytrs(lu, piv, b, lower=1)
        if info != 0:
            raise np.linalg.LinAlgError("dsytrs failed")
        return x
    neg, sign, logabs = 0, 1.0, 0.0
    k = 0
    while k < n:
        if piv[k] > 0:
            d = lu[k, k]
            neg += d < 0
            sign *= np.sign(d) if d != 0 else 0.0
            logabs += np.log(abs(d)) if d != 0 else -np.inf
            k += 1
        else:
            a11, a21, a22 = lu[k, k], lu[k + 1, k], lu[k + 1, k + 1]
            det = a11 * a22 - a21 * a21
            if det < 0:
                neg += 1
            elif a11 + a22 < 0:
                neg += 2
            sign *= np.sign(det)
            logabs += np.log(abs(det)) if det != 0 else -np.inf
            k += 2
    return int(neg), float(sign), float(logabs), solve


def _sparse_inertia(a):
    n = a.shape[0]
    if n == 0:
        return 0, 1.0, 0.0, None
    lu = spla.splu(sp.csc_matrix(a), permc_spec="NATURAL", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    if not (np.array_equal(lu.perm_r, lu.perm_c) or np.array_equal(lu.perm_r, np.arange(n))):
        raise ArithmeticError("sparse LDL^T pivoted off the diagonal; inertia not available")
    d = lu.U.diagonal()
    neg = int(np.sum(d < 0))
    sign = float(np.prod(np.sign(d)))
    logabs = float(np.sum(np.log(np.abs(d))))
    return neg, sign, logabs, lu.solve


class _Scatter:
    """Element entries -> data of the reduced sparse K = T^T K_full T, at once.

    Every reduced entry is a fixed linear combination of element matrix
    entries, so the map is one sparse matrix ``S`` (built once, symmetrised
    so K comes out exactly symmetric): assembling K at a frequency is one
    sparse mat-vec on the stacked element matrices, with the CSC pattern
    (in the bandwidth-reducing order of T's columns) reused.
    """

    def __init__(self, model, T):
        n = T.shape[1]
        rows, cols = [], []
        for g in model.groups:
            d = np.asarray(g.dofs)
            rows.append(np.repeat(d, d.shape[1], axis=1).ravel())
            cols.append(np.tile(d, (1, d.shape[1])).ravel())
        r_e = np.concatenate(rows) if rows else np.zeros(0, int)
        c_e = np.concatenate(cols) if cols else np.zeros(0, int)
        Tr = sp.csr_matrix(T)
        a, b = Tr[r_e], Tr[c_e]  # the T rows each element entry lands on
        na, nb = np.diff(a.indptr), np.diff(b.indptr)
        pairs = na * nb
        e = np.repeat(np.arange(len(r_e)), pairs)
        p = np.arange(len(e)) - np.repeat(np.cumsum(pairs) - pairs, pairs)
        oa = a.indptr[e] + p // nb[e]
        ob = b.indptr[e] + p % nb[e]
        i, j = a.indices[oa].astype(np.int64), b.indices[ob].astype(np.int64)
        keys, pos = np.unique(j * n + i, return_inverse=True)  # CSC order
        self.indices = (keys % n).astype(np.int32)
        self.indptr = np.concatenate([[0], np.cumsum(np.bincount(keys // n, minlength=n))])
        S = sp.csr_matrix((a.data[oa] * b.data[ob], (pos.ravel(), e)), shape=(len(keys), len(r_e)))
        # position of the transposed entry (the pattern is symmetric)
        tpos = np.searchsorted(keys, (keys % n) * n + keys // n)
        self.S = sp.csr_matrix(0.5 * (S + S[tpos]))
        self.shape = (n, n)

    def assemble(self, mats):
        vals = np.concatenate([m.reshape(-1) for m in mats]) if mats else np.zeros(0)
        data = self.S @ vals
        return sp.csc_matrix((data, self.indices, self.indptr), shape=self.shape)


class System:
    """Reduced dynamic stiffness of a model under a set of constraints.

    Parameters
    ----------
    model : flexnet.model.Model
    T : scipy.sparse matrix
        Map from independent DOFs to the model's full DOFs.
    labels : list of (node, dof)
        The DOF each independent coordinate belongs to.
    constrain : str, optional
        Name of the port whose sensor coordinate is held (the zeros' system).
    """

    def __init__(self, model, T, labels, dense=None, constrain=None):
        self.model = model
        self.constrain = constrain
        self.labels = labels
        self.n = T.shape[1]
        self.dense = self.n <= DENSE_LIMIT if dense is None else dense
        T = sp.csr_matrix(T)
        if not self.dense and self.n:
            # bandwidth-reducing order of the reduced DOFs
            pattern = (T.T @ self._pattern(model) @ T).tocsr()
            perm = csgraph.reverse_cuthill_mckee(pattern, symmetric_mode=True)
            T = T[:, perm]
            self.labels = [labels[i] for i in perm]
        self.T = T
        self.Td = T.toarray() if self.dense else None
        self._scatter = _Scatter(model, T) if self.n else None
        self._factorizations = 0
        # damped: a complex modulus or dashpots (then K(s) is not real on the
        # imaginary axis and there is no Wittrick-Williams count)
        self.damped = any(getattr(g, "damped", False) for g in model.groups)
        self._damping = None
        self._pole_members = None
        self._splits = {}  # split variants (split_near), by (members, fraction)

    @property
    def finite(self) -> bool:
        """True if only lumped elements: finitely many natural frequencies."""
        from .elements.base import LumpedGroup
        return all(isinstance(g, LumpedGroup) for g in self.model.groups)

    @staticmethod
    def _pattern(model):
        rows, cols = [], []
        for g in model.groups:
            for d in g.dofs:
                rows.append(np.repeat(d, len(d)))
                cols.append(np.tile(d, len(d)))
        if not rows:
            return sp.csr_matrix((model.n_full, model.n_full))
        r, c = np.concatenate(rows), np.concatenate(cols)
        return sp.csr_matrix((np.ones(len(r)), (r, c)), shape=(model.n_full, model.n_full))

    # -- K(s) ------------------------------------------------------------
    def _full(self, w2):
        mats = [(g.dofs, g.matrices(w2)) for g in self.model.groups]
        dtype = np.result_type(float, *[m.dtype for _, m in mats]) if mats else float
        nf = self.model.n_full
        if self.dense:
            k = np.zeros((nf, nf), dtype=dtype)
            for dofs, m in mats:
                idx = dofs[:, :, None], dofs[:, None, :]
                np.add.at(k, idx, m)
            return k
        rows = np.concatenate([np.repeat(d, d.shape[1], axis=1).ravel() for d, _ in mats])
        cols = np.concatenate([np.tile(d, (1, d.shape[1])).ravel() for d, _ in mats])
        data = np.concatenate([m.ravel() for _, m in mats])
        return sp.csr_matrix((data, (rows, cols)), shape=(nf, nf))

    def matrix_w2(self, w2):
        """Reduced K at ``w2 = -s**2`` (dense array or sparse CSC matrix)."""
        if self._scatter is not None:
            k = self._scatter.assemble([g.matrices(w2) for g in self.model.groups])
            return k.toarray() if self.dense else k
        k = self._full(w2)
        if self.dense:
            return self.Td.T @ k @ self.Td
        return (self.T.T @ k @ self.T).tocsc()

    def damping_matrix(self):
        """Reduced viscous damping matrix ``C`` (dashpots), or None without dashpots.

        ``K(s) = K_w2(-s**2) + s * C``; dense array or sparse CSC matrix.
        """
        groups = self.model.groups
        if not self.n or not any(hasattr(g, "damping_matrices") for g in groups):
            return None
        if self._damping is None:
            mats = [g.damping_matrices() if hasattr(g, "damping_matrices")
                    else np.zeros(g.dofs.shape + g.dofs.shape[1:]) for g in groups]
            c = self._scatter.assemble(mats)
            self._damping = c.toarray() if self.dense else c
        return self._damping

    def matrix(self, s):
        """Reduced dynamic stiffness K(s) at a complex Laplace variable ``s``
        (with ``s * C`` from dashpots)."""
        s = complex(s)
        w2 = -s * s
        if (s.real == 0.0 or s.imag == 0.0) and not self.damped:
            w2 = w2.real  # on either axis an undamped K is real
        k = self.matrix_w2(w2)
        c = self.damping_matrix() if self.damped else None
        return k if c is None else k + s * c

    def derivative_w2(self, w2):
        """dK/dw2 of the reduced K (w2 = -s^2), exact to rounding.

        Complex step on the real axis (the kernels are analytic in w2, so
        Im K(w2 + ih)/h is the derivative with no cancellation); elsewhere a
        16-point Cauchy integral on a small circle, spectrally accurate.
        """
        if np.isrealobj(w2) or np.imag(w2) == 0.0:
            w2 = float(np.real(w2))
            h = 1e-30 * max(abs(w2), 1.0)
            return self.matrix_w2(w2 + 1j * h).imag / h
        r = 1e-3 * abs(w2)
        theta = 2 * np.pi * np.arange(16) / 16
        return sum(self.matrix_w2(w2 + r * np.exp(1j * t)) * np.exp(-1j * t)
                   for t in theta) / (16 * r)

    def derivative(self, s):
        """dK/ds of the reduced dynamic stiffness at complex ``s``."""
        s = complex(s)
        d = -2.0 * s * self.derivative_w2(-s * s)
        c = self.damping_matrix() if self.damped else None
        return d if c is None else d + c

    # -- factorization ----------------------------------------------------
    def sample(self, w2: float) -> Sample:
        """Factorize K at real ``w2``: Wittrick-Williams count and det F."""
        return self.factor(w2)[0]

    def factor(self, w2: float):
        """``(Sample, K, solve)`` at real ``w2``: the sample, the matrix and a
        solver ``solve(B) = K^-1 B`` from the same factorization (None if the
        system has no DOFs)."""
        if self.damped:
            from .errors import AnalysisError
            raise AnalysisError("Wittrick-Williams counting applies to undamped models only "
                                "(see flexnet.analysis.damping for damped ones)")
        w2 = float(w2)
        k = self.matrix_w2(w2)
        if np.iscomplexobj(k):
            k = k.real
        self._factorizations += 1
        data = k if self.dense else k.data
        if not np.all(np.isfinite(data)):
            raise ArithmeticError("K is not finite here (a member pole)")
        if self.dense:
            k = 0.5 * (k + k.T)
            neg, sign, logabs, solve = _dense_inertia(k)
        else:
            neg, sign, logabs, solve = _sparse_inertia(k)  # exactly symmetric by construction
        count = neg
        count += sum(g.count(w2) for g in self.model.groups)
        phase, la = self.member_characteristic(w2)
        sign *= float(np.real(phase))
        logabs += la
        return Sample(w2, int(count), float(sign), float(logabs)), k, solve

    def member_characteristic(self, w2):
        """Product of the members' clamped characteristic functions at ``w2``:
        ``(phase, logabs)`` (phase complex; for real w2 a sign +-1)."""
        phase, logabs = 1.0 + 0j, 0.0
        for g in self.model.groups:
            sg, la = g.char(w2)
            phase *= complex(np.prod(sg))
            logabs += float(la)
        return phase, logabs

    @property
    def factorizations(self) -> int:
        """Factorizations of K so far, those of split variants included."""
        return self._factorizations + sum(v.factorizations for v in self._splits.values() if v)

    def split_near(self, lo, hi):
        """The same structure as a system whose members with an own frequency
        near ``[lo, hi]`` (within POLE_MARGIN) are cut in two (Model.split),
        at a fraction that leaves no piece with an own frequency there; None
        if no member has one.

        Next to a pole of K the factorization loses ~ eps / distance (the
        determinant, the inertia, solves); on the variant the same structure
        frequency is an ordinary zero of an analytic matrix.

        Parameters
        ----------
        lo, hi : float
            The frequency window (rad/s), widened by POLE_MARGIN each side.

        Returns
        -------
        System or None
            The variant (cached; free or held like this system), or None.
        """
        lo, hi = lo * (1 - POLE_MARGIN), hi * (1 + POLE_MARGIN)
        names = frozenset(self.members_with_poles(lo, hi))
        if not names:
            return None
        for fraction in SPLIT_FRACTIONS:
            key = (names, fraction)
            if key not in self._splits:
                model = self.model.split(names, fraction)
                port = model.ports[self.constrain] if self.constrain else None
                self._splits[key] = model.system(constrain=port)
            variant = self._splits[key]
            if not variant.members_with_poles(lo, hi):
                return variant
        return None

    @property
    def _in_k(self):
        """(group, mask) of the line members that reach a reduced DOF: only
        their own frequencies are poles of K (a member held at all its DOFs
        is counted and characterised in closed form alone)."""
        if self._pole_members is None:
            reached = np.diff(sp.csr_matrix(self.T).indptr) > 0
            self._pole_members = [(g, reached[np.asarray(g.dofs)].any(axis=1))
                                  for g in self.model.groups if hasattr(g, "member_counts")]
        return self._pole_members

    def _member_counts(self, omega):
        counts = [g.member_counts(omega * omega)[m] for g, m in self._in_k]
        return np.concatenate(counts) if counts else np.zeros(0, int)

    def members_with_poles(self, lo, hi):
        """Names of the line members with an own (clamped, as condensed)
        natural frequency in ``(lo, hi]`` (omegas) that is a pole of K."""
        names = [e.name for g, m in self._in_k for e, keep in zip(g.elements, m) if keep]
        moved = self._member_counts(hi) != self._member_counts(lo)
        return [n for n, m in zip(names, moved) if m]

    def member_poles(self, lo, hi, rtol):
        """The members' own natural frequencies in ``(lo, hi]``, each to within
        ``rtol`` relative (bisection on the members' closed-form counts: no
        factorization)."""
        out = []
        stack = [(lo, hi, self._member_counts(lo), self._member_counts(hi))]
        while stack:
            a, b, ca, cb = stack.pop()
            if np.array_equal(ca, cb):
                continue
            if b - a <= rtol * b:
                out.append(0.5 * (a + b))
                continue
            c = 0.5 * (a + b)
            cc = self._member_counts(c)
            stack += [(a, c, ca, cc), (c, b, cc, cb)]
        return sorted(out)

    def count(self, omega: float) -> int:
        """Number of natural frequencies strictly below ``omega``."""
        return self.sample(omega * omega).count

    def solve(self, s, rhs):
        """Solve K(s) x = rhs (reduced coordinates)."""
        k = self.matrix(s)
        if self.dense:
            return np.linalg.solve(k, rhs)
        return spla.spsolve(sp.csc_matrix(k), rhs)

    def null_basis(self, omega, m):
        """(Q, M): an orthonormal basis Q (n, m) of the null space of K at a
        natural frequency ``omega`` of multiplicity ``m``, and the modal mass
        matrix ``M = -Q^T dK/d(omega^2) Q`` (exact by complex step).

        Dense: the m eigenvectors of K of smallest |eigenvalue|.  Sparse: two
        steps of block inverse iteration on an LU of K (nearly singular, which
        is what amplifies the null directions) and a Rayleigh-Ritz step.
        """
        w2 = omega * omega
        k = self.matrix_w2(w2)
        if self.dense:
            k = np.real(k)
            vals, vecs = np.linalg.eigh(0.5 * (k + k.T))
            Q = vecs[:, np.argsort(np.abs(vals))[:m]]
        else:
            k = sp.csc_matrix(k.real)
            lu = spla.splu(k)
            X = np.random.default_rng(0).standard_normal((self.n, m + 2))
            for _ in range(2):
                X, _ = np.linalg.qr(lu.solve(X))
            vals, vecs = np.linalg.eigh(X.T @ (k @ X))
            Q = X @ vecs[:, np.argsort(np.abs(vals))[:m]]
        d = self.derivative_w2(w2)
        M = -Q.T @ (d @ Q)
        return Q, 0.5 * (M + M.T)

    def reduce(self, full_vector):
        """Full-DOF load or sensor vector -> reduced coordinates (T^T v)."""
        return self.T.T @ full_vector
