"""What every element family provides, and the declarative field schema.

An element family is one module with one class. The class declares its YAML
``kind``, its fields (validated by the spec layer from this declaration) and
one hook, :meth:`Element.group`, that returns an object computing the exact
dynamic stiffness of *all* elements of that family at once.  The assembly only
talks to groups:

``matrices(w2)``
    stack ``(n, d, d)`` of element matrices in global coordinates for the DOFs
    in ``dofs`` (``(n, d)`` indices into the model's full DOF vector).
``count(w2)``
    Wittrick-Williams J0: number of natural frequencies of the elements with
    their connected DOFs clamped that lie strictly below ``omega``
    (``w2 = omega**2``, real).
``char(w2)``
    ``(sign, logabs)`` of the product of the elements' clamped characteristic
    functions: entire functions whose zeros are exactly those frequencies.

``w2`` is ``-s**2``: ``omega**2`` on the imaginary axis (real), complex
elsewhere.  Dimensions are the spec's own consistent units.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

# Global DOF names in the order used for every node.
DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")
TRANSLATIONS = DOF_NAMES[:3]
ROTATIONS = DOF_NAMES[3:]


@dataclass(frozen=True)
class Field:
    """One key an element accepts in the spec.

    Parameters
    ----------
    name : str
        The YAML key.
    doc : str
        One line for the spec reference.
    kind : str
        ``number``, ``node``, ``nodes``, ``vector``, ``dof``, ``inertia``,
        ``release``, ``names``.
    required : bool
        Whether the key must be present.
    check : str or None
        ``positive`` or ``nonnegative`` for numbers.
    length : int or None
        For ``nodes``: how many node names (None: 1 or 2).
    """

    name: str
    doc: str
    kind: str = "number"
    required: bool = True
    check: str | None = None
    length: int | None = None


@dataclass(frozen=True)
class Geometry:
    """What an element needs to know about the model it sits in.

    Parameters
    ----------
    coords : dict
        Node name -> coordinates (3,).
    active : tuple of str
        Active global DOF names, in model order.
    index : dict
        Node name -> position of the node in the model's node order.
    """

    coords: dict
    active: tuple
    index: dict

    def dofs(self, node: str) -> np.ndarray:
        """Indices of a node's active DOFs in the full DOF vector."""
        n = len(self.active)
        return self.index[node] * n + np.arange(n)

    def selector(self, names) -> np.ndarray:
        """(len(names), n_active) matrix picking global DOFs by name (0 if inactive)."""
        out = np.zeros((len(names), len(self.active)))
        for i, name in enumerate(names):
            if name in self.active:
                out[i, self.active.index(name)] = 1.0
        return out


class ElementError(ValueError):
    """An element's values or geometry are unusable (reported as a spec error)."""


class Element:
    """Base class of element families.

    Subclasses set ``kind``, ``fields`` and ``node_fields`` and implement
    :meth:`group`.  Instances are immutable records of one element's resolved
    values.
    """

    kind: ClassVar[str] = ""
    doc: ClassVar[str] = ""
    fields: ClassVar[tuple[Field, ...]] = ()

    def __init__(self, name: str, values: dict[str, Any], geometry: Geometry,
                 where: Any = None):
        self.name = name
        self.values = dict(values)
        self.geometry = geometry
        self.where = where  # position info for error messages (spec layer)
        self.setup()

    def setup(self) -> None:
        """Derive per-element data from values and geometry (override)."""

    @property
    def nodes(self) -> tuple[str, ...]:
        """Names of the nodes this element connects."""
        raise NotImplementedError

    def end_forces(self) -> dict[str, np.ndarray]:
        """Preload forces the element exerts on its end nodes (global, (3,)).

        Used for the geometric stiffness of preloads acting through rigid-body
        offsets.  Elements without preload return ``{}``.
        """
        return {}

    @classmethod
    def group(cls, elements: list["Element"]) -> "Group":
        """Return a :class:`Group` evaluating ``elements`` together."""
        raise NotImplementedError


class Group:
    """Evaluates a list of same-kind elements; see the module docstring."""

    dofs: np.ndarray  # (n, d) int

    def matrices(self, w2):
        raise NotImplementedError

    def count(self, w2: float) -> int:
        return 0

    def char(self, w2) -> tuple[Any, float]:
        return 1.0, 0.0

    def touched(self) -> np.ndarray:
        """(n, k, d): directions (rows, in each element's global DOF basis)
        that the elements give stiffness or inertia to."""
        raise NotImplementedError


class LumpedGroup(Group):
    """Group of elements with frequency-independent stiffness and mass.

    ``K - w2 * M`` per element; no clamped frequencies (J0 = 0).
    """

    def __init__(self, dofs, stiffness, mass):
        self.dofs = np.asarray(dofs, dtype=int).reshape(len(stiffness), -1)
        self.stiffness = np.asarray(stiffness, dtype=float)
        self.mass = np.asarray(mass, dtype=float)

    def matrices(self, w2):
        return self.stiffness - np.asarray(w2)[..., None, None] * self.mass

    def touched(self):
        # null(K^2 + M^2) = null(K) & null(M): directions with neither
        # stiffness nor inertia; normalised per element so units do not matter
        def sq(a):
            norm = np.abs(a).max(axis=(1, 2), keepdims=True)
            a = a / np.where(norm > 0, norm, 1.0)
            return a @ a
        return sq(self.stiffness) + sq(self.mass)


def rotation_matrix(x1, x2, reference=None) -> np.ndarray:
    """Rows: local x (along the member), y, z in global coordinates.

    Local z is the component of ``reference`` (default global Z, or global Y
    for a member parallel to Z) normal to the member, so a member in the
    global xy-plane has local z = global Z and bends in-plane about local z.
    """
    ex = np.asarray(x2, float) - np.asarray(x1, float)
    ex = ex / np.linalg.norm(ex)
    if reference is None:
        reference = (0.0, 0.0, 1.0) if abs(ex[2]) < 0.999 else (0.0, 1.0, 0.0)
    ref = np.asarray(reference, float)
    ez = ref - ex * (ref @ ex)
    nz = np.linalg.norm(ez)
    if nz < 1e-9 * max(np.linalg.norm(ref), 1e-300):
        raise ElementError("orientation vector is parallel to the member")
    ez = ez / nz
    ey = np.cross(ez, ex)
    return np.vstack([ex, ey, ez])
