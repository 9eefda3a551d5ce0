# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The MEKF on a tumbling torque-free body: convergence of attitude and gyro bias, consistency.

Truth: the simulator (RK4, 10 ms, diag(4, 7, 9) kg m^2, tumbling at |w| = 0.11 rad/s). Sensors:
gyro at 100 Hz (ARW 5e-5 rad/sqrt(s), RRW 1e-6 rad/s^(3/2), constant bias up to 3e-4 rad/s =
62 deg/h), star tracker at 4 Hz (5 and 40 arcsec, tilted mounting). Bounds, for every star
tracker update from 60 s to 120 s:

- each axis of the attitude error within 4.5 sigma of the filter's own covariance, and the error
  angle below 60 arcsec;
- each axis of the bias error within 4.5 sigma, and below 3e-5 rad/s (a tenth of the initial
  error);
- the mean attitude NEES over the window between 1.5 and 6 (3 for a consistent filter; the
  samples are correlated, so this is a sanity bound, not a chi-square test).
"""

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.rotations import quaternion_relative, quaternion_to_rotation_vector
from attitude_sim.core.sensors import (ARCSEC, AttitudeEstimator, Gyro, SensorScheduler,
                                       StarTracker, Truth)
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
import numpy as np


def test_mekf_converges_on_a_tumbling_body():
    config = SimulatorConfig(Inertia.from_values((4.0, 7.0, 9.0)), (0.0, 0.0, 0.0, 1.0),
                             (0.1, 0.02, -0.05), 10_000_000, 'rk4', 100.0)
    simulator = AttitudeSimulator(config)
    gyro = Gyro(rate_hz=100, noise_seed=7, angle_random_walk=5e-5, rate_random_walk=1e-6,
                bias=(2e-4, -1e-4, 3e-4))
    tracker = StarTracker(rate_hz=4, noise_seed=7, cross_boresight_noise_arcsec=5.0,
                          about_boresight_noise_arcsec=40.0,
                          mounting_quaternion=(0.2, -0.1, 0.3, 0.9))
    scheduler = SensorScheduler([gyro, tracker], plant_sample_rate=100)
    estimator = AttitudeEstimator.for_gyro(gyro, initial_bias_std=1e-3)
    checks = []
    for sample in simulator.advance(120 * 10**9):
        for sensor, measurement in scheduler.observe(Truth.from_sample(sample)):
            if sensor is gyro:
                estimator.propagate(measurement.time_ns, measurement.angular_velocity)
                continue
            estimator.update(measurement.time_ns, *tracker.body_attitude(measurement))
            if sample.time_ns >= 60 * 10**9:
                attitude_error = quaternion_to_rotation_vector(quaternion_relative(
                    np.array(estimator.quaternion), np.array(sample.quaternion)))
                bias_error = np.array(gyro.true_bias) - estimator.bias
                covariance = estimator.covariance
                checks.append((attitude_error, bias_error, covariance))
    assert len(checks) == 241
    attitude_errors = np.array([c[0] for c in checks])
    bias_errors = np.array([c[1] for c in checks])
    sigmas = np.array([np.sqrt(np.diag(c[2])) for c in checks])
    assert np.all(np.abs(attitude_errors) < 4.5 * sigmas[:, :3])
    assert np.all(np.linalg.norm(attitude_errors, axis=1) < 60 * ARCSEC)
    assert np.all(np.abs(bias_errors) < 4.5 * sigmas[:, 3:])
    assert np.all(np.abs(bias_errors) < 3e-5)
    nees = [e @ np.linalg.solve(c[:3, :3], e) for e, _, c in checks]
    assert 1.5 < np.mean(nees) < 6.0


def test_an_update_later_than_the_estimate_propagates_with_the_last_rate_first():
    estimator = AttitudeEstimator(0.0, 0.0, initial_quaternion=(0.0, 0.0, 0.0, 1.0),
                                  initial_attitude_std=1e-3)
    estimator.propagate(0, (0.0, 0.0, 0.1))
    estimator.propagate(1_000_000_000, (0.0, 0.0, 0.1))  # 1 s at 0.1 rad/s about z
    # A measurement equal to the propagated truth (0.2 rad after 2 s) changes nothing.
    truth = (0.0, 0.0, np.sin(0.1), np.cos(0.1))
    estimator.update(2_000_000_000, truth, np.eye(3) * 1e-6)
    assert np.allclose(estimator.quaternion, truth, atol=1e-12)
    assert estimator.time_ns == 2_000_000_000


def test_covariance_propagation_without_rotation_matches_the_closed_form():
    # With w = 0 the error dynamics are d dtheta/dt = -dbeta - eta_v, d dbeta/dt = eta_u, whose
    # covariance from P(0) = diag(0, s^2 I) is, per axis, exactly
    # P_tt = sv^2 T + su^2 T^3 / 3 + s^2 T^2, P_tb = -su^2 T^2 / 2 - s^2 T, P_bb = su^2 T + s^2.
    sv, su, s = 1e-4, 1e-5, 1e-3
    estimator = AttitudeEstimator(sv, su, initial_bias_std=s,
                                  initial_quaternion=(0.0, 0.0, 0.0, 1.0), initial_attitude_std=0)
    for k in range(501):
        estimator.propagate(k * 20_000_000, (0.0, 0.0, 0.0))
    t = 10.0
    p = estimator.covariance
    expected = np.array([[sv ** 2 * t + su ** 2 * t ** 3 / 3 + s ** 2 * t ** 2,
                          -su ** 2 * t ** 2 / 2 - s ** 2 * t],
                         [-su ** 2 * t ** 2 / 2 - s ** 2 * t, su ** 2 * t + s ** 2]])
    assert np.allclose(p[0::3, 0::3], expected, rtol=1e-12, atol=0)
    assert np.allclose(p, np.kron(expected, np.eye(3)), rtol=0, atol=1e-18)
