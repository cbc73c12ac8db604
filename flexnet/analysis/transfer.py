"""The exact transfer function G(s) = c^T K(s)^-1 b of a port."""
from __future__ import annotations

import numpy as np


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

    def __call__(self, s):
        s_arr = np.asarray(s, dtype=complex)
        out = np.array([self._one(v) for v in s_arr.ravel()]).reshape(s_arr.shape)
        return out if out.shape else complex(out)

    def _one(self, s):
        if self.system.n == 0:
            return 0.0
        x = self.system.solve(s, self.b)
        return complex(self.c @ x)

    def at_omega(self, omega):
        """G on the imaginary axis, s = i omega (real for undamped models)."""
        return self(1j * np.asarray(omega, float))

    def residue(self, omega: float, rel: float = 1e-6) -> float:
        """Port participation of the modes at ``omega``.

        The residue of G in s^2: ``p = lim (omega^2 - w^2) G(i w)`` as
        w -> omega (for omega = 0: ``lim -w^2 G``), i.e. the sum over the
        modes at omega of (c.phi)(b.phi) / (modal mass).  Estimated from two
        evaluations symmetric in w^2, which cancels the regular part to first
        order.
        """
        if omega == 0.0:
            w = np.array([1e-4, 2e-4]) * self._scale()
            vals = -(w**2) * self.at_omega(w).real
            return float((4 * vals[0] - vals[1]) / 3)  # Richardson in w^2
        w2 = omega**2 * np.array([1 - rel, 1 + rel])
        g = self.at_omega(np.sqrt(w2)).real
        return float(np.mean((omega**2 - w2) * g))

    def _scale(self):
        from ..roots.spectrum import reference_frequency
        if not hasattr(self, "_omega_ref"):
            self._omega_ref = reference_frequency(self.system)
        return self._omega_ref
