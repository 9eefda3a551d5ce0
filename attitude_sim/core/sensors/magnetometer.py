# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Three-axis magnetometer: the true field in sensor axes plus a constant bias and white noise.

Model
-----
With the mounting ``q_BS`` (``mounting_quaternion``), ``q_IS = q_IB (x) q_BS`` and, per axis
``i`` of the sensor frame::

    B_meas,i = (R(q_IS)^T B_I)_i + b_i + sigma_i N_i [+ fault bias_i]      N_i ~ N(0, 1)

``B_I`` is the true field at the spacecraft in inertial axes (T, from the field model),
``b`` = ``bias`` (T, constant, sensor axes), ``sigma`` = ``noise`` (T, 1-sigma per axis,
independent between axes and samples; the noise of one sample at the output rate, not a
density: a datasheet density ``d`` in T/sqrt(Hz) gives ``sigma = d sqrt(rate / 2)`` for an
output band-limited to the Nyquist frequency). No scale factor, misalignment, quantization or
saturation is modelled.

Covariance reported (``sensor_msgs/MagneticField.magnetic_field_covariance``)
--------------------------------------------------------------------------------
``diag(sigma_i^2)``, T^2, 3x3 row-major, sensor axes: the variance of the measurement about
``R(q_IS)^T B_I + b``, excluding the constant bias (systematic: a per-sample variance would
be averaged away) and injected bias steps.
"""

from typing import NamedTuple

from attitude_sim.core.sensors import base
from attitude_sim.core.sensors.base import compose, mounting, rotate_inverse, vector


class MagnetometerMeasurement(NamedTuple):
    """
    One magnetometer output.

    Attributes
    ----------
    time_ns : int
        The sample instant, ns.
    magnetic_field : tuple of 3 float
        T, sensor axes.
    covariance : tuple of 9 float
        T^2, row-major, diagonal, sensor axes.

    """

    time_ns: int
    magnetic_field: tuple
    covariance: tuple


class Magnetometer(base.Sensor):
    """
    Three-axis magnetometer; see the module for the model and the covariance.

    Parameters
    ----------
    name : str
        Default ``'magnetometer'``.
    rate_hz : float
        Output rate, Hz (default 10).
    noise_seed : int
        The run's seed.
    faults : iterable of Fault
        ``bias_step`` biases are T, sensor axes.
    **parameters
        ``noise`` (T, 1-sigma per axis; one number for all), ``bias`` (T),
        ``mounting_quaternion``; see :attr:`PARAMETERS`.

    """

    KIND = 'magnetometer'
    DRAWS = 3
    PARAMETERS = (
        vector('noise', (0.0, 0.0, 0.0), 0.0, 1e-3, 'T',
               '1-sigma white noise per sample, per sensor axis', scalar=True),
        vector('bias', (0.0, 0.0, 0.0), -1e-3, 1e-3, 'T', 'constant bias, sensor axes'),
        mounting(),
    )

    def __init__(self, name='magnetometer', rate_hz=10.0, noise_seed=0, faults=(),
                 **parameters):
        super().__init__(name, rate_hz, noise_seed, faults, **parameters)

    def _derive(self, p):
        sx, sy, sz = p['noise']
        return {'_sigma': p['noise'], '_bias': p['bias'], '_mounting': p['mounting_quaternion'],
                '_covariance': (sx * sx, 0.0, 0.0, 0.0, sy * sy, 0.0, 0.0, 0.0, sz * sz)}

    @property
    def covariance(self):
        """Return ``diag(sigma^2)`` (9 floats, T^2, sensor axes), as published."""
        return self._covariance

    def observe(self, truth):
        """Take the measurement due at ``truth.time_ns`` (attitude and magnetic field)."""
        if truth.magnetic_field is None:
            raise ValueError(f"magnetometer '{self._name}': the truth has no magnetic field")
        return self.measure(truth.time_ns, truth.quaternion, truth.magnetic_field)

    def measure(self, time_ns, quaternion, magnetic_field):
        """
        Measure at the due instant ``time_ns``.

        Parameters
        ----------
        time_ns : int
            Must be :attr:`next_time_ns`.
        quaternion : sequence of 4 float
            True ``q_IB`` at ``time_ns``, unit.
        magnetic_field : sequence of 3 float
            True field ``B_I``, T, inertial axes.

        Returns
        -------
        MagnetometerMeasurement or None
            None when a fault suppresses the output (see :attr:`status`).

        """
        n1, n2, n3 = self._begin(time_ns)
        fx, fy, fz = rotate_inverse(compose(quaternion, self._mounting), magnetic_field)
        bx, by, bz = self._bias
        sx, sy, sz = self._sigma
        ex, ey, ez = self._fault_biased(bx + sx * n1, by + sy * n2, bz + sz * n3)
        value = self._finish((fx + ex, fy + ey, fz + ez))
        if value is None:
            return None
        return MagnetometerMeasurement(time_ns, value, self._covariance)


__all__ = ['Magnetometer', 'MagnetometerMeasurement']
