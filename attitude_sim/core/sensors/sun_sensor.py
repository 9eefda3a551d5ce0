# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Sun sensor: the unit Sun vector in sensor axes with angular noise, a field of view, eclipses.

Model
-----
With the mounting ``q_BS`` (``mounting_quaternion``) and ``q_IS = q_IB (x) q_BS``, the true
direction ``s = R(q_IS)^T s_I / |s_I|`` (sensor axes) is turned by a small rotation::

    s_meas = R(exp(delta / 2)) s,   delta = sigma (N1 e1 + N2 e2) [+ fault bias]

``(e1, e2, s)`` is a right-handed orthonormal triad
(:func:`~attitude_sim.core.sensors.base.perpendicular_basis`), ``sigma`` = ``angular_noise``
(rad, 1-sigma about each of the two axes across the line of sight), ``N1, N2 ~ N(0, 1)``: the
angle between ``s_meas`` and ``s`` is Rayleigh-distributed with scale ``sigma``, in a uniformly
random direction. A fault bias is a rotation vector (rad, sensor axes; its component along
``s`` does nothing).

Outages
-------
No output in eclipse (or with no Sun direction given), nor while the true direction is more than
``fov_half_angle_deg`` from the ``boresight`` (a cone; 180: no limit).

Covariance
----------
:attr:`SunSensorMeasurement.covariance` is ``sigma^2 (I - s_meas s_meas^T)`` (3x3 row-major,
sensor axes, dimensionless): the first-order covariance of the unit vector, of rank 2 (no error
along the line of sight). ``geometry_msgs/Vector3Stamped`` carries no covariance; a node
publishes the vector and states ``angular_noise`` in its parameters.
"""

import math
from typing import NamedTuple

from attitude_sim.core.rotations._dispatch import MATH
from attitude_sim.core.rotations.quaternion import _rotate_kernel
from attitude_sim.core.sensors import base
from attitude_sim.core.sensors.base import (compose, number, perpendicular_basis,
                                            rotate_inverse, rotation_vector_quaternion)


class SunSensorMeasurement(NamedTuple):
    """
    One sun sensor output.

    Attributes
    ----------
    time_ns : int
        The sample instant, ns.
    direction : tuple of 3 float
        Unit vector towards the Sun, sensor axes.
    covariance : tuple of 9 float
        ``sigma^2 (I - s s^T)``, row-major, sensor axes (see the module).

    """

    time_ns: int
    direction: tuple
    covariance: tuple


class SunSensor(base.Sensor):
    """
    Two-axis (vector) sun sensor; see the module for the model, outages and covariance.

    Parameters
    ----------
    name : str
        Default ``'sun_sensor'``.
    rate_hz : float
        Output rate, Hz (default 10).
    noise_seed : int
        The run's seed.
    faults : iterable of Fault
        ``bias_step`` biases are rotation vectors, rad, sensor axes.
    **parameters
        ``angular_noise`` (rad), ``fov_half_angle_deg``, ``boresight``,
        ``mounting_quaternion``; see :attr:`PARAMETERS`.

    """

    KIND = 'sun_sensor'
    DRAWS = 2
    PARAMETERS = (
        number('angular_noise', 0.0, 0.0, 0.5, 'rad',
               '1-sigma about each axis across the line of sight'),
        number('fov_half_angle_deg', 60.0, 0.0, 180.0, 'deg',
               'field of view: cone half-angle about the boresight; 180: no limit'),
        *base.pointing('boresight axis, sensor axes'),
    )

    def __init__(self, name='sun_sensor', rate_hz=10.0, noise_seed=0, faults=(), **parameters):
        super().__init__(name, rate_hz, noise_seed, faults, **parameters)

    def _derive(self, p):
        half_angle = p['fov_half_angle_deg']
        return {'_sigma': p['angular_noise'], '_boresight': p['boresight'],
                '_mounting': p['mounting_quaternion'],
                '_fov_cos': None if half_angle >= 180.0 else math.cos(math.radians(half_angle))}

    def observe(self, truth):
        """Take the measurement due at ``truth.time_ns`` (attitude, Sun direction, eclipse)."""
        return self.measure(truth.time_ns, truth.quaternion, truth.sun_direction, truth.eclipse)

    def measure(self, time_ns, quaternion, sun_direction, eclipse=False):
        """
        Measure at the due instant ``time_ns``.

        Parameters
        ----------
        time_ns : int
            Must be :attr:`next_time_ns`.
        quaternion : sequence of 4 float
            True ``q_IB`` at ``time_ns``, unit.
        sun_direction : sequence of 3 float or None
            Spacecraft-to-Sun direction, inertial axes, any non-zero length; None: no Sun.
        eclipse : bool
            The Sun is hidden: no output.

        Returns
        -------
        SunSensorMeasurement or None
            None in an outage or when a fault suppresses the output (see :attr:`status`).

        """
        n1, n2 = self._begin(time_ns)
        if eclipse or sun_direction is None:
            value = self._finish(None, 'eclipse' if eclipse else 'no Sun direction given')
        else:
            value = self._direction(n1, n2, quaternion, sun_direction)
        if value is None:
            return None
        mx, my, mz = value
        v = self._sigma * self._sigma
        covariance = (v * (1.0 - mx * mx), -v * mx * my, -v * mx * mz,
                      -v * my * mx, v * (1.0 - my * my), -v * my * mz,
                      -v * mz * mx, -v * mz * my, v * (1.0 - mz * mz))
        return SunSensorMeasurement(time_ns, value, covariance)

    def _direction(self, n1, n2, quaternion, sun_direction):
        """Measure the direction with the deviates ``n1, n2``, check the field of view, finish."""
        sx, sy, sz = rotate_inverse(compose(quaternion, self._mounting), sun_direction)
        scale = 1.0 / math.hypot(sx, sy, sz)
        sx, sy, sz = sx * scale, sy * scale, sz * scale
        outage = None
        if self._fov_cos is not None:
            ux, uy, uz = self._boresight
            cosine = sx * ux + sy * uy + sz * uz
            if cosine < self._fov_cos:
                outage = 'Sun %.3f deg from the boresight, outside the field of view' % (
                    math.degrees(math.acos(max(-1.0, min(1.0, cosine)))))
        (ax, ay, az), (bx, by, bz) = perpendicular_basis(sx, sy, sz)
        sigma = self._sigma
        a, b = sigma * n1, sigma * n2
        dx, dy, dz = a * ax + b * bx, a * ay + b * by, a * az + b * bz
        dx, dy, dz = self._fault_biased(dx, dy, dz)
        return self._finish(_rotate_kernel(MATH, *rotation_vector_quaternion(dx, dy, dz),
                                           sx, sy, sz), outage)


__all__ = ['SunSensor', 'SunSensorMeasurement']
