"""Complex poles and zeros of damped structures, by continuation in the damping level.

Damping comes from a complex modulus (``loss_factor`` eta on beams, strings
and beam-columns: stiffness ``* (1 + i eta)``) and from dashpots (``s * C``
in ``K(s)``).  The poles and zeros are then complex and there is no
Wittrick-Williams count, so they are found from the undamped ones:

1. the undamped structure (every loss factor and dashpot scaled by 0) gives
   certified natural frequencies of the free and of the held structure
   (:mod:`flexnet.analysis.polezero`);
2. each is continued in the damping level ``t`` from 0 to 1 (loss factors
   and dashpot coefficients times ``t``), with a linear predictor and a
   Newton corrector on the entire function

       f(s; t) = det K_t(s) * prod(member characteristic functions)

   (no member poles; for the zeros, of the structure with the port's sensor
   held);
3. at ``t = 1`` the argument principle counts the zeros of ``f`` in the
   rectangle ``-R <= Re s <= x1, -y0 <= Im s <= Y`` (upper half plane and a
   sliver below the real axis, so real roots lie inside); a subdivision
   search adds any root the continuation lost (a multiple root that split, a
   rigid-body root leaving ``s = 0``), so the list is certified complete;
4. free and held roots that coincide (modes the port cannot see) cancel, as
   in the undamped case.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from ..errors import AnalysisError
from ..roots.complex import ContourError, Disk, Rectangle, find_roots, newton, winding_number
from ..roots.spectrum import Spectrum, reference_frequency

SAME_RTOL = 1e-8    # two roots closer than this (relative) are one root
REAL_RTOL = 1e-10   # |Im s| below this (relative) is a real root
RIGID_RADIUS = 1e-4  # roots within this (times the reference frequency) of 0 are s = 0
WIDEN = 64.0        # the certified region reaches this far left of the roots tracked


def is_damped(model) -> bool:
    """True if any element of ``model`` has a loss factor or is a dashpot."""
    return any(getattr(g, "damped", False) for g in model.groups)


def at_damping(model, level):
    """A copy of ``model`` with every loss factor and dashpot scaled by ``level``.

    ``level = 0`` is the undamped structure (real, Wittrick-Williams counting);
    ``level = 1`` the model as specified.  The copy shares everything but its
    element groups.
    """
    return model.at_damping(level)


class CharacteristicFunction:
    """``f(s) = det K(s) * prod(member characteristic functions)`` in log form.

    Parameters
    ----------
    system : flexnet.assembly.System
        Free or held, of a model at some damping level.
    """

    def __init__(self, system):
        self.system = system
        self.evaluations = 0

    def __call__(self, s):
        """``(phase, log|f|)`` at complex ``s``."""
        self.evaluations += 1
        s = complex(s)
        w2 = -s * s
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore", sla.LinAlgWarning)
            phase, logabs = self.system.member_characteristic(w2)
            if self.system.n:
                k = self.system.matrix(s)
                if not isinstance(k, np.ndarray):
                    k = k.toarray()
                if not np.all(np.isfinite(k)):
                    return complex("nan"), math.nan
                lu, piv = sla.lu_factor(k, check_finite=False)
                d = np.diag(lu)
                if np.any(d == 0):
                    return 0j, -math.inf
                swaps = int(np.sum(piv != np.arange(len(piv))))
                phase *= complex(np.prod(d / np.abs(d))) * (-1) ** swaps
                logabs += float(np.sum(np.log(np.abs(d))))
        if not (np.isfinite(logabs) and phase == phase) or phase == 0:
            return complex("nan"), math.nan
        return phase / abs(phase), logabs


@dataclass(frozen=True)
class DampedRoot:
    """A complex pole or zero ``s`` (``Im s >= 0``; a pair is listed once).

    ``multiplicity`` is the order in ``s`` (a rigid rotation without damping
    to ground is ``s = 0`` twice).  ``zeta = -Re s / |s|`` (None at ``s = 0``).
    """

    s: complex
    multiplicity: int = 1

    @property
    def omega(self) -> float:
        return abs(self.s)

    @property
    def zeta(self):
        return None if self.s == 0 else -self.s.real / abs(self.s)

    def as_dict(self):
        d = {"s": [self.s.real, self.s.imag], "omega": self.omega, "zeta": self.zeta}
        if self.multiplicity != 1:
            d["multiplicity"] = self.multiplicity
        return d


@dataclass(frozen=True)
class DampedPoleZero:
    """Result of :func:`damped_pole_zero`.

    Attributes
    ----------
    poles, zeros : list of DampedRoot
        Of G after cancellation, ascending in ``|s|``, every one with
        ``|s| < region[3]`` (the certified region holds all of them).
    cancelled : list of DampedRoot
        Roots of both the free and the held structure (modes the port cannot see).
    undamped : flexnet.analysis.polezero.PoleZero
        The undamped poles and zeros the continuation started from.
    region : tuple (re_min, re_max, im_min, im_max)
        The rectangle in which the argument principle certified every root
        of the free and of the held structure.
    certified : dict
        ``{"free": n, "held": n}``: zeros of ``f`` in the region (conjugates
        inside the region counted).
    """

    port: str
    poles: list
    zeros: list
    cancelled: list
    undamped: object
    region: tuple
    certified: dict
    evaluations: int
    warnings: list = field(default_factory=list)
    damped: bool = True

    @property
    def factorizations(self) -> int:
        return self.undamped.factorizations + self.evaluations

    def as_dict(self):
        return {
            "port": self.port,
            "damped": True,
            "poles": [r.as_dict() for r in self.poles],
            "zeros": [r.as_dict() for r in self.zeros],
            "cancelled": [r.as_dict() for r in self.cancelled],
            "undamped": {"poles": [m.as_dict() for m in self.undamped.poles],
                         "zeros": [m.as_dict() for m in self.undamped.zeros]},
            "region": {"re_min": self.region[0], "re_max": self.region[1],
                       "im_min": self.region[2], "im_max": self.region[3]},
            "certified_count": dict(self.certified),
            "factorizations": self.factorizations,
            "warnings": list(self.warnings),
        }

    def plot(self, ax=None):
        """Damped poles (x) and zeros (o) in the upper half s-plane (matplotlib)."""
        import matplotlib.pyplot as plt  # optional dependency, imported lazily
        if ax is None:
            _, ax = plt.subplots()
        from ..plot.polezero import s_plane_markers
        s_plane_markers(ax, [r.s for r in self.poles], [r.s for r in self.zeros])
        ax.set_title(f"damped poles and zeros, port '{self.port}'")
        ax.legend(loc="best")
        return ax

    def table(self, title=""):
        """The text table of ``flexnet analyze`` for a damped spec."""
        lines = [title, ""] if title else []
        lines.append(f"{'':>4}  {'pole s':>34}  {'zeta':>10}  {'zero s':>34}  {'zeta':>10}")

        def cell(r):
            if r is None:
                return f"{'':>34}  {'':>10}"
            m = f" (x{r.multiplicity})" if r.multiplicity > 1 else ""
            s = f"{r.s.real:.10g} {'+' if r.s.imag >= 0 else '-'} {abs(r.s.imag):.10g}i{m}"
            zeta = "" if r.zeta is None else f"{r.zeta:.6g}"
            return f"{s:>34}  {zeta:>10}"
        for i in range(max(len(self.poles), len(self.zeros))):
            p = self.poles[i] if i < len(self.poles) else None
            z = self.zeros[i] if i < len(self.zeros) else None
            lines.append(f"{i + 1:>4}  {cell(p)}  {cell(z)}")
        x0, x1, y0, y1 = self.region
        lines.append("")
        lines.append(f"certified: every root in {x0:.4g} <= Re s <= {x1:.4g}, "
                     f"{y0:.4g} <= Im s <= {y1:.4g} (argument principle: "
                     f"{self.certified['free']} free, {self.certified['held']} held)")
        if self.cancelled:
            lines.append("cancelled (the port cannot see): " + ", ".join(
                f"{r.s.real:.6g}{r.s.imag:+.6g}i" for r in self.cancelled))
        for w in self.warnings:
            lines.append(f"warning: {w}")
        return "\n".join(lines)


def _same(a, b, scale):
    return abs(a - b) <= SAME_RTOL * max(abs(a), abs(b), scale)


def _clean(r, scale):
    """Snap a nearly real root onto the axis and take the upper-half-plane member."""
    if abs(r.imag) <= REAL_RTOL * max(abs(r), scale):
        r = complex(r.real, 0.0)
    return r.conjugate() if r.imag < 0 else r


def _continue(make_f, roots, mults, scale):
    """Continue ``roots`` (zeros of ``f(.; t)`` at ``t = 0``) to ``t = 1``.

    Returns (roots, mults) at ``t = 1``; a root whose corrector fails at the
    smallest step is dropped (the certified search re-finds it).
    """
    roots = list(roots)
    mults = list(mults)
    if not roots:
        return roots, mults
    prev = None        # (t, roots) of the previous accepted step
    t, dt = 0.0, 0.25
    while t < 1.0 - 1e-12:
        dt = min(dt, 1.0 - t)
        tn = t + dt
        f = make_f(tn)
        guesses, steps = [], []
        for i, r in enumerate(roots):
            pred = r if prev is None else r + (r - prev[1][i]) * dt / (t - prev[0])
            others = [abs(pred - q) for j, q in enumerate(roots) if j != i]
            others += [2 * abs(pred.imag)] if pred.imag > 0 else []
            others += [abs(pred)]
            gap = min(others)
            guesses.append(pred)
            steps.append(max(0.3 * gap, 1e-9 * scale))
        new = [newton(f, g, scale, multiplicity=m, max_step=h)
               for g, h, m in zip(guesses, steps, mults)]
        new = [None if r is None else _clean(r, scale) for r in new]
        ok = all(r is not None for r in new) and not any(
            _same(new[i], new[j], scale) for i in range(len(new)) for j in range(i))
        if not ok and dt > 1.0 / 512:
            dt *= 0.5
            continue
        keep = [i for i, r in enumerate(new) if r is not None
                and not any(_same(r, new[j], scale) for j in range(i) if new[j] is not None)]
        prev = (t, [roots[i] for i in keep])
        roots = [new[i] for i in keep]
        mults = [mults[i] for i in keep]
        t = tn
        dt *= 1.5
    return roots, mults


def _inside(box, roots, mults):
    """Zeros of f inside ``box`` among the known roots and their conjugates."""
    n = 0
    for r, m in zip(roots, mults):
        n += m * box.contains(r)
        if r.imag != 0:
            n += m * box.contains(r.conjugate())
    return n


def _certify(f, box, roots, mults, scale):
    """Complete the roots in ``box`` (argument principle + subdivision search)."""
    n = winding_number(f, box)
    if _inside(box, roots, mults) == n:
        return roots, mults, n
    known = []
    for r, m in zip(roots, mults):
        known += [r] * m + ([r.conjugate()] * m if r.imag != 0 else [])
    new = find_roots(f, box, known, scale, min_size=1e-5 * box.size)
    for r in new:
        r = _clean(r, scale)
        for i, q in enumerate(roots):
            if _same(r, q, scale):
                break   # already known (found again across a box edge)
        else:
            roots.append(r)
            mults.append(1)
    if _inside(box, roots, mults) != n:
        raise AnalysisError(f"root count mismatch: the argument principle gives {n} zeros in "
                            f"the region, {_inside(box, roots, mults)} were found")
    return roots, mults, n


def _merge(free, held, scale):
    """Pair equal free and held roots: (poles, zeros, cancelled) lists of DampedRoot."""
    held = [list(x) for x in held]
    poles, cancelled = [], []
    for r, m in free:
        for h in held:
            if h[1] and _same(r, h[0], scale):
                c = min(m, h[1])
                cancelled.append(DampedRoot(r, c))
                m -= c
                h[1] -= c
                break
        if m:
            poles.append(DampedRoot(r, m))
    zeros = [DampedRoot(r, m) for r, m in held if m]
    return poles, zeros, cancelled


def _upper_gap(values, lo, hi):
    """A height in [lo, hi] as far as possible from every value."""
    pts = sorted([lo, hi] + [v for v in values if lo < v < hi])
    a, b = max(zip(pts, pts[1:]), key=lambda ab: ab[1] - ab[0])
    return 0.5 * (a + b)


def damped_pole_zero(model, port=None, count=10):
    """Complex poles and zeros of a colocated port of a damped structure.

    Parameters
    ----------
    model : flexnet.model.Model
        With loss factors and/or dashpots.
    port : str, optional
        Port name (default: the spec's first).
    count : int
        How many poles and how many zeros to report (the ``count`` smallest
        in ``|s|`` of each).

    Returns
    -------
    DampedPoleZero
    """
    from .polezero import Mode, PoleZero, _merge as merge_modes, pole_zero
    p = model.port(port)
    if not p.colocated:
        raise AnalysisError(f"port '{p.name}' is not colocated: its zeros are not natural "
                            "frequencies of a constrained structure (not supported yet)")
    base = at_damping(model, 0.0)
    free_sys0, held_sys0 = base.system(), base.system(constrain=p)
    scale = reference_frequency(free_sys0)
    free = Spectrum(free_sys0)
    held = Spectrum(held_sys0, omega_ref=free.omega_ref, check_buckling=False)
    if free_sys0.finite:
        # lumped elements only: finitely many frequencies, all of them
        f0 = free.first(free_sys0.n) if free_sys0.n else []
        h0 = held.first(held_sys0.n) if held_sys0.n else []
        merged = merge_modes(f0, h0)
        pz0 = PoleZero(p.name, [Mode(w, k - kc) for w, k, kc in merged if k > kc][:count],
                       [Mode(w, kc - k) for w, k, kc in merged if kc > k][:count], [], [],
                       free.factorizations + held.factorizations, len(f0) + len(h0))
        top = max([r.omega for r in f0 + h0] + [scale])
    else:
        pz0 = pole_zero(base, p.name, count)
        top = max([m.omega for m in pz0.poles + pz0.zeros] + [scale])
        # track well beyond the reported band, so the certified rectangle's
        # top edge can sit in a gap between continued roots
        f0 = free.up_to(1.6 * top)
        held.seed([r.omega * (1 + e) for r in f0 if r.omega > 0 for e in (-1e-10, 1e-10)])
        h0 = held.up_to(1.6 * top)

    functions = []

    def make(constrained):
        def at(t):
            m = at_damping(model, t)
            fn = CharacteristicFunction(m.system(constrain=p) if constrained else m.system())
            functions.append(fn)
            return fn
        return at

    results = {}
    for name, roots0, constrained in (("free", f0, False), ("held", h0, True)):
        start = [1j * r.omega for r in roots0 if r.omega > 0]
        mults = [r.multiplicity for r in roots0 if r.omega > 0]
        roots, mults = _continue(make(constrained), start, mults, scale)
        rigid = sum(2 * r.multiplicity for r in roots0 if r.omega == 0)
        if rigid:
            # roots at s = 0 (rigid-body modes; those a dashpot to ground moves
            # leave along the negative real axis): their number from a small
            # circle, since f near s = 0 is below rounding (det K ~ s^(2m))
            q = winding_number(make(constrained)(1.0), Disk(RIGID_RADIUS * scale))
            if q:
                roots, mults = roots + [0j], mults + [q]
        results[name] = (roots, mults)

    # the certified rectangle: its top in a gap between continued roots above
    # the reported band, its left edge beyond every root found
    ims = [r.imag for name in results for r in results[name][0]]
    y1 = _upper_gap(ims, 1.05 * top, 1.5 * top)
    reach = max([abs(r.real) for name in results for r in results[name][0]] + [0.0])
    x0 = -max(y1, 1.5 * reach)
    x1 = 0.02 * y1
    y0 = -0.0137 * y1
    certified, final = {}, {}
    for name, constrained in (("free", False), ("held", True)):
        roots, mults = results[name]
        f = make(constrained)(1.0)
        for attempt in range(5):
            bump = 1.0 + 0.0111 * attempt   # move the contour off a root it hit
            box = Rectangle(x0 * bump, x1 * bump, y0 * bump, y1 * bump)
            try:
                r_, m_, n = _certify(f, box, list(roots), list(mults), scale)
            except ContourError:
                continue
            break
        else:
            raise AnalysisError("the certification contour keeps passing through roots")
        # a root the continuation lost far to the left (an overdamped root
        # heading for -infinity): certify a region reaching WIDEN times further
        # (for distributed members far less: their kernels at |s| >> the band
        # lose the phase accuracy the count needs)
        widen = WIDEN if free_sys0.finite else 2.0
        for factor in (widen, widen * 1.037):
            wide = Rectangle(factor * box.x0, box.x1, box.y0, box.y1)
            try:
                more = winding_number(f, wide)
            except ContourError:
                continue
            if more != n:
                r_, m_, n = _certify(f, wide, r_, m_, scale)
            box = wide
            break
        certified[name] = n
        final[name] = sorted(((r, m) for r, m in zip(r_, m_) if box.contains(r)),
                             key=lambda rm: (abs(rm[0]), rm[0].imag))
    region = (min(x0, box.x0), box.x1, box.y0, box.y1)
    poles, zeros, cancelled = _merge(final["free"], final["held"], scale)
    notes = []
    # only roots with |s| < Y are known to be complete in order of |s| (and,
    # for lumped models, every root is in the region)
    if not free_sys0.finite:
        poles = [r for r in poles if abs(r.s) < y1]
        zeros = [r for r in zeros if abs(r.s) < y1]
    if not free_sys0.finite and (len(poles) < count or len(zeros) < count):
        notes.append(f"only {len(poles)} poles and {len(zeros)} zeros lie in the certified "
                     f"region |s| < {y1:.6g} (damping moved roots out of the tracked band)")
    return DampedPoleZero(
        port=p.name, poles=poles[:count], zeros=zeros[:count],
        cancelled=[c for c in cancelled if abs(c.s) < y1 or free_sys0.finite],
        undamped=pz0, region=region, certified=certified,
        evaluations=sum(fn.evaluations for fn in functions), warnings=notes)
