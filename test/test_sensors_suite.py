# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""A plant's sensor suite: the common sample grid, truth on the publish_rate subset, the truth."""

from fractions import Fraction
import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.sensors import Gyro, Magnetometer, StarTracker
from attitude_sim.core.sensors.suite import plant_sample_rate, SampleRateError, SensorSuite
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.core.sun import Sun
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

SECOND = 1_000_000_000


def simulator(publish_rate):
    return AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values([4.0, 7.0, 9.0]), initial_quaternion=(0.0, 0.0, 0.0, 1.0),
        initial_body_rates=(0.3, 0.02, -0.2), integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=publish_rate))


def run(suite, until_ns):
    """Feed every sample of a simulator on the suite's grid to it; return truth and outputs."""
    plant = simulator(suite.sample_rate)
    truth, outputs = [], []
    for sample in plant.advance(until_ns):
        is_truth, measurements = suite.observe(sample)
        if is_truth:
            truth.append(sample)
        outputs += [(sensor.name, m) for sensor, m in measurements]
    return truth, outputs


def test_the_sample_rate_is_the_least_common_multiple_or_refused_with_the_sensor_named():
    assert plant_sample_rate(100, {'gyro': 100, 'star_tracker': 4, 'sun': 10}) == 100
    assert plant_sample_rate(50, {'gyro': 100}) == 100
    assert plant_sample_rate(100, {'gyro': 30}) == 300
    assert plant_sample_rate(0.5, {'a': 0.75}) == Fraction(3, 2)
    with pytest.raises(SampleRateError, match='least common multiple') as refused:
        plant_sample_rate(100, {'gyro': 100, 'star_tracker': 0.3})
    assert refused.value.name == 'star_tracker'


def test_truth_samples_are_the_publish_rate_grid_and_the_trajectory_is_unchanged():
    # publish_rate 50 Hz, a gyro at 100 Hz and a tracker at 4 Hz: the plant samples at 100 Hz,
    # the truth is every other sample; 100 Hz divides the 1 kHz step, so every truth sample is
    # bit for bit the sample of a plant without sensors.
    suite = SensorSuite([Gyro(rate_hz=100), StarTracker(rate_hz=4)], 50)
    assert suite.sample_rate == 100
    truth, outputs = run(suite, 2 * SECOND)
    assert [s.time_ns for s in truth] == [k * 20_000_000 for k in range(101)]
    alone = simulator(50).advance(2 * SECOND)
    assert truth == alone
    gyro = [m.time_ns for name, m in outputs if name == 'gyro']
    tracker = [m.time_ns for name, m in outputs if name == 'star_tracker']
    assert gyro == [k * 10_000_000 for k in range(201)]
    assert tracker == [k * 250_000_000 for k in range(9)]


def test_an_off_grid_sensor_rate_keeps_the_truth_accurate_and_on_its_grid():
    # 30 Hz with 100 Hz: samples at 300 Hz, 1/3 ms apart from the step grid: shortened steps land
    # on them, so the truth is no longer bit-identical but as accurate (RK4 at <= 1 ms).
    suite = SensorSuite([Gyro(rate_hz=30)], 100)
    truth, outputs = run(suite, SECOND)
    alone = simulator(100).advance(SECOND)
    assert [s.time_ns for s in truth] == [s.time_ns for s in alone]
    worst = max(np.linalg.norm(np.subtract(a.quaternion, b.quaternion))
                for a, b in zip(truth, alone))
    assert 0.0 < worst < 1e-12
    assert [m.time_ns for _, m in outputs] == [math.floor(k * SECOND / 30) for k in range(31)]


def test_rate_changes_move_the_grid_from_the_given_time_and_refusals_change_nothing():
    suite = SensorSuite([Gyro(rate_hz=100)], 100)
    assert suite.set_rates(0, gyro=200) == 200
    assert suite.set_rates(0, publish_rate=10) == 200
    with pytest.raises(SampleRateError):
        suite.set_rates(0, gyro=0.3)
    assert suite.sample_rate == 200 and suite['gyro'].rate == 200
    # Both at once: a 7001 Hz gyro with publish_rate 10 Hz needs 70 kHz (refused); together with
    # publish_rate 7001 Hz it does not pass through that combination.
    with pytest.raises(SampleRateError):
        suite.set_rates(0, gyro=7001)
    assert suite.set_rates(0, publish_rate=7001, gyro=7001) == 7001
    assert suite['gyro'].rate == 7001


def test_the_truth_the_sensors_see_turns_the_field_into_inertial_axes_and_has_the_sun():
    suite = SensorSuite([Magnetometer(rate_hz=10)], 10, Sun(direction=(0.0, 1.0, 0.0)))

    class Sample:
        time_ns = 0
        quaternion = tuple(Rotation.from_euler('z', 90, degrees=True).as_quat())
        body_rates = (0.0, 0.0, 0.0)
        magnetic_field = (1e-5, 0.0, 0.0)  # body axes, as the simulator gives it
        position = None

    truth = suite.truth(Sample)
    np.testing.assert_allclose(truth.magnetic_field, (0.0, 1e-5, 0.0), atol=1e-20)
    np.testing.assert_allclose(truth.sun_direction, (0.0, 1.0, 0.0))
    assert truth.eclipse is False
