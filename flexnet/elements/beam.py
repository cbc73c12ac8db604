"""Bernoulli-Euler beam: axial (EA), torsion (GJ), bending in two planes."""
from __future__ import annotations

from .base import Field
from .line import LINE_FIELDS, LOSS_FACTOR, LineElement


class Beam(LineElement):
    """Exact Bernoulli-Euler beam.

    Bending about local z uses ``EIz`` (else ``EI``), about local y ``EIy``
    (else ``EI``).  Axial motion needs ``EA`` when it is active; torsion is
    left out when ``GJ`` is not given (a torsion-free member).
    """

    kind = "beam"
    doc = "Bernoulli-Euler beam (axial, torsion, bending in both planes)"
    fields = LINE_FIELDS + (
        Field("mass", "mass per unit length", check="positive"),
        Field("EI", "bending stiffness, both planes", required=False, check="positive"),
        Field("EIy", "bending stiffness about local y", required=False, check="positive"),
        Field("EIz", "bending stiffness about local z", required=False, check="positive"),
        Field("EA", "axial stiffness", required=False, check="positive"),
        Field("GJ", "torsional stiffness (omit for a torsion-free member)", required=False,
              check="positive"),
        Field("polar_mass", "mass polar moment of inertia per unit length (torsion)",
              required=False, check="nonnegative"),
        LOSS_FACTOR,
    )

    compression = 0.0

    def behaviour_data(self):
        v = self.values
        m, L = v["mass"], self.length
        p_of = (lambda EI: self.compression * L**2 / EI) if self.compression else (lambda EI: None)

        def bend(EI):
            return None if EI is None else (EI, m * L**4 / EI, p_of(EI))

        data = {
            "axial": None if v.get("EA") is None else (v["EA"], m * L**2 / v["EA"], None),
            "bend_z": bend(v.get("EIz", v.get("EI"))),
            "bend_y": bend(v.get("EIy", v.get("EI"))),
        }
        if v.get("GJ") is not None:
            data["torsion"] = (v["GJ"], v.get("polar_mass", 0.0) * L**2 / v["GJ"], None)
        return data
