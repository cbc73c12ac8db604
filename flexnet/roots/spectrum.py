"""Natural frequencies of a dynamic-stiffness system, none missed.

Wittrick-Williams: J(omega) = sum of member clamped counts + negative
eigenvalues of K(omega) is the number of natural frequencies below omega.
Counting isolates every root with its multiplicity; each isolated root (or
cluster of k) is refined by Brent's method on g = sign * |F|^(1/k), where F
is the determinant times the members' characteristic functions (smooth, its
zeros exactly the natural frequencies) and the sign comes from the count,
not from F.  Every function evaluation is one factorization and also a
count, so a trial point that falls between two roots of a cluster splits it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..assembly import POLE_MARGIN
from ..errors import AnalysisError
from .linearised import pencil_estimates

RTOL = 1e-12  # relative width of the final bracket of each root
NEWTON_STEPS = 8  # linearisation steps before Brent takes over
NEWTON_CLOSE = 1e-7  # a step this small (relative) leaves an error ~1e-14
NOISE_OK = 10.0  # estimates are trusted to this many times their rounding floor


@dataclass(frozen=True)
class Root:
    """A natural frequency ``omega`` (rad/s or spec units) of multiplicity m.

    ``lo`` and ``hi`` bracket it: the count proves exactly ``multiplicity``
    roots in (lo, hi].
    """

    omega: float
    multiplicity: int
    lo: float
    hi: float


class _Split(Exception):
    def __init__(self, sample_omega):
        self.omega = sample_omega


class Sampler:
    """Factorizations of one system, cached by omega (a negative omega
    means w2 = -omega**2)."""

    def __init__(self, system):
        self.system = system
        self.cache = {}

    def __call__(self, omega):
        s = self.cache.get(omega)
        return s if s is not None else self.factor(omega)[0]

    def factor(self, omega):
        """``(Sample, K, solve)`` at omega (see System.factor); cached sample."""
        w2 = omega * omega if omega >= 0 else -omega * omega
        w2_0 = w2
        for k in range(12):
            try:
                out = self.system.factor(w2)
                break
            except (ArithmeticError, np.linalg.LinAlgError):
                # (numerically) on a member pole or a released block's
                # root: a measure-zero point; move off it by a few ulps
                w2 = w2_0 * (1 + 4.0**k * 2.2e-16) if w2_0 else 4.0**k * 1e-300
        else:
            raise AnalysisError(f"K cannot be factorized near omega = {omega!r}")
        self.cache[omega] = out[0]
        return out

    def count(self, omega):
        return self(omega).count


class Spectrum:
    """Lazily computed, complete list of a system's natural frequencies.

    Parameters
    ----------
    system : flexnet.assembly.System
    omega_ref : float, optional
        Frequency scale of the structure (default: from its stiffness and
        mass diagonals); modes below 1e-6 * omega_ref count as rigid.
    check_buckling : bool
        Raise :class:`flexnet.SpecError` if compression adds omega = 0 modes
        (a load exactly at buckling); a load above buckling always raises.
    """

    def __init__(self, system, omega_ref=None, rtol=RTOL, check_buckling=True):
        self.system = system
        self.rtol = rtol
        self.omega_ref = omega_ref or reference_frequency(system)
        # the floor also uses the members' own scale: near buckling the static
        # stiffness (and omega_ref with it) collapses, and rigid modes computed
        # at ~1e-8 would otherwise pass for elastic ones
        # The lowest member scale, not the median: with stiffness contrasts
        # (a short stiff stub on a soft beam) the median is ~ the stiff
        # member's scale and every elastic mode below 1e-6 of it became "rigid".
        lowest = member_scale(system.model, np.min)
        self.floor = 1e-6 * (lowest if lowest > 0 else self.omega_ref)
        self._sample = Sampler(system)
        self._split = {}  # samplers of split variants (System.split_near)
        self._guesses = []  # estimates of a split cluster's roots (see _newton)
        below = self._sample(-self.floor)
        if below.count > 0:
            # a load at or above buckling is bad input: a SpecError at the load
            from ..analysis.stability import unstable_error
            raise unstable_error(system, below.count, below.w2)
        self.unstable = below.count
        self.rigid = self._sample(self.floor).count
        if check_buckling:
            from ..analysis.stability import check_not_at_buckling
            check_not_at_buckling(system, self.floor, self.rigid)
        self.roots: list[Root] = [Root(0.0, self.rigid, 0.0, self.floor)] if self.rigid else []
        self._done = self.floor  # all roots below this are in self.roots

    # -- sampling ---------------------------------------------------------
    def count(self, omega):
        """Number of natural frequencies strictly below ``omega``."""
        return self._sample(omega).count

    @property
    def factorizations(self):
        return self.system.factorizations

    def _pole_cuts(self, a, b):
        """Points cutting (a, b] so that every member pole lies in a piece of
        relative width ~2 POLE_MARGIN around it (none if (a, b] is such a piece)."""
        if b - a <= 2.5 * POLE_MARGIN * b:
            return []
        poles = self.system.member_poles(a * (1 - POLE_MARGIN), b * (1 + POLE_MARGIN),
                                         0.25 * POLE_MARGIN)
        return sorted({c for p in poles for c in (p * (1 - POLE_MARGIN), p * (1 + POLE_MARGIN))
                       if a < c < b})

    def _sampler_for(self, a, b):
        """The sampler to refine (a, b] with: the system's own, or, for a
        narrow bracket next to a member's own frequency, a split variant's."""
        if b - a > 2.5 * POLE_MARGIN * b:
            return self._sample  # cut at the poles already (_pole_cuts): none near
        variant = self.system.split_near(a, b)
        if variant is None:
            return self._sample
        if variant not in self._split:
            self._split[variant] = Sampler(variant)
        return self._split[variant]

    # -- queries ----------------------------------------------------------
    def first(self, n):
        """The lowest ``n`` natural frequencies (counting multiplicity)."""
        hi = max(self._done, self.omega_ref)
        while self.count(hi) < n:
            hi *= 2.0
            if hi > 1e12 * self.omega_ref:
                if self.system.finite:
                    break  # lumped elements only: finitely many natural frequencies
                raise AnalysisError("could not bracket the requested number of roots")
        self._extend(hi, need=n)
        out, total = [], 0
        for r in self.roots:
            if total >= n:
                break
            out.append(r)
            total += r.multiplicity
        return out

    def up_to(self, omega_max):
        """All natural frequencies <= omega_max."""
        self._extend(omega_max * (1 + 4 * self.rtol))
        return [r for r in self.roots if r.omega <= omega_max]

    def seed(self, omegas):
        """Sample at ``omegas`` before solving, e.g. where roots are expected
        to be separated (interlacing): cheap isolation."""
        for w in omegas:
            if w > self._done:
                self.count(float(w))

    # -- isolation and refinement ------------------------------------------
    def _extend(self, hi, need=None):
        """Find the roots in (done, hi] in ascending order; with ``need``, stop
        once the spectrum holds that many (counting multiplicity)."""
        if hi <= self._done:
            return
        have = sum(r.multiplicity for r in self.roots)
        inside = sorted(w for w in self._sample.cache if self._done < w < hi)
        points = [self._done] + inside + [hi]
        # a stack whose top is the leftmost interval: roots come out in order
        stack = [(a, b, 0) for a, b in zip(points, points[1:])][::-1]
        while stack:
            a, b, tries = stack.pop()
            if need is not None and have >= need:
                return  # self._done stays at the last root's bracket
            ja, jb = self.count(a), self.count(b)
            k = jb - ja
            if k == 0:
                self._done = b
                continue
            cuts = self._pole_cuts(a, b)
            if cuts:
                # next to a member pole counts and F are unreliable: isolate
                # the pole's neighbourhood, refined on a split model
                pts = [a] + cuts + [b]
                stack += [(u, v, 0) for u, v in zip(pts, pts[1:])][::-1]
                continue
            if k > 1 and tries < 4 and b - a > 1e-6 * b:
                # several roots: bisect to separate them; after a few halvings
                # that do not split, treat them as one k-fold (repeated) root
                c = 0.5 * (a + b)
                jc = self.count(c)
                t = 0 if ja < jc < jb else tries + 1
                stack += [(c, b, t), (a, c, t)]
                continue
            sample = self._sampler_for(a, b)
            try:
                x, left, right = self._newton(sample, a, b, ja, jb)
            except _Split as split:
                stack += [(split.omega, b, 0), (a, split.omega, 0)]
                continue
            width = max(self.rtol * x, 1e-300)
            if right - left > 2.5 * width:
                # close the bracket tightly around x so the count certifies it
                left, right = max(left, x - width), min(right, x + width)
            jl, jr = sample.count(left), sample.count(right)
            # counts within ~1e-12 of an (exactly) repeated root are at the
            # rounding level and can be non-monotone; the interval's end
            # counts are the certified ones, so clamp to them
            jl = min(max(jl, ja), jb)
            jr = min(max(jr, jl), jb)
            rest = [(right, b, 0)] if jr < jb else []
            if jl > ja:
                stack += rest + [(a, left, 0)]  # a root below x: do it first
                continue
            if jr > jl:
                omega = x if left <= x <= right else 0.5 * (left + right)
                last = self.roots[-1] if self.roots else None
                if last is not None and last.omega > 0 and abs(omega - last.omega) <= \
                        2 * self.rtol * omega:
                    # a repeated root that rounding split into adjacent brackets (an
                    # E pair of a symmetric structure): one root, its multiplicity summed
                    self.roots[-1] = Root(last.omega, last.multiplicity + jr - jl, last.lo, right)
                else:
                    self.roots.append(Root(omega, jr - jl, left, right))
                have += jr - jl
            self._done = right
            stack += rest
        self._done = hi

    def _newton(self, sample, a, b, ja, jb):
        """Refine the k = jb - ja roots in (a, b] by the pencil estimates of
        a local linearisation (:mod:`flexnet.roots.linearised`), each shift a
        factorization that also counts: (estimate, lo, hi) as for
        :meth:`_refine` (which takes over, in the bracket narrowed so far,
        without DOFs or convergence), or raise _Split at a count between roots.

        Converges quadratically: a simple root costs ~3 factorizations from
        the bracket's midpoint plus the two closing counts; a cluster of
        nearly repeated roots is split at once between its estimates, and
        each part starts from its estimate (kept in ``self._guesses``).
        Where the estimates' rounding floor is above the 1e-12 bracket (low
        modes of stiff structures), Brent on F finishes from a bracket of
        a few times that floor.
        """
        if sample.system.n == 0:
            return self._refine(sample, a, b, ja, jb)
        k = jb - ja
        lo, hi = a, b
        mine = [g for g in self._guesses if a < g[0] < b]
        self._guesses = [g for g in self._guesses if g not in mine]
        if k == 1 and len(mine) == 1 and mine[0][1] <= NOISE_OK * self.rtol:
            return mine[0][0], lo, hi  # an estimate to ~gap^2: the counts certify it
        sigma = float(np.mean([g[0] for g in mine])) if len(mine) >= k else 0.5 * (a + b)
        X, est, last = None, [], np.inf
        for _ in range(NEWTON_STEPS):
            s, K, solve = sample.factor(sigma)
            if ja < s.count < jb:
                # the shift fell inside the cluster: its estimates start the parts
                self._guesses += [(e, np.inf) for e in est if a < e < b]
                raise _Split(sigma)
            if s.count <= ja:
                lo = max(lo, sigma)
            else:
                hi = min(hi, sigma)
            est, X, noise = pencil_estimates(sample.system, sigma, K, solve, k, X)
            if est is None:
                est = []
                break  # no linearisation to use (massless directions): Brent
            est = sorted([e for e in est if lo < e < hi][:k])
            if len(est) < k:
                sigma = 0.5 * (lo + hi)  # the linearisation is not there yet
                continue
            x = float(np.mean(est))
            step = abs(x - sigma)
            if k > 1 and est[-1] - est[0] > 4 * self.rtol * x:
                # separate estimates: a count between two of them may split the
                # cluster (worth one count even below the estimates' floor)
                i = int(np.argmax(np.diff(est)))
                c = 0.5 * (est[i] + est[i + 1])
                jc = sample.count(c)
                if ja < jc < jb:
                    self._guesses += [(e, noise) for e in est]
                    raise _Split(c)
                lo, hi = (max(lo, c), hi) if jc <= ja else (lo, min(hi, c))
                if not step <= NEWTON_CLOSE * x:
                    last = step
                    sigma = x if lo < x < hi else 0.5 * (lo + hi)
                    continue
            if step <= NEWTON_CLOSE * x and noise <= NOISE_OK * self.rtol:
                return x, lo, hi  # error ~ step^2: the counts certify it
            elif step <= NEWTON_CLOSE * x or (step >= 0.5 * last and step <= 1e-4 * x):
                # the steps no longer shrink: the estimates sit at their
                # rounding floor, above the counts' resolution (low modes of a
                # stiff lattice); Brent on F in a bracket of a few steps
                tau = 4 * max(step, self.rtol * x)
                left, right = max(lo, x - tau), min(hi, x + tau)
                if sample.count(left) == ja and sample.count(right) == jb:
                    lo, hi = left, right
                break
            last = step
            sigma = x if lo < x < hi else 0.5 * (lo + hi)
        try:
            return self._refine(sample, lo, hi, ja, jb)
        except _Split:
            self._guesses += [(e, np.inf) for e in est if a < e < b]
            raise

    def _refine(self, sample, a, b, ja, jb):
        """Refine the k = jb - ja roots in (a, b] on ``sample`` (a Sampler):
        (estimate, lo, hi) with count(lo) == ja and count(hi) == jb, or raise _Split.

        Brent's method on g = sign * |F|^(1/k) / prod |x - r|^(m/k), the sign
        from the count and the product over known roots r next to the
        interval: deflating them keeps g away from zero at an endpoint that
        closes a neighbouring root's bracket, where interpolation would stall.
        """
        k = jb - ja
        span = b - a
        near = [(r.omega, r.multiplicity) for r in self.roots
                if a - span <= r.omega <= a or b <= r.omega <= b + span]
        def deflated(x, logabs):
            return logabs - sum(m * np.log(abs(x - r)) for r, m in near if x != r)

        # F carries a smooth positive factor that varies by e^10 and more
        # across a bracket (the members' characteristic functions); left in,
        # the first interpolation steps land next to an endpoint and Brent
        # falls back to bisection.  Dividing by exp(ref + slope * (x - a)),
        # fitted through the endpoints, changes neither roots nor signs.
        la, lb = deflated(a, sample(a).logabs), deflated(b, sample(b).logabs)
        if not (np.isfinite(la) and np.isfinite(lb)):
            ref, slope = 0.0, 0.0
        elif abs(lb - la) > 3.0 * k:
            ref, slope = la, (lb - la) / (b - a)
        else:  # comparable ends: the plain function interpolates better
            ref, slope = 0.5 * (la + lb), 0.0
        bracket = [a, b]

        def g(x):
            s = sample(x)
            if ja < s.count < jb:
                raise _Split(x)
            if s.count <= ja:
                bracket[0] = max(bracket[0], x)
            else:
                bracket[1] = min(bracket[1], x)
            log = deflated(x, s.logabs) - ref - slope * (x - a)
            mag = np.exp(np.clip(log / k, -700.0, 700.0))
            return mag if s.count <= ja else -mag

        best = None
        if b - a > self.rtol * b:
            try:
                best = brentq(g, a, b, xtol=1e-300, rtol=max(self.rtol, 4.5e-16), maxiter=300)
            except (RuntimeError, ValueError):
                # ValueError: g has one sign at both ends (an end at rounding
                # distance from a root); the count-driven bisection below decides
                pass
            while bracket[1] - bracket[0] > 2.5 * self.rtol * bracket[1]:
                g(0.5 * (bracket[0] + bracket[1]))  # bisection fallback
        lo, hi = bracket
        # Brent's estimate is usually far better than the bracket's midpoint;
        # the bracket is what the count certifies
        x = best if best is not None and lo <= best <= hi else 0.5 * (lo + hi)
        return x, lo, hi


def reference_frequency(system) -> float:
    """A frequency scale: median over DOFs of sqrt(K_ii / M_ii) at s = 0."""
    if system.n == 0:
        return _element_scale(system.model)
    try:
        k0 = system.matrix_w2(0.0)
        m0 = -system.derivative_w2(0.0)  # the static mass matrix
    except (ArithmeticError, np.linalg.LinAlgError):
        # a member pole at omega = 0 (a member spinning freely about a ball
        # joint at one end, free at the other): no static stiffness to use
        return _element_scale(system.model)
    if not system.dense:
        k0, m0 = k0.diagonal(), m0.diagonal()
    else:
        k0, m0 = np.diag(k0), np.diag(m0)
    ok = (m0 > 0) & (k0 > 0)
    if not ok.any():
        return _element_scale(system.model)
    return float(np.sqrt(np.median(k0[ok] / m0[ok])))


def member_scale(model, reduce=np.median) -> float:
    """Median over line members of their own frequency scale (0 if none).

    ``1 / sqrt(zfac)`` with ``z = omega**2 * zfac`` the kernel argument:
    sqrt(EI / (m L^4)) for bending, c / L for axial, torsion and strings.
    Independent of preloads.
    """
    scales = []
    for g in model.groups:
        for part in getattr(g, "parts", ()):
            zfac = np.asarray(part[2], float)
            scales += list(1.0 / np.sqrt(zfac[zfac > 0]))
    return float(reduce(scales)) if scales else 0.0


def _element_scale(model) -> float:
    """Fallback scale when no DOF has both stiffness and mass: the members'
    own scale (1 rad/s would depend on the units), else 1."""
    return member_scale(model) or 1.0
