"""Element families and the registry of YAML kinds.

Adding a kind (a Timoshenko beam, a dashpot) is one new module with one
:class:`~flexnet.elements.base.Element` subclass and one line here.
"""
from .beam import Beam
from .beam_column import BeamColumn
from .dashpot import Dashpot, RotationalDashpot
from .lumped import PointMass, RotaryInertia, RotationalSpring, Spring
from .rigid_body import RigidBody
from .string import String

REGISTRY = {cls.kind: cls for cls in (
    Beam, String, BeamColumn, RigidBody, PointMass, RotaryInertia, Spring, RotationalSpring,
    Dashpot, RotationalDashpot)}

__all__ = ["REGISTRY"]
