"""High-precision path: decide pole-zero cancellations double precision cannot.

Double precision locates roots to ~1e-12 relative; a pole and a zero closer
than that (a near cancellation: the rigid frame with a huge inertia ratio, a
hub with a tiny asymmetry) cannot be told apart from an exact cancellation.
This module re-evaluates the decisive functions in mpmath at ``dps`` digits
for small dense models:

* every element's dynamic stiffness (Bernoulli-Euler bending, beam-columns,
  rods / torsion / strings, lumped items) from closed forms, condensed at
  released and free ends exactly as the double-precision code does, and its
  characteristic function;
* the reduced matrix ``T^T K T`` with the model's constraint map ``T`` (of the
  free system or with the port's sensor held) and
  ``F = det K * prod(member characteristic functions)``, an entire function
  whose zeros are the natural frequencies;
* the roots of ``F`` in a small window around a double-precision cluster:
  ``F`` is interpolated at Chebyshev points (a polynomial of high degree is
  exact to the working precision over a window 1e-6 wide) and the
  interpolant's roots are computed at the working precision; two fits of
  different degree must agree, which certifies the digits.

The model's numbers are the doubles it was built from (coordinates, lengths,
stiffnesses): the decision is exact for that model.  An exactly repeated
root of multiplicity k is computed at ``k * dps + 20`` digits, so that its
numerical splitting stays below the decision tolerance ``10**-(dps - 5)``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import AnalysisError, UsageError

MAX_DOFS = 80   # reduced DOFs up to which the (dense, pure-Python) path is allowed
WINDOW = 1e-6   # default relative half-width of a refinement window


def _mp():
    try:
        import mpmath
    except ImportError:  # pragma: no cover - mpmath comes with sympy/scipy stacks
        raise UsageError("the high-precision path needs mpmath (pip install mpmath)") from None
    return mpmath


# --------------------------------------------------------------------------
# dimensionless kernels in mpmath (EI = L = 1 or EA = L = 1), z real (mpf)
# --------------------------------------------------------------------------

def _rod(mp, z):
    """[[d, o], [o, d]] and the clamped characteristic sin(mu)/mu."""
    if z == 0:
        return mp.matrix([[1, -1], [-1, 1]]), mp.mpf(1)
    mu = mp.sqrt(mp.mpc(z))
    s, c = mp.sin(mu), mp.cos(mu)
    d, o = mp.re(mu * c / s), mp.re(-mu / s)
    return mp.matrix([[d, o], [o, d]]), mp.re(s / mu)


def _trig(mp, z):
    lam = mp.root(mp.mpc(z), 4)
    return lam, mp.sin(lam), mp.cos(lam), mp.sinh(lam), mp.cosh(lam)


def _bending(mp, z):
    """4x4 on [v1, theta1, v2, theta2] and the clamped characteristic 1 - cos cosh."""
    lam, s, c, S, C = _trig(mp, z)
    D = 1 - c * C
    k11 = lam**3 * (s * C + c * S) / D
    k12 = lam**2 * s * S / D
    k13 = -lam**3 * (s + S) / D
    k14 = lam**2 * (C - c) / D
    k22 = lam * (s * C - c * S) / D
    k24 = lam * (S - s) / D
    k = [[k11, k12, k13, k14],
         [k12, k22, -k14, k24],
         [k13, -k14, k11, -k12],
         [k14, k24, -k12, k22]]
    return mp.matrix([[mp.re(x) for x in row] for row in k]), mp.re(D)


def _beam_column(mp, z, p):
    """K = A B^-1 from the exact basis cosh(a x), sinh(a x)/a, cos(b x), sin(b x)/b.

    End forces F1 = (y''' + p y')(0), M1 = -y''(0), F2 = -(y''' + p y')(1),
    M2 = y''(1) (the conventions of :mod:`flexnet.elements.axial_load`);
    the characteristic function is det B (zeros: the clamped frequencies).
    """
    q = mp.sqrt(mp.mpc(p * p + 4 * z))
    a = mp.sqrt((q - p) / 2)
    b = mp.sqrt((q + p) / 2)

    def derivs(x):
        ch, sh, co, si = mp.cosh(a * x), mp.sinh(a * x), mp.cos(b * x), mp.sin(b * x)
        # rows: derivative order 0..3; columns: the four basis functions
        return [[ch, sh / a, co, si / b],
                [a * sh, ch, -b * si, co],
                [a * a * ch, a * sh, -b * b * co, -b * si],
                [a**3 * sh, a * a * ch, b**3 * si, -b * b * co]]

    d0, d1 = derivs(0), derivs(1)
    B = mp.matrix([d0[0], d0[1], d1[0], d1[1]])
    A = mp.matrix([[d0[3][j] + p * d0[1][j] for j in range(4)],
                   [-d0[2][j] for j in range(4)],
                   [-(d1[3][j] + p * d1[1][j]) for j in range(4)],
                   [d1[2][j] for j in range(4)]])
    K = A * mp.inverse(B)
    K = mp.matrix([[mp.re((K[i, j] + K[j, i]) / 2) for j in range(4)] for i in range(4)])
    return K, mp.re(mp.det(B))


def _free_end(mp, z, held_end):
    """Bending with one end free, condensed in closed form (flexnet.elements.cantilever)."""
    lam, s, c, S, C = _trig(mp, z)
    d = 1 + c * C
    sign = -1 if held_end == 0 else 1
    k11 = -lam**3 * (s * C + c * S) / d
    k12 = sign * lam**2 * s * S / d
    k22 = -lam * (s * C - c * S) / d
    return mp.matrix([[mp.re(k11), mp.re(k12)], [mp.re(k12), mp.re(k22)]]), mp.re(d)


def _rod_free_end(mp, z):
    mu = mp.sqrt(mp.mpc(z))
    return mp.matrix([[mp.re(-mu * mp.tan(mu))]]), mp.re(mp.cos(mu))


# --------------------------------------------------------------------------
# elements and assembly
# --------------------------------------------------------------------------

def _line_local(mp, group, i, w2):
    """Condensed local matrix of element i of a LineGroup, and its characteristic value."""
    L = mp.mpf(float(group.length[i]))
    blocks, char = [], mp.mpf(1)
    for part in group.parts:
        b, stiff, zfac, p, keep, drop = part
        stiff_i, z = mp.mpf(float(stiff[i])), w2 * mp.mpf(float(zfac[i]))
        p_i = None if p is None else mp.mpf(float(p[i]))
        mode = group._mode(part)
        n = len(b.dofs)
        if mode == "free_end":
            held = 0 if drop == [2, 3] else 1
            k, ch = _free_end(mp, z, held)
            idx = keep
        elif mode == "free_rod_end":
            k, ch = _rod_free_end(mp, z)
            idx = keep
        elif mode == "free_rod":
            kk, ch = _rod(mp, z)
            char *= ch * mp.det(kk)  # the free-free rod's own frequencies
            continue
        else:
            if b.kernel == "rod":
                k, ch = _rod(mp, z)
            elif p_i is None or p_i == 0:
                k, ch = _bending(mp, z)
            else:
                k, ch = _beam_column(mp, z, p_i)
            idx = list(range(n))
        # dimensional scaling and signs (LineGroup._scale)
        scale = [1, L, 1, L] if b.order == 4 else [1] * n
        fac = stiff_i / L**3 if b.order == 4 else stiff_i / L
        sg = b.signs
        m = len(idx)
        kd = mp.matrix(m, m)
        for r in range(m):
            for c in range(m):
                ir, ic = idx[r], idx[c]
                kd[r, c] = k[r, c] * fac * scale[ir] * scale[ic] * sg[ir] * sg[ic]
        if mode == "numeric":
            kaa = mp.matrix([[kd[x, y] for y in keep] for x in keep]) if keep else None
            kab = mp.matrix([[kd[x, y] for y in drop] for x in keep]) if keep else None
            kbb = mp.matrix([[kd[x, y] for y in drop] for x in drop])
            char *= ch * mp.det(kbb)
            if keep:
                blocks.append(kaa - kab * mp.inverse(kbb) * kab.T)
            continue
        blocks.append(kd)
        char *= ch
    t = sum(blk.rows for blk in blocks)
    out = mp.matrix(t, t)
    o = 0
    for blk in blocks:
        for r in range(blk.rows):
            for c in range(blk.cols):
                out[o + r, o + c] = blk[r, c]
        o += blk.rows
    return out, char


class PreciseCharacteristic:
    """``F(omega) = det(T^T K(omega) T) * prod(member characteristic functions)`` in mpmath.

    Parameters
    ----------
    system : flexnet.assembly.System
        A free or port-held system of a small model (at most ``MAX_DOFS``
        reduced DOFs).
    dps : int
        Working precision in decimal digits.

    Notes
    -----
    Members with large lambda or very small lambda lose digits in their
    closed forms (``1 - cos cosh`` cancels like lambda**4 at small lambda; a
    released end's block is singular only through e**-2 lambda terms); the
    evaluation adds the digits that cost, per call, from the members' lambda.
    """

    def __init__(self, system, dps=40):
        from ..elements.base import LumpedGroup
        from ..elements.line import LineGroup
        if system.n > MAX_DOFS:
            raise UsageError(f"the high-precision path is for small models (at most {MAX_DOFS} "
                             f"reduced DOFs); this system has {system.n}")
        self.mp = _mp()
        self.system = system
        self.dps = int(dps)
        T = system.T.toarray() if hasattr(system.T, "toarray") else np.asarray(system.T)
        self.items = []  # (kind, group, i, dofs columns (reduced), T block)
        self.zfacs = []
        for g in system.model.groups:
            if isinstance(g, LineGroup):
                kind = "line"
                for part in g.parts:
                    self.zfacs += [float(v) for v in np.atleast_1d(part[2])]
            elif isinstance(g, LumpedGroup):
                kind = "lumped"
            else:
                raise UsageError(f"the high-precision path does not support {type(g).__name__}")
            for i in range(len(g.dofs)):
                if kind == "line":
                    lam = g.lam[i]
                    rows = T[g.dofs[i], :]
                    rows = lam @ rows  # local kept DOFs <- reduced
                else:
                    rows = T[g.dofs[i], :]
                cols = np.flatnonzero(np.any(rows != 0.0, axis=0))
                self.items.append((kind, g, i, cols, rows[:, cols]))
        self.n = system.n

    def _extra_digits(self, w2):
        """Digits lost in the closed forms at this frequency (see class notes)."""
        extra = 10
        for zf in self.zfacs:
            z = abs(w2) * zf
            if z > 0:
                lam = z ** 0.25
                extra = max(extra, 10 + int(0.87 * lam) + (int(4 * np.log10(1 / lam)) if lam < 1 else 0))
        return extra

    def __call__(self, omega, dps=None):
        """F at real ``omega`` (spec units), computed at ``dps`` (default self.dps) digits."""
        mp = self.mp
        dps = self.dps if dps is None else int(dps)
        w2f = float(omega) ** 2
        with mp.workdps(dps + self._extra_digits(w2f)):
            om = mp.mpf(omega)
            w2 = om * om
            K = mp.matrix(self.n, self.n) if self.n else None
            char = mp.mpf(1)
            for kind, g, i, cols, rows in self.items:
                if kind == "line":
                    ke, ch = _line_local(mp, g, i, w2)
                    char *= ch
                else:
                    ks, ms = g.stiffness[i], g.mass[i]
                    d = ks.shape[0]
                    ke = mp.matrix([[mp.mpf(float(ks[r, c])) - w2 * mp.mpf(float(ms[r, c]))
                                     for c in range(d)] for r in range(d)])
                if K is None or not len(cols):
                    continue
                R = mp.matrix(rows.tolist())
                contrib = R.T * ke * R
                for a, ca in enumerate(cols):
                    for b, cb in enumerate(cols):
                        K[int(ca), int(cb)] += contrib[a, b]
            det = mp.det(K) if K is not None else mp.mpf(1)
            return +(det * char)


# --------------------------------------------------------------------------
# roots in a window
# --------------------------------------------------------------------------

def _fit_roots(mp, F, centre, half, npts, work, count):
    """The ``count`` roots of F nearest ``centre`` (within centre +- half/2).

    F is interpolated at ``npts`` Chebyshev points of centre + half * t,
    t in [-1, 1] (monomial coefficients in t); the power sums of the
    interpolant's roots inside |t| = 1 come from the trapezoidal rule for
    (1 / 2 pi i) * contour integral of t**j p'/p, and Newton's identities
    turn them into a polynomial of degree ``count`` whose roots are the
    wanted ones.  The integral's zeroth sum must round to ``count``: it
    counts the roots inside the circle.
    """
    prec = work + npts
    with mp.workdps(prec):
        ts = [mp.cos(mp.pi * (j + mp.mpf(0.5)) / npts) for j in range(npts)]
        xs = [centre + half * t for t in ts]
    vals = [F(x, dps=prec) for x in xs]
    with mp.workdps(prec):
        V = mp.matrix([[t**m for m in range(npts)] for t in ts])
        coef = mp.lu_solve(V, mp.matrix(vals))
        c = [coef[m] for m in range(npts)]
        dc = [m * c[m] for m in range(1, npts)]
        n_circle = work + 20
        sums = [mp.mpf(0)] * (count + 1)
        for j in range(n_circle):
            t = mp.expjpi(2 * mp.mpf(j) / n_circle)
            ratio = t * _horner(dc, t) / _horner(c, t)
            tp = mp.mpf(1)
            for i in range(count + 1):
                sums[i] += ratio * tp
                tp *= t
        sums = [s / n_circle for s in sums]
        inside = mp.re(sums[0])
        if abs(inside - count) > mp.mpf("0.01"):
            return None, int(mp.nint(inside))
        # Newton's identities: e_j from power sums s_1..s_k
        e = [mp.mpf(1)]
        for j in range(1, count + 1):
            e.append(sum((-1) ** (i - 1) * e[j - i] * sums[i] for i in range(1, j + 1)) / j)
        poly = [(-1) ** j * e[j] for j in range(count + 1)]
        roots = _polyroots(poly, prec) if count > 1 else [-poly[1]]
        roots = [mp.re(r) for r in (roots if isinstance(roots, list) else [roots])]
        return sorted(centre + half * r for r in roots), count


def window_roots(F, omega, count, half=WINDOW, dps=None, spacing=1e-3):
    """The ``count`` roots of ``F`` within ``omega * (1 +- half)``, to ~``dps`` digits.

    Parameters
    ----------
    F : PreciseCharacteristic
    omega : float
        Centre of the window (a double-precision estimate).
    count : int
        Roots (with multiplicity) the Wittrick-Williams count puts in the window.
    half : float
        Relative half-width of the window.
    dps : int, optional
        Digits wanted (default ``F.dps``).
    spacing : float
        Relative distance to the nearest root outside the window (sets the
        interpolation degree).

    Returns
    -------
    roots : list of mpf
    error : mpf
        Largest change of a root between two interpolants of different degree
        (relative to omega).
    """
    mp = F.mp
    dps = F.dps if dps is None else dps
    work = max(count, 1) * dps + 20
    ratio = max(spacing / half, 1e3)
    npts = count + 6 + int(np.ceil(work / np.log10(ratio / 3)))
    centre = mp.mpf(omega)
    h = centre * mp.mpf(half)
    first, n1 = _fit_roots(mp, F, centre, h, npts, work, count)
    second, n2 = _fit_roots(mp, F, centre, h, npts + 6, work, count)
    if first is None or second is None:
        raise AnalysisError(f"high-precision refinement near omega = {omega:.15g}: found "
                            f"{n2 if second is None else n1} roots of F where the count gives "
                            f"{count}")
    err = max((abs(a - b) / centre for a, b in zip(first, second)), default=mp.mpf(0))
    if err > mp.mpf(10) ** (-(dps - 5)):
        raise AnalysisError(f"high-precision refinement near omega = {omega:.15g} did not "
                            f"converge to {dps - 5} digits (two fits differ by {mp.nstr(err, 3)})")
    return second, err


# --------------------------------------------------------------------------
# decisions
# --------------------------------------------------------------------------

@dataclass(frozen=True)
class Coincidence:
    """A frequency with its multiplicity in the free and in the held system."""

    omega: object   # mpf
    free: int
    held: int

    @property
    def pole(self) -> int:
        """Order of the pole of G here (in s^2), after cancellation."""
        return max(self.free - self.held, 0)

    @property
    def zero(self) -> int:
        return max(self.held - self.free, 0)

    @property
    def cancelled(self) -> int:
        return min(self.free, self.held)


@dataclass(frozen=True)
class Refinement:
    """Result of :func:`refine`: the roots of a window at ``dps`` digits.

    Attributes
    ----------
    free_roots, held_roots : list of mpf
        Natural frequencies of the free structure and of the structure with
        the port's sensor held (the zeros), with repetitions.
    events : list of Coincidence
        Distinct frequencies (roots closer than ``tol`` relative merged).
    error : mpf
        Estimated relative error of the roots.
    """

    port: str
    omega: float
    dps: int
    tol: object
    free_roots: list
    held_roots: list
    events: list = field(default_factory=list)
    error: object = None

    @property
    def cancelled(self) -> bool:
        """True if some free and held roots coincide (an exact cancellation)."""
        return any(e.cancelled for e in self.events)

    def separation(self):
        """Smallest relative distance between a free and a held root (mpf)."""
        pairs = [abs(a - b) / abs(a) for a in self.free_roots for b in self.held_roots]
        return min(pairs) if pairs else None


def _count_in(system, lo, hi):
    from .spectrum import Sampler
    sample = Sampler(system)  # only the sampling (no buckling checks, no floor)
    return sample.count(hi) - sample.count(lo)


def _events(mp, free, held, tol):
    tagged = sorted([(r, 1, 0) for r in free] + [(r, 0, 1) for r in held], key=lambda e: e[0])
    out = []
    for r, a, b in tagged:
        if out and abs(r - out[-1][0]) <= tol * abs(r):
            w, x, y = out[-1]
            out[-1] = (w, x + a, y + b)
        else:
            out.append((r, a, b))
    return [Coincidence(w, x, y) for w, x, y in out]


def refine(model, port=None, omega=None, dps=40, window=WINDOW, spacing=1e-3, systems=None):
    """Decide at ``dps`` digits what happens near ``omega``: pole, zero or cancellation.

    Parameters
    ----------
    model : flexnet.model.Model
        A small model (dense, at most ``MAX_DOFS`` reduced DOFs).
    port : str, optional
        Colocated port (default: the spec's first).
    omega : float
        Double-precision estimate of the frequency (> 0), e.g. a pair named by
        a :class:`~flexnet.errors.PrecisionWarning`.
    dps : int
        Digits; roots closer than ``10**-(dps - 5)`` relative are the same.
    window : float
        Relative half-width of the window around ``omega`` searched.
    spacing : float
        Relative distance from ``omega`` to the nearest root outside the window.

    Returns
    -------
    Refinement
    """
    if omega is None or not omega > 0:
        raise UsageError("refine needs a frequency omega > 0")
    if not 15 <= int(dps) <= 2000:
        raise UsageError(f"dps must be between 15 and 2000, got {dps}")
    mp = _mp()
    p = model.port(port)
    if not p.colocated:
        raise AnalysisError(f"port '{p.name}' is not colocated")
    free_sys, held_sys = systems or (model.system(), model.system(constrain=p))
    lo, hi = omega * (1 - window), omega * (1 + window)
    kf, kh = _count_in(free_sys, lo, hi), _count_in(held_sys, lo, hi)
    free, ef = (window_roots(PreciseCharacteristic(free_sys, dps), omega, kf, window, dps, spacing)
                if kf else ([], mp.mpf(0)))
    held, eh = (window_roots(PreciseCharacteristic(held_sys, dps), omega, kh, window, dps, spacing)
                if kh else ([], mp.mpf(0)))
    tol = mp.mpf(10) ** (-(int(dps) - 5))
    return Refinement(p.name, float(omega), int(dps), tol, free, held,
                      _events(mp, free, held, tol), max(ef, eh))


def resolve_merged(model, port, merged, dps=40, near=1e-7, systems=None):
    """Re-decide double-precision (omega, k_free, k_held) events at ``dps`` digits.

    Groups of events within ``near`` (relative) of each other that involve
    both systems -- cancellations and near pairs, exactly the decisions
    double precision cannot make -- are refined with :func:`refine`.

    Returns
    -------
    merged : list of (float, int, int)
        The events, with each refined group replaced by its decisions.
    notes : list of str
        One line per refined group.
    """
    groups, cur = [], []
    for ev in merged:
        if cur and abs(ev[0] - cur[-1][0]) <= near * max(ev[0], 1e-300):
            cur.append(ev)
        else:
            if cur:
                groups.append(cur)
            cur = [ev]
    if cur:
        groups.append(cur)
    out, notes = [], []
    mp = _mp()
    for i, grp in enumerate(groups):
        both = any(k for _, k, _ in grp) and any(kc for _, _, kc in grp)
        if not both or grp[0][0] <= 0:
            out += grp
            continue
        centre = 0.5 * (grp[0][0] + grp[-1][0])
        span = (grp[-1][0] - grp[0][0]) / centre
        window = max(WINDOW, 10 * span)
        neigh = [g[0][0] for g in groups[max(i - 1, 0):i + 2] if g is not grp]
        spacing = min([abs(w - centre) / centre for w in neigh] + [1e-1])
        if spacing <= 2 * window:
            window = spacing / 4
        ref = refine(model, port, centre, dps, window, spacing, systems=systems)
        for e in ref.events:
            out.append((float(e.omega), e.free, e.held))
        gaps = [abs(b.omega - a.omega) / abs(b.omega) for a, b in zip(ref.events, ref.events[1:])]
        notes.append(f"omega = {centre:.12g} decided at {dps} digits: "
                     + ", ".join(f"{mp.nstr(e.omega, 20)} (free {e.free}, held {e.held})"
                                 for e in ref.events)
                     + (f"; distinct frequencies {mp.nstr(min(gaps), 3)} apart (relative)"
                        if gaps else ""))
    return out, notes


def _horner(ascending, t):
    """Polynomial with coefficients in ascending order at t (own Horner: mpmath
    1.4 deprecates polyval's descending order, 1.3 has no other)."""
    out = _mp().mpf(0)
    for c in reversed(ascending):
        out = out * t + c
    return out


def _polyroots(descending, prec):
    """mp.polyroots of descending coefficients, without mpmath 1.4's order warning."""
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        return _mp().polyroots(descending, maxsteps=200, extraprec=prec)
