# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The gyro model against closed forms: Allan variance, Farrenkopf white part, bits of truth.

Statistical checks use fixed seeds and a significance of ``ALPHA`` = 1e-3 per check (see
``statistics_support``): a correct model fails a given check for one seed in a thousand.
"""

import math
import struct

from attitude_sim.core.sensors import (bias_step, DEG_PER_HOUR_PER_SQRT_HOUR, DEG_PER_SQRT_HOUR,
                                       Gyro, misalignment_from_rotation_vector)
from attitude_sim.core.sensors.gyro import farrenkopf_white_variance
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from statistics_support import (covariance_statistic, edf_random_walk_fm, edf_white_fm,
                                mean_statistic, overlapping_allan_variance, upper_critical,
                                variance_interval)

ARW = 5e-5   # rad/sqrt(s), 0.17 deg/sqrt(h)
RRW = 5e-6   # rad/s^(3/2): crossover sqrt(3) ARW / RRW = 17 s, so both slopes are visible


def bits(values):
    return struct.pack(f'{len(values)}d', *values)


def allan_record():
    """8 h of a static 20 Hz gyro (576 000 samples, 3 axes), vectorised."""
    gyro = Gyro(rate_hz=20, noise_seed=2026, angle_random_walk=ARW, rate_random_walk=RRW)
    _, rates, _ = gyro.measure_batch(np.zeros((8 * 3600 * 20, 3)))
    return rates


def theory_avar(tau):
    # Exact for interval averages of white FM plus random-walk FM (see the gyro module).
    return ARW ** 2 / tau + RRW ** 2 * tau / 3.0


@pytest.fixture(scope='module')
def record():
    return allan_record()


def pooled_interval(record, m, edf):
    """Allan variance pooled over the 3 independent axes, with its chi-square interval."""
    estimate = overlapping_allan_variance(record, 0.05, m).mean()
    return estimate, variance_interval(estimate, 3.0 * edf(record.shape[0] + 1, m))


def test_allan_deviation_at_one_second_recovers_the_arw(record):
    # tau = 1 s: white FM dominates (the random walk adds 0.3 %, in the closed form); edf of
    # the overlapping estimator for white FM, ~43 000 per axis: the interval is +-0.5 %.
    estimate, (low, high) = pooled_interval(record, 20, edf_white_fm)
    assert low <= theory_avar(1.0) <= high, (estimate, low, high)
    assert math.sqrt(estimate) == pytest.approx(ARW, rel=0.01)


def test_allan_deviation_slopes_are_minus_and_plus_one_half(record):
    # Short tau (0.5 s to 5 s): slope -1/2 (ARW); long tau (100 s to 1000 s): +1/2 (RRW). Each
    # Allan variance is tested against the closed form in its chi-square interval (white-FM
    # edf at short, random-walk-FM edf at long tau), and the measured slope's interval, from
    # the two intervals, must contain the closed form's slope, which is within 0.02 of -1/2
    # and +1/2 there.
    for (m1, m2, edf, nominal) in ((10, 100, edf_white_fm, -0.5),
                                   (2000, 20000, edf_random_walk_fm, 0.5)):
        tau1, tau2 = m1 * 0.05, m2 * 0.05
        (_, (low1, high1)), (_, (low2, high2)) = (pooled_interval(record, m, edf)
                                                  for m in (m1, m2))
        assert low1 <= theory_avar(tau1) <= high1 and low2 <= theory_avar(tau2) <= high2
        theory_slope = 0.5 * math.log(theory_avar(tau2) / theory_avar(tau1)) / math.log(10.0)
        assert abs(theory_slope - nominal) < 0.02
        slope_low = 0.5 * math.log(low2 / high1) / math.log(10.0)
        slope_high = 0.5 * math.log(high2 / low1) / math.log(10.0)
        assert slope_low <= theory_slope <= slope_high, (slope_low, slope_high)
        assert slope_high - slope_low < 0.45  # and the interval says which slope it is


def test_rate_random_walk_scales_with_the_square_root_of_time():
    # The bias after T s is N(0, RRW^2 T) per axis: 400 gyros (1200 independent walks), each
    # 1000 samples at 10 Hz.
    finals = []
    for seed in range(400):
        gyro = Gyro(rate_hz=10, noise_seed=seed, rate_random_walk=1e-3)
        gyro.measure_batch(np.zeros((1000, 3)))
        finals.append(gyro.true_bias)
    # 1000 samples end at t = 99.9 s; the walk starts one period before t = 0: 100 s.
    variance = np.diag(np.full(3, 1e-6 * 100.0))
    assert mean_statistic(finals, np.zeros(3), variance) < upper_critical(3)
    assert covariance_statistic(finals, np.zeros(3), variance) < upper_critical(6)


def test_white_part_has_the_farrenkopf_variance_and_is_reported():
    # sigma_v^2 / dt and sigma_u^2 dt / 12 made equal (dt = 0.5 s), so a missing 1/12 term, or
    # a bias taken at one end of the interval instead of the mean of both, fails.
    sigma_u, dt = 2e-3, 0.5
    sigma_v = sigma_u * dt / math.sqrt(12.0)
    gyro = Gyro(rate_hz=1.0 / dt, noise_seed=11, angle_random_walk=sigma_v,
                rate_random_walk=sigma_u, bias=(1e-3, -2e-3, 3e-3))
    expected = sigma_v ** 2 / dt + sigma_u ** 2 * dt / 12.0
    residuals, previous = [], gyro.true_bias
    for _ in range(20000):
        measurement = gyro.measure(gyro.next_time_ns, (0.0, 0.0, 0.0))
        current = gyro.true_bias
        residuals.append(np.array(measurement.angular_velocity) - 0.5 * (
            np.array(previous) + np.array(current)))
        previous = current
        assert measurement.covariance == (expected, 0, 0, 0, expected, 0, 0, 0, expected)
    covariance = np.eye(3) * expected
    assert mean_statistic(residuals, np.zeros(3), covariance) < upper_critical(3)
    assert covariance_statistic(residuals, np.zeros(3), covariance) < upper_critical(6)
    # White: consecutive residuals uncorrelated (|r| < 3.3 / sqrt(N), ALPHA two-sided).
    flat = np.array(residuals)
    lag = [np.corrcoef(flat[:-1, i], flat[1:, i])[0, 1] for i in range(3)]
    assert max(map(abs, lag)) < 3.3 / math.sqrt(len(flat))
    assert farrenkopf_white_variance(sigma_v, sigma_u, dt) == pytest.approx(expected, rel=1e-15)


def test_zero_noise_gyro_equals_truth_to_the_last_bit():
    gyro = Gyro(rate_hz=100)
    rng = np.random.default_rng(5)
    for rates in [(-0.0, 0.0, 1e-300), (3.0, -2.5, 1e-17)] + rng.normal(size=(50, 3)).tolist():
        # A constant rate over the interval: the mean rate is the rate itself.
        gyro.measure(gyro.next_time_ns, rates)
        measured = gyro.measure(gyro.next_time_ns, rates).angular_velocity
        assert bits(measured) == bits(rates)
    # A varying rate: the output is the trapezoidal mean of the two ends, to the bit.
    first, second = (0.1, -0.2, 0.3), (0.4, 0.5, -0.6)
    gyro.measure(gyro.next_time_ns, first)
    measured = gyro.measure(gyro.next_time_ns, second).angular_velocity
    assert measured == tuple(0.5 * (a + b) for a, b in zip(first, second))


def test_mean_rate_of_a_linear_ramp_is_exact():
    # w(t) = w0 + a t: the average over each interval is w at its midpoint.
    gyro = Gyro(rate_hz=50)
    w0, slope = np.array([0.1, -0.2, 0.05]), np.array([1e-3, 2e-3, -3e-3])
    for _ in range(10):
        t = gyro.next_time_ns * 1e-9
        measured = gyro.measure(gyro.next_time_ns, tuple(w0 + slope * t))
    assert np.allclose(measured.angular_velocity, w0 + slope * (t - 0.01), atol=1e-16)


def test_scale_factor_and_misalignment_are_applied_as_documented():
    rotation = np.array([1e-3, -2e-3, 5e-4])
    misalignment = misalignment_from_rotation_vector(rotation)
    scale = (1e-3, -5e-4, 2e-4)
    gyro = Gyro(rate_hz=10, scale_factor_error=scale, misalignment=misalignment)
    rates = np.array([0.3, -0.1, 0.2])
    gyro.measure(0, tuple(rates))
    measured = gyro.measure(gyro.next_time_ns, tuple(rates)).angular_velocity
    # Independent truth: the triad rotated by `rotation` reads R(theta)^T w, then each axis
    # is scaled by 1 + s_i.
    expected = (1.0 + np.array(scale)) * Rotation.from_rotvec(rotation).inv().apply(rates)
    assert np.allclose(measured, expected, rtol=0, atol=1e-16)


def test_quantization_and_saturation():
    lsb, limit = 1e-4, 0.5
    gyro = Gyro(rate_hz=10, noise_seed=3, angle_random_walk=1e-3, quantization=lsb,
                saturation=limit)
    variance = 1e-6 / 0.1 + lsb ** 2 / 12.0
    for rates in np.random.default_rng(1).uniform(-0.8, 0.8, size=(500, 3)).tolist():
        gyro.measure(gyro.next_time_ns, rates)  # constant over the interval
        measurement = gyro.measure(gyro.next_time_ns, rates)
        out = np.array(measurement.angular_velocity)
        assert np.all(np.abs(out) <= limit)
        saturated = np.abs(rates) > limit + 0.01  # far beyond: noise cannot bring it back
        assert np.all(np.abs(out[saturated]) == limit)
        inside = np.abs(out) < limit
        counts = out[inside] / lsb
        assert np.allclose(counts, np.round(counts), rtol=0, atol=1e-6)
        assert measurement.covariance[0] == pytest.approx(variance, rel=1e-15)


def test_batch_and_single_samples_agree_to_the_bit():
    settings = {'noise_seed': 9, 'rate_hz': 3, 'angle_random_walk': 1e-4,
                'rate_random_walk': 1e-5, 'bias': (1e-3, 0.0, -1e-3),
                'scale_factor_error': (1e-3, 2e-3, -1e-3),
                'misalignment': misalignment_from_rotation_vector((1e-3, 2e-3, 3e-3)),
                'quantization': 1e-6, 'saturation': 2.0}
    single, batch = Gyro(**settings), Gyro(**settings)
    rates = np.random.default_rng(2).normal(size=(3000, 3))
    one = [single.measure(single.next_time_ns, r) for r in rates.tolist()]
    times, many, variance = batch.measure_batch(rates[:1234])
    times2, many2, variance2 = batch.measure_batch(rates[1234:])
    assert bits(np.ravel([m.angular_velocity for m in one])) == bits(
        np.concatenate((many, many2)).ravel())
    assert [m.covariance[0] for m in one] == np.concatenate((variance, variance2)).tolist()
    assert [m.time_ns for m in one] == times + times2
    assert times[:4] == [0, 333_333_333, 666_666_666, 1_000_000_000]
    assert single.true_bias == batch.true_bias and single.next_time_ns == batch.next_time_ns
    batch.inject_fault(bias_step((1, 1, 1), batch.next_time_ns + 10**9))
    with pytest.raises(ValueError, match='faults'):
        batch.measure_batch(rates)


def test_interval_covers_the_actual_spacing_across_a_rate_change():
    gyro = Gyro(rate_hz=10, angle_random_walk=1e-3)
    first = gyro.measure(0, (0, 0, 0))
    assert first.covariance[0] == pytest.approx(1e-6 / 0.1)  # one nominal period before t_0
    gyro.measure(gyro.next_time_ns, (0, 0, 0))              # t = 0.1 s
    gyro.set_rate(4)                                        # next: 0.25 s, 0.15 s later
    assert gyro.next_time_ns == 250_000_000
    assert gyro.measure(250_000_000, (0, 0, 0)).covariance[0] == pytest.approx(1e-6 / 0.15)


def test_datasheet_unit_constants():
    # 1 deg/sqrt(h) = (pi/180) rad / sqrt(3600 s); 1 deg/h/sqrt(h) = (pi/180) / 3600 / 60.
    assert DEG_PER_SQRT_HOUR == pytest.approx(2.908882086657216e-4, rel=1e-15)
    assert DEG_PER_HOUR_PER_SQRT_HOUR == pytest.approx(8.080227907381156e-8, rel=1e-15)


@pytest.mark.parametrize('name, value', [
    ('angle_random_walk', -1e-3), ('angle_random_walk', float('nan')), ('bias', (1, 2)),
    ('scale_factor_error', (0.0, 0.0, 0.6)), ('misalignment', (0.0,) * 8), ('saturation', -1),
    ('quantization', True), ('unknown', 1.0)])
def test_refused_parameters_name_the_parameter_and_change_nothing(name, value):
    gyro = Gyro(angle_random_walk=1e-4, rate_random_walk=1e-6)
    with pytest.raises(ValueError, match=name):
        gyro.set_parameters(**{'rate_random_walk': 2e-6, name: value})
    assert gyro.parameters['angle_random_walk'] == 1e-4
    assert gyro.parameters['rate_random_walk'] == 1e-6
