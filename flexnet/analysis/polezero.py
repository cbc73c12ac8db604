"""Poles, zeros and natural frequencies of a colocated port, after exact cancellation.

For a colocated port G = c^T K^-1 c is proportional to det K_c / det K (K_c:
the structure with the sensor coordinate held), times the same member
factors, so at each frequency where the free structure has multiplicity k
and the held one k', G has a pole of order k - k' (if positive) or a zero of
order k' - k (if positive).  The min(k, k') modes in common are cancelled:
they exist but the port neither excites nor sees them.  Both spectra come
from Wittrick-Williams counting, so the decision is a comparison of counts,
not of a residue against a threshold.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field


from ..errors import AnalysisError, PrecisionWarning, UsageError
from ..roots.spectrum import Spectrum

MATCH_RTOL = 1e-9   # free and held roots closer than this are the same frequency
NEAR_RTOL = 1e-7    # closer than this but not matched: double precision is marginal


@dataclass(frozen=True)
class Mode:
    """A frequency with its multiplicity (and, for natural frequencies,
    the port participation: the residue of G in s^2, sum over the modes)."""

    omega: float
    multiplicity: int
    participation: float | None = None
    cancelled: int | None = None  # of a natural frequency: modes the port cannot see

    def as_dict(self):
        d = {"omega": self.omega, "multiplicity": self.multiplicity}
        if self.participation is not None:
            d["participation"] = self.participation
        if self.cancelled is not None:
            d["cancelled"] = self.cancelled
        return d


@dataclass(frozen=True)
class PoleZero:
    """Result of :func:`pole_zero`.

    Attributes
    ----------
    poles, zeros : list of Mode
        Of the transfer function after exact cancellation, ascending; a rigid
        rotation is ``Mode(0.0, 1)`` (a double pole in s).
    natural_frequencies : list of Mode
        Of the free structure, with port participation.
    cancelled : list of Mode
        Frequencies where free and held modes cancel in G.
    factorizations : int
        Factorizations used (free and held systems together).
    """

    port: str
    poles: list
    zeros: list
    natural_frequencies: list
    cancelled: list
    factorizations: int
    roots_found: int
    warnings: list = field(default_factory=list)

    def plot(self, ax=None):
        """Pole-zero map along the imaginary axis (matplotlib), as in the paper's figures."""
        from ..plot.polezero import pole_zero_plot
        return pole_zero_plot(self, ax=ax)

    @property
    def factorizations_per_root(self) -> float:
        return self.factorizations / max(self.roots_found, 1)

    def as_dict(self):
        return {
            "port": self.port,
            "poles": [m.as_dict() for m in self.poles],
            "zeros": [m.as_dict() for m in self.zeros],
            "natural_frequencies": [m.as_dict() for m in self.natural_frequencies],
            "cancelled": [m.as_dict() for m in self.cancelled],
            "factorizations": self.factorizations,
            "factorizations_per_root": self.factorizations_per_root,
            "warnings": list(self.warnings),
        }


def _merge(free, held):
    """Pair free and held roots at equal frequencies: list of (omega, k, k')."""
    events = sorted([(r.omega, r.multiplicity, 0) for r in free] +
                    [(r.omega, 0, r.multiplicity) for r in held])
    merged = []
    for omega, k, kc in events:
        if merged and abs(omega - merged[-1][0]) <= MATCH_RTOL * max(abs(omega), 1e-300):
            w, a, b = merged[-1]
            merged[-1] = (w if a else omega, a + k, b + kc)
        else:
            merged.append((omega, k, kc))
    return merged


def pole_zero(model, port=None, count=10, participation=None, precision="double",
              dps=40) -> PoleZero:
    """Exact poles and zeros of a colocated port, and the natural frequencies.

    Parameters
    ----------
    model : flexnet.model.Model
    port : str, optional
        Port name (default: the spec's first).
    count : int
        How many poles and how many zeros to report; the natural frequencies
        are those up to the highest of them.
    participation : callable, optional
        ``f(omega) -> float`` giving the port residue at a natural frequency
        (default: from the exact transfer function).
    precision : {"double", "high"}
        ``"high"``: every cancellation and every near pole-zero pair is
        re-decided with the roots computed at ``dps`` digits
        (:mod:`flexnet.roots.precise`; small dense models only).
    dps : int
        Digits of the high-precision path.

    Returns
    -------
    PoleZero
        Or, for a model with damping (loss factors, dashpots), a
        :class:`~flexnet.analysis.damping.DampedPoleZero` of complex roots.
    """
    from .transfer import TransferFunction
    from .damping import damped_pole_zero, is_damped
    if is_damped(model):
        # complex poles and zeros: continued from the undamped ones, certified
        return damped_pole_zero(model, port, count)
    if precision not in ("double", "high"):
        raise UsageError(f"precision must be 'double' or 'high', got {precision!r}")
    p = model.port(port)
    if not p.colocated:
        raise AnalysisError(f"port '{p.name}' is not colocated: its zeros are not natural "
                            "frequencies of a constrained structure (not supported yet)")
    free_sys = model.system()
    held_sys = model.system(constrain=p)
    free = Spectrum(free_sys)
    # the free system has been checked for loads at buckling; holding a DOF
    # only stiffens it
    held = Spectrum(held_sys, omega_ref=free.omega_ref, check_buckling=False)
    tf = TransferFunction(model, p.name, system=free_sys)
    residue = (lambda w, k: participation(w)) if participation else tf.residue

    # extend until count + 1 poles and zeros lie below the cut, so that the
    # last reported entry is not disturbed by a partner just above it
    nat = free.first(count + 1)
    # (not beyond: the reference frequency of a stiff frame is ~100 modes up)
    omega_max = nat[-1].omega if nat and nat[-1].omega > 0 else free.omega_ref
    high_notes = []
    for _ in range(12):
        f = free.up_to(omega_max)
        # interlacing: each held root lies between consecutive free roots or on
        # one of them (a cancellation); samples just either side of every free
        # root isolate them all
        held.seed([r.omega * (1 + e) for r in f if r.omega > 0 for e in (-1e-10, 1e-10)])
        h = held.up_to(omega_max)
        merged = _merge(f, h)
        if precision == "high":
            from ..roots.precise import resolve_merged
            merged, high_notes = resolve_merged(model, p.name, merged, dps, NEAR_RTOL,
                                                systems=(free_sys, held_sys))
        poles = [(w, k - kc) for w, k, kc in merged if k > kc]
        zeros = [(w, kc - k) for w, k, kc in merged if kc > k]
        if len(poles) > count and len(zeros) > count and sum(r.multiplicity for r in f) > count:
            break
        omega_max *= 1.5
    else:
        # every natural frequency found cancels against a zero: in double
        # precision the poles cannot be told from the zeros (never loop forever)
        raise AnalysisError(
            f"port '{p.name}': fewer than {count + 1} poles and zeros below omega = "
            f"{omega_max:.6g}: the natural frequencies cancel against zeros within double "
            "precision; decide with the high-precision path (precision='high', "
            "--precision high)")
    cut = min(poles[count][0], zeros[count][0])
    notes = []
    for a, b in zip(merged, merged[1:]):
        if b[0] < cut and abs(b[0] - a[0]) <= NEAR_RTOL * b[0] and (a[1] or b[1]) and (a[2] or b[2]):
            notes.append(f"near pole-zero cancellation at omega = {a[0]:.12g} and {b[0]:.12g}: "
                         "separation close to double precision; check with the high-precision path")
    if precision == "high":
        notes = high_notes  # decided at dps digits: reported, not warned about
    for n in notes if precision == "double" else ():
        warnings.warn(n, PrecisionWarning, stacklevel=2)
    # natural frequencies over the band of the reported poles and zeros
    band = max(poles[count - 1][0], zeros[count - 1][0])
    natural, cancelled = [], []
    for w, k, kc in merged:
        if k and w <= band:
            # k <= k': every mode here is invisible to the port, so its residue is
            # exactly zero (the computed one is rounding)
            part = 0.0 if k <= kc else float(residue(w, k))
            natural.append(Mode(w, k, part, min(k, kc)))
        if k and kc and w < cut:
            cancelled.append(Mode(w, min(k, kc)))
    return PoleZero(
        port=p.name,
        poles=[Mode(w, m) for w, m in poles[:count]],
        zeros=[Mode(w, m) for w, m in zeros[:count]],
        natural_frequencies=natural,
        cancelled=cancelled,
        factorizations=free.factorizations + held.factorizations,
        roots_found=sum(r.multiplicity for r in f) + sum(r.multiplicity for r in h),
        warnings=notes,
    )
