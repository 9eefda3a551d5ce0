# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Sensor sample instants on the plant's samples: the grid, the rule, the scheduler, the plant."""

from fractions import Fraction

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.sensors import (common_sample_rate, Gyro, Magnetometer,
                                       MissedSampleError, SensorScheduler, StarTracker, Truth)
from attitude_sim.core.sensors.schedule import SampleGrid
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
import pytest


def test_instants_are_floor_of_k_over_rate_in_exact_integers():
    grid = SampleGrid(3)
    assert grid.instants_ns(5) == [0, 333_333_333, 666_666_666, 1_000_000_000, 1_333_333_333]
    grid.advance(3 * 3600 * 1000)  # a thousand hours at 3 Hz: still exact
    assert grid.next_ns == 3600 * 1000 * 10**9
    assert grid.last_ns == 3600 * 1000 * 10**9 - 333_333_334
    assert SampleGrid(7).period_before_first_ns() == 142_857_143  # 0 - floor(-1e9 / 7)


def test_a_rate_change_continues_on_the_new_grid_after_the_given_time():
    grid = SampleGrid(10)
    grid.advance(5)                                   # last taken: 0.4 s
    grid.set_rate(3)
    assert grid.next_ns == 666_666_666                # first 3 Hz instant after 0.4 s
    grid.set_rate(4, after_ns=1_000_000_000)          # instants up to 1 s are past
    assert grid.next_ns == 1_250_000_000
    grid.set_rate(4, after_ns=1_249_999_999)
    assert grid.next_ns == 1_250_000_000
    with pytest.raises(ValueError, match='Hz'):
        grid.set_rate(0.0)


def test_common_sample_rate_is_the_least_common_multiple():
    assert common_sample_rate([100, 4, 10, 10]) == 100
    assert common_sample_rate([100, 3]) == 300
    assert common_sample_rate([0.5, 0.75]) == Fraction(3, 2)
    assert common_sample_rate([Fraction(1, 3), 0.5]) == 1
    with pytest.raises(ValueError):
        common_sample_rate([])


def test_scheduler_refuses_rates_whose_instants_are_not_plant_samples():
    gyro, tracker = Gyro(rate_hz=100), StarTracker(rate_hz=3)
    with pytest.raises(ValueError, match="'star_tracker' at 3 Hz.*e.g. 300 Hz"):
        SensorScheduler([gyro, tracker], plant_sample_rate=100)
    scheduler = SensorScheduler([gyro, tracker], plant_sample_rate=300)
    with pytest.raises(ValueError, match='gyro'):
        scheduler.set_plant_sample_rate(150)
    assert scheduler.plant_sample_rate == 300
    with pytest.raises(ValueError, match='7 Hz'):
        scheduler.set_rate('star_tracker', 7)
    assert scheduler['star_tracker'].rate == 3
    with pytest.raises(ValueError, match='already'):
        scheduler.add(Gyro(rate_hz=100))
    assert scheduler.required_plant_sample_rate() == 300


def test_sensors_sample_the_plant_at_their_own_instants():
    # The plant samples at 300 Hz (the common rate of 100, 3 and 10); a noise-free tracker reads
    # the plant's attitude at its instant, the gyro its rate.
    config = SimulatorConfig(Inertia.from_values((4.0, 7.0, 9.0)), (0.0, 0.0, 0.0, 1.0),
                             (0.3, -0.2, 0.1), 1_000_000, 'rk4', 300.0)
    simulator = AttitudeSimulator(config)
    gyro = Gyro(rate_hz=100)
    tracker = StarTracker(rate_hz=3)
    magnetometer = Magnetometer(rate_hz=10)
    scheduler = SensorScheduler([gyro, tracker, magnetometer],
                                plant_sample_rate=config.publish_rate)
    taken = {'gyro': [], 'star_tracker': [], 'magnetometer': []}
    for sample in simulator.advance(2 * 10**9):
        truth = Truth.from_sample(sample, magnetic_field=(1e-5, 0.0, 0.0))
        for sensor, measurement in scheduler.observe(truth):
            taken[sensor.name].append(measurement.time_ns)
            assert measurement.time_ns == sample.time_ns
            if sensor is tracker:
                q = sample.quaternion if sample.quaternion[3] >= 0 else tuple(
                    -v for v in sample.quaternion)
                assert measurement.quaternion == pytest.approx(q, abs=1e-15)
    assert len(taken['gyro']) == 201 and len(taken['magnetometer']) == 21
    assert taken['star_tracker'] == [0, 333_333_333, 666_666_666, 1_000_000_000,
                                     1_333_333_333, 1_666_666_666, 2_000_000_000]
    assert scheduler.next_due_ns == 2_010_000_000


def test_a_skipped_instant_or_a_wrong_time_is_an_error():
    gyro = Gyro(rate_hz=10)
    scheduler = SensorScheduler([gyro], plant_sample_rate=100)
    truth = Truth(0, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0))
    assert [s for s, _ in scheduler.observe(truth)] == [gyro]
    assert scheduler.due(50_000_000) == []
    with pytest.raises(MissedSampleError, match='100000000 ns was not taken'):
        scheduler.due(110_000_000)
    with pytest.raises(ValueError, match='not due'):
        gyro.measure(110_000_000, (0.0, 0.0, 0.0))
