"""The exact transfer function G(s) = c^T K(s)^-1 b of a port."""
from __future__ import annotations

import numpy as np

from ..assembly import POLE_MARGIN


class TransferFunction:
    """Exact, transcendental G(s) of a port, callable at any complex ``s``.

    Parameters
    ----------
    model : flexnet.model.Model
    port : str, optional
        Port name (default: the spec's first).

    Examples
    --------
    >>> G = TransferFunction(model, "hub")     # doctest: +SKIP
    >>> G(0.5j), G([1j, 2j])                    # doctest: +SKIP
    """

    def __init__(self, model, port=None, system=None):
        self.port = model.port(port)
        self.system = system or model.system()
        self.b = self.system.reduce(self.port.actuator)
        self.c = self.system.reduce(self.port.sensor)
        self._variants = {}

    def __call__(self, s):
        s_arr = np.asarray(s, dtype=complex)
        out = np.array([self._one(v) for v in s_arr.ravel()]).reshape(s_arr.shape)
        return out if out.shape else complex(out)

    def _one(self, s):
        if self.system.n == 0:
            return 0.0
        w = abs(s)
        if w > 0 and abs(s.real) <= POLE_MARGIN * w:
            # next to a member's own frequency K^-1 b loses ~ eps / distance:
            # evaluate on the variant with that member split
            variant = self.system.split_near(w, w)
            if variant is not None:
                return self._variant(variant)._one(s)
        x = self.system.solve(s, self.b)
        return complex(self.c @ x)

    def at_omega(self, omega):
        """G on the imaginary axis, s = i omega (real for undamped models)."""
        return self(1j * np.asarray(omega, float))

    def residue(self, omega: float, multiplicity: int = 1) -> float:
        """Port participation of the modes at ``omega``.

        The residue of G in s^2, ``p = lim (omega^2 - w^2) G(i w)`` as
        w -> omega, i.e. the sum over the modes at omega of (c.phi)(b.phi) /
        (modal mass): from the null space Q of K(omega) and the modal mass
        M = -Q^T K' Q, ``p = (c Q) M^-1 (Q^T b)`` (on the split variant next
        to a member's own frequency).  At omega = 0 (rigid modes, where K(0)
        may have no null space to speak of through constraint elimination)
        ``lim -w^2 G`` by Richardson extrapolation in w^2.
        """
        if omega == 0.0:
            w = np.array([1e-4, 2e-4]) * self._scale()
            vals = -(w**2) * self.at_omega(w).real
            return float((4 * vals[0] - vals[1]) / 3)  # Richardson in w^2
        if self.system.n == 0:
            return 0.0
        tf = self._variant(self.system.split_near(omega, omega))
        Q, M = tf.system.null_basis(omega, multiplicity)
        return float((tf.c @ Q) @ np.linalg.solve(M, Q.T @ tf.b))

    def _variant(self, system):
        """The transfer function evaluated on a split variant (self if None)."""
        if system is None:
            return self
        if system not in self._variants:
            self._variants[system] = TransferFunction(system.model, self.port.name, system=system)
        return self._variants[system]

    def _scale(self):
        from ..roots.spectrum import reference_frequency
        if not hasattr(self, "_omega_ref"):
            self._omega_ref = reference_frequency(self.system)
        return self._omega_ref
