# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the sensor models against the plant they sample, measured in the same run.

Run ``python -m bench.bench_sensors`` from the repository root (``--quick``: fewer repeats).
Tables:

1. Cost per sample of every sensor (us, best of many short samples), each model with its
   errors switched on (and the gyro also bare), the scheduler per plant sample, and the
   estimator; next to it the baseline: the plant's cost per integration step and per published
   sample of :class:`~attitude_sim.core.simulator.AttitudeSimulator` (RK4 at 1 kHz, samples at
   100 Hz), measured the same way.
2. Budget per simulated second at typical rates (gyro 100 Hz, star tracker 4 Hz, magnetometer
   10 Hz, sun sensor 10 Hz, scheduler at the 100 Hz plant samples, 1 kHz integration): the
   sensors' share of the plant's cost.
3. The real-time factor of the whole loop (plant + sensors + scheduler, no ROS) timed end to end
   over 10 simulated seconds, against the plant alone (best of repeats, alternating).

Verdicts: the sensors add at most 10 % to the plant's cost; the core loop runs at >= 40x real
time (the later node's target), and what is left of the 25 ms per simulated second that 40x
allows is the budget for ROS publishing.
"""

import argparse
import math
import sys
import time

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.sensors import (AttitudeEstimator, bias_step, Gyro, Magnetometer,
                                       SensorScheduler, StarTracker, SunSensor, Truth)
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from bench.common import microseconds_per_call, print_table

RATES = {'gyro': 100, 'star_tracker': 4, 'magnetometer': 10, 'sun_sensor': 10}
PLANT_SAMPLE_RATE = 100
STEP_NS = 1_000_000
SHARE_TARGET = 0.10
LOOP_TARGET = 40.0

Q = (0.1, 0.2, 0.3, math.sqrt(1.0 - 0.14))
W = (0.01, -0.02, 0.03)
FIELD = (2e-5, -1e-5, 3e-5)
SUN = (0.6, 0.8, 0.0)


def make_simulator():
    config = SimulatorConfig(Inertia.from_values((4.0, 7.0, 9.0)), (0.0, 0.0, 0.0, 1.0),
                             (0.1, 0.02, -0.05), STEP_NS, 'rk4', float(PLANT_SAMPLE_RATE))
    return AttitudeSimulator(config)


def make_sensors(seed=1):
    """Return the four sensors with every error on, at their typical rates."""
    return [
        Gyro(rate_hz=RATES['gyro'], noise_seed=seed, angle_random_walk=5e-5,
             rate_random_walk=1e-6, bias=(1e-4, -2e-4, 5e-5),
             scale_factor_error=(1e-4, -2e-4, 1e-4),
             misalignment=(0.0, 1e-4, -2e-4, 1e-4, 0.0, 3e-4, 2e-4, -3e-4, 0.0),
             quantization=1e-7, saturation=0.5),
        StarTracker(rate_hz=RATES['star_tracker'], noise_seed=seed,
                    cross_boresight_noise_arcsec=5.0, about_boresight_noise_arcsec=40.0,
                    mounting_quaternion=(0.2, -0.1, 0.3, 0.9), sun_exclusion_half_angle_deg=30.0),
        Magnetometer(rate_hz=RATES['magnetometer'], noise_seed=seed, noise=1e-7,
                     bias=(1e-6, 0.0, -1e-6), mounting_quaternion=(0.0, 0.1, 0.0, 1.0)),
        SunSensor(rate_hz=RATES['sun_sensor'], noise_seed=seed, angular_noise=1e-3,
                  fov_half_angle_deg=80.0, mounting_quaternion=(0.0, 0.7, 0.0, 0.7)),
    ]


def best(function, number, repeat):
    return min(microseconds_per_call(function, number, 1) for _ in range(repeat))


def plant_costs(repeat):
    """Return (us per integration step, us per published sample) at 1 kHz / 100 Hz."""
    simulator = make_simulator()
    span = 100_000_000  # 0.1 s: 100 steps, 10 samples

    def advance():
        simulator.advance(simulator.time_ns + span)

    per_call = best(advance, 5, repeat)
    return per_call / 100.0, per_call / 10.0


def sensor_rows(repeat):
    number = 2000
    gyro, tracker, magnetometer, sun = make_sensors()
    bare = Gyro(angle_random_walk=5e-5, rate_random_walk=1e-6)
    faulty = Gyro(angle_random_walk=5e-5, rate_random_walk=1e-6,
                  faults=[bias_step((1e-4, 0.0, 0.0), 0)])
    cases = [
        ('gyro, ARW + RRW only', bare, lambda: bare.measure(bare.next_time_ns, W)),
        ('gyro, every error on', gyro, lambda: gyro.measure(gyro.next_time_ns, W)),
        ('gyro, with an active bias step', faulty,
         lambda: faulty.measure(faulty.next_time_ns, W)),
        ('star tracker (exclusion check on)', tracker,
         lambda: tracker.measure(tracker.next_time_ns, Q, SUN, False)),
        ('magnetometer', magnetometer,
         lambda: magnetometer.measure(magnetometer.next_time_ns, Q, FIELD)),
        ('sun sensor (field of view on)', sun,
         lambda: sun.measure(sun.next_time_ns, Q, SUN, False)),
    ]
    rows = {}
    for name, sensor, function in cases:
        rows[name] = best(function, number, repeat)
        assert sensor.status.condition == 'ok', (name, sensor.status)
    # Per plant sample: the truth record and the scheduler's look at 4 sensors (none due).
    four = SensorScheduler(make_sensors())
    four.observe(Truth(0, Q, W, FIELD, SUN, False))
    sample = make_simulator().sample()

    def schedule():
        four.due(Truth.from_sample(sample, FIELD, SUN, False).time_ns + 5_000_000)

    rows['Truth + scheduler.due, per plant sample'] = best(schedule, number, repeat)
    estimator = AttitudeEstimator(5e-5, 1e-6, initial_quaternion=(0.0, 0.0, 0.0, 1.0))
    ticks = [0]

    def propagate():
        ticks[0] += 10_000_000
        estimator.propagate(ticks[0], W)

    def update():
        ticks[0] += 10_000_000
        estimator.update(ticks[0], Q, ((1e-9, 0, 0), (0, 1e-9, 0), (0, 0, 1e-9)))

    rows['estimator propagate (per gyro sample)'] = best(propagate, 500, repeat)
    rows['estimator update (per star tracker sample)'] = best(update, 200, repeat)
    return rows


def _loop(seconds, with_sensors):
    simulator = make_simulator()
    scheduler = SensorScheduler(make_sensors(), plant_sample_rate=PLANT_SAMPLE_RATE)
    outputs = 0
    start = time.perf_counter()
    # 0.1 s at a time, as a node integrates in bursts between callbacks.
    for until_ns in range(0, seconds * 10**9 + 1, 100_000_000):
        for sample in simulator.advance(until_ns):
            if with_sensors:
                truth = Truth.from_sample(sample, FIELD, SUN, False)
                outputs += sum(m is not None for _, m in scheduler.observe(truth))
    return time.perf_counter() - start, outputs


def loop_factor(seconds=10, repeat=3):
    """
    Time plant + sensors and the plant alone end to end, alternating, ``repeat`` times each.

    Returns the real-time factors (simulated s per wall s) of every repeat, with sensors and
    without, and the number of measurements output in one run.
    """
    with_sensors, plant = [], []
    for _ in range(repeat):
        elapsed, outputs = _loop(seconds, True)
        with_sensors.append(seconds / elapsed)
        plant.append(seconds / _loop(seconds, False)[0])
    return with_sensors, plant, outputs


def main(argv=None):
    """Print the tables and the verdicts; return 0 (targets are reported, not enforced)."""
    options = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    options.add_argument('--quick', action='store_true', help='fewer repeats')
    arguments = options.parse_args(argv)
    repeat = 5 if arguments.quick else 25
    print(f'python {sys.version.split()[0]}')
    step_us, sample_us = plant_costs(repeat)
    costs = sensor_rows(repeat)
    rows = [(name, f'{us:.2f}', f'{us / step_us:.2f}') for name, us in costs.items()]
    rows.append(('baseline: plant, one RK4 step at 1 kHz', f'{step_us:.2f}', '1.00'))
    rows.append(('baseline: plant, per 100 Hz sample (10 steps + sample)', f'{sample_us:.2f}',
                 f'{sample_us / step_us:.2f}'))
    print_table(('per sample', 'us', 'x plant step'), rows,
                title='Cost per sample (best of repeats)')

    per_second = {
        'gyro': RATES['gyro'] * costs['gyro, every error on'],
        'star_tracker': RATES['star_tracker'] * costs['star tracker (exclusion check on)'],
        'magnetometer': RATES['magnetometer'] * costs['magnetometer'],
        'sun_sensor': RATES['sun_sensor'] * costs['sun sensor (field of view on)'],
        'scheduler': PLANT_SAMPLE_RATE * costs['Truth + scheduler.due, per plant sample'],
    }
    plant_per_second = PLANT_SAMPLE_RATE * sample_us
    sensors_per_second = sum(per_second.values())
    budget = [(name, f'{us / 1000.0:.3f}', f'{100.0 * us / plant_per_second:.1f} %')
              for name, us in per_second.items()]
    budget.append(('all sensors', f'{sensors_per_second / 1000.0:.3f}',
                   f'{100.0 * sensors_per_second / plant_per_second:.1f} %'))
    budget.append(('baseline: plant (1 kHz RK4, 100 Hz samples)',
                   f'{plant_per_second / 1000.0:.3f}', '100.0 %'))
    print_table(('per simulated second', 'ms', 'of plant'), budget,
                title='Budget at typical rates (from the costs above)')
    factors, plant_factors, outputs = loop_factor(repeat=2 if arguments.quick else 5)
    factor = max(factors)
    ros_ms = 1000.0 * (1.0 / LOOP_TARGET - 1.0 / factor)
    print_table(('loop, 10 simulated s', 'real-time factor, best', 'range over repeats'),
                [('plant + 4 sensors + scheduler (no ROS)', f'{factor:.0f}x',
                  f'{min(factors):.0f}x to {max(factors):.0f}x'),
                 ('baseline: plant alone', f'{max(plant_factors):.0f}x',
                  f'{min(plant_factors):.0f}x to {max(plant_factors):.0f}x')],
                title=f'End to end ({outputs} measurements per run)')
    print('\n(End to end includes what the cost table leaves out (building the lists of due '
          'measurements, cache effects of the interleaving); on a shared machine compare the '
          'ranges: differences within them are noise.)')
    share = sensors_per_second / plant_per_second
    print(f'\nVerdict: sensors add {100 * share:.1f} % to the plant: '
          f'{"met" if share <= SHARE_TARGET else "NOT met"} (<= {100 * SHARE_TARGET:.0f} %); '
          f'core loop {factor:.0f}x real time: '
          f'{"met" if factor >= LOOP_TARGET else "NOT met"} (>= {LOOP_TARGET:.0f}x, the '
          f"node's target), leaving {ros_ms:.1f} ms of wall time per simulated second for ROS")
    return 0


if __name__ == '__main__':
    sys.exit(main())
