# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The installed attitude_node executable: start-up errors, signals, params file, namespaces.

Also determinism as fast as possible, and a torque flood.
"""

import math
import signal
import time

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.nodes.messages import message_class
from attitude_sim.nodes.plant_topics import published_topics
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import pytest
import rclpy
from rclpy.duration import Duration
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import deserialize_message
from ros_harness import (assert_clean_exit, Collector, DEADLINE_S, RELIABLE, ROOT, ros_context,
                         spin_until, stamp_ns, start_executable, status_values, statuses, stop,
                         TRACEBACK, wait_for_exit)
from sensor_msgs.msg import Imu
from std_srvs.srv import SetBool, Trigger

PARAMS_FILE = ROOT / 'install' / 'attitude_sim' / 'share' / 'attitude_sim' / 'config' / \
    'attitude_sim.yaml'


def run_until(arguments, topic, kind, samples, sig=signal.SIGINT):
    """
    Start attitude_node with ``arguments``, take ``samples`` messages of ``topic``, signal it.

    Returns ``(messages, returncode, stderr)``.
    """
    process = start_executable('attitude_node', *arguments)
    with ros_context() as (context, executor):
        probe = rclpy.create_node('probe', context=context)
        executor.add_node(probe)
        got = Collector(probe, {topic: kind})
        spin_until(executor, lambda: got.count(topic) >= samples,
                   DEADLINE_S, f'{samples} on {topic}')
    returncode, _, err = stop(process, sig)
    return got.messages[topic], returncode, err


@pytest.mark.parametrize('arguments, fragment', [
    (['-p', 'inertia:=[1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]'], "'inertia'"),
    (['-p', 'inertia:=[1.0, 1.0, 3.0]'], 'triangle'),
    (['-p', 'integrator:=leapfrog'], "'integrator'"),
    (['-p', 'real_time_factor:=0.0'], "'real_time_factor'"),
    (['-p', 'initial_quaternion:=[0.0, 0.0, 0.0, 0.0]'], "'initial_quaternion'"),
    (['-p', 'publish_rate:=-1.0'], 'publish_rate'),
    (['-p', 'publish_rate:=.nan'], "'publish_rate': must be finite, got nan"),
    (['-p', 'integration_step:=.inf'], "'integration_step': must be finite, got inf"),
    (['-p', 'real_time_factor:=1e-200'], '1e-200 is outside 0, or [0.001, 10000]'),
    (['-p', 'publish_rate:=1e-200'], '1e-200 is outside [0.001, 10000]'),
    (['-p', 'inertia:=[1.0, 1.0, 5.0]'], "attitude_node: parameter 'inertia': inertia is not "),
    (['-p', 'initial_body_rates:=[3000.0, 2000.0, 1000.0]'],
     "parameter 'initial_body_rates': initial body rates |w| = 3741.66 rad/s cannot be "
     'integrated with rk4 at 0.001 s'),
    (['-p', 'gravity_gradient:=true'],
     "attitude_node: parameter 'gravity_gradient': needs an orbit (orbit_altitude > 0)"),
    (['-p', 'wheel_names:=[a, b]', '-p', 'wheel_axes:=[0.0, 0.0, 1.0]'],
     "parameter 'wheel_axes': 3 values for 2 wheels (wheel_names); give 3 per wheel"),
    (['-p', 'lockstep_inputs:=[wheels/command]'],
     "parameter 'lockstep_inputs': wheels/command not configured (no wheels)"),
    (['-p', 'wheel_names:=[a]', '-p', 'wheel_axes:=[0.0, 0.0, 1.0]', '-p', 'wheel_inertia:=[1e-4]',
      '-p', 'wheel_max_torque:=[0.01]', '-p', 'wheel_max_speed:=[100.0]',
      '-p', 'initial_wheel_speeds:=[200.0]'],
     "parameter 'initial_wheel_speeds': initial speed 200 rad/s of wheel 0 exceeds its "
     'max_speed 100 rad/s'),
    (['-p', 'sensors:=[magnetometer]'],
     "parameter 'sensors': magnetometer needs magnetic_field: true (and an orbit)"),
    (['-p', 'sensors:=[gyro, gyro]'], "'gyro' named twice"),
    (['-p', 'sensors:=[gyro, star_tracker]', '-p', 'star_tracker.rate:=0.3'],
     "parameter 'star_tracker.rate': 0.3 Hz with publish_rate 100 Hz"),
    (['-p', 'gyro.angle_random_walk:=-1.0'], "parameter 'gyro.angle_random_walk'"),
    (['-p', 'sun_direction:=[0.0, 0.0, 0.0]'], "parameter 'sun_direction'"),
])
def test_bad_start_up_parameter_exits_2_with_one_clear_line(arguments, fragment):
    process = start_executable('attitude_node', *arguments)
    _, err = process.communicate(timeout=DEADLINE_S)
    assert process.returncode == 2, err
    # The node's own line only: not rclpy's "Invalid parameter value (...) for parameter".
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('attitude_node: parameter ') and \
        fragment in lines[0], err


@pytest.mark.parametrize('executable', ['attitude_node', 'conversion_node', 'slew_controller'])
@pytest.mark.parametrize('arguments, fragment', [
    (['--params-file', '/nonexistent/params.yaml'], "Couldn't parse params file"),
    (['--params-file'], 'No file path provided'),
    (['-p', 'inertia'], "Couldn't parse parameter override rule: '-p inertia'"),
    (['-p', 'publish_rate:=[1.0'], "Couldn't parse"),
    (['-r', 'foo'], "Couldn't parse remap rule"),
])
def test_malformed_ros_args_exit_2_with_one_line(executable, arguments, fragment):
    process = start_executable(executable, *arguments)
    _, err = process.communicate(timeout=DEADLINE_S)
    assert process.returncode == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f'{executable}: bad --ros-args: ') and \
        fragment in lines[0] and ', at /' not in lines[0], err


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_params_file_loads_and_signals_shut_down_cleanly(sig):
    _, returncode, err = run_until(['--params-file', str(PARAMS_FILE), '-p',
                                    'real_time_factor:=4.0'], 'attitude/quaternion',
                                   QuaternionStamped, 5, sig)
    assert_clean_exit(returncode, err)
    assert 'inertia' not in err  # the file's values were accepted


def test_a_ros2_param_dump_file_loads_again(tmp_path):
    # What `ros2 param dump /attitude_dynamics` writes (Jazzy ros2cli, checked by hand): every
    # parameter under /**, the unset initial attitudes as null.
    dump = tmp_path / 'dump.yaml'
    dump.write_text("""/**:
  ros__parameters:
    body_frame_id: body
    inertia:
    - 0.185
    - 0.144
    - 0.061
    inertial_frame_id: world
    initial_body_rates:
    - 0.0
    - 0.02
    - 0.0
    initial_euler_321: null
    initial_quaternion: null
    integration_step: 0.001
    integrator: rk4
    max_torque: 0.0
    publish_clock: false
    publish_rate: 100.0
    real_time_factor: 4.0
    start_paused: false
    start_type_description_service: true
    torque_timeout: 0.0
    use_sim_time: false
""")
    rates, returncode, err = run_until(['--params-file', str(dump)], 'attitude/body_rates',
                                       Vector3Stamped, 3)
    assert_clean_exit(returncode, err)
    assert rates[0].vector.y == 0.02


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_signals_while_publishing_flat_out_shut_down_cleanly(sig):
    # As fast as possible the node is inside publish() nearly all the time, so the signal
    # handler's shutdown of the context usually lands in the middle of one: that must still be
    # a quiet exit 0 (it once ended in "RCLError: Failed to publish: publisher's context is
    # invalid" and status 1, caught by hand with ros2cli).
    for attempt in range(4):
        _, returncode, err = run_until(['-p', 'real_time_factor:=0.0', '-p', 'publish_clock:=true',
                                        '-p', 'publish_rate:=1000.0'], 'attitude/body_rates',
                                       Vector3Stamped, 20, sig)
        assert_clean_exit(returncode, err, attempt)


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_signals_while_services_are_called_flat_out_shut_down_cleanly(sig):
    # A signal that lands while the node takes a service request once ended the process with
    # "SystemError: ... service_take_request ... returned a result with an exception set".
    for attempt in range(4):
        process = start_executable('attitude_node', '-p', 'real_time_factor:=0.0',
                                   '-p', 'publish_clock:=true')
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            client = probe.create_client(SetBool, '/attitude_dynamics/pause')
            spin_until(executor, client.service_is_ready, DEADLINE_S, 'the pause service')
            answered = 0
            deadline = time.monotonic() + 20
            signalled = False
            while process.poll() is None and time.monotonic() < deadline:
                futures = [client.call_async(SetBool.Request(data=False)) for _ in range(20)]
                executor.spin_once(timeout_sec=0.001)
                answered += sum(1 for future in futures if future.done())
                if answered >= 40 and process.returncode is None:
                    process.send_signal(sig)
                    signalled = True
                    break
        # One signal: a second one (stop() sends its own to a process still running) can land
        # in the interpreter's finalization, after Python has put the default handlers back,
        # and end it by the signal (status -2) on a loaded machine.
        returncode, _, err = wait_for_exit(process) if signalled else stop(process, sig)
        assert_clean_exit(returncode, err, attempt)


def test_two_spacecraft_in_two_namespaces_do_not_clash():
    one = start_executable('attitude_node', '-r', '__ns:=/sat1', '-p', 'real_time_factor:=4.0',
                           '-p', 'initial_body_rates:=[0.1, 0.0, 0.0]')
    two = start_executable('attitude_node', '-r', '__ns:=/sat2', '-p', 'real_time_factor:=4.0',
                           '-p', 'initial_body_rates:=[0.0, 0.0, -0.2]')
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            got = Collector(probe, {'/sat1/attitude/body_rates': Vector3Stamped,
                                    '/sat2/attitude/body_rates': Vector3Stamped})
            spin_until(executor, lambda: min(got.count(t) for t in got.messages) >= 5 and
                       len(got.messages) == 2, DEADLINE_S, 'both spacecraft')
    finally:
        for process in (one, two):
            assert stop(process)[0] == 0
    assert {m.vector.x for m in got.messages['/sat1/attitude/body_rates']} == {0.1}
    assert {m.vector.z for m in got.messages['/sat2/attitude/body_rates']} == {-0.2}


def record_fast_run(sim_seconds):
    """
    Return the serialized outputs of one as-fast-as-possible run, started paused so none is missed.

    A 20 kHz step and 10 Hz publishing keep the sample rate (~200/s) low enough for this Python
    subscriber to take every message even on a loaded machine.
    """
    topics = ['attitude/quaternion', 'attitude/euler', 'attitude/body_rates', 'attitude/imu',
              'attitude/angular_momentum']
    process = start_executable(
        'attitude_node', '-p', 'real_time_factor:=0.0', '-p', 'publish_clock:=true',
        '-p', 'start_paused:=true', '-p', 'integration_step:=0.00005', '-p', 'publish_rate:=10.0',
        '-p', 'initial_body_rates:=[0.3, 0.02, -0.2]', '-p', 'inertia:=[4.0, 7.0, 9.0]')
    received = {topic: [] for topic in topics}
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            types = {'attitude/imu': Imu, 'attitude/quaternion': QuaternionStamped}
            for topic in topics:
                probe.create_subscription(types.get(topic, Vector3Stamped), topic,
                                          received[topic].append, 1000, raw=True)
            client = probe.create_client(SetBool, '/attitude_dynamics/pause')
            assert client.wait_for_service(timeout_sec=DEADLINE_S)
            # Our readers matched the plant's writers; the writers' side of the same match
            # completes in the same discovery exchange (not observable from here): a margin.
            spin_until(executor, lambda: all(s.get_publisher_count() > 0
                                             for s in probe.subscriptions),
                       DEADLINE_S, 'matched subscriptions')
            time.sleep(0.5)
            future = client.call_async(SetBool.Request(data=False))
            spin_until(executor, future.done, DEADLINE_S, 'resume')
            samples = sim_seconds * 10 + 1
            spin_until(executor, lambda: min(len(v) for v in received.values()) >= samples,
                       60, f'{samples} samples per topic')
    finally:
        stop(process)
    return {topic: messages[:sim_seconds * 10 + 1] for topic, messages in received.items()}


def test_as_fast_as_possible_runs_are_bit_identical():
    runs = record_fast_run(20), record_fast_run(20)
    for run in runs:  # every sample of each run arrived, none lost or late-matched
        stamps = [stamp_ns(deserialize_message(raw, QuaternionStamped))
                  for raw in run['attitude/quaternion']]
        assert stamps == [k * 100_000_000 for k in range(201)], stamps[:5]
    for topic in runs[0]:
        differing = [k for k, (a, b) in enumerate(zip(runs[0][topic], runs[1][topic]))
                     if a != b]
        assert not differing, f'{topic}: samples {differing[:5]} differ'


def test_torque_flood_neither_crashes_nor_corrupts_the_state():
    process = start_executable('attitude_node', '-p', 'real_time_factor:=1.0',
                               '-p', 'initial_body_rates:=[0.3, 0.02, -0.2]',
                               '-p', 'inertia:=[4.0, 7.0, 9.0]', '-p', 'publish_rate:=50.0')
    bad = [((math.nan, 0.0, 0.0), ''), ((0.0, math.inf, 0.0), 'body'),
           ((1.0, 1.0, 1.0), 'moon'), ((0.0, 0.0, 0.0), 'world'), ((0.0, 0.0, 0.0), '')]
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            got = Collector(probe, {'attitude/body_rates': Vector3Stamped})
            publisher = probe.create_publisher(Vector3Stamped, 'torque', 10)
            spin_until(executor, lambda: publisher.get_subscription_count() > 0,
                       DEADLINE_S, 'node')
            message = Vector3Stamped()
            for sent in range(30_000):  # as fast as this process can (rates: bench/)
                (message.vector.x, message.vector.y, message.vector.z), \
                    message.header.frame_id = bad[sent % len(bad)]
                publisher.publish(message)
                if sent % 100 == 0:
                    executor.spin_once(timeout_sec=0)
            count = got.count('attitude/body_rates')
            spin_until(executor, lambda: got.count('attitude/body_rates') > count + 25, 10,
                       'samples after the flood')
    finally:
        returncode, _, err = stop(process)
    assert_clean_exit(returncode, err)
    assert 'dropped; last good torque kept' in err
    # Only zero torques were valid: the published trajectory is the torque-free one.
    reference = AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values([4.0, 7.0, 9.0]), initial_quaternion=(0, 0, 0, 1),
        initial_body_rates=(0.3, 0.02, -0.2), integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=50.0))
    for message in got.messages['attitude/body_rates']:
        expected = reference.advance(stamp_ns(message))[-1]
        assert (message.vector.x, message.vector.y, message.vector.z) == expected.body_rates


def test_the_last_command_sent_after_a_flood_is_in_force_and_stays():
    # Two publishers (two DDS participants, as two processes would be) flood torques; then a
    # third sends zero torque. With I = identity, dw/dt = M: once the zero command is in force
    # the body rates stay constant, and any flood message applied after it would show. Reliable
    # delivery retransmits the floods' backlog after they stop, out of the order of sending;
    # the plant keeps the command sent last (DDS source timestamps). Samples are told apart by
    # when the plant published them (their source timestamps, the same machine clock as the
    # commands'), not by when this process got them: on a loaded machine it gets them late.
    process = start_executable('attitude_node', '-p', 'inertia:=[1.0, 1.0, 1.0]',
                               '-p', 'publish_rate:=100.0', '-p', 'real_time_factor:=1.0')
    contexts = [rclpy.Context() for _ in range(3)]
    try:
        for context in contexts:
            rclpy.init(context=context)
        nodes = [rclpy.create_node(f'commander{k}', context=c) for k, c in enumerate(contexts)]
        publishers = [node.create_publisher(Vector3Stamped, 'torque', 10) for node in nodes]
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            samples = []  # (published at, ns of the machine clock; body rates)
            reader = probe.create_subscription(
                Vector3Stamped, 'attitude/body_rates',
                lambda message, info: samples.append((info['source_timestamp'],
                                                      vector3(message))), RELIABLE)
            spin_until(executor, lambda: all(p.get_subscription_count() > 0 for p in publishers)
                       and reader.get_publisher_count() > 0 and samples, DEADLINE_S,
                       'matched both ways')
            # A publisher that sees the plant is not yet seen by it: a volatile reader that
            # matches a writer later skips what it sent before. A zero torque (no change at
            # rest) from each, acknowledged by the plant, proves the plant reads every one.
            for publisher in publishers:
                publisher.publish(Vector3Stamped())
                assert publisher.wait_for_all_acked(Duration(seconds=DEADLINE_S))
            flood, final = Vector3Stamped(), Vector3Stamped()
            flood.vector.x, flood.vector.y = 0.01, -0.02
            for round_ in range(3):
                flood_sent_ns = time.time_ns()
                for sent in range(5000):
                    flood.vector.z = 0.001 * (sent % 7)
                    publishers[sent % 2].publish(flood)
                    if sent % 200 == 0:
                        executor.spin_once(timeout_sec=0)
                final_sent_ns = time.time_ns()
                publishers[2].publish(final)

                def since_final():
                    return [rates for t, rates in samples if t >= final_sent_ns]

                # Every flood torque changes the rates at every sample, the final zero torque
                # none: the rates settle only once the final command is in force (how soon is
                # the bench's business: on a loaded machine the plant works through the floods'
                # backlog first) ...
                spin_until(executor, lambda: len(set(since_final()[-100:])) == 1 and
                           len(since_final()) >= 100, DEADLINE_S, 'the final command in force')
                settled = len(since_final()) - 100
                # ... and nothing sent before it replaces it later: 100 more samples unchanged.
                spin_until(executor, lambda: len(since_final()) >= settled + 200, DEADLINE_S,
                           'samples after the final command')
                after = since_final()[settled:]
                assert set(after) == {after[0]}, round_
                before = [rates for t, rates in samples if t < flood_sent_ns]
                assert after[0] != before[-1], round_  # the flood acted before it
    finally:
        for context in contexts:
            rclpy.try_shutdown(context=context)
        returncode, _, err = stop(process)
    assert_clean_exit(returncode, err)


def vector3(message):
    return (message.vector.x, message.vector.y, message.vector.z)


def test_a_factor_the_machine_cannot_keep_leaves_the_node_responsive_and_says_so():
    # 10000x with 1 kHz steps and every topic at 100 Hz is beyond any machine: services and
    # parameter calls must still be answered, and /diagnostics report the achieved factor.
    process = start_executable('attitude_node', '-p', 'real_time_factor:=10000.0',
                               '-p', 'publish_rate:=100.0')
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            got = Collector(probe, {'/diagnostics': DiagnosticArray})
            # Every topic subscribed, so that every one is written (none is, unheard).
            for topic, type_name in published_topics().items():
                if topic != '/diagnostics':
                    probe.create_subscription(message_class(type_name), topic, lambda _: None,
                                              RELIABLE)
            pause = probe.create_client(SetBool, '/attitude_dynamics/pause')
            parameters = AsyncParameterClient(probe, '/attitude_dynamics')
            spin_until(executor, lambda: pause.service_is_ready() and
                       parameters.services_are_ready(), DEADLINE_S, 'services')
            spin_until(executor, lambda: any(achieved(s) for s in pace(got)), DEADLINE_S,
                       'an achieved factor in /diagnostics')
            for data in (True, False, True, False):
                future = pause.call_async(SetBool.Request(data=data))
                spin_until(executor, future.done, DEADLINE_S, f'pause {data}')
                assert future.result().success
            future = parameters.set_parameters([Parameter('max_torque', value=0.5)])
            spin_until(executor, future.done, DEADLINE_S, 'set_parameters')
            assert future.result().results[0].successful
            # Time is given up only once more than 1 s of wall time's worth is due (the
            # pace restarts at each resume): a status within 1 s of the last one may say OK.
            count = len(pace(got))
            spin_until(executor, lambda: len(pace(got)) > count and
                       pace(got)[-1].level == DiagnosticStatus.WARN, DEADLINE_S,
                       'a WARN pace status after the calls')
    finally:
        returncode, _, err = stop(process)
    status = pace(got)[-1]
    assert 0 < achieved(status) < 10000
    assert 'cannot keep real_time_factor' in status.message
    assert_clean_exit(returncode, err)


def pace(got):
    return statuses(got.messages['/diagnostics'], 'pace and inputs')


def achieved(status):
    text = status_values(status).get('real_time_factor_achieved', 'n/a')
    return None if text == 'n/a' else float(text)


@pytest.mark.parametrize('torque, frame', [((1e3, 0.0, 0.0), 'world'), ((1e60, 0.0, 0.0), 'body')])
def test_a_state_that_cannot_be_integrated_halts_loudly_and_reset_recovers(torque, frame):
    # It used to die with a ZeroDivisionError or "q has non-finite entries" within seconds.
    process = start_executable('attitude_node', '-p', 'real_time_factor:=0.0',
                               '-p', 'publish_clock:=true')
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            got = Collector(probe, {'/diagnostics': DiagnosticArray})
            publisher = probe.create_publisher(Vector3Stamped, 'torque', 10)
            reset = probe.create_client(Trigger, '/attitude_dynamics/reset')
            spin_until(executor, lambda: publisher.get_subscription_count() > 0 and
                       reset.service_is_ready(), DEADLINE_S, 'the node')
            command = Vector3Stamped()
            command.header.frame_id = frame
            command.vector.x, command.vector.y, command.vector.z = torque
            # Sent until it acts: the writer can see the plant's reader before that reader has
            # matched it, and a volatile reader skips what was sent before it matched (seen
            # when this ran after test_lockstep).
            resend = probe.create_timer(0.2, lambda: publisher.publish(command))
            publisher.publish(command)

            def plant_statuses():
                return statuses(got.messages['/diagnostics'], 'attitude plant')

            spin_until(executor, lambda: any(s.level == DiagnosticStatus.ERROR
                                             for s in plant_statuses()), DEADLINE_S, 'an ERROR')
            probe.destroy_timer(resend)
            halted = [s for s in plant_statuses() if s.level == DiagnosticStatus.ERROR][0]
            assert halted.message.startswith('halted at t = ') and 'reset' in halted.message
            assert status_values(halted)['halted'] == 'true'
            # It says so again while halted, and lives on.
            count = len(plant_statuses())
            spin_until(executor, lambda: len(plant_statuses()) > count, DEADLINE_S, 'a repeat')
            assert process.poll() is None
            # Zero torque and a reset: integrating again from t = 0.
            command.vector.x = 0.0
            publisher.publish(command)
            future = reset.call_async(Trigger.Request())
            spin_until(executor, future.done, DEADLINE_S, 'reset')
            count = len(plant_statuses())
            spin_until(executor, lambda: any(s.level == DiagnosticStatus.OK
                                             for s in plant_statuses()[count:]), DEADLINE_S,
                       'OK')
    finally:
        returncode, _, err = stop(process)
    assert returncode == 0 and TRACEBACK not in err, err
    assert '[ERROR]' in err and 'halted at t = ' in err
