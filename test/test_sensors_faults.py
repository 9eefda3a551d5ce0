# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Fault injection: exact start and end on the sample grid, what each kind outputs, status."""

from attitude_sim.core.sensors import (bias_step, dropout, ERROR, Gyro, Magnetometer, OK,
                                       StarTracker, stuck)
from attitude_sim.core.sensors.faults import Fault
import pytest

RATES = (0.01, -0.02, 0.03)


def gyro(**faults):
    return Gyro(rate_hz=10, noise_seed=5, angle_random_walk=1e-4, rate_random_walk=1e-6,
                **faults)


def run(sensor, count=60):
    """Return {instant: output or None} and the statuses, feeding constant truth."""
    outputs, statuses = {}, {}
    for _ in range(count):
        time_ns = sensor.next_time_ns
        measurement = sensor.measure(time_ns, RATES)
        outputs[time_ns] = None if measurement is None else measurement.angular_velocity
        statuses[time_ns] = sensor.status
    return outputs, statuses


def test_dropout_starts_at_the_first_instant_at_or_after_start_and_ends_before_end():
    # 10 Hz instants are multiples of 0.1 s: start 1.05 s (between instants) -> first affected
    # 1.1 s; end 2.0 s (an instant) -> 2.0 s is free again.
    outputs, statuses = run(gyro(faults=[dropout(1_050_000_000, 2_000_000_000)]))
    reference, _ = run(gyro())
    affected = [t for t, value in outputs.items() if value is None]
    assert affected == list(range(1_100_000_000, 2_000_000_000, 100_000_000))
    assert all(outputs[t] == reference[t] for t in outputs if t not in affected)
    status = statuses[1_500_000_000]
    assert (status.condition, status.level, status.active_faults) == ('dropout', ERROR,
                                                                      ('dropout',))
    assert statuses[2_000_000_000].level == OK and statuses[2_000_000_000].active_faults == ()


def test_stuck_holds_the_last_output_and_the_noise_goes_on_underneath():
    outputs, statuses = run(gyro(faults=[stuck(1_000_000_000, 3_000_000_000)]))
    reference, _ = run(gyro())
    held = reference[900_000_000]
    for t, value in outputs.items():
        if 1_000_000_000 <= t < 3_000_000_000:
            assert value == held, t
        else:
            assert value == reference[t], t   # the same noise sequence before and after
    assert statuses[2_000_000_000].condition == 'stuck'
    assert 'holding the value output at t = 900000000 ns' in statuses[2_000_000_000].message


def test_stuck_before_any_output_gives_nothing():
    outputs, _ = run(gyro(faults=[stuck(0, 500_000_000)]), count=10)
    assert [t for t, v in outputs.items() if v is None] == [0, 100_000_000, 200_000_000,
                                                            300_000_000, 400_000_000]


def test_bias_step_adds_exactly_the_bias_in_its_interval():
    bias = (1e-3, -2e-3, 4e-4)  # rad/s
    sensor = gyro(faults=[bias_step(bias, 2_000_000_000, 4_000_000_000),
                          bias_step(bias, 3_000_000_000)])  # overlapping steps add up
    outputs, statuses = run(sensor)
    reference, _ = run(gyro())
    for t, value in outputs.items():
        steps = (2_000_000_000 <= t < 4_000_000_000) + (t >= 3_000_000_000)
        difference = [a - b for a, b in zip(value, reference[t])]
        assert difference == pytest.approx([steps * b for b in bias], abs=1e-17), t
    assert statuses[3_500_000_000].active_faults == ('bias_step',)
    assert statuses[3_500_000_000].level == ERROR
    assert statuses[3_500_000_000].condition == 'ok'


def test_precedence_dropout_over_stuck_over_outage():
    # Sun in the exclusion cone from the start: the stuck tracker still outputs (held value),
    # unless a dropout is active too.
    tracker = StarTracker(rate_hz=1, sun_exclusion_half_angle_deg=20.0,
                          faults=[stuck(2_000_000_000), dropout(4_000_000_000, 5_000_000_000)])
    q = (0.0, 0.0, 0.0, 1.0)
    first = tracker.measure(0, q, (1.0, 0.0, 0.0))   # Sun far from the boresight (+z)
    tracker.measure(1_000_000_000, q, (1.0, 0.0, 0.0))
    conditions = []
    for time_ns in range(2_000_000_000, 7_000_000_000, 1_000_000_000):
        measurement = tracker.measure(time_ns, q, (0.0, 0.0, 1.0))  # Sun on the boresight
        conditions.append((tracker.status.condition,
                           None if measurement is None else measurement.time_ns))
    assert conditions == [('stuck', 2_000_000_000), ('stuck', 3_000_000_000), ('dropout', None),
                          ('stuck', 5_000_000_000), ('stuck', 6_000_000_000)]
    assert first.quaternion == tracker.measure(7_000_000_000, q, None).quaternion


def test_magnetometer_bias_step_and_clearing_faults():
    magnetometer = Magnetometer(rate_hz=1, faults=[bias_step((1e-6, 0.0, 0.0), 1)])
    field = (2e-5, -1e-5, 3e-5)
    assert magnetometer.measure(0, (0.0, 0.0, 0.0, 1.0), field).magnetic_field == field
    assert magnetometer.measure(10**9, (0.0, 0.0, 0.0, 1.0), field).magnetic_field == (
        2e-5 + 1e-6, -1e-5, 3e-5)
    magnetometer.clear_faults()
    assert magnetometer.measure(2 * 10**9, (0.0, 0.0, 0.0, 1.0), field).magnetic_field == field


@pytest.mark.parametrize('fault', [
    Fault('explode', 0), Fault('dropout', -1), Fault('dropout', 10, 10),
    Fault('stuck', 1.5), Fault('bias_step', 0, None, (1.0, float('inf'), 0.0))])
def test_refused_faults(fault):
    with pytest.raises(ValueError, match='fault'):
        gyro().inject_fault(fault)
