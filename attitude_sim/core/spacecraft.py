# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The spacecraft inside the plant: which model a configuration describes, and what it reports.

:class:`Spacecraft` turns the optional parts of a
:class:`~attitude_sim.core.simulator.SimulatorConfig` into the terms and effectors of one
:class:`~attitude_sim.core.dynamics.AttitudeModel` (each part off unless configured):

- ``wheels``: :class:`~attitude_sim.core.wheels.ReactionWheels`, the state grows by their speeds;
- ``orbit``: a :class:`~attitude_sim.core.orbit.CircularOrbit` (the inertial frame is then
  ECI); with it ``gravity_gradient`` adds :class:`~attitude_sim.core.torques.GravityGradient`,
  and ``magnetic_field`` (a :class:`~attitude_sim.core.geomagnetic.TiltedDipole`) gives the
  field at the spacecraft, with :class:`~attitude_sim.core.torques.MagneticTorque` as a term
  when magnetorquers (``max_dipole``) or a non-zero ``residual_dipole`` are configured.

:meth:`Spacecraft.outputs` reports, for one state and the held inputs, the quantities a sample
carries beyond the rigid body (wheel torques and flags, orbit position, field, torques).
"""

import math

from attitude_sim.core.dynamics import AttitudeModel
from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import _rotate_kernel
from attitude_sim.core.torques import GravityGradient, InertialTorque, MagneticTorque
from attitude_sim.core.wheels import ReactionWheels


class Spacecraft:
    """
    The model of a configuration (one with the inertial-torque term too) and its outputs.

    Attributes
    ----------
    model : AttitudeModel
        Body torque commands only.
    model_with_inertial_torque : AttitudeModel
        The same plus :class:`~attitude_sim.core.torques.InertialTorque`.
    wheels : ReactionWheels or None
    orbit : CircularOrbit or None
    gravity_gradient : GravityGradient or None
    magnetic : MagneticTorque or None
        The field at the spacecraft (and the magnetorquers, if any).
    has_magnetorquers : bool

    Raises
    ------
    ValueError
        For parts that need an orbit without one, or initial wheel speeds of the wrong count.

    """

    def __init__(self, config):
        inertia = config.inertia
        self.wheels = ReactionWheels(config.wheels) if config.wheels else None
        speeds = tuple(float(v) for v in config.initial_wheel_speeds) or \
            (0.0,) * len(config.wheels)
        if len(speeds) != len(config.wheels):
            raise ValueError('initial_wheel_speeds has %d values for %d wheels'
                             % (len(speeds), len(config.wheels)))
        self.initial_wheel_speeds = speeds
        self.orbit = config.orbit
        if self.orbit is None and (config.gravity_gradient or config.magnetic_field is not None):
            raise ValueError('gravity_gradient and magnetic_field need an orbit')
        self.gravity_gradient = GravityGradient(self.orbit, inertia) \
            if config.gravity_gradient else None
        self.has_magnetorquers = config.max_dipole is not None
        self.magnetic = None
        if config.magnetic_field is not None:
            self.magnetic = MagneticTorque(
                self.orbit, config.magnetic_field,
                config.max_dipole if self.has_magnetorquers else (math.inf,) * 3,
                config.residual_dipole)
        elif self.has_magnetorquers or any(config.residual_dipole):
            raise ValueError('magnetorquers and a residual dipole need a magnetic_field')
        torques = tuple(term for term in (self.gravity_gradient, self._magnetic_term(config))
                        if term is not None)
        effectors = (self.wheels,) if self.wheels is not None else ()
        self.model = AttitudeModel(inertia, torques, effectors)
        self.model_with_inertial_torque = self.model.with_torques(InertialTorque())

    def _magnetic_term(self, config):
        if self.magnetic is not None and (self.has_magnetorquers or any(config.residual_dipole)):
            return self.magnetic
        return None

    def outputs(self, t, state, inputs):
        """
        Return the sample fields beyond the rigid body for ``state`` at ``t`` (s).

        Returns
        -------
        dict
            ``wheel_speeds``, ``wheel_torques`` (on each wheel after saturation, the speed limit
            and friction, N m), ``wheel_saturated``, ``wheel_speed_limited``, ``wheel_momentum``
            (their share of ``H_I``, N m s, inertial axes); ``position``, ``velocity`` (ECI, m,
            m/s), ``attitude_lvlh``; ``magnetic_field`` (body axes, T), ``dipole`` (applied,
            A m^2); ``gravity_gradient_torque``, ``magnetic_torque`` (N m, body axes) — each
            only for the parts configured.

        """
        values = {}
        qx, qy, qz, qw = state[:4]
        if self.wheels is not None:
            speeds = state[7:7 + self.wheels.size]
            torques, limited, _ = self.wheels.applied_torques(speeds, inputs.wheel_torques)
            values.update(
                wheel_speeds=speeds, wheel_torques=tuple(torques),
                wheel_saturated=self.wheels.saturated(inputs.wheel_torques),
                wheel_speed_limited=tuple(limited),
                wheel_momentum=_rotate_kernel(MATH, qx, qy, qz, qw, *self.wheels.momentum(speeds)))
        if self.orbit is not None:
            values.update(position=self.orbit.position(t), velocity=self.orbit.velocity(t),
                          attitude_lvlh=self.orbit.attitude_in_lvlh(state[:4], t))
        if self.gravity_gradient is not None:
            values['gravity_gradient_torque'] = self.gravity_gradient.torque(t, state, inputs)
        if self.magnetic is not None:
            values['magnetic_field'] = self.magnetic.field_body(t, state)
            if self._magnetic_term_active():
                values['dipole'] = inputs.dipole
                values['magnetic_torque'] = self.magnetic.torque(t, state, inputs)
        return values

    def _magnetic_term_active(self):
        return self.magnetic in self.model.torques
