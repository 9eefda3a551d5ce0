# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The installed ADCS example: ``config/cubesat_adcs.yaml`` with the installed executables.

The README's B-dot detumbling example (plant and ``bdot_controller`` in lockstep), run for a
short stretch: the tumble slows. And the start-up refusals of the controllers' new parameters.
"""

import math

from geometry_msgs.msg import Vector3Stamped
import pytest
import rclpy
from ros_harness import (assert_clean_exit, DEADLINE_S, ROOT, ros_context, run_installed_loop,
                         spin_until, stamp_ns, start_executable, stop)

CONFIG = ROOT / 'install' / 'attitude_sim' / 'share' / 'attitude_sim' / 'config' / \
    'cubesat_adcs.yaml'
# The README's command lines, as arguments after --ros-args.
README_PLANT = ['--params-file', str(CONFIG), '-p', 'initial_body_rates:=[0.1, -0.08, 0.12]',
                '-p', 'lockstep:=true', '-p', 'lockstep_inputs:=[magnetorquers/command]',
                '-p', 'real_time_factor:=0.0', '-p', 'publish_clock:=true',
                '-p', 'publish_rate:=10.0']
README_CONTROLLER = ['--params-file', str(CONFIG)]


def test_the_readme_b_dot_example_slows_the_tumble():
    # 150 s of the README's run at a 10 ms step (the README's 1 ms takes ten times the wall
    # time for the same figures); paused until the probe has matched.
    limit_ns, ns = 150_000_000_000, '/bdot_example'
    plant = start_executable('attitude_node', '-r', f'__ns:={ns}', *README_PLANT,
                             '-p', 'integration_step:=0.01', '-p', 'start_paused:=true',
                             '-p', 'sim_time_limit:=150.0', '-p', 'lockstep_timeout:=0.0')
    controller = start_executable('bdot_controller', '-r', f'__ns:={ns}', *README_CONTROLLER)
    rates, commands = f'{ns}/attitude/body_rates', f'{ns}/magnetorquers/command'
    # The probe's readers matched; the plant's side of those matches may complete a moment
    # later, unobservable from here, and the plant writes a topic only once it sees a subscriber:
    # without a margin the probe may miss the sample at t = 0 (seen once under two suites).
    got = run_installed_loop(
        (plant, controller), ns, {rates: Vector3Stamped, commands: Vector3Stamped},
        lambda probe: probe.count_subscribers(f'{ns}/environment/magnetic_field') >= 1 and
        probe.count_subscribers(commands) >= 2,
        # The last sample, not a count: the probe is not in the loop, and a reader that falls
        # more than the outputs' keep-last 10 behind (a loaded machine) misses samples, so a
        # count of all 1501 could never be reached.
        lambda got: got.count(rates) and stamp_ns(got.messages[rates][-1]) >= limit_ns,
        'the sample at sim_time_limit (150 s)', margin_s=1.0)
    first, last = got.messages[rates][0], got.messages[rates][-1]
    assert (stamp_ns(first), stamp_ns(last)) == (0, limit_ns)
    speeds = [math.hypot(m.vector.x, m.vector.y, m.vector.z) for m in got.messages[rates]]
    assert speeds[0] == pytest.approx(math.hypot(0.1, -0.08, 0.12))
    assert speeds[-1] < 0.98 * speeds[0]
    dipoles = [abs(v) for m in got.messages[commands] for v in (m.vector.x, m.vector.y,
                                                                m.vector.z)]
    assert max(dipoles) == 0.2  # the config's limit: saturated while tumbling


@pytest.mark.parametrize('executable, arguments, line', [
    ('bdot_controller', [], "bdot_controller: parameter 'magnetorquer_max_dipole': the 3 "
     'per-axis limits (A m^2) are needed, as the plant has them'),
    ('bdot_controller', ['-p', 'bdot_gain:=-1.0'],
     "bdot_controller: parameter 'bdot_gain': -1 is outside (0, 1e+12]"),
    ('slew_controller', ['-p', 'actuator:=wheels'], "slew_controller: parameter 'actuator': "
     "wheels needs wheel_names, wheel_axes and wheel_inertia (as the plant's)"),
    ('slew_controller', ['-p', 'actuator:=wheels', '-p', 'wheel_names:=[a]',
                         '-p', 'wheel_axes:=[0.0, 0.0, 1.0]'],
     "slew_controller: parameter 'wheel_inertia': 0 values for 1 wheel (wheel_names)"),
])
def test_controllers_refuse_bad_start_up_parameters_with_one_line(executable, arguments, line):
    process = start_executable(executable, *arguments)
    _, err = process.communicate(timeout=DEADLINE_S)
    assert process.returncode == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(line), err


def test_the_config_starts_the_slew_controller_on_the_wheels():
    # Its own section sets actuator: wheels; the shared one the wheels' geometry.
    ns = '/config_check'
    process = start_executable('slew_controller', '-r', f'__ns:={ns}', '--params-file',
                               str(CONFIG))
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)

            def endpoints(topic, kind):
                infos = getattr(probe, f'get_{kind}_info_by_topic')(f'{ns}/{topic}')
                return [info for info in infos if info.node_name == 'slew_controller']

            spin_until(executor, lambda: endpoints('wheels/command', 'publishers') and
                       endpoints('wheels/state', 'subscriptions'), DEADLINE_S,
                       'the controller on the wheels')
            assert not endpoints('torque', 'publishers')
    finally:
        returncode, _, err = stop(process)
    assert_clean_exit(returncode, err)
    assert 'commanding 4 wheels' in err
