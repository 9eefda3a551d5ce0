# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Seeding: reproducible, one stream per sensor, untouched by other sensors and noise changes."""

import struct

from attitude_sim.core.sensors import (Gyro, Magnetometer, sensor_key, SensorScheduler,
                                       StarTracker, SunSensor, Truth)
from attitude_sim.core.sensors.noise import NoiseStream
import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from statistics_support import covariance_statistic, upper_critical

TRUTHS = [Truth(0, tuple(q), (0.01, -0.02, 0.03), (2e-5, -1e-5, 3e-5), (1.0, 0.5, 0.2), False)
          for q in Rotation.random(400, random_state=1).as_quat().tolist()]


def suite(seed, gyro_rate=100.0, tracker_rate=4.0, with_magnetometer=True, reverse=False):
    sensors = [Gyro(rate_hz=gyro_rate, noise_seed=seed, angle_random_walk=1e-4,
                    rate_random_walk=1e-5, bias=(1e-3, 0.0, 0.0)),
               StarTracker(rate_hz=tracker_rate, noise_seed=seed,
                           cross_boresight_noise_arcsec=5.0, about_boresight_noise_arcsec=40.0),
               SunSensor(rate_hz=10.0, noise_seed=seed, angular_noise=1e-3,
                         fov_half_angle_deg=180.0)]
    if with_magnetometer:
        sensors.append(Magnetometer(rate_hz=10.0, noise_seed=seed, noise=1e-7))
    return SensorScheduler(sensors[::-1] if reverse else sensors)


def record(scheduler, seconds=4):
    """Feed constant truth on a 100 Hz plant grid; return {sensor name: packed outputs}."""
    outputs = {sensor.name: [] for sensor in scheduler.sensors}
    for k in range(100 * seconds + 1):
        truth = TRUTHS[k % len(TRUTHS)]._replace(time_ns=k * 10_000_000)
        for sensor, measurement in scheduler.observe(truth):
            values = measurement[1]
            outputs[sensor.name].append(struct.pack(f'q{len(values)}d', measurement.time_ns,
                                                    *values))
    return {name: b''.join(values) for name, values in outputs.items()}


def test_same_seed_gives_bit_identical_measurements_and_reset_replays():
    first, second = record(suite(42)), record(suite(42))
    assert first == second and all(first.values())
    scheduler = suite(42)
    record(scheduler)
    for sensor in scheduler.sensors:
        sensor.reset()
    assert record(scheduler) == first


def test_other_sensors_and_their_rates_do_not_change_a_sensors_noise():
    reference = record(suite(7))
    # No magnetometer, the tracker at 10 Hz instead of 4, the sensors made in reverse order.
    changed = record(suite(7, tracker_rate=10.0, with_magnetometer=False, reverse=True))
    assert changed['gyro'] == reference['gyro']
    assert changed['sun_sensor'] == reference['sun_sensor']
    assert changed['star_tracker'] != reference['star_tracker']
    # ... and the gyro at 50 Hz leaves the tracker's sequence as it was.
    assert record(suite(7, gyro_rate=50.0))['star_tracker'] == reference['star_tracker']


def test_different_seeds_give_different_noise_with_the_same_statistics():
    cross, about = np.deg2rad(5.0 / 3600.0), np.deg2rad(40.0 / 3600.0)
    covariance = np.diag([cross ** 2, cross ** 2, about ** 2])  # boresight +z
    errors = {}
    for seed in (1, 2):
        tracker = StarTracker(noise_seed=seed, cross_boresight_noise_arcsec=5.0,
                              about_boresight_noise_arcsec=40.0)
        measured = [tracker.measure(tracker.next_time_ns, (0.0, 0.0, 0.0, 1.0)).quaternion
                    for _ in range(10000)]
        errors[seed] = Rotation.from_quat(measured).as_rotvec()
        assert covariance_statistic(errors[seed], np.zeros(3), covariance) < upper_critical(6)
    # Independent streams: correlation of the two seeds' errors within 3.3 / sqrt(N) (ALPHA).
    correlation = [np.corrcoef(errors[1][:, i], errors[2][:, i])[0, 1] for i in range(3)]
    assert max(map(abs, correlation)) < 3.3 / np.sqrt(10000)


def test_a_noise_change_scales_the_same_draws_from_the_next_sample():
    def errors(change_at):
        tracker = StarTracker(noise_seed=3, cross_boresight_noise_arcsec=5.0,
                              about_boresight_noise_arcsec=5.0)
        out = []
        for k in range(200):
            if k == change_at:
                tracker.set_parameters(cross_boresight_noise_arcsec=10.0,
                                       about_boresight_noise_arcsec=10.0)
            out.append(tracker.measure(tracker.next_time_ns, (0.0, 0.0, 0.0, 1.0)).quaternion)
        return Rotation.from_quat(out).as_rotvec()

    steady, changed = errors(None), errors(100)
    assert np.array_equal(steady[:100], changed[:100])
    assert np.allclose(changed[100:], 2.0 * steady[100:], rtol=1e-9, atol=0)
    with pytest.raises(ValueError, match='cross_boresight_noise_arcsec'):
        StarTracker().set_parameters(cross_boresight_noise_arcsec=-1.0)


def test_a_gyro_noise_change_takes_effect_at_the_next_sample_on_the_same_draws():
    # ARW only, static: each output is ARW / sqrt(dt) N; doubling ARW doubles it exactly (a
    # power of two), from the sample after the change, and changes no draw.
    def outputs(change_at):
        gyro = Gyro(rate_hz=50, noise_seed=8, angle_random_walk=1e-4)
        out = []
        for k in range(100):
            if k == change_at:
                gyro.set_parameters(angle_random_walk=2e-4)
            out.append(gyro.measure(gyro.next_time_ns, (0.0, 0.0, 0.0)).angular_velocity)
        return np.array(out)

    steady, changed = outputs(None), outputs(60)
    assert np.array_equal(changed[:60], steady[:60])
    assert np.array_equal(changed[60:], 2.0 * steady[60:])


def test_the_stream_is_the_same_whatever_the_block_size_and_the_key_is_stable():
    streams = [NoiseStream(11, 'gyro', 6, block=block) for block in (1, 7, 256)]
    drawn = []
    for stream in streams:
        values = [stream.draw() for _ in range(10)] + stream.take(300).tolist()
        values += [stream.draw() for _ in range(5)]
        drawn.append(values)
        assert stream.position == 315
    assert drawn[0] == drawn[1] == drawn[2]
    # The key (BLAKE2b-64 of the name) is part of the reproducibility contract: pinned here.
    assert sensor_key('gyro') == 0x9F587BB2B82E0EB5  # printf gyro | b2sum -l 64
    expected = np.random.Generator(np.random.PCG64(np.random.SeedSequence(
        11, spawn_key=(sensor_key('gyro'),)))).standard_normal((1, 6))
    assert drawn[0][0] == expected[0].tolist()
    with pytest.raises(ValueError, match='noise_seed'):
        NoiseStream(-1, 'gyro', 3)
