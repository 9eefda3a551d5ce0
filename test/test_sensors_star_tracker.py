# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The star tracker: error statistics against the configured covariance, frames, the Sun cone.

Truth is built independently with scipy's ``Rotation`` (scalar-last quaternions, like ours).
Statistical checks: fixed seeds, significance ``ALPHA`` = 1e-3 each (``statistics_support``).
"""

import math

from attitude_sim.core.sensors import ARCSEC, StarTracker, WARN
import numpy as np
import pytest
from scipy import stats
from scipy.spatial.transform import Rotation
from statistics_support import ALPHA, covariance_statistic, mean_statistic, upper_critical

CROSS, ABOUT = 5.0, 40.0  # arcsec, 1-sigma
BORESIGHT = np.array([1.0, 1.0, 1.0]) / math.sqrt(3.0)
MOUNTING = Rotation.from_rotvec([0.3, -0.2, 1.1])


def expected_covariance():
    # Closed form, from the parameters only: sigma_c^2 (I - u u^T) + sigma_a^2 u u^T, rad^2.
    cross, about = np.deg2rad(CROSS / 3600.0), np.deg2rad(ABOUT / 3600.0)
    outer = np.outer(BORESIGHT, BORESIGHT)
    return cross ** 2 * (np.eye(3) - outer) + about ** 2 * outer


def make_tracker(seed=1, **overrides):
    settings = {'noise_seed': seed, 'cross_boresight_noise_arcsec': CROSS,
                'about_boresight_noise_arcsec': ABOUT, 'boresight': tuple(BORESIGHT * 2.0),
                'mounting_quaternion': tuple(MOUNTING.as_quat())}
    settings.update(overrides)
    return StarTracker(**settings)


def sensor_errors(tracker, count=20000, seed=0):
    """Return the errors dtheta (sensor axes) and body-axes errors with their covariances."""
    attitudes = Rotation.random(count, random_state=seed)
    measured, body, reported, body_reported = [], [], [], []
    for q in attitudes.as_quat().tolist():
        measurement = tracker.measure(tracker.next_time_ns, tuple(q))
        q_body, covariance_body = tracker.body_attitude(measurement)
        measured.append(measurement.quaternion)
        body.append(q_body)
        reported.append(measurement.covariance)
        body_reported.append(covariance_body)
    measured, body = np.array(measured), np.array(body)
    assert np.all(measured[:, 3] >= 0.0) and np.all(body[:, 3] >= 0.0)
    errors = ((attitudes * MOUNTING).inv() * Rotation.from_quat(measured)).as_rotvec()
    body_errors = (attitudes.inv() * Rotation.from_quat(body)).as_rotvec()
    return errors, body_errors, reported, body_reported


def test_errors_have_zero_mean_and_the_configured_covariance():
    tracker = make_tracker()
    errors, body_errors, reported, body_reported = sensor_errors(tracker)
    covariance = expected_covariance()
    assert mean_statistic(errors, np.zeros(3), covariance) < upper_critical(3)
    assert covariance_statistic(errors, np.zeros(3), covariance) < upper_critical(6)
    # The published covariance is the generating one: the same matrix, every sample.
    assert len(set(reported)) == 1
    assert np.allclose(np.reshape(reported[0], (3, 3)), covariance, rtol=1e-12, atol=0)
    assert tracker.covariance == reported[0]
    # In body axes: R(q_BS) P R(q_BS)^T, and the body-axes errors have it.
    body_covariance = MOUNTING.as_matrix() @ covariance @ MOUNTING.as_matrix().T
    assert np.allclose(body_reported[0], body_covariance, rtol=1e-12, atol=1e-28)
    assert mean_statistic(body_errors, np.zeros(3), body_covariance) < upper_critical(3)
    assert covariance_statistic(body_errors, np.zeros(3), body_covariance) < upper_critical(6)


def test_variances_about_and_across_the_boresight():
    errors, _, _, _ = sensor_errors(make_tracker(seed=4), count=20000, seed=3)
    along = errors @ BORESIGHT
    across = np.linalg.norm(errors - np.outer(along, BORESIGHT), axis=1)
    # Variance about the boresight and mean square across it (2 axes), each within the
    # chi-square bounds of its degrees of freedom (N and 2N), ALPHA two-sided.
    n = len(errors)
    for values, sigma, dof in ((along, ABOUT * ARCSEC, n), (across, CROSS * ARCSEC, 2 * n)):
        statistic = np.sum(values ** 2) / sigma ** 2
        assert stats.chi2.ppf(ALPHA / 2, dof) < statistic < stats.chi2.ppf(1 - ALPHA / 2, dof)
    assert ARCSEC == math.radians(1.0 / 3600.0)


def test_noise_free_tracker_reads_the_sensor_attitude():
    tracker = make_tracker(cross_boresight_noise_arcsec=0.0, about_boresight_noise_arcsec=0.0)
    for attitude in Rotation.random(50, random_state=2):
        measured = tracker.measure(tracker.next_time_ns, tuple(attitude.as_quat().tolist()))
        truth = (attitude * MOUNTING).as_quat()
        truth = truth if truth[3] >= 0 else -truth
        assert np.allclose(measured.quaternion, truth, rtol=0, atol=1e-15)
        assert measured.covariance == (0.0,) * 9


def test_no_output_while_the_sun_is_inside_the_exclusion_cone():
    # The body spins about inertial z with a period of 61 s; the boresight (sensor z) is
    # mounted along body x; the Sun is along inertial x: the Sun-boresight angle is w t
    # (folded into [0, pi]), so the outage is |w t mod 2 pi| < 30 deg, computed here.
    rate = 2.0 * math.pi / 61.0
    mounting = Rotation.from_euler('y', 90, degrees=True)  # sensor z -> body x
    tracker = StarTracker(rate_hz=4, sun_exclusion_half_angle_deg=30.0,
                          mounting_quaternion=tuple(mounting.as_quat()))
    outputs, expected = [], []
    for _ in range(4 * 130):
        t = tracker.next_time_ns * 1e-9
        attitude = Rotation.from_rotvec([0.0, 0.0, rate * t])
        angle = math.acos(math.cos(rate * t))
        assert abs(angle - math.radians(30.0)) > 1e-6  # no instant on the boundary
        expected.append(angle >= math.radians(30.0))
        measurement = tracker.measure(tracker.next_time_ns, tuple(attitude.as_quat()),
                                      (2.0, 0.0, 0.0), False)
        outputs.append(measurement is not None)
        if measurement is None:
            status = tracker.status
            assert status.condition == 'outage' and status.level == WARN
            assert 'exclusion cone' in status.message
    assert outputs == expected
    assert 0 < expected.count(False) < len(expected)


def test_eclipse_or_no_sun_means_no_exclusion():
    tracker = StarTracker(sun_exclusion_half_angle_deg=45.0)
    assert tracker.measure(0, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0), eclipse=False) is None
    assert tracker.measure(tracker.next_time_ns, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0),
                           eclipse=True) is not None
    assert tracker.measure(tracker.next_time_ns, (0.0, 0.0, 0.0, 1.0), None) is not None
    # With the half-angle 0 there is no exclusion at all.
    tracker.set_parameters(sun_exclusion_half_angle_deg=0.0)
    assert tracker.measure(tracker.next_time_ns, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0)) \
        is not None


def test_exclusion_boundary_is_the_configured_half_angle():
    # Sun 30 deg -+ 1e-7 rad from the boresight (+z), in the x-z plane.
    tracker = StarTracker(rate_hz=1, sun_exclusion_half_angle_deg=30.0)
    for offset, visible in ((-1e-7, False), (1e-7, True), (-1e-7, False), (1e-7, True)):
        angle = math.radians(30.0) + offset
        sun = (math.sin(angle), 0.0, math.cos(angle))
        measurement = tracker.measure(tracker.next_time_ns, (0.0, 0.0, 0.0, 1.0), sun)
        assert (measurement is not None) == visible, offset


@pytest.mark.parametrize('name, value', [
    ('cross_boresight_noise_arcsec', -1.0), ('about_boresight_noise_arcsec', 1e9),
    ('boresight', (0.0, 0.0, 0.0)), ('mounting_quaternion', (0.0, 0.0, 1.0)),
    ('sun_exclusion_half_angle_deg', 91.0)])
def test_refused_parameters(name, value):
    with pytest.raises(ValueError, match=name):
        StarTracker(**{name: value})
