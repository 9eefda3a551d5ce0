# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The converter used as a service: request/reply semantics and ConversionClient.

The converter is the installed ``conversion_node`` in a subprocess, each test in a namespace
of its own; scipy's ``Rotation`` is the oracle (see ``test_conversion_node.py``).
"""

import contextlib
import itertools
import json
import math
import os
import subprocess
import sys
import threading

from attitude_sim.nodes.conversion_client import (ConversionClient, ConversionMismatchError,
                                                  ConversionTimeout, STAMP_VALUES)
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
from rcl_interfaces.msg import ParameterEvent
import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import (ExternalShutdownException, MultiThreadedExecutor,
                             SingleThreadedExecutor)
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from ros_harness import (Collector, INSTALL_ENV, ROOT, ros_context, spin_until, stamp_ns,
                         start_executable, stop, TRACEBACK)
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu
from test_conversion_node import body_rates
from test_rotations_support import scipy_sequence

TIMEOUT_S = 20.0  # generous: discovery and a loaded 2-core machine, never the expected path
OUTPUTS = {'euler_out': Vector3Stamped, 'axis_angle_out': Vector3Stamped,
           'euler_rates_out': Vector3Stamped, 'quaternion_out': QuaternionStamped}
_namespaces = itertools.count()


@contextlib.contextmanager
def converter(*parameters):
    """Start conversion_node in a fresh namespace; yield its name; check a clean exit."""
    namespace = f'/svc{os.getpid()}_{next(_namespaces)}'
    process = start_executable('conversion_node', '-r', f'__ns:={namespace}', *itertools.chain(
        *(('-p', p) for p in parameters)))
    try:
        yield f'{namespace}/attitude_converter'
    finally:
        returncode, _, err = stop(process)
    assert returncode == 0 and TRACEBACK not in err, err


def euler_truth(rotation, sequence, degrees):
    return rotation.as_euler(scipy_sequence(sequence), degrees=degrees)


def imu_message(quaternion, omega=(0.0, 0.0, 0.0), frame_id='imu'):
    message = Imu()
    message.header.frame_id = frame_id
    o, w = message.orientation, message.angular_velocity
    o.x, o.y, o.z, o.w = (float(v) for v in quaternion)
    w.x, w.y, w.z = (float(v) for v in omega)
    return message


def canonical(quaternion):
    return quaternion * np.sign(quaternion[3])


@pytest.mark.parametrize('sequence, degrees', [('321', False), ('313', True), ('132', False)])
def test_each_request_kind_returns_the_conversion_scipy_gives(sequence, degrees):
    rng = np.random.default_rng(int(sequence))
    scale = 180.0 / math.pi if degrees else 1.0
    with converter(f'sequence:={sequence}', f'degrees:={str(degrees).lower()}') as name, \
            ros_context() as (context, _):
        # A script: the node is in no executor, and the first call comes at once, while the
        # converter may still be starting (the call waits for the matches within its timeout).
        client = ConversionClient(rclpy.create_node('script', context=context), name)
        for rotation in Rotation.random(5, random_state=rng):
            truth = euler_truth(rotation, sequence, degrees)
            q = rotation.as_quat() * rng.uniform(0.5, 2.0) * rng.choice([-1.0, 1.0])
            result = client.convert_quaternion(q, TIMEOUT_S, frame_id='world')
            assert (result.sequence, result.degrees) == (sequence, degrees)
            assert np.allclose(result.euler, truth, rtol=0, atol=1e-9 * scale)
            assert np.allclose(result.rotation_vector, rotation.as_rotvec(), rtol=0, atol=1e-12)

            result = client.convert_euler(truth, sequence, TIMEOUT_S, degrees=degrees)
            assert np.allclose(result.quaternion, canonical(rotation.as_quat()), atol=1e-12)

            rates = rng.normal(size=3)
            omega = body_rates(lambda a: Rotation.from_euler(scipy_sequence(sequence), a),
                               euler_truth(rotation, sequence, False), rates)
            result = client.convert_imu(imu_message(rotation.as_quat(), omega), TIMEOUT_S)
            assert np.allclose(result.euler, truth, rtol=0, atol=1e-9 * scale)
            assert np.allclose(result.euler_rates, rates * scale, rtol=0, atol=1e-6 * scale)
        client.destroy()


# The replies each output carries for one request_each_kind.
EACH_KIND = {'euler_out': 2, 'axis_angle_out': 1, 'quaternion_out': 1, 'euler_rates_out': 1}


def request_each_kind(client, frame_id):
    """One request of each kind from ``client``, all with ``frame_id``: replies on every output."""
    client.convert_quaternion((0, 0, 0, 1), TIMEOUT_S, frame_id=frame_id)
    client.convert_euler((0, 0, 0), '321', TIMEOUT_S, frame_id=frame_id)
    client.convert_imu(imu_message((0, 0, 0, 1), (0.1, 0, 0), frame_id), TIMEOUT_S)


def observer(context, name):
    """Return a node collecting every output of the converter ``name``, and its collector."""
    node = rclpy.create_node('observer', context=context)
    return node, Collector(node, {f'{name}/{t}': kind for t, kind in OUTPUTS.items()})


def test_concurrent_callers_each_get_exactly_their_replies():
    """Two callers in two contexts (two DDS participants, as two processes) at once."""
    count = 100
    rotations = Rotation.random(2 * count, random_state=np.random.default_rng(3))
    results, errors = {}, []
    start = threading.Barrier(2, timeout=2 * TIMEOUT_S)

    def caller(index, name):
        try:
            with ros_context() as (context, _):
                client = ConversionClient(rclpy.create_node(f'caller{index}', context=context),
                                          name)
                # Matched and ready, then both at once: each sees the other's replies.
                client.convert_quaternion((0, 0, 0, 1), TIMEOUT_S, frame_id=f'ready{index}')
                start.wait()
                frame = f'caller{index}'
                for k in range(index * count, (index + 1) * count):
                    q = rotations[k].as_quat()
                    if index == 0:  # quaternion requests: euler_out and axis_angle_out
                        results[k] = client.convert_quaternion(q, TIMEOUT_S, frame_id=frame)
                    elif k % 2:  # euler requests: quaternion_out
                        results[k] = client.convert_euler(rotations[k].as_euler('ZYX'), '321',
                                                          TIMEOUT_S, frame_id=frame)
                    else:  # Imu requests: euler_out (shared with caller 0) and rates
                        results[k] = client.convert_imu(imu_message(q, frame_id=frame),
                                                        TIMEOUT_S)
                client.destroy()
        except Exception as error:  # reported by the test's thread
            errors.append(error)

    with converter() as name, ros_context() as (context, executor):
        node, got = observer(context, name)
        executor.add_node(node)
        spin_until(executor, lambda: all(s.get_publisher_count() > 0 for s in node.subscriptions),
                   TIMEOUT_S, 'the observer matched')
        # That is the observer's side of the matches; the converter's side may complete a
        # moment later, and until it does the observer misses replies (seen once under two
        # suites). A reply of each kind received shows it complete on every output.
        with ConversionClient(node, name) as first:
            request_each_kind(first, 'first')
        observed(executor, got, name, 'first')
        threads = [threading.Thread(target=caller, args=(i, name)) for i in range(2)]
        for thread in threads:
            thread.start()
        spin_until(executor, lambda: not any(t.is_alive() for t in threads), 10 * TIMEOUT_S,
                   'both callers done')
        # One more request of each kind, and their replies: on each topic everything the
        # converter published before them has arrived, so the counts below are final.
        with ConversionClient(node, name) as last:
            request_each_kind(last, 'last')
        observed(executor, got, name, 'last')
    assert not errors, errors
    for k, rotation in enumerate(rotations):
        if k < count:
            assert np.allclose(results[k].euler, rotation.as_euler('ZYX'), atol=1e-9)
            assert np.allclose(results[k].rotation_vector, rotation.as_rotvec(), atol=1e-12)
        elif k % 2:
            assert np.allclose(results[k].quaternion, canonical(rotation.as_quat()), atol=1e-12)
        else:
            assert np.allclose(results[k].euler, rotation.as_euler('ZYX'), atol=1e-9)
            assert results[k].euler_rates == (0.0, 0.0, 0.0)

    def frames(topic):
        messages = got.messages[f'{name}/{topic}']
        # Every request has a stamp of its own, a valid Time: none was answered twice.
        assert len({stamp_ns(m) for m in messages}) == len(messages), topic
        assert all(0 <= m.header.stamp.sec < 2**31 and 0 <= m.header.stamp.nanosec < 10**9
                   for m in messages)
        return sorted(m.header.frame_id for m in messages)

    # Exactly one reply per request on each output it feeds, and nothing else.
    half = count // 2
    assert STAMP_VALUES == 2**31 * 10**9
    ready = ['ready0', 'ready1']
    ends = {topic: ['first'] * n + ['last'] * n for topic, n in EACH_KIND.items()}
    assert frames('euler_out') == ['caller0'] * count + ['caller1'] * half + ends['euler_out'] + \
        ready
    assert frames('axis_angle_out') == ['caller0'] * count + ends['axis_angle_out'] + ready
    assert frames('quaternion_out') == ['caller1'] * half + ends['quaternion_out']
    assert frames('euler_rates_out') == ['caller1'] * half + ends['euler_rates_out']


def observed(executor, got, name, frame_id):
    """Spin until ``got`` holds the replies of ``request_each_kind(client, frame_id)``."""
    spin_until(executor, lambda: all(
        sum(m.header.frame_id == frame_id for m in got.messages[f'{name}/{topic}']) == n
        for topic, n in EACH_KIND.items()), TIMEOUT_S, f'the {frame_id!r} replies')


CALLER_PROGRAM = """
import json, sys
import rclpy
from attitude_sim.nodes.conversion_client import ConversionClient
rclpy.init()
client = ConversionClient(rclpy.create_node(sys.argv[3]), sys.argv[1])
for line in sys.stdin:
    q = json.loads(line)
    print(json.dumps(client.convert_quaternion(q, float(sys.argv[2])).euler), flush=True)
"""


def test_a_restarted_converter_is_matched_again_and_its_new_parameters_read():
    rotation = Rotation.from_euler('ZXZ', [0.3, 0.5, -0.2])
    with ros_context() as (context, executor):
        probe = rclpy.create_node('probe', context=context)
        executor.add_node(probe)
        with converter('sequence:=321') as name:
            client = ConversionClient(probe, name)
            assert client.convert_quaternion(rotation.as_quat(), TIMEOUT_S).sequence == '321'
            watch = probe.create_subscription(Vector3Stamped, f'{name}/euler_out',
                                              lambda _: None, 10)
            spin_until(executor, lambda: watch.get_publisher_count() == 1, TIMEOUT_S, 'matched')
        spin_until(executor, lambda: watch.get_publisher_count() == 0, TIMEOUT_S,
                   'the converter gone from the graph')
        namespace = name.rsplit('/', 1)[0]
        process = start_executable('conversion_node', '-r', f'__ns:={namespace}',
                                   '-p', 'sequence:=313')
        try:
            # At once: the call waits for the new converter's matches and reads its sequence.
            result = client.convert_quaternion(rotation.as_quat(), TIMEOUT_S)
        finally:
            returncode, _, err = stop(process)
        client.destroy()
    assert returncode == 0, err
    assert result.sequence == '313'
    assert np.allclose(result.euler, rotation.as_euler('ZXZ'), atol=1e-12)


def test_two_caller_processes_at_once():
    rotations = Rotation.random(60, random_state=np.random.default_rng(5))
    with converter() as name:
        callers = [subprocess.Popen(
            [sys.executable, '-c', CALLER_PROGRAM, name, str(TIMEOUT_S), f'caller{i}'], cwd=ROOT,
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
            env={**os.environ, **INSTALL_ENV}) for i in range(2)]
        requests = [[json.dumps(list(r.as_quat())) for r in rotations[i::2]] for i in range(2)]
        outputs = []
        # Both get all their requests before either is read: they run at the same time.
        for caller, lines in zip(callers, requests):
            caller.stdin.write('\n'.join(lines) + '\n')
            caller.stdin.flush()
        for caller in callers:
            out, err = caller.communicate(timeout=10 * TIMEOUT_S)
            assert caller.returncode == 0, err
            outputs.append([json.loads(line) for line in out.splitlines()])
    for i, euler in enumerate(outputs):
        assert np.allclose(euler, rotations[i::2].as_euler('ZYX'), atol=1e-9)


def diagnostics_of(messages, name):
    """Return the values (a dict) and the last conversions status of the converter ``name``."""
    for message in reversed(messages):
        for status in message.status:
            if status.name == f'{name}: conversions':
                return {kv.key: int(kv.value) for kv in status.values}, status
    return None, None


def test_a_dropped_request_times_out_and_is_counted_on_diagnostics():
    good = Rotation.from_euler('ZYX', [0.4, -0.3, 0.2])
    no_orientation = imu_message(good.as_quat())
    no_orientation.orientation_covariance[0] = -1.0
    singular = Rotation.from_euler('ZYX', [0.7, math.pi / 2, 0.0]).as_quat()
    with converter() as name, ros_context() as (context, executor):
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'/diagnostics': DiagnosticArray})
        client = ConversionClient(probe, name)
        assert np.allclose(client.convert_quaternion(good.as_quat(), TIMEOUT_S).euler,
                           good.as_euler('ZYX'), atol=1e-12)
        # Matched and answering: what is not answered now was dropped by the converter.
        for request in (lambda: client.convert_quaternion((0, 0, 0, 0), 2.0),
                        lambda: client.convert_euler((0.0, math.nan, 0.0), '321', 2.0),
                        lambda: client.convert_imu(no_orientation, 2.0)):
            with pytest.raises(ConversionTimeout) as raised:
                request()
            assert '_dropped on /diagnostics' in str(raised.value), raised.value
        # Partial: euler_out but no rates, at once (not a timeout).
        assert client.convert_imu(imu_message(singular, (0.1, 0.2, 0.3)), TIMEOUT_S)[1] is None
        assert np.allclose(client.convert_quaternion(good.as_quat(), TIMEOUT_S).euler,
                           good.as_euler('ZYX'), atol=1e-12)
        executor.add_node(probe)
        expected = {'quaternion_in_received': 3, 'quaternion_in_converted': 2,
                    'quaternion_in_partial': 0, 'quaternion_in_dropped': 1,
                    'euler_in_received': 1, 'euler_in_converted': 0, 'euler_in_partial': 0,
                    'euler_in_dropped': 1, 'imu_in_received': 2, 'imu_in_converted': 0,
                    'imu_in_partial': 1, 'imu_in_dropped': 1}
        received = {k: v for k, v in expected.items() if k.endswith('_received')}

        def all_counted():  # counts only grow: once every request is in, they are final
            values = diagnostics_of(got.messages['/diagnostics'], name)[0] or {}
            return all(values.get(k) == v for k, v in received.items())

        spin_until(executor, all_counted, TIMEOUT_S, 'every request counted on /diagnostics')
        values, status = diagnostics_of(got.messages['/diagnostics'], name)
        client.destroy()
    assert values == expected
    assert status.hardware_id == name


def test_imu_replies_without_rates_return_at_once_with_none():
    axes = scipy_sequence('321')
    locked = Rotation.from_euler(axes, [0.7, math.pi / 2, 0.2])
    regular = Rotation.from_euler(axes, [0.1, 0.6, 0.2])
    with converter() as name, ros_context() as (context, _):
        client = ConversionClient(rclpy.create_node('script', context=context), name)
        # At the Euler-rate singularity: the gimbal-lock angles (third 0), no rates.
        result = client.convert_imu(imu_message(locked.as_quat(), (0.1, -0.2, 0.3)), TIMEOUT_S)
        assert result.euler_rates is None and result.euler[2] == 0.0
        assert np.allclose(Rotation.from_euler(axes, result.euler).as_matrix(),
                           locked.as_matrix(), atol=1e-12)
        # No angular velocity (REP 145), a non-finite one: Euler angles, no rates.
        for omega, covariance in (((0.1, 0.2, 0.3), -1.0), ((math.nan, 0.0, 0.0), 0.0)):
            message = imu_message(regular.as_quat(), omega)
            message.angular_velocity_covariance[0] = covariance
            result = client.convert_imu(message, TIMEOUT_S)
            assert result.euler_rates is None
            assert np.allclose(result.euler, regular.as_euler(axes), atol=1e-12)
        # A regular one has rates.
        result = client.convert_imu(imu_message(regular.as_quat(), (0.1, -0.2, 0.3)), TIMEOUT_S)
        assert result.euler_rates is not None
        client.destroy()


def wait_for(predicate, what):
    """Wait (another thread spins) until ``predicate()``; fail after TIMEOUT_S."""
    event = threading.Event()
    for _ in range(int(TIMEOUT_S / 0.01)):
        if predicate():
            return
        event.wait(0.01)
    raise AssertionError(f'timed out after {TIMEOUT_S} s waiting for {what}')


@contextlib.contextmanager
def spinning(executor):
    """Spin ``executor`` in a background thread for the duration of the block."""
    stopping = threading.Event()

    def spin():
        while not stopping.is_set():
            executor.spin_once(timeout_sec=0.01)

    thread = threading.Thread(target=spin)
    thread.start()
    try:
        yield
    finally:
        stopping.set()
        thread.join()


def test_a_sequence_or_unit_other_than_the_converters_is_refused_and_changes_are_followed():
    rotation = Rotation.from_euler('ZXZ', [0.3, 0.5, -0.2])
    with converter('sequence:=321') as name, ros_context() as (context, executor):
        probe = rclpy.create_node('probe', context=context)
        replies = f'{name}/quaternion_out'
        got = Collector(probe, {replies: QuaternionStamped, '/parameter_events': ParameterEvent})
        client = ConversionClient(probe, name)
        parameters = AsyncParameterClient(probe, name)
        executor.add_node(probe)
        with spinning(executor):
            assert client.parameters(TIMEOUT_S) == {'sequence': '321', 'degrees': False}
            for angles, sequence, degrees in (((0.3, 0.5, -0.2), '313', False),
                                              ((17.0, 28.0, -11.0), '321', True)):
                with pytest.raises(ConversionMismatchError) as raised:
                    client.convert_euler(angles, sequence, TIMEOUT_S, degrees=degrees)
                assert 'nothing was sent' in str(raised.value)
            with pytest.raises(ConversionMismatchError):
                client.convert_quaternion(rotation.as_quat(), TIMEOUT_S, sequence='313')
            # In the converter's terms it works; the refused requests never reached it (their
            # replies would have come first on the same topic).
            client.convert_euler(rotation.as_euler('ZYX'), '321', TIMEOUT_S)
            wait_for(lambda: got.count(replies) > 0, 'the reply')
            assert got.count(replies) == 1

            def set_parameters(*changes):
                # As `ros2 param set` does, through the parameter services; then until the
                # event has reached this process (the probe shares the client's participant),
                # so it is in the client's queue before any reply, which DDS does not order
                # against it (the contract: a change whose event comes after the reply is
                # not seen by that call).
                events = len(got.messages['/parameter_events'])
                future = parameters.set_parameters(list(changes))
                wait_for(future.done, 'set_parameters')
                assert all(result.successful for result in future.result().results)
                wait_for(lambda: any(event.node == name and event.changed_parameters for event
                                     in got.messages['/parameter_events'][events:]),
                         'the parameter event')

            set_parameters(Parameter('sequence', value=313), Parameter('degrees', value=True))
            # The client has not looked since: its first request in the old terms learns the
            # change while waiting, and is refused instead of answered in the new terms.
            with pytest.raises(ConversionMismatchError):
                client.convert_euler(rotation.as_euler('ZYX'), '321', TIMEOUT_S)
            assert client.parameters(TIMEOUT_S) == {'sequence': '313', 'degrees': True}
            result = client.convert_euler(rotation.as_euler('ZXZ', degrees=True), '313',
                                          TIMEOUT_S, degrees=True)
            assert np.allclose(result.quaternion, canonical(rotation.as_quat()), atol=1e-12)
            # Back, and a request that states no terms: the result is in the new ones.
            set_parameters(Parameter('sequence', value='132'))
            result = client.convert_quaternion(rotation.as_quat(), TIMEOUT_S)
            assert (result.sequence, result.degrees) == ('132', True)
            assert np.allclose(result.euler, rotation.as_euler('XZY', degrees=True), atol=1e-9)
        client.destroy()


def test_calls_from_inside_callbacks_of_any_executor_and_from_several_threads():
    rotation = Rotation.from_euler('ZYX', [0.4, -0.3, 0.2])
    truth = rotation.as_euler('ZYX')
    with converter() as name:
        # Inside a timer callback of the executor that spins the caller's node: a
        # single-threaded one, the EventsExecutor, a multi-threaded one (two callbacks at once).
        for make_executor, calls in ((SingleThreadedExecutor, 1), (EventsExecutor, 1),
                                     (MultiThreadedExecutor, 2)):
            with ros_context() as (context, _):
                node = rclpy.create_node('user', context=context)
                client = ConversionClient(node, name)
                executor = make_executor(context=context)
                results = []
                group = ReentrantCallbackGroup()

                def on_timer(timer_holder):
                    timer_holder[0].cancel()
                    try:
                        results.append(client.convert_quaternion(rotation.as_quat(), TIMEOUT_S))
                    except Exception as error:
                        results.append(error)

                for _ in range(calls):
                    holder = []
                    holder.append(node.create_timer(0.01, lambda h=holder: on_timer(h), group))
                executor.add_node(node)
                spin_until(executor, lambda: len(results) == calls, 2 * TIMEOUT_S,
                           f'{calls} calls from callbacks of a {make_executor.__name__}')
                executor.shutdown()
                client.destroy()
            for result in results:
                assert not isinstance(result, Exception), result
                assert np.allclose(result.euler, truth, atol=1e-12)
        # One client, four threads at once, the node spun in the background.
        with ros_context() as (context, executor):
            node = rclpy.create_node('user', context=context)
            client = ConversionClient(node, name)
            executor.add_node(node)
            rotations = Rotation.random(4 * 10, random_state=np.random.default_rng(9))
            answers = [None] * len(rotations)

            def worker(first):
                for k in range(first, len(rotations), 4):
                    answers[k] = client.convert_quaternion(rotations[k].as_quat(), TIMEOUT_S)

            threads = [threading.Thread(target=worker, args=(i,)) for i in range(4)]
            for thread in threads:
                thread.start()
            spin_until(executor, lambda: not any(t.is_alive() for t in threads),
                       10 * TIMEOUT_S, 'four threads')
            client.destroy()
        for answer, rotation in zip(answers, rotations):
            assert np.allclose(answer.euler, rotation.as_euler('ZYX'), atol=1e-9)


def test_without_a_converter_the_call_times_out_naming_the_missing_match():
    with ros_context() as (context, _):
        client = ConversionClient(rclpy.create_node('script', context=context),
                                  '/nobody/attitude_converter')
        with pytest.raises(ConversionTimeout) as raised:
            client.convert_quaternion((0.0, 0.0, 0.0, 1.0), 1.0)
        assert 'matched on quaternion_in' in str(raised.value)
        client.destroy()
        with pytest.raises(RuntimeError):
            client.convert_quaternion((0.0, 0.0, 0.0, 1.0), 1.0)


def test_a_shutdown_of_the_context_ends_a_waiting_call():
    with ros_context() as (context, _):
        client = ConversionClient(rclpy.create_node('script', context=context),
                                  '/nobody/attitude_converter')
        # Whether the shutdown comes before or while the call waits, it ends the call.
        shutdown = threading.Timer(0.5, rclpy.shutdown, kwargs={'context': context})
        shutdown.start()
        with pytest.raises(ExternalShutdownException):
            client.convert_quaternion((0.0, 0.0, 0.0, 1.0), 2 * TIMEOUT_S)
        shutdown.join()
