"""Rigid body: mass and inertia at a reference node, with attached nodes.

Attached nodes move with the body (u_a = u_c + theta x r, theta_a = theta_c);
the model turns that into constraints.  Preloads that element ends exert at
attached nodes (string tension, beam-column thrust) add a geometric stiffness
to the body's rotations: a constant force F at offset r does second-order
work -F . (theta x (theta x r)) / 2, i.e. stiffness (F.r) I - (F r^T + r F^T)/2.
"""
from __future__ import annotations

import numpy as np

from .base import DOF_NAMES, Element, Field, LumpedGroup


def preload_stiffness(forces_offsets) -> np.ndarray:
    """Rotational geometric stiffness (3, 3) of preload forces at offsets."""
    k = np.zeros((3, 3))
    for f, r in forces_offsets:
        f, r = np.asarray(f, float), np.asarray(r, float)
        k += (f @ r) * np.eye(3) - 0.5 * (np.outer(f, r) + np.outer(r, f))
    return k


class RigidBody(Element):
    """Rigid body with reference node at its centre of mass."""

    kind = "rigid_body"
    doc = "rigid body: mass, inertia about its centre (node), attached nodes move with it"
    fields = (
        Field("node", "reference node at the centre of mass", kind="node"),
        Field("mass", "mass", check="nonnegative"),
        Field("inertia", "inertia about the centre: number (isotropic), [Ixx, Iyy, Izz], "
              "a 3x3 tensor, {sphere: R}, {shell: R} or {box: [a, b, c]}", kind="inertia",
              required=False),
        Field("attach", "nodes rigidly attached to the body (offsets from coordinates)",
              kind="names", required=False),
    )

    @property
    def nodes(self):
        return (self.values["node"],)

    @property
    def attached(self):
        return tuple(self.values.get("attach") or ())

    def setup(self):
        m = self.values["mass"]
        inertia = np.asarray(self.values.get("inertia", np.zeros((3, 3))), float)
        mass6 = np.zeros((6, 6))
        mass6[:3, :3] = m * np.eye(3)
        mass6[3:, 3:] = inertia
        geo6 = np.zeros((6, 6))
        centre = np.asarray(self.geometry.coords[self.values["node"]], float)
        preloads = self.values.get("_preloads", {})
        geo6[3:, 3:] = preload_stiffness(
            (f, np.asarray(self.geometry.coords[n], float) - centre) for n, f in preloads.items())
        sel = self.geometry.selector(DOF_NAMES)
        self.mass_matrix = sel.T @ mass6 @ sel
        self.geometric_stiffness = sel.T @ geo6 @ sel

    @classmethod
    def group(cls, elements):
        geo = elements[0].geometry
        return LumpedGroup([geo.dofs(e.nodes[0]) for e in elements],
                           [e.geometric_stiffness for e in elements],
                           [e.mass_matrix for e in elements])
