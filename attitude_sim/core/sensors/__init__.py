# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Sensor models fed with true values: gyro, star tracker, magnetometer, sun sensor; an estimator.

No ROS here: a node passes the truth in (attitude and rates from the plant, the magnetic field,
the Sun direction and the eclipse flag from the environment models) and publishes what comes out.

- :mod:`.gyro`: Farrenkopf angle and rate random walk sampled exactly at the output rate, bias,
  scale factor, misalignment, quantization, saturation.
- :mod:`.star_tracker`: attitude of the sensor frame with noise across and about the boresight,
  published covariance = generating covariance, Sun exclusion cone.
- :mod:`.magnetometer`: field in sensor axes, white noise and bias.
- :mod:`.sun_sensor`: unit Sun vector with angular noise, field of view, eclipse.
- :mod:`.noise`: seeding (``noise_seed``, one stream per sensor keyed by its name).
- :mod:`.schedule`: sample instants ``floor(k * 1e9 / rate)`` ns, the rule that puts them on the
  plant's samples, and :class:`SensorScheduler`.
- :mod:`.faults`: stuck output, bias step, dropout over ``[start_ns, end_ns)``.
- :mod:`.base`: what the models share (truth record, parameters, status).
- :mod:`.estimator`: a multiplicative EKF (gyro propagation, attitude updates, gyro bias).

Conventions are those of ``docs/interface.md``: ``q = (x, y, z, w)`` body in inertial
(``v_I = R(q) v_B``), rates rad/s in body axes, SI units (T for the field), time in integer ns.
A sensor's frame is given by its mounting quaternion ``q_BS`` (sensor frame in body frame).
Every noise level is a 1-sigma of a stated quantity in stated units (or, for the gyro's random
walks, a density whose discretisation is written out in :mod:`.gyro`); nothing is scaled
implicitly.

Usage::

    gyro = Gyro(rate_hz=100, noise_seed=seed, angle_random_walk=1e-4, rate_random_walk=1e-6)
    tracker = StarTracker(rate_hz=4, noise_seed=seed, cross_boresight_noise_arcsec=5,
                          about_boresight_noise_arcsec=40, sun_exclusion_half_angle_deg=30)
    scheduler = SensorScheduler([gyro, tracker], plant_sample_rate=100)
    for sample in simulator.advance(until_ns):
        truth = Truth.from_sample(sample, magnetic_field=b_i, sun_direction=s_i, eclipse=dark)
        for sensor, measurement in scheduler.observe(truth):
            ...  # publish measurement (None: no output; sensor.status says why)
"""

from attitude_sim.core.sensors.base import ERROR, OK, Sensor, SensorStatus, Truth, WARN
from attitude_sim.core.sensors.estimator import AttitudeEstimator
from attitude_sim.core.sensors.faults import bias_step, dropout, Fault, FAULT_KINDS, stuck
from attitude_sim.core.sensors.gyro import (DEG_PER_HOUR_PER_SQRT_HOUR, DEG_PER_SQRT_HOUR, Gyro,
                                            GyroMeasurement, misalignment_from_rotation_vector)
from attitude_sim.core.sensors.magnetometer import Magnetometer, MagnetometerMeasurement
from attitude_sim.core.sensors.noise import sensor_key
from attitude_sim.core.sensors.schedule import (common_sample_rate, MissedSampleError,
                                                SensorScheduler)
from attitude_sim.core.sensors.star_tracker import ARCSEC, StarTracker, StarTrackerMeasurement
from attitude_sim.core.sensors.sun_sensor import SunSensor, SunSensorMeasurement

__all__ = [
    'ARCSEC', 'AttitudeEstimator', 'DEG_PER_HOUR_PER_SQRT_HOUR', 'DEG_PER_SQRT_HOUR', 'ERROR',
    'FAULT_KINDS', 'Fault', 'Gyro', 'GyroMeasurement', 'Magnetometer',
    'MagnetometerMeasurement', 'MissedSampleError', 'OK', 'Sensor', 'SensorScheduler',
    'SensorStatus', 'StarTracker', 'StarTrackerMeasurement', 'SunSensor',
    'SunSensorMeasurement', 'Truth', 'WARN', 'bias_step', 'common_sample_rate', 'dropout',
    'misalignment_from_rotation_vector', 'sensor_key', 'stuck',
]
