"""Lumped items: point mass, rotary inertia, translational and rotational springs."""
from __future__ import annotations

import numpy as np

from .base import DOF_NAMES, Element, Field, LumpedGroup, ROTATIONS, TRANSLATIONS


def _embed(block3, offset, geometry):
    """3x3 block on translations (offset 0) or rotations (3) -> active DOFs."""
    six = np.zeros((6, 6))
    six[offset:offset + 3, offset:offset + 3] = block3
    sel = geometry.selector(DOF_NAMES)
    return sel.T @ six @ sel


def directional(element, coefficient):
    """``coefficient * d d^T`` along the element's ``dof``/``direction`` on
    translations or rotations, to ground (one node) or between two nodes."""
    d = element.values.get("direction")
    if d is None:
        d = np.eye(3)[element.names.index(element.values["dof"])]
    d = np.asarray(d, float) / np.linalg.norm(d)
    k = _embed(coefficient * np.outer(d, d), element.offset, element.geometry)
    return k if len(element.nodes) == 1 else np.block([[k, -k], [-k, k]])


def directional_fields(coefficient, doc, rotation=False):
    """Fields of a directional item: nodes, its coefficient, and dof or direction."""
    if rotation:
        dof = Field("dof", "axis as a DOF name: rx, ry or rz", kind="dof", required=False,
                    check="rotation")
        direction = Field("direction", "axis vector (instead of dof)", kind="vector",
                          required=False)
    else:
        dof = Field("dof", "direction as a DOF name: ux, uy or uz", kind="dof", required=False,
                    check="translation")
        direction = Field("direction", "direction vector (instead of dof)", kind="vector",
                          required=False)
    return (Field("nodes", "one node (to ground) or two", kind="nodes"),
            Field(coefficient, doc, check="positive"), dof, direction)


def check_direction(values):
    """Exactly one of ``dof`` and ``direction``."""
    if ("dof" in values) == ("direction" in values):
        return "give exactly one of 'dof' and 'direction'"
    return None


class _Lumped(Element):
    @classmethod
    def group(cls, elements):
        geo = elements[0].geometry
        dofs = [np.concatenate([geo.dofs(n) for n in e.nodes]) for e in elements]
        return LumpedGroup(dofs, [e.stiffness for e in elements], [e.mass for e in elements])


class PointMass(_Lumped):
    kind = "point_mass"
    doc = "point mass at a node (translations)"
    fields = (Field("node", "node", kind="node"), Field("mass", "mass", check="positive"))

    @property
    def nodes(self):
        return (self.values["node"],)

    def setup(self):
        self.mass = _embed(self.values["mass"] * np.eye(3), 0, self.geometry)
        self.stiffness = np.zeros_like(self.mass)


class RotaryInertia(_Lumped):
    kind = "rotary_inertia"
    doc = "rotary inertia at a node (rotations)"
    fields = (Field("node", "node", kind="node"),
              Field("inertia", "number (isotropic), [Ixx, Iyy, Izz] or a 3x3 tensor",
                    kind="inertia"))

    @property
    def nodes(self):
        return (self.values["node"],)

    def setup(self):
        self.mass = _embed(np.asarray(self.values["inertia"], float), 3, self.geometry)
        self.stiffness = np.zeros_like(self.mass)


class _Spring(_Lumped):
    offset = 0
    names = TRANSLATIONS

    @classmethod
    def check_fields(cls, values):
        return check_direction(values)

    @property
    def nodes(self):
        return tuple(self.values["nodes"])

    def setup(self):
        self.stiffness = directional(self, self.values["stiffness"])
        self.mass = np.zeros_like(self.stiffness)


class Spring(_Spring):
    kind = "spring"
    doc = "translational spring to ground (one node) or between two nodes"
    fields = directional_fields("stiffness", "stiffness (force per displacement)")


class RotationalSpring(_Spring):
    kind = "rotational_spring"
    doc = "rotational spring to ground (one node) or between two nodes"
    offset = 3
    names = ROTATIONS
    fields = directional_fields("stiffness", "stiffness (moment per radian)", rotation=True)
