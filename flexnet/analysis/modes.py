"""Mode shapes from the exact element fields, normalised to unit modal mass.

For a natural frequency omega (each mode of a repeated one) the mode vector
is the null space of K(omega); every line member's shape between its ends is
the member's exact solution with those end displacements (rod, string:
cos/sin; Bernoulli-Euler: cos, sin and decaying exponentials, or the Krylov
series at small lambda; beam-column: the same with the two wavenumbers of
the axial load).  End DOFs a member condenses (released rotations, free
ends) are not recovered as numbers first: the field is solved with the
natural condition there instead (zero moment y'' = 0 at a released
rotation, zero shear y''' + p y' = 0 at a free end, u' = 0 for a rod), so
the member's end forces vanish where it is condensed; this stays well posed
at the member's clamped-clamped frequencies (a free-free beam's).

At (or next to) a member's own clamped frequency K has a pole, and the mode
may even live inside members whose ends are at rest (the symmetric string
modes of the rigid membrane frame); such modes are taken from the variant
with those members split (System.split_near), where they are ordinary null
vectors, and the pieces' shapes joined back.  ``resolved = False`` marks the
rare mode where no split leaves the pieces free of own frequencies there.

Normalisation: unit modal mass, ``phi^T M phi = 1`` with the modal mass
taken exactly as ``-phi^T dK/d(omega^2) phi`` (the kinetic energy of the
dynamic-stiffness form, including the members' distributed mass); repeated
modes are mass-orthonormalised.  The sign makes the largest displacement
component positive.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse.linalg as spla

from ..elements.line import BEHAVIOURS, LineElement
from ..errors import AnalysisError, UsageError
from ..roots.spectrum import Spectrum

# local displacement component (0 u, 1 v, 2 w) of each behaviour's field
_COMPONENT = {"axial": 0, "bend_z": 1, "bend_y": 2, "string_y": 1, "string_z": 2}


# -- exact member fields ----------------------------------------------------
def _krylov(lam, xi, deriv=0, terms=30):
    """Krylov functions S1..S4 of y'''' = lam^4 y (and their derivatives) by series.

    S_k(x) = sum_n lam^(4n) x^(4n+k-1) / (4n+k-1)!, entire; used for lam < 2."""
    xi = np.asarray(xi, float)
    out = np.zeros((4,) + xi.shape)
    for k in range(4):
        for n in range(terms):
            p = 4 * n + k - deriv
            if p < 0:
                continue
            out[k] += lam ** (4 * n) * xi**p / math.factorial(p)
    return out


def _bending_basis(z, p, xi, deriv):
    """(4, len(xi)) basis of the member ODE  y'''' + p y'' - z y = 0  (or derivative)."""
    xi = np.asarray(xi, float)
    if not p:
        lam = max(z, 0.0) ** 0.25
        if lam < 2.0:
            return _krylov(lam, xi, deriv)
        a = b = lam
    else:
        root = math.sqrt(p * p + 4 * z)
        a = math.sqrt(max((-p + root) / 2, 0.0))
        b = math.sqrt(max((p + root) / 2, 0.0))
    if a >= 2.0:
        ea, eb = np.exp(-a * xi), np.exp(-a * (1 - xi))
        hyp = [(-a) ** deriv * ea, a**deriv * eb]
    else:
        ch = [np.cosh(a * xi), a * np.sinh(a * xi)]
        sh = [np.sinh(a * xi) / a if a else xi, np.cosh(a * xi)]
        for _ in range(2):
            ch.append(a * a * ch[-2])
            sh.append(a * a * sh[-2])
        hyp = [ch[deriv], sh[deriv]]
    cb = [np.cos(b * xi), -b * np.sin(b * xi)]
    sb = [np.sin(b * xi) / b if b else xi, np.cos(b * xi)]
    for _ in range(2):
        cb.append(-b * b * cb[-2])
        sb.append(-b * b * sb[-2])
    return np.array([cb[deriv], sb[deriv]] + hyp)


def _rod_basis(z, xi, deriv=0):
    mu = math.sqrt(max(z, 0.0))
    xi = np.asarray(xi, float)
    if mu < 1e-8:
        return np.array([np.ones_like(xi), xi] if deriv == 0 else [0 * xi, 1 + 0 * xi])
    if deriv == 0:
        return np.array([np.cos(mu * xi), np.sin(mu * xi) / mu])
    return np.array([-mu * np.sin(mu * xi), np.cos(mu * xi)])


def member_field(kernel, z, p, ends, xi):
    """Exact field of a member between its end values.

    Parameters
    ----------
    kernel : {"rod", "bending"}
    z : float
        The kernel's dimensionless frequency (mu^2 or lambda^4).
    p : float or None
        Dimensionless axial compression (bending only).
    ends : array_like
        Rod: ``[u(0), u(1)]``; bending: ``[y(0), y'(0), y(1), y'(1)]`` in the
        member's unit-length coordinate (rotations times L).  NaN marks a
        condensed (released or free) end DOF: its end force vanishes instead.
    xi : array_like
        Positions along the member, 0..1.

    Returns
    -------
    ndarray, the field at ``xi``.
    """
    ends = np.asarray(ends, float)
    free = np.isnan(ends)
    if kernel == "rod":
        ev = lambda x, d: _rod_basis(z, [x], d)[:, 0]  # noqa: E731
        # a NaN end value is a free end: zero axial force, u' = 0
        rows = np.array([ev(x, 1 if f else 0) for x, f in zip((0.0, 1.0), free)])
        coef = np.linalg.lstsq(rows, np.where(free, 0.0, ends), rcond=None)[0]
        return coef @ _rod_basis(z, xi)
    p = float(p or 0.0)
    ev = lambda x, d: _bending_basis(z, p, [x], d)[:, 0]  # noqa: E731
    rows = []
    for (x, d, natural), f in zip(((0.0, 0, "shear"), (0.0, 1, "moment"),
                                   (1.0, 0, "shear"), (1.0, 1, "moment")), free):
        if not f:
            rows.append(ev(x, d))
        elif natural == "moment":   # released rotation: zero moment, y'' = 0
            rows.append(ev(x, 2))
        else:                       # free translation: zero shear, y''' + p y' = 0
            rows.append(ev(x, 3) + p * ev(x, 1))
    coef = np.linalg.lstsq(np.array(rows), np.where(free, 0.0, ends), rcond=None)[0]
    return coef @ _bending_basis(z, p, xi, 0)


def _kernel_ends(el, name, d12, w2):
    """Kernel-order end values of one behaviour, condensed DOFs recovered."""
    b = BEHAVIOURS[name]
    stiff, zfac, p = el.active_behaviours[name]
    L = el.length
    scale = np.array([1.0, L, 1.0, L]) if b.order == 4 else np.ones(2)
    d = np.array(b.signs, float) * d12[list(b.dofs)] * scale
    drop = [i for i, dof in enumerate(b.dofs) if dof in el.released]
    d[drop] = np.nan  # condensed: the member's natural condition holds there instead
    return b.kernel, w2 * zfac, p, d


# -- results ---------------------------------------------------------------
@dataclass(frozen=True)
class MemberShape:
    """Shape of one element: ``points`` (P, 3) undeformed, ``displacement`` (P, 3) global."""

    element: str
    kind: str
    points: np.ndarray
    displacement: np.ndarray


@dataclass(frozen=True)
class ModeShape:
    """One mode: ``omega``, ``index`` within a repeated frequency, the reduced and full
    mode vectors (unit modal mass) and the exact shape of every element."""

    omega: float
    index: int
    multiplicity: int
    q: np.ndarray
    u: np.ndarray
    members: tuple
    nodes: dict  # node -> global translation (3,)
    resolved: bool = True  # False: omega is a member's clamped frequency (see mode_shapes)

    def as_dict(self):
        return {
            "omega": self.omega, "index": self.index, "multiplicity": self.multiplicity,
            "resolved": self.resolved, "normalisation": "unit modal mass",
            "nodes": {n: [float(v) for v in d] for n, d in self.nodes.items()},
            "elements": [{"element": m.element, "kind": m.kind,
                          "points": m.points.tolist(), "displacement": m.displacement.tolist()}
                         for m in self.members],
        }

    def max_displacement(self):
        vals = [np.abs(m.displacement).max() for m in self.members]
        vals += [np.abs(v).max() for v in self.nodes.values()]
        return max(vals) if vals else 0.0


@dataclass(frozen=True)
class ModeShapes:
    """Result of :func:`mode_shapes`: a list of :class:`ModeShape`, ascending in omega."""

    modes: tuple
    name: str = ""
    normalisation: str = "unit modal mass"

    def __iter__(self):
        return iter(self.modes)

    def __len__(self):
        return len(self.modes)

    def __getitem__(self, i):
        return self.modes[i]

    def as_dict(self):
        return {"name": self.name, "normalisation": self.normalisation,
                "modes": [m.as_dict() for m in self.modes]}

    def plot(self, ax=None, **kwargs):
        """Deformed structure of each mode (matplotlib); see :func:`flexnet.plot.modes.mode_plot`."""
        from ..plot.modes import mode_plot
        return mode_plot(self, ax=ax, **kwargs)


# -- computation -------------------------------------------------------------
def _merge_pieces(members):
    """Shapes of split pieces (``<name>#a``, ``<name>#b``, Model.split) joined
    back into their member's."""
    out, first = [], {}
    for m in members:
        name, sep, piece = m.element.rpartition("#")
        if not sep or piece not in ("a", "b"):
            out.append(m)
        elif piece == "a":
            first[name] = m
        else:
            a = first.pop(name)
            out.append(MemberShape(name, m.kind, np.vstack([a.points, m.points]),
                                   np.vstack([a.displacement, m.displacement])))
    return out


def _shape(model, system, omega, index, mult, q, points):
    u = system.T @ q
    nodes = {}
    na = len(model.active)
    from ..elements.base import DOF_NAMES
    for n in model.node_names:
        i = model.geometry.index[n] * na
        t = np.zeros(3)
        for k, name in enumerate(DOF_NAMES[:3]):
            if name in model.active:
                t[k] = u[i + model.active.index(name)]
        nodes[n] = t
    xi_member = np.linspace(0.0, 1.0, points)
    f = model.split_fraction
    members = []
    w2 = omega * omega
    for el in model.elements:
        if not isinstance(el, LineElement):
            continue
        # the pieces of a split member share its points (joined in _merge_pieces)
        piece = el.name[-2:] if f is not None else ""
        xi = xi_member[xi_member <= f] / f if piece == "#a" else \
            (xi_member[xi_member > f] - f) / (1 - f) if piece == "#b" else xi_member
        ue = np.concatenate([u[model.geometry.dofs(n)] for n in el.nodes])
        d12 = el.lam @ ue
        local = np.zeros((len(xi), 3))
        done = set()
        for name in el.active_behaviours:
            if name not in _COMPONENT:
                continue
            kernel, z, p, ends = _kernel_ends(el, name, d12, w2)
            c = _COMPONENT[name]
            sign = BEHAVIOURS[name].signs[0]
            local[:, c] = sign * member_field(kernel, z, p, ends, xi)
            done.add(c)
        for c in range(3):
            if c not in done:  # no dynamics along it: the ends' straight line
                local[:, c] = (1 - xi) * d12[c] + xi * d12[6 + c]
        x1, x2 = (model.coords[n] for n in el.nodes)
        x1 = np.pad(x1, (0, 3 - len(x1)))
        x2 = np.pad(x2, (0, 3 - len(x2)))
        pts = x1[None, :] + xi[:, None] * (x2 - x1)[None, :]
        disp = local @ el.rotation
        members.append(MemberShape(el.name, el.kind, pts, disp))
        if "_free_end" in el.values:  # the dangling node lives inside the member
            end = el.values["_free_end"]
            nodes[el.nodes[end]] = disp[-1 if end else 0].copy()
    for el in model.elements:
        if el.kind == "rigid_body":  # drawn as links from its centre to attached nodes
            c = el.nodes[0]
            for n in el.attached:
                pts = np.array([np.pad(model.coords[c], (0, 3 - len(model.coords[c]))),
                                np.pad(model.coords[n], (0, 3 - len(model.coords[n])))])
                members.append(MemberShape(f"{el.name}>{n}", el.kind, pts, np.array([nodes[c], nodes[n]])))
    return ModeShape(float(omega), index, mult, q, u, tuple(_merge_pieces(members)),
                     {n: v for n, v in nodes.items() if not n.endswith("#mid")})


def mode_shapes(model, count=6, points=41, **kwargs) -> ModeShapes:
    """The lowest ``count`` modes of the free structure with their exact shapes.

    Parameters
    ----------
    model : flexnet.model.Model
    count : int
        Number of modes (a repeated frequency counts once per mode).
    points : int
        Points per element at which the exact field is evaluated.

    Returns
    -------
    ModeShapes
        Unit modal mass; rigid-body modes (omega = 0) included.
    """
    if kwargs:
        raise TypeError(f"unexpected keyword argument(s): {', '.join(kwargs)}")
    if int(count) != count or count < 1:
        raise UsageError(f"count must be a positive whole number, got {count}")
    if points < 2:
        raise UsageError("points must be at least 2")
    system = model.system()
    spectrum = Spectrum(system)
    roots = []
    for r in spectrum.first(count):
        roots.append(r)
        if sum(x.multiplicity for x in roots) >= count:
            break
    out = []
    for r in roots:
        # next to a member's own frequency K has a pole; the mode may even live
        # inside the member with its ends at rest: take it from the variant
        # with that member split, where it is an ordinary null vector of K
        sub = system.split_near(r.omega, r.omega) if r.omega > 0 else None
        # no split found (every piece had a frequency there too): a mode living
        # inside a member would not be determined by the members' ends
        unresolved = sub is None and r.omega > 0 and bool(
            system.members_with_poles(r.omega * (1 - 1e-9), r.omega * (1 + 1e-9)))
        sub = sub or system
        Q, M = sub.null_basis(r.omega, r.multiplicity)
        try:
            L = np.linalg.cholesky(M)
        except np.linalg.LinAlgError:
            raise AnalysisError(f"modal mass at omega = {r.omega:.12g} is not positive") from None
        Q = Q @ np.linalg.inv(L).T
        for i in range(r.multiplicity):
            if len(out) >= count:
                break
            q = Q[:, i]
            shape = _shape(sub.model, sub, r.omega, i, r.multiplicity, q, points)
            disp = np.concatenate([m.displacement.ravel() for m in shape.members]
                                  + [v for v in shape.nodes.values()])
            # the largest displacement positive; of (nearly) equal largest ones, as
            # at the two ends of an antisymmetric mode, the first: rounding must
            # not pick the sign
            big = np.abs(disp)
            if disp.size and disp[np.argmax(big >= (1 - 1e-6) * big.max())] < 0:
                q = -q
                shape = _shape(sub.model, sub, r.omega, i, r.multiplicity, q, points)
            if sub is not system:
                # back to the structure's own coordinates (its nodes come first)
                u = shape.u[:model.n_full]
                q = spla.lsqr(system.T, u, atol=1e-15, btol=1e-15)[0] if system.n else q[:0]
                shape = replace(shape, q=q, u=u)
            out.append(replace(shape, resolved=not unresolved))
    return ModeShapes(tuple(out), model.spec.name or "")
