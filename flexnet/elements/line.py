"""Machinery shared by two-node line members (beam, string, beam-column).

A line member is a set of uncoupled *behaviours* (axial, torsion, bending in
the local xy- and xz-planes, transverse string motion), each an exact
dimensionless kernel (``rod``, ``bending``, ``axial_load``) scaled to the
member.  Released end rotations are condensed out per behaviour; the
Wittrick-Williams count and the characteristic function are corrected for
the condensation (J0 of the released member = J0 + negative eigenvalues of
the released block; its characteristic function gains det of that block).

Local DOFs per end are ``u v w tx ty tz`` (index ``6*end + i``), local x
along the member from ``nodes[0]`` (start) to ``nodes[1]`` (end).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import axial_load, bending, cantilever, rod
from ..errors import AnalysisError
from .base import DOF_NAMES, Element, ElementError, Field, Group, rotation_matrix

LOCAL_ROTATIONS = {"rx": 3, "ry": 4, "rz": 5}
BALL = ("rx", "ry", "rz")
RELEASE_WORDS = {"ball": BALL, "pin": BALL, "hinge": BALL}

LINE_FIELDS = (
    Field("nodes", "start and end node", kind="nodes", length=2),
    Field("orientation", "vector in the local x-z plane (default global Z, or Y for members along Z)",
          kind="vector", required=False),
    Field("release", "moment-free ends: {start: ball, end: [rz]} (ball/pin/hinge = all rotations; "
          "or local rotations rx, ry, rz)", kind="release", required=False),
)

# structural damping: every stiffness of the member becomes stiffness * (1 + i eta)
LOSS_FACTOR = Field("loss_factor", "structural loss factor eta (complex modulus E (1 + i eta)), "
                    "default 0", required=False, check="nonnegative")


@dataclass(frozen=True)
class Behaviour:
    """One uncoupled motion of a line member.

    ``dofs`` are local DOF indices in kernel order; ``signs`` flip kernel
    DOFs into local ones (bending in the xz-plane has theta_y = -dw/dx).
    ``kernel(z, p) -> (matrix, count, (sign, logabs))`` is dimensionless;
    ``stiffness`` (force per unit displacement at L = 1 scaling), ``zfac``
    (z = w2 * zfac) and ``p`` are per member.  ``order`` is 2 (rod) or 4
    (bending): rotations scale with L in bending.
    """

    name: str
    dofs: tuple
    signs: tuple
    order: int
    kernel: str


BEHAVIOURS = {
    "axial": Behaviour("axial", (0, 6), (1, 1), 2, "rod"),
    "torsion": Behaviour("torsion", (3, 9), (1, 1), 2, "rod"),
    "bend_z": Behaviour("bend_z", (1, 5, 7, 11), (1, 1, 1, 1), 4, "bending"),
    "bend_y": Behaviour("bend_y", (2, 4, 8, 10), (1, -1, 1, -1), 4, "bending"),
    "string_y": Behaviour("string_y", (1, 7), (1, 1), 2, "rod"),
    "string_z": Behaviour("string_z", (2, 8), (1, 1), 2, "rod"),
}


def _rod_stiffness(z):
    d, o = rod.rod_stiffness(z)
    return np.stack([np.stack([d, o], -1), np.stack([o, d], -1)], -2)


def kernel_functions(kernel, p):
    """``(stiffness, char, count)`` of a behaviour's kernel, each a function of z.

    Bending uses the beam-column kernel only under an axial load ``p``.
    """
    if kernel == "rod":
        return _rod_stiffness, rod.rod_char, rod.rod_count
    if p is None or not np.any(p):
        return bending.bending_stiffness, bending.bending_char, bending.bending_count
    return (lambda z: axial_load.beam_column_stiffness(z, p),
            lambda z: axial_load.beam_column_char(z, p),
            lambda z: axial_load.beam_column_count(z, p))


class LineElement(Element):
    """Base of two-node members; subclasses define :meth:`behaviour_data`."""

    @property
    def nodes(self):
        return tuple(self.values["nodes"])

    def setup(self):
        g = self.geometry
        x1, x2 = (np.asarray(g.coords[n], float) for n in self.nodes)
        self.length = float(np.linalg.norm(x2 - x1))
        self.axis = (x2 - x1) / self.length
        self.rotation = rotation_matrix(x1, x2, self.values.get("orientation"))
        # local (12) <- global active (2 * n_active): local = lam @ global
        full = np.zeros((6, len(DOF_NAMES)))
        full[:3, :3] = self.rotation
        full[3:, 3:] = self.rotation
        sel = g.selector(DOF_NAMES)  # (6 global, n_active)
        end = full @ sel                # (6 local, n_active)
        na = len(g.active)
        self.lam = np.zeros((12, 2 * na))
        self.lam[:6, :na] = end
        self.lam[6:, na:] = end
        # what part of each local direction lies outside the active DOFs
        self.leak = np.linalg.norm(full @ (np.eye(6) - sel @ sel.T), axis=1)
        self.released = self._releases()
        self.active_behaviours = self._select_behaviours()
        # kept apart from the behaviour data: the group applies it, scaled by a
        # damping level, so the undamped member stays exactly real
        self.loss_factor = float(self.values.get("loss_factor") or 0.0)

    def _releases(self) -> frozenset:
        spec = self.values.get("release") or {}
        out = set()
        if "_free_end" in self.values:  # a dangling end: every DOF there is condensed
            out.update(6 * self.values["_free_end"] + np.arange(6))
        for end, what in spec.items():
            base = 0 if end == "start" else 6
            names = RELEASE_WORDS.get(what, what) if isinstance(what, str) else what
            out.update(base + LOCAL_ROTATIONS[n] for n in names)
        return frozenset(out)

    def behaviour_data(self) -> dict:
        """name -> (stiffness, zfac, p) for behaviours the member has.

        stiffness: EA, GJ, EI or tension; zfac multiplies w2 to give the
        kernel's z; p is the dimensionless axial load (bending) or None.
        A value of ``None`` means the behaviour's property is missing.
        """
        raise NotImplementedError

    def _select_behaviours(self):
        chosen = {}
        for name, data in self.behaviour_data().items():
            b = BEHAVIOURS[name]
            leaks = self.leak[[d % 6 for d in b.dofs]]
            inside = leaks < 1e-9
            if not inside.any():
                continue  # the behaviour lies wholly in inactive DOFs
            if not inside.all():
                raise ElementError(
                    f"member is not aligned with the active DOFs: its {name} motion "
                    "mixes active and inactive directions")
            if data is None:
                raise MissingProperty(name)
            if all(d in self.released for d in b.dofs) and data[1] == 0:
                continue  # a massless motion between released ends carries nothing
            chosen[name] = data
        return chosen

    def signature(self):
        """Members with equal signatures are evaluated together."""
        return (type(self), tuple(sorted(self.active_behaviours)), self.released)

    @classmethod
    def group(cls, elements):
        return LineGroup(elements)


class MissingProperty(ElementError):
    """A behaviour is active but the member lacks its stiffness property."""

    def __init__(self, behaviour):
        self.behaviour = behaviour
        super().__init__(behaviour)


class LineGroup(Group):
    """Vectorised evaluation of line members sharing one signature.

    ``damping_level`` scales the members' loss factors (1: as specified, 0:
    undamped).  With a loss factor eta the member's stiffnesses are
    ``stiffness * (1 + i eta)``, so the kernel argument ``z = w2 * zfac`` and
    the load parameter ``p`` are divided by ``1 + i eta`` (complex); undamped
    groups keep real data and real arithmetic.
    """

    def __init__(self, elements, damping_level=1.0):
        self.elements = elements
        self.damping_level = float(damping_level)
        eta = self.damping_level * np.array([getattr(e, "loss_factor", 0.0) for e in elements])
        self.damped = bool(np.any(eta > 0))
        factor = 1.0 + 1j * eta
        first = elements[0]
        self.names = sorted(first.active_behaviours)
        released = first.released
        geo = first.geometry
        self.dofs = np.array([np.concatenate([geo.dofs(n) for n in e.nodes]) for e in elements])
        self.length = np.array([e.length for e in elements])
        self.parts = []
        kept_local = []
        for name in self.names:
            b = BEHAVIOURS[name]
            data = np.array([e.active_behaviours[name][:2] for e in elements], float)
            p = [e.active_behaviours[name][2] for e in elements]
            p = None if all(v is None for v in p) else np.array([v or 0.0 for v in p])
            stiff, zfac = data[:, 0], data[:, 1]
            if self.damped:
                stiff, zfac = stiff * factor, zfac / factor
                p = None if p is None else p / factor
            keep = [i for i, d in enumerate(b.dofs) if d not in released]
            drop = [i for i, d in enumerate(b.dofs) if d in released]
            self.parts.append((b, stiff, zfac, p, keep, drop))
            kept_local += [b.dofs[i] for i in keep]
        self.kept_local = kept_local
        lam = np.array([e.lam for e in elements])
        self.lam = lam[:, kept_local, :]  # (n, t, d)

    def at_damping(self, level):
        """The same members with their loss factors scaled by ``level``."""
        return LineGroup(self.elements, level)

    def _scale(self, part, k, idx):
        """Dimensional form of kernel matrices restricted to kernel DOFs idx."""
        b, stiff, _, _, _, _ = part
        L = self.length
        if b.order == 4:
            scale = np.stack([np.ones_like(L), L, np.ones_like(L), L], -1)[:, idx]
            k = k * (stiff / L**3)[:, None, None] * scale[:, :, None] * scale[:, None, :]
        else:
            k = k * (stiff / L)[:, None, None]
        sg = np.array(b.signs, float)[idx]
        return k * sg[:, None] * sg[None, :]

    @staticmethod
    def _mode(part):
        """How a behaviour is condensed: plain, numeric, free_rod or free_end."""
        b, _, _, p, keep, drop = part
        if not drop:
            return "plain"
        if b.kernel == "rod" and not keep:
            return "free_rod"
        if b.kernel == "bending" and p is None and drop in ([0, 1], [2, 3]):
            return "free_end"
        if b.kernel == "rod" and len(keep) == 1:
            return "free_rod_end"
        return "numeric"

    def _blocks(self, part, w2):
        """Dimensional (kept, kept) matrices and the released block (or None)."""
        b, _, zfac, p, keep, drop = part
        z = np.asarray(w2) * zfac
        mode = self._mode(part)
        if mode == "free_end":
            held = 0 if drop == [2, 3] else 1
            return self._scale(part, cantilever.free_end_stiffness(z, held), keep), None
        if mode == "free_rod_end":
            k = cantilever.rod_free_end_stiffness(np.broadcast_to(z, zfac.shape))
            return self._scale(part, k[:, None, None], keep), None
        k = self._scale(part, kernel_functions(b.kernel, p)[0](z), list(range(len(b.dofs))))
        kaa = k[:, keep][:, :, keep]
        if mode != "numeric":
            return kaa, None
        kab, kbb = k[:, keep][:, :, drop], k[:, drop][:, :, drop]
        return kaa - kab @ np.linalg.solve(kbb, np.swapaxes(kab, 1, 2)), kbb

    def local_matrices(self, w2):
        """(n, t, t) condensed local matrices on the kept local DOFs."""
        blocks = [self._blocks(part, w2)[0] for part in self.parts]
        n = len(self.elements)
        t = sum(b.shape[1] for b in blocks)
        out = np.zeros((n, t, t), dtype=np.result_type(*blocks))
        i = 0
        for blk in blocks:
            j = i + blk.shape[1]
            out[:, i:j, i:j] = blk
            i = j
        return out

    def matrices(self, w2):
        k = self.local_matrices(w2)
        # batched lam^T k lam: two matmuls, far faster than a 3-operand einsum
        return np.swapaxes(self.lam, 1, 2) @ (k @ self.lam)

    def count(self, w2):
        """J0 of the members as condensed: clamped count + released-block negatives."""
        return int(np.sum(self.member_counts(w2)))

    def member_counts(self, w2):
        """J0 of each member (as condensed), an int array in element order."""
        if self.damped:
            raise AnalysisError("Wittrick-Williams counting applies to undamped members only")
        total = np.zeros(len(self.elements), int)
        for part in self.parts:
            b, _, zfac, p, _, _ = part
            z = np.broadcast_to(float(w2) * zfac, zfac.shape)
            mode = self._mode(part)
            if mode == "free_end":
                total += cantilever.free_end_count(z)
                continue
            if mode == "free_rod_end":
                total += cantilever.rod_free_end_count(z)
                continue
            total += kernel_functions(b.kernel, p)[2](z)
            if mode == "free_rod":
                # free-free rod: its frequencies n*pi coincide with the clamped
                # ones, plus the rigid mode at 0 (below any omega > 0)
                total += 1 if w2 > 0 else 0
            elif mode == "numeric":
                kbb = self._blocks(part, w2)[1]
                total += np.sum(np.linalg.eigvalsh(kbb) < 0, axis=-1)
        return total

    def char(self, w2):
        """Characteristic function of the members as condensed, (sign, logabs)."""
        sign, logabs = 1.0, 0.0
        for part in self.parts:
            b, stiff, zfac, p, _, _ = part
            z = np.asarray(w2) * zfac
            mode = self._mode(part)
            if mode == "free_end":
                sg, la = cantilever.free_end_char(z)
            elif mode == "free_rod_end":
                sg, la = cantilever.rod_free_end_char(np.broadcast_to(z, zfac.shape))
            else:
                sg, la = kernel_functions(b.kernel, p)[1](z)
            sign = sign * np.prod(sg)
            logabs += float(np.sum(la))
            if b.kernel == "bending" and np.isrealobj(z) and np.all(z > 0):
                # divide out the smooth, positive growth e^lambda of the
                # characteristic function: the zeros stay, the root finder sees
                # a nearly trigonometric function instead of an exponential
                logabs -= float(np.sum(z**0.25))
            if mode == "free_rod":
                # det of the free-free block is -(mu * stiffness / L)^2 exactly;
                # computed from the entries it would cancel near the poles
                z = np.broadcast_to(z, zfac.shape)
                sign = sign * np.prod(-np.sign(z) if np.isrealobj(z) else -z / np.abs(z))
                if np.iscomplexobj(stiff):  # a complex modulus: its phase, squared
                    sign = sign * np.prod((stiff / np.abs(stiff)) ** 2)
                logabs += float(np.sum(np.log(np.abs(z)) + 2 * np.log(np.abs(stiff) / self.length)))
            elif mode == "numeric":
                det = np.linalg.det(self._blocks(part, w2)[1])
                sign = sign * np.prod(det / np.abs(det))
                logabs += float(np.sum(np.log(np.abs(det))))
        return sign, logabs

    def touched(self):
        return np.swapaxes(self.lam, 1, 2) @ self.lam
