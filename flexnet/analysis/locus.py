"""Exact root locus of a structure closed through a port.

The loop is ``u = -k C(s) exp(-s tau) y`` with ``C = n(s)/d(s)`` one of

* ``rate``: ``C = s`` (rate feedback; stabilizing for k > 0 at a colocated port),
* ``position``: ``C = 1``,
* ``pd``: ``C = 1 + a s`` (proportional plus rate, rate weight ``a``),
* ``lead``: ``C = (s + z) / (s + p)`` (zero at ``-z``, pole at ``-p``),

and an optional pure delay ``tau``.  With ``G = c^T K(s)^-1 b`` the closed
loop is ``d(s) + k n(s) exp(-s tau) G(s) = 0``.  Multiplied by
``F(s) = det K(s) * prod(member characteristic functions)`` (entire, zeros
at the natural frequencies) and divided by the factors ``(s^2 + omega^2)``
of the natural frequencies the port cannot see (fixed closed-loop roots,
reported separately), it is the entire function

    f(s; k) = F(s) [d(s) + k n(s) exp(-s tau) G(s)] / prod(fixed factors)

whose zeros are exactly the closed-loop roots that the loop moves.  At
``k -> 0`` they are the poles of G (and of C), at ``k -> inf`` the zeros of
G (and of C).  Every branch is followed by continuation in ``log k``
(extrapolated predictor, Newton corrector, step halving); at every reported
gain the argument principle counts the zeros of ``f`` in ``|s| <= R`` and a
subdivision search finds any root the continuation did not bring (a branch
coming in from infinity), so the list is certified complete.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from ..errors import AnalysisError, UsageError
from ..roots.complex import ContourError, Disk, Rectangle, find_roots, newton, winding_number
from ..roots.spectrum import Spectrum, reference_frequency

LAWS = ("rate", "position", "pd", "lead")
SAME_RTOL = 1e-8     # two roots closer than this (relative) are one root
REAL_RTOL = 1e-9     # |Im s| below this (relative) is a real root


@dataclass(frozen=True)
class Feedback:
    """The control law ``u = -k C(s) exp(-s delay) y`` without its gain ``k``.

    Parameters
    ----------
    law : {"rate", "position", "pd", "lead"}
    rate : float
        ``pd`` only: ``C = 1 + rate * s``.
    zero, pole : float
        ``lead`` only: ``C = (s + zero) / (s + pole)`` (positive numbers; a
        lead network has ``zero < pole``).
    delay : float
        Pure loop delay ``tau >= 0``.
    """

    law: str = "rate"
    rate: float | None = None
    zero: float | None = None
    pole: float | None = None
    delay: float = 0.0

    def __post_init__(self):
        if self.law not in LAWS:
            raise UsageError(f"unknown feedback law '{self.law}' (choose from {', '.join(LAWS)})")
        if self.law == "pd" and (self.rate is None or not self.rate >= 0):
            raise UsageError("pd feedback needs a rate weight a >= 0 (u = -k (y + a s y))")
        if self.law == "lead" and (self.zero is None or self.pole is None
                                   or not self.zero > 0 or not self.pole > 0):
            raise UsageError("lead feedback needs a zero and a pole, both > 0 "
                             "(C = (s + zero) / (s + pole))")
        if self.law != "pd" and self.rate is not None:
            raise UsageError("a rate weight is only for pd feedback")
        if self.law != "lead" and (self.zero is not None or self.pole is not None):
            raise UsageError("a zero and a pole are only for lead feedback")
        if not (self.delay >= 0 and math.isfinite(self.delay)):
            raise UsageError("the delay must be a finite number >= 0")

    def numerator(self, s):
        if self.law == "rate":
            return s
        if self.law == "position":
            return 1.0 + 0j
        if self.law == "pd":
            return 1.0 + self.rate * s
        return s + self.zero

    def denominator(self, s):
        return s + self.pole if self.law == "lead" else 1.0 + 0j

    def poles(self):
        """Zeros of d: closed-loop roots at k = 0 besides the poles of G."""
        return [complex(-self.pole)] if self.law == "lead" else []

    def zeros(self):
        """Zeros of n: where branches end at k = inf besides the zeros of G."""
        if self.law == "rate":
            return [0j]
        if self.law == "pd" and self.rate > 0:
            return [complex(-1.0 / self.rate)]
        if self.law == "lead":
            return [complex(-self.zero)]
        return []

    def describe(self):
        if self.law == "pd":
            c = f"(1 + {self.rate:g} s)"
        elif self.law == "lead":
            c = f"(s + {self.zero:g})/(s + {self.pole:g})"
        else:
            c = {"rate": "s", "position": "1"}[self.law]
        d = f" exp(-{self.delay:g} s)" if self.delay else ""
        return f"u = -k {c}{d} y"


class ClosedLoop:
    """The entire function ``f(s; k)`` of the module docstring, in log form.

    Parameters
    ----------
    model : flexnet.model.Model
    port : str or None
    feedback : Feedback
    fixed : list of (omega, multiplicity)
        Natural frequencies (and multiplicities) the port cannot see.
    """

    def __init__(self, model, port, feedback, fixed=()):
        self.port = model.port(port)
        self.system = model.system()
        self.b = np.asarray(self.system.reduce(self.port.actuator), dtype=complex)
        self.c = np.asarray(self.system.reduce(self.port.sensor), dtype=complex)
        self.feedback = feedback
        self.fixed = list(fixed)
        self.scale = reference_frequency(self.system)
        self.evaluations = 0

    def _fixed(self, s):
        v = 1.0 + 0j
        for omega, m in self.fixed:
            v *= ((s / self.scale) ** 2 if omega == 0 else 1.0 + (s / omega) ** 2) ** m
        return v

    def parts(self, s):
        """``(F phase, log|F|, G)`` at ``s``, F = det K times member characteristic functions."""
        self.evaluations += 1
        w2 = complex(-s * s)
        # matrix(s), not matrix_w2: dashpots make K depend on s itself
        k = self.system.matrix(s) if self.system.damped else self.system.matrix_w2(w2)
        if not isinstance(k, np.ndarray):
            k = k.toarray()
        if not np.all(np.isfinite(k)):
            return complex("nan"), math.nan, complex("nan")
        phase, logabs = self.system.member_characteristic(w2)
        if self.system.n:
            lu, piv = sla.lu_factor(k, check_finite=False)
            d = np.diag(lu)
            if np.any(d == 0):
                return 0j, -math.inf, complex("nan")
            swaps = int(np.sum(piv != np.arange(len(piv))))
            phase *= complex(np.prod(d / np.abs(d))) * (-1) ** swaps
            logabs += float(np.sum(np.log(np.abs(d))))
            G = complex(self.c @ sla.lu_solve((lu, piv), self.b, check_finite=False))
        else:
            G = 0j
        return phase / abs(phase), logabs, G

    def __call__(self, s, gain):
        """``(phase, log|f|)`` of ``f(s; gain)``."""
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", sla.LinAlgWarning)
            return self._value(complex(s), gain)

    def _value(self, s, gain):
        phase, logabs, G = self.parts(s)
        fb = self.feedback
        loop = fb.denominator(s) + gain * fb.numerator(s) * np.exp(-s * fb.delay) * G
        fx = self._fixed(s)
        if not (np.isfinite(loop) and np.isfinite(logabs)) or loop == 0:
            return (0j, -math.inf) if loop == 0 else (complex("nan"), math.nan)
        v = loop / fx
        return phase * v / abs(v), logabs + math.log(abs(v))

    def at(self, gain):
        """``f(., gain)`` as a one-argument callable."""
        return lambda s: self(s, gain)


@dataclass(frozen=True)
class LocusPoint:
    """Closed-loop roots at one gain.

    Attributes
    ----------
    gain : float
    roots : tuple of complex
        Every root the loop moves with ``|s| <= radius``, a complex pair once
        (``Im s > 0``), a multiple root repeated; ascending in ``|s|``.
    branch : tuple of int
        Branch id of each root (same id = same continuous branch).
    certified_count : int
        Number of such roots certified by the argument principle (equals
        ``len(roots)``).
    winding_number : int
        Zeros of ``f`` in the disk, conjugates counted (a pair counts 2).
    radius : float
    """

    gain: float
    roots: tuple
    branch: tuple
    certified_count: int
    winding_number: int
    radius: float

    def as_dict(self):
        return {"gain": self.gain,
                "roots": [{"s": [r.real, r.imag]} for r in self.roots],
                "certified_count": self.certified_count,
                "radius": self.radius}


@dataclass(frozen=True)
class RootLocus:
    """Result of :func:`root_locus`.

    Attributes
    ----------
    points : list of LocusPoint
        One per gain, in the order given.
    open_loop_poles, open_loop_zeros : list of complex
        Poles and zeros of ``C(s) G(s)`` in the region (upper half plane,
        ``Im s >= 0``, repeated for multiplicity; the delay has no zeros).
    fixed : list of (omega, multiplicity)
        Natural frequencies the port cannot see: closed-loop roots
        ``s = +-i omega`` at every gain, not on any branch.
    feedback : Feedback
    port : str
    evaluations : int
        Evaluations of the characteristic function.
    """

    points: list
    open_loop_poles: list
    open_loop_zeros: list
    fixed: list
    feedback: Feedback
    port: str
    evaluations: int = 0
    warnings: list = field(default_factory=list)

    @property
    def gains(self):
        return [p.gain for p in self.points]

    def branches(self):
        """``{branch id: [root or None per gain]}``."""
        ids = sorted({b for p in self.points for b in p.branch})
        out = {i: [None] * len(self.points) for i in ids}
        for j, p in enumerate(self.points):
            for r, b in zip(p.roots, p.branch):
                out[b][j] = r
        return out

    def as_dict(self):
        fixed = [{"omega": w, "multiplicity": m} for w, m in self.fixed]
        head = {"port": self.port, "feedback": self.feedback.describe(),
                "open_loop_poles": [[z.real, z.imag] for z in self.open_loop_poles],
                "open_loop_zeros": [[z.real, z.imag] for z in self.open_loop_zeros],
                "fixed": fixed, "evaluations": self.evaluations}
        if len(self.points) == 1:
            return {**self.points[0].as_dict(), **head}
        br = self.branches()
        return {**head, "gains": self.gains,
                "branches": [[None if r is None else [r.real, r.imag] for r in v]
                             for v in br.values()],
                "loci": [p.as_dict() for p in self.points]}

    def plot(self, ax=None):
        """Root locus as in the paper's Figs. 3 and 10: open-loop poles (x),
        zeros (o) and the branches, in the upper half plane."""
        import matplotlib.pyplot as plt  # optional dependency, imported lazily
        if ax is None:
            _, ax = plt.subplots()
        for v in self.branches().values():
            pts = np.array([np.nan if r is None else r for r in v], dtype=complex)
            ax.plot(pts.real, pts.imag, "-", lw=1.2)
        from ..plot.polezero import s_plane_markers
        s_plane_markers(ax, self.open_loop_poles, self.open_loop_zeros, "open-loop ")
        ax.set_title(f"root locus, port '{self.port}': {self.feedback.describe()}")
        return ax

    def pole_zero_data(self):
        """The locus as ``control.PoleZeroData`` (python-control >= 0.10)."""
        try:
            import control
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("pole_zero_data needs python-control: pip install control") from exc
        poles = _with_conjugates(self.open_loop_poles)
        zeros = _with_conjugates(self.open_loop_zeros)
        loci = np.array([_with_conjugates(p.roots) for p in self.points], dtype=object)
        width = max((len(r) for r in loci), default=0)
        arr = np.full((len(self.points), width), np.nan + 0j)
        for i, r in enumerate(loci):
            arr[i, :len(r)] = r
        return control.PoleZeroData(poles, zeros, np.array(self.gains), arr)


def _with_conjugates(roots):
    out = []
    for r in roots:
        out.append(complex(r))
        if r.imag > 0:
            out.append(complex(r).conjugate())
    return np.array(out, dtype=complex)


def _deflated(f, known):
    """``f(s) / prod(s - r)`` over the known roots, in (phase, logabs) form."""
    def g(s):
        ph, la = f(s)
        for r in known:
            d = s - r
            if d == 0:
                return complex("nan"), math.nan
            ph *= d.conjugate() / abs(d)
            la -= math.log(abs(d))
        return ph, la
    return g


def _same(a, b, scale):
    return abs(a - b) <= SAME_RTOL * max(abs(a), abs(b), scale)


class _Tracker:
    """Continuation of all branches of ``f(s; k)`` in the upper half plane."""

    def __init__(self, loop, radius):
        self.loop = loop
        self.radius = radius
        self.scale = loop.scale
        self.next_id = 0

    def new_id(self):
        self.next_id += 1
        return self.next_id - 1

    # -- one gain -----------------------------------------------------------
    def polish(self, gain, guesses, steps):
        """Newton from each guess (max step limits); returns list or None per guess."""
        f = self.loop.at(gain)
        out = []
        for g, h in zip(guesses, steps):
            r = newton(f, g, self.scale, max_step=h)
            if r is not None and abs(r) <= 1e-13 * self.scale:
                r = 0j  # a root at the origin (rate feedback of a rigid mode), to rounding
            if r is not None and abs(r.imag) <= REAL_RTOL * max(abs(r), self.scale):
                r = complex(r.real, 0.0)
            elif r is not None and r.imag < 0:
                r = r.conjugate()
            out.append(r)
        return out

    def complete(self, gain, roots, ids, radius):
        """Add roots the continuation missed; certify the disk ``|s| < radius``.

        Returns (roots, ids, winding number of the disk).
        """
        f = self.loop.at(gain)

        def found():
            return sum(1 if r.imag == 0 else 2 for r in roots if abs(r) < radius)

        n = winding_number(f, Disk(radius))
        if found() == n:
            return roots, ids, n
        # cheap first: Newton on f deflated by the known roots, from where
        # missing roots appear (a breakaway beside a known real root, the
        # negative real axis for branches from infinity)
        guesses = [r + 1e-3j * max(abs(r), self.scale) for r in roots if r.imag == 0]
        guesses += [complex(-radius * x, 0.0) for x in (0.03, 0.1, 0.25, 0.5, 0.8)]
        for g in guesses:
            if found() >= n:
                break
            known = roots + [r.conjugate() for r in roots if r.imag > 0]
            r = newton(_deflated(f, known), g, self.scale, max_step=0.2 * radius)
            if r is None or abs(r) >= radius:
                continue
            if abs(r.imag) <= REAL_RTOL * max(abs(r), self.scale):
                r = complex(r.real, 0.0)
            r = r.conjugate() if r.imag < 0 else r
            if any(_same(r, q, self.scale) for q in roots):
                continue
            roots, ids = roots + [r], ids + [self.new_id()]
        if found() == n:
            return roots, ids, n
        for attempt in range(6):
            r_box = radius * (1.0 + 0.013 * attempt)
            box = Rectangle(-r_box, r_box, -0.0137 * r_box, r_box)
            known = roots + [r.conjugate() for r in roots if r.imag > 0]
            try:
                new = find_roots(f, box, known, self.scale, min_size=1e-4 * r_box)
            except ContourError:
                continue
            break
        else:
            raise AnalysisError("the search box keeps passing through closed-loop roots")
        for r in new:
            if abs(r.imag) <= REAL_RTOL * max(abs(r), self.scale):
                r = complex(r.real, 0.0)
            if r.imag >= 0:
                roots = roots + [r]
                ids = ids + [self.new_id()]
        if found() != n:
            raise AnalysisError(f"root count mismatch at gain {gain:g}: the argument principle "
                                f"gives {n} zeros in |s| < {radius:g}, {found()} were found")
        return roots, ids, n

    # -- continuation ----------------------------------------------------------
    def advance(self, roots, ids, history, k0, k1):
        """Continue every branch from gain k0 to k1 (log-spaced steps, halving)."""
        t0, t1 = math.log(k0), math.log(k1)
        t, dt = t0, (t1 - t0) / 4
        keep = 2.5 * self.radius
        while t < t1 - 1e-12:
            dt = min(dt, t1 - t)
            tn = t + dt
            guesses, steps = [], []
            for i, r in enumerate(roots):
                prev = history.get(ids[i])
                pred = r
                if prev is not None and prev[0] < t:
                    pred = r + (r - prev[1]) * dt / (t - prev[0])
                others = [abs(pred - q) for j, q in enumerate(roots) if j != i]
                others += [2 * abs(pred.imag)] if pred.imag > 0 else []
                gap = min(others) if others else self.radius
                guesses.append(pred)
                steps.append(max(0.3 * gap, 1e-6 * self.scale))
            new = self.polish(math.exp(tn), guesses, steps)
            ok = all(x is not None for x in new)
            if ok:
                for i in range(len(new)):
                    for j in range(i):
                        if _same(new[i], new[j], self.scale):
                            ok = False
            if not ok and dt > 1e-3:
                dt *= 0.5
                continue
            # accept; branches that merged (a breakaway) or failed are dropped here
            # and re-found by the certified search at the reported gain
            kept_r, kept_i = [], []
            for i, r in enumerate(new):
                if r is None or abs(r) > keep or any(_same(r, q, self.scale) for q in kept_r):
                    continue
                history[ids[i]] = (t, roots[i])
                kept_r.append(r)
                kept_i.append(ids[i])
            roots, ids = kept_r, kept_i
            t = tn
            dt *= 1.5
        return roots, ids


def fixed_modes(model, port, omega_max):
    """Open-loop poles, zeros and fixed (cancelled) frequencies up to ``omega_max``.

    Returns
    -------
    poles, zeros, fixed : lists of (omega, multiplicity)
    """
    from .polezero import _merge
    p = model.port(port)
    if not p.colocated:
        raise AnalysisError(f"port '{p.name}' is not colocated: the root locus needs its "
                            "cancelled modes, known only for colocated ports (not supported yet)")
    free = Spectrum(model.system())
    held = Spectrum(model.system(constrain=p), omega_ref=free.omega_ref)
    f = free.up_to(omega_max)
    held.seed([r.omega * (1 + e) for r in f if r.omega > 0 for e in (-1e-10, 1e-10)])
    merged = _merge(f, held.up_to(omega_max))
    poles = [(w, k - kc) for w, k, kc in merged if k > kc]
    zeros = [(w, kc - k) for w, k, kc in merged if kc > k]
    fixed = [(w, min(k, kc)) for w, k, kc in merged if k and kc]
    return poles, zeros, fixed


def _upper(modes):
    """(omega, m) -> roots in s with Im >= 0: i omega m times; at 0, 2m times."""
    out = []
    for w, m in modes:
        out += [1j * w] * (2 * m if w == 0 else m)
    return out


def root_locus(model, port=None, gains=(1.0,), feedback=None, radius=None, count=None,
               **law):
    """Exact closed-loop roots of a structure under feedback through a port.

    Parameters
    ----------
    model : flexnet.model.Model
    port : str, optional
        A colocated port (default: the spec's first).
    gains : sequence of float
        Positive gains ``k``, ascending.
    feedback : Feedback or str, optional
        The law (default ``rate``); a string is the law's name and ``law``
        its keyword arguments (``rate``, ``zero``, ``pole``, ``delay``).
    radius : float, optional
        Report every root with ``|s| <= radius``.
    count : int, optional
        Instead of ``radius``: the ``count`` roots of smallest modulus at
        each gain (a complex pair counts once).

    Returns
    -------
    RootLocus
    """
    if feedback is None or isinstance(feedback, str):
        feedback = Feedback(feedback or "rate", **law)
    elif law:
        raise TypeError(f"unexpected keyword arguments {sorted(law)} with a Feedback object")
    gains = [float(k) for k in gains]
    if not gains or any(not (k > 0 and math.isfinite(k)) for k in gains):
        raise UsageError("gains must be finite and > 0")
    if any(b < a for a, b in zip(gains, gains[1:])):
        raise UsageError("gains must be ascending")
    if (radius is None) == (count is None):
        raise UsageError("give exactly one of radius and count")
    if radius is not None and not radius > 0:
        raise UsageError("the radius must be > 0")
    if count is not None and count < 1:
        raise UsageError("count must be >= 1")

    p = model.port(port)
    scale = reference_frequency(model.system())
    r_work = radius if radius is not None else scale
    while True:
        # the cancelled frequencies are divided out of f well beyond the region
        band = 4.0 * r_work
        poles, zeros, fixed = fixed_modes(model, p.name, band)
        if count is None or len(_upper(poles)) + len(feedback.poles()) >= count + 1:
            break
        r_work *= 2.0
    loop = ClosedLoop(model, p.name, feedback, fixed)
    ol_poles = _upper(poles) + feedback.poles()
    ol_zeros = _upper(zeros) + feedback.zeros()
    points = []
    tracker = _Tracker(loop, r_work)
    roots = list(ol_poles)
    ids = [tracker.new_id() for _ in roots]
    history = {}
    k_prev = gains[0] * 1e-4
    roots = [r for r in tracker.polish(k_prev, roots, [0.05 * scale] * len(roots))
             if r is not None]
    ids = ids[:len(roots)]
    dedup_r, dedup_i = [], []
    for r, i in zip(roots, ids):
        if not any(_same(r, q, scale) for q in dedup_r):
            dedup_r.append(r)
            dedup_i.append(i)
    roots, ids = dedup_r, dedup_i
    for k in gains:
        if k > k_prev:
            roots, ids = tracker.advance(roots, ids, history, k_prev, k)
        k_prev = k
        rad = r_work
        while True:
            roots, ids, n = tracker.complete(k, roots, ids, rad)
            inside = sorted(range(len(roots)), key=lambda i: abs(roots[i]))
            inside = [i for i in inside if abs(roots[i]) < rad]
            if count is None or len(inside) >= count:
                break
            rad *= 1.5
            if rad > band:
                raise AnalysisError(f"fewer than {count} closed-loop roots with |s| < {band:g}")
            tracker.radius = rad
        if count is not None:
            inside = inside[:count]
        # a root at the origin (rate feedback of a rigid mode) is exactly 0
        pts = tuple(0j if abs(roots[i]) <= 1e-13 * tracker.scale else roots[i] for i in inside)
        points.append(LocusPoint(k, pts, tuple(ids[i] for i in inside), len(pts), n,
                                 rad if count is None else abs(pts[-1])))
    limit = max(pt.radius for pt in points)
    return RootLocus(points=points,
                     open_loop_poles=[z for z in ol_poles if abs(z) <= limit],
                     open_loop_zeros=[z for z in ol_zeros if abs(z) <= limit],
                     fixed=[(w, m) for w, m in fixed if w <= limit],
                     feedback=feedback, port=p.name, evaluations=loop.evaluations)
