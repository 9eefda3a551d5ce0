# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the spacecraft model (reaction wheels, gravity gradient, magnetics) against Basilisk.

Run from the repository root: ``.venv/bin/python -m bench.bench_spacecraft`` (``--no-basilisk``
skips Basilisk; it is installed into ``bench/.site`` on first use, as by
``bench/bench_dynamics.py``, and runs in a subprocess, ``bench/basilisk_spacecraft.py``).
Printed, all in one run:

1. Cross-validation: one spacecraft (full inertia tensor, four wheels on a pyramid with viscous
   friction and piecewise-constant motor torques, gravity gradient on a circular 500 km orbit)
   integrated for 10 minutes by both with RK4 at the same step; the largest differences of
   attitude, rates and wheel speeds over the samples (target: attitude within 1e-9 rad).
2. Per-step cost and wall time for 600 s of the full model (wheels, gravity gradient and a
   dipole field with magnetorquers; Basilisk: its balanced wheels, GravityGradientEffector,
   magneticFieldCenteredDipole and MtbEffector), sampled every 10 s (target: ours per step at
   most Basilisk's).
3. What each part costs us: microseconds per derivative evaluation and per RK4 step as the
   parts are added, and per step of the simulator at 1 kHz with 100 Hz samples (what
   ``attitude_node`` runs; its publishing comes on top).
"""

import argparse
import math
import os
import sys
import time

from attitude_sim.core.dynamics import AttitudeModel, Inertia, Inputs
from attitude_sim.core.geomagnetic import IGRF14_2025_DIPOLE, IGRF_REFERENCE_RADIUS, TiltedDipole
from attitude_sim.core.integrators import make_stepper
from attitude_sim.core.orbit import CircularOrbit
from attitude_sim.core.rotations import quaternion_angle_between
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.core.torques import GravityGradient, MagneticTorque
from attitude_sim.core.wheels import ReactionWheel, ReactionWheels
from bench.bench_dynamics import ensure_basilisk
from bench.common import microseconds_per_call, print_table, run_basilisk_script
import numpy as np

DURATION = 600.0
SAMPLE = 10.0
AGREEMENT_TARGET = 1e-9  # rad over 10 minutes
BASILISK_MU = 3.986004415e14  # Basilisk's Earth; ours takes it for the comparison
TILT = math.acos(1.0 / math.sqrt(3.0))
PYRAMID = tuple((math.sin(TILT) * math.cos(k * math.pi / 2), math.sin(TILT) *
                 math.sin(k * math.pi / 2), math.cos(TILT)) for k in range(4))
INERTIA = Inertia.from_values([12.0, 0.4, -0.3, 0.4, 14.0, 0.6, -0.3, 0.6, 9.0])
WHEELS = tuple(ReactionWheel(axis, 2e-3, 0.05, 600.0, viscous_friction=2e-6) for axis in PYRAMID)
SPEEDS = (100.0, -80.0, 60.0, 40.0)
ORBIT = CircularOrbit.from_altitude(500e3, math.radians(51.6), 0.3, 0.1, mu=BASILISK_MU)
Q0 = tuple(float(v) for v in np.array([0.1, -0.3, 0.2, 0.9]) / math.sqrt(0.95))
W0 = (0.02, -0.01, 0.03)
MOTOR_SCHEDULE = [(60.0 * k, [0.01 * math.sin(k + i) for i in range(4)]) for k in range(10)]
DIPOLE = (0.05, -0.03, 0.02)  # A m^2, held
MAX_DIPOLE = 0.2


def model(magnetic):
    """Our model of the benchmark spacecraft, with or without the magnetic part."""
    torques = [GravityGradient(ORBIT, INERTIA)]
    if magnetic:
        torques.append(MagneticTorque(ORBIT, TiltedDipole(), (MAX_DIPOLE,) * 3))
    return AttitudeModel(INERTIA, torques, (ReactionWheels(WHEELS),))


def run_ours(dt, magnetic, repeats=3):
    """Integrate 600 s with RK4 at ``dt``; states every 10 s and the best wall time."""
    step = make_stepper('rk4', model(magnetic)).step
    per_sample, per_segment = int(round(SAMPLE / dt)), int(round(60.0 / SAMPLE))
    best, states = math.inf, None
    for _ in range(repeats):
        state, t = Q0 + W0 + SPEEDS, 0.0
        inputs = Inputs(dipole=DIPOLE)
        out = [state]
        start = time.perf_counter()
        for _, torques in MOTOR_SCHEDULE:
            inputs.wheel_torques = tuple(torques)
            for _ in range(per_segment):
                for _ in range(per_sample):
                    state = step(t, state, dt, inputs)
                    t += dt
                out.append(state)
        best = min(best, time.perf_counter() - start)
        states = np.array(out)
    return {'states': states, 'wall': best, 'steps': int(round(DURATION / dt))}


def run_basilisk(dt, magnetic, repeats=3):
    """Run the same in Basilisk's subprocess; return its record with ``states`` like ours."""
    job = {
        'inertia': INERTIA.tensor.tolist(), 'q0': list(Q0), 'omega0': list(W0),
        'wheels': [{'axis': list(w.axis), 'spin_inertia': w.spin_inertia, 'speed': speed,
                    'max_torque': w.max_torque, 'viscous': w.viscous_friction}
                   for w, speed in zip(WHEELS, SPEEDS)],
        'motor_torques': MOTOR_SCHEDULE, 'mu': ORBIT.mu, 'r0': list(ORBIT.position(0.0)),
        'v0': list(ORBIT.velocity(0.0)), 'dt': dt, 'duration': DURATION, 'sample': SAMPLE,
        'repeats': repeats,
        'magnetic': None if not magnetic else {
            'g10': IGRF14_2025_DIPOLE[0], 'g11': IGRF14_2025_DIPOLE[1],
            'h11': IGRF14_2025_DIPOLE[2], 'radius': IGRF_REFERENCE_RADIUS,
            'dipole': list(DIPOLE), 'max_dipole': MAX_DIPOLE},
    }
    record = run_basilisk_script('basilisk_spacecraft.py', job)
    record['states'] = np.column_stack([record['q'], record['omega'], record['wheel_speeds']])
    return record


def differences(ours, theirs):
    """Largest attitude (rad), rate (rad/s) and wheel-speed (rad/s) differences."""
    count = min(len(ours), len(theirs))
    a, b = ours[:count], theirs[:count]
    return (float(np.max(quaternion_angle_between(a[:, :4], b[:, :4]))),
            float(np.max(np.abs(a[:, 4:7] - b[:, 4:7]))),
            float(np.max(np.abs(a[:, 7:] - b[:, 7:]))))


def parts_table():
    """Microseconds per derivative and per RK4 step as the parts are added."""
    magnetic = MagneticTorque(ORBIT, TiltedDipole(), (MAX_DIPOLE,) * 3)
    parts = [('rigid body (full tensor)', (), ()),
             ('+ 4 reaction wheels', (), (ReactionWheels(WHEELS),)),
             ('+ gravity gradient', (GravityGradient(ORBIT, INERTIA),), (ReactionWheels(WHEELS),)),
             ('+ magnetorquers in the dipole field',
              (GravityGradient(ORBIT, INERTIA), magnetic), (ReactionWheels(WHEELS),))]
    rows = []
    inputs = Inputs(wheel_torques=(0.01, -0.02, 0.005, 0.0), dipole=DIPOLE)
    for label, torques, effectors in parts:
        each = AttitudeModel(INERTIA, torques, effectors)
        state = (Q0 + W0 + SPEEDS)[:each.size]
        step = make_stepper('rk4', each).step
        times = iter([0.001 * k for k in range(10 ** 7)])  # new stage times: no cache hits
        rows.append((label, '%.2f' % microseconds_per_call(
            lambda: each.derivative(next(times), state, inputs), number=1000),
            '%.2f' % microseconds_per_call(lambda: step(next(times), state, 0.001, inputs),
                                           number=300)))
    return rows


def simulator_step_cost(seconds=2.0):
    """Microseconds per 1 ms step of the full simulator with 100 Hz samples (best of 3)."""
    config = SimulatorConfig(
        inertia=INERTIA, initial_quaternion=Q0, initial_body_rates=W0,
        integration_step_ns=1_000_000, integrator='rk4', publish_rate=100.0, wheels=WHEELS,
        initial_wheel_speeds=SPEEDS, orbit=ORBIT, gravity_gradient=True,
        magnetic_field=TiltedDipole(), max_dipole=(MAX_DIPOLE,) * 3)
    best = math.inf
    for _ in range(3):
        simulator = AttitudeSimulator(config)
        simulator.set_wheel_torque_command((0.01, -0.02, 0.005, 0.0))
        simulator.set_dipole_command(DIPOLE)
        start = time.perf_counter()
        simulator.advance(int(seconds * 1e9))
        best = min(best, time.perf_counter() - start)
    return best / (seconds * 1000) * 1e6


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--no-basilisk', action='store_true', help='skip the Basilisk runs')
    parser.add_argument('--step', type=float, default=0.01, help='integration step, s')
    args = parser.parse_args(argv)
    problem = None if args.no_basilisk else ensure_basilisk()
    print('# attitude_sim spacecraft benchmark\n')
    print('Python %s, numpy %s; %d cores'
          % (sys.version.split()[0], np.__version__, os.cpu_count() or 0))
    print_table(('model', 'µs per derivative', 'µs per RK4 step'), parts_table(),
                'What each part costs (one state, new stage times)')
    cost = simulator_step_cost()
    print('\nSimulator at 1 kHz with 100 Hz samples, every part on: %.1f µs per step '
          '(%.0fx real time before publishing; the node needs <= 25 µs per step with its '
          'publishing for 40x)' % (cost, 1e3 / cost))
    if args.no_basilisk or problem is not None:
        print('\nBasilisk: not run (%s)' % (problem or '--no-basilisk'))
        return 0
    rows, verdicts = [], []
    for magnetic in (False, True):
        ours = run_ours(args.step, magnetic)
        theirs = run_basilisk(args.step, magnetic)
        attitude, rates, speeds = differences(ours['states'], theirs['states'])
        label = 'wheels + gravity gradient' + (' + magnetics' if magnetic else '')
        mine, basilisk = (run['wall'] / run['steps'] * 1e6 for run in (ours, theirs))
        rows.append((label, '%g' % args.step, '%.1e' % attitude, '%.1e' % rates, '%.1e' % speeds,
                     '%.2f' % mine, '%.2f' % basilisk, '%.1f' % (ours['wall'] * 1e3),
                     '%.1f' % (theirs['wall'] * 1e3)))
        if not magnetic:
            verdicts.append('- agreement with Basilisk over 10 minutes (wheels + gravity '
                            'gradient): %.1e rad -> %s (target <= %.0e rad)' % (
                                attitude, 'PASS' if attitude <= AGREEMENT_TARGET else 'FAIL',
                                AGREEMENT_TARGET))
        verdicts.append('- per step, %s: ours %.2f µs, Basilisk %.2f µs -> %s (target: ours <= '
                        'Basilisk; ours is %.2fx)' % (label, mine, basilisk,
                                                      'PASS' if mine <= basilisk else 'FAIL',
                                                      mine / basilisk))
        version = theirs['version']
    print_table(('model', 'dt (s)', 'max att diff (rad)', 'max rate diff (rad/s)',
                 'max wheel diff (rad/s)', 'ours µs/step', 'Basilisk µs/step', 'ours wall (ms)',
                 'Basilisk wall (ms)'), rows,
                '600 s, RK4, sampled every 10 s: attitude_sim against Basilisk %s (the magnetic '
                "row differs by design: Basilisk's dipole does not turn with the Earth)" % version)
    print('\n### Verdicts\n')
    print('\n'.join(verdicts))
    return 0


if __name__ == '__main__':
    sys.exit(main())
