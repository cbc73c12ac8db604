"""Beam-column: a Bernoulli-Euler beam under constant axial load."""
from __future__ import annotations

from .base import Field
from .beam import Beam


class BeamColumn(Beam):
    """Beam under a constant axial force (``compression`` > 0 compresses).

    Bending in both planes includes the axial load exactly (P-delta term in
    the end shear); the axial and torsion behaviours are those of the beam.
    The load pushes on the end nodes (geometric stiffness through rigid-body
    offsets, see ``rigid_body``).
    """

    kind = "beam_column"
    doc = "beam under constant axial load (compression positive, tension negative)"
    fields = Beam.fields + (
        Field("compression", "axial compressive force (negative for tension)"),
    )

    def setup(self):
        self.compression = float(self.values["compression"])
        super().setup()

    def end_forces(self):
        f = self.compression * self.axis
        return {self.nodes[0]: -f, self.nodes[1]: f}
