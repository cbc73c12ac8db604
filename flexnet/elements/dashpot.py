"""Viscous dampers: translational and rotational dashpots.

A dashpot adds ``s * C`` to the dynamic stiffness ``K(s)``.  That is not a
function of ``w2 = -s**2`` alone, so a dashpot group gives nothing to
``matrices(w2)`` (zeros) and declares its damping matrix instead
(:meth:`DashpotGroup.damping_matrices`); :meth:`flexnet.assembly.System.matrix`
adds ``s * C`` from the groups that have one.  A damped model has no
Wittrick-Williams count (its natural frequencies are complex); see
:mod:`flexnet.analysis.damping`.
"""
from __future__ import annotations

import numpy as np

from .base import Element, LumpedGroup, ROTATIONS, TRANSLATIONS
from .lumped import check_direction, directional, directional_fields


class DashpotGroup(LumpedGroup):
    """Dashpots evaluated together: ``K = 0``, damping ``C`` (times ``damping_level``).

    A lumped group (finitely many DOFs, no clamped frequencies) with zero
    stiffness and mass.
    """

    damped = True

    def __init__(self, dofs, damping, damping_level=1.0):
        self.dofs = np.asarray(dofs, dtype=int).reshape(len(damping), -1)
        self._damping = np.asarray(damping, dtype=float)
        self.stiffness = self.mass = np.zeros_like(self._damping)
        self.damping_level = float(damping_level)
        self.damped = self.damping_level > 0

    def matrices(self, w2):
        return np.zeros(np.shape(w2) + self._damping.shape)

    def damping_matrices(self):
        """(n, d, d) viscous damping matrices (force per velocity)."""
        return self.damping_level * self._damping

    def at_damping(self, level):
        """The same dashpots with coefficients scaled by ``level``."""
        return DashpotGroup(self.dofs, self._damping, level)

    def touched(self):
        # a dashpot gives neither stiffness nor inertia: the directions it acts
        # on must be carried by other elements
        return np.zeros_like(self._damping)


class Dashpot(Element):
    """Translational viscous damper to ground (one node) or between two nodes.

    Force ``c * v`` along ``dof`` or ``direction`` opposing the (relative)
    velocity ``v``.
    """

    kind = "dashpot"
    doc = "translational viscous damper to ground (one node) or between two nodes"
    offset = 0
    names = TRANSLATIONS
    fields = directional_fields("damping", "damping coefficient c (force per velocity)")

    @classmethod
    def check_fields(cls, values):
        return check_direction(values)

    @property
    def nodes(self):
        return tuple(self.values["nodes"])

    def setup(self):
        self.damping = directional(self, self.values["damping"])

    @classmethod
    def group(cls, elements):
        geo = elements[0].geometry
        dofs = [np.concatenate([geo.dofs(n) for n in e.nodes]) for e in elements]
        return DashpotGroup(dofs, [e.damping for e in elements])


class RotationalDashpot(Dashpot):
    """Rotational viscous damper: moment ``c * (angular velocity)`` about an axis."""

    kind = "rotational_dashpot"
    doc = "rotational viscous damper to ground (one node) or between two nodes"
    offset = 3
    names = ROTATIONS
    fields = directional_fields("damping", "damping coefficient c (moment per angular velocity)",
                                rotation=True)
