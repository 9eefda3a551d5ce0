# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
External torque terms of :class:`attitude_sim.core.dynamics.AttitudeModel`.

Each term is an object with ``torque(t, state, inputs) -> (mx, my, mz)``: the torque in body axes
(N m) at time ``t`` (s) for the stage ``state`` (``(qx, qy, qz, qw, wx, wy, wz, ...)``, the
quaternion possibly a little off the unit sphere inside a step) and the held ``inputs``
(:class:`~attitude_sim.core.dynamics.Inputs`). The model sums them at every derivative
evaluation, so a term that depends on the attitude follows it within the step.
"""

import math

from attitude_sim.core.dynamics import symmetric_product, upper_triangle
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import _rotate_kernel


class InertialTorque:
    """
    The commanded torque ``inputs.torque_inertial``, held constant in the inertial frame.

    Body torque ``R(q)^T M_I`` with the stage attitude: rotated at every evaluation, not once
    per step, so the integrators keep their order. The rotation divides by ``|q|^2``: a stage
    quaternion off the unit sphere rotates as its direction does.
    """

    def torque(self, t, state, inputs):
        """Return ``R(q)^T inputs.torque_inertial``, N m, body axes."""
        qx, qy, qz, qw = state[:4]
        return _rotate_kernel(MATH, -qx, -qy, -qz, qw, *inputs.torque_inertial)

    def __repr__(self):
        """Return ``InertialTorque()``."""
        return 'InertialTorque()'


class GravityGradient:
    """
    The gravity-gradient torque ``3 mu / r^3 r_B × (I r_B)`` on a circular orbit.

    ``r_B = R(q)^T r_hat(t)`` is the unit position in body axes at the stage's time and
    attitude; ``I`` the whole spacecraft's inertia (wheels locked: spinning wheels do not move
    mass). The torque vanishes when a principal axis points along ``r_hat``.

    Parameters
    ----------
    orbit : attitude_sim.core.orbit.CircularOrbit
    inertia : attitude_sim.core.dynamics.Inertia

    """

    def __init__(self, orbit, inertia):
        self.orbit = orbit
        self.inertia = inertia
        self._elements = upper_triangle(inertia.tensor)
        self._scale = 3.0 * orbit.mu / orbit.radius ** 3

    def torque(self, t, state, inputs):
        """Return the gravity-gradient torque, N m, body axes."""
        qx, qy, qz, qw = state[:4]
        rx, ry, rz = _rotate_kernel(MATH, -qx, -qy, -qz, qw, *self.orbit.direction(t))
        hx, hy, hz = symmetric_product(self._elements, rx, ry, rz)
        s = self._scale
        return s * (ry * hz - rz * hy), s * (rz * hx - rx * hz), s * (rx * hy - ry * hx)

    def __repr__(self):
        """Return ``GravityGradient(orbit, inertia)``."""
        return 'GravityGradient(%r, %r)' % (self.orbit, self.inertia)


class MagneticTorque:
    """
    Magnetorquers and a residual dipole in the geomagnetic field: ``m × B_B``.

    ``m = clip(inputs.dipole) + residual`` is set by :meth:`applied_dipole` when a command is
    given (``inputs.dipole`` holds the result, held over the step); ``B_B = R(q)^T B(t, r(t))``
    with the stage's attitude and the field at the stage's time and orbit position.

    Parameters
    ----------
    orbit : attitude_sim.core.orbit.CircularOrbit
    field : attitude_sim.core.geomagnetic.TiltedDipole
    max_dipole : tuple of 3 float, optional
        Per-axis saturation of the commanded dipole, A m^2 (body axes; inf = none).
    residual_dipole : tuple of 3 float, optional
        Constant dipole of the spacecraft itself, A m^2, body axes.

    """

    def __init__(self, orbit, field, max_dipole=(math.inf,) * 3, residual_dipole=(0.0,) * 3):
        self.orbit = orbit
        self.field = field
        self.max_dipole = tuple(float(v) for v in max_dipole)
        self.residual_dipole = tuple(float(v) for v in residual_dipole)
        if len(self.max_dipole) != 3 or not all(v > 0.0 for v in self.max_dipole):
            raise ValueError('max_dipole must be 3 positive numbers (A m^2), got %r'
                             % (max_dipole,))
        if len(self.residual_dipole) != 3 or not all(map(math.isfinite, self.residual_dipole)):
            raise ValueError('residual_dipole must be 3 finite numbers (A m^2), got %r'
                             % (residual_dipole,))
        self._cached_time = None
        self._cached_field = (0.0, 0.0, 0.0)

    def applied_dipole(self, command):
        """Return ``(clip(command) + residual, saturated)``: A m^2 and which axes were clipped."""
        dipole, saturated = [], []
        for value, limit, residual in zip(command, self.max_dipole, self.residual_dipole):
            dipole.append(min(limit, max(-limit, value)) + residual)
            saturated.append(abs(value) > limit)
        return tuple(dipole), tuple(saturated)

    def field_inertial(self, t):
        """Return ``B`` at the orbit's position at ``t``, T, ECI."""
        # The stages of a step share their times (RK4: two of four): the last one is kept.
        if t != self._cached_time:
            self._cached_field = self.field.field_inertial(t, *self.orbit.position(t))
            self._cached_time = t
        return self._cached_field

    def field_body(self, t, state):
        """Return ``B_B = R(q)^T B``, T, body axes (a magnetometer's reading)."""
        qx, qy, qz, qw = state[:4]
        return _rotate_kernel(MATH, -qx, -qy, -qz, qw, *self.field_inertial(t))

    def torque(self, t, state, inputs):
        """Return ``m × B_B``, N m, body axes."""
        bx, by, bz = self.field_body(t, state)
        mx, my, mz = inputs.dipole
        return my * bz - mz * by, mz * bx - mx * bz, mx * by - my * bx

    def __repr__(self):
        """Return ``MagneticTorque(orbit, field, max_dipole, residual_dipole)``."""
        return 'MagneticTorque(%r, %r, %r, %r)' % (self.orbit, self.field, self.max_dipole,
                                                   self.residual_dipole)
