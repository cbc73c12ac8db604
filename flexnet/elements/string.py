"""Pretensioned string or membrane strip: transverse motion in both planes."""
from __future__ import annotations

from .base import Field
from .line import LINE_FIELDS, LOSS_FACTOR, LineElement


class String(LineElement):
    """Taut string (or a membrane strip of given width, per-width values times width).

    Transverse motion only, restoring force from the tension.  The tension
    also pulls on the end nodes, which matters where an end is attached to a
    rigid body at an offset (geometric stiffness, see ``rigid_body``).
    """

    kind = "string"
    doc = "pretensioned string / membrane strip (transverse, both planes)"
    fields = (LINE_FIELDS[0], LINE_FIELDS[1]) + (
        Field("tension", "tension force", check="positive"),
        Field("mass", "mass per unit length", check="positive"),
        LOSS_FACTOR,
    )

    def behaviour_data(self):
        T, m, L = self.values["tension"], self.values["mass"], self.length
        data = (T, m * L**2 / T, None)
        return {"string_y": data, "string_z": data}

    def end_forces(self):
        f = self.values["tension"] * self.axis
        return {self.nodes[0]: f, self.nodes[1]: -f}
