# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Magnetometer and sun sensor: error statistics against their parameters, frames, outages.

Truth from scipy's ``Rotation``; statistical checks with fixed seeds at ``ALPHA`` = 1e-3 each.
"""

import math

from attitude_sim.core.sensors import Magnetometer, SunSensor, Truth, WARN
import numpy as np
import pytest
from scipy import stats
from scipy.spatial.transform import Rotation
from statistics_support import ALPHA, covariance_statistic, mean_statistic, upper_critical

MOUNTING = Rotation.from_rotvec([-0.4, 0.9, 0.2])


def test_magnetometer_minus_true_field_has_the_configured_statistics():
    sigma = np.array([1e-7, 2e-7, 5e-8])        # T
    bias = np.array([1e-6, -2e-6, 5e-7])        # T
    magnetometer = Magnetometer(noise_seed=3, noise=tuple(sigma), bias=tuple(bias),
                                mounting_quaternion=tuple(MOUNTING.as_quat()))
    count = 20000
    rng = np.random.default_rng(8)
    attitudes = Rotation.random(count, random_state=4)
    fields = rng.normal(scale=3e-5, size=(count, 3))  # T, inertial axes
    measured = []
    for q, field in zip(attitudes.as_quat().tolist(), fields.tolist()):
        measurement = magnetometer.measure(magnetometer.next_time_ns, tuple(q), tuple(field))
        measured.append(measurement.magnetic_field)
        assert measurement.covariance == tuple(np.diag(sigma ** 2).ravel())
    truth = (attitudes * MOUNTING).inv().apply(fields)  # R(q_IS)^T B_I
    residuals = np.array(measured) - truth
    covariance = np.diag(sigma ** 2)
    assert mean_statistic(residuals, bias, covariance) < upper_critical(3)
    assert covariance_statistic(residuals, bias, covariance) < upper_critical(6)


def test_magnetometer_noise_may_be_one_number_and_needs_a_field():
    magnetometer = Magnetometer(noise=2e-7)
    assert magnetometer.parameters['noise'] == (2e-7, 2e-7, 2e-7)
    with pytest.raises(ValueError, match='magnetic field'):
        magnetometer.observe(Truth(0, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0)))
    with pytest.raises(ValueError, match='noise'):
        Magnetometer(noise=(-1e-7, 0.0, 0.0))


def tangent_components(true_directions, measured):
    """Return the error rotation s_true x s_meas in a right-handed basis (e1, e2) across s."""
    cross = np.cross(true_directions, measured)
    helper = np.where(np.abs(true_directions[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = np.cross(true_directions, helper)
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(true_directions, e1)
    return np.stack([np.einsum('ij,ij->i', cross, e1), np.einsum('ij,ij->i', cross, e2)], 1)


def test_sun_sensor_angular_error_is_isotropic_with_the_configured_sigma():
    sigma = 2e-3  # rad
    sensor = SunSensor(noise_seed=6, angular_noise=sigma, fov_half_angle_deg=180.0,
                       mounting_quaternion=tuple(MOUNTING.as_quat()))
    count = 20000
    attitudes = Rotation.random(count, random_state=9)
    suns = np.random.default_rng(3).normal(size=(count, 3)) * 1.5e11  # any length
    measured, reported = [], []
    for q, sun in zip(attitudes.as_quat().tolist(), suns.tolist()):
        measurement = sensor.measure(sensor.next_time_ns, tuple(q), tuple(sun))
        measured.append(measurement.direction)
        reported.append(measurement.covariance)
    measured = np.array(measured)
    truth = (attitudes * MOUNTING).inv().apply(suns)
    truth /= np.linalg.norm(truth, axis=1)[:, None]
    assert np.allclose(np.linalg.norm(measured, axis=1), 1.0, rtol=0, atol=1e-15)
    # The error is a rotation across the line of sight: 2 components, each N(0, sigma^2),
    # independent (sin(angle) = angle to 1e-6 relative at these sizes).
    components = tangent_components(truth, measured)
    covariance = np.eye(2) * sigma ** 2
    assert mean_statistic(components, np.zeros(2), covariance) < upper_critical(2)
    assert covariance_statistic(components, np.zeros(2), covariance) < upper_critical(3)
    angles = np.arccos(np.clip(np.einsum('ij,ij->i', truth, measured), -1, 1))
    statistic = np.sum(angles ** 2) / sigma ** 2  # Rayleigh: chi-square with 2N dof
    assert stats.chi2.ppf(ALPHA / 2, 2 * count) < statistic < \
        stats.chi2.ppf(1 - ALPHA / 2, 2 * count)
    # Reported: sigma^2 (I - s s^T) at the measured direction.
    s = measured[-1]
    assert np.allclose(np.reshape(reported[-1], (3, 3)), sigma ** 2 * (np.eye(3) - np.outer(s, s)),
                       rtol=0, atol=1e-20)


def test_sun_sensor_field_of_view_and_eclipse():
    # Body spins about inertial z (period 50 s), boresight = sensor z mounted along body x,
    # Sun along inertial x: the Sun is w t (folded) from the boresight; FOV half-angle 60 deg.
    rate = 2.0 * math.pi / 50.0
    mounting = Rotation.from_euler('y', 90, degrees=True)
    sensor = SunSensor(rate_hz=10, fov_half_angle_deg=60.0,
                       mounting_quaternion=tuple(mounting.as_quat()))
    eclipse = (12_000_000_000, 17_500_000_000)  # [start, end) ns
    for _ in range(10 * 60):
        time_ns = sensor.next_time_ns
        angle = math.acos(math.cos(rate * time_ns * 1e-9))
        assert abs(angle - math.radians(60.0)) > 1e-6
        dark = eclipse[0] <= time_ns < eclipse[1]
        attitude = Rotation.from_rotvec([0.0, 0.0, rate * time_ns * 1e-9])
        measurement = sensor.measure(time_ns, tuple(attitude.as_quat()), (1.0, 0.0, 0.0), dark)
        visible = angle <= math.radians(60.0) and not dark
        assert (measurement is not None) == visible, time_ns
        if visible:
            truth = (attitude * mounting).inv().apply([1.0, 0.0, 0.0])
            assert np.allclose(measurement.direction, truth, rtol=0, atol=1e-15)
        else:
            status = sensor.status
            assert status.condition == 'outage' and status.level == WARN
            assert ('eclipse' if dark else 'field of view') in status.message
