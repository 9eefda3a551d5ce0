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
