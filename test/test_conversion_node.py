# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
conversion_node: every input -> output pair against scipy, parameters, bad input, one process.

scipy's ``Rotation`` is the independent oracle: our intrinsic ``'321'`` is its uppercase
``'ZYX'``, its quaternions are scalar-last like ROS, ``as_matrix()`` is ``R`` and ``as_euler``
returns the angles in the order of application (our digit order), which the topics reverse.
"""

import math
import signal
import time

from attitude_sim.core.rotations import EULER_SEQUENCES
from attitude_sim.nodes.conversion_node import ConversionNode
from attitude_sim.nodes.parameters import ParameterError
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from ros_harness import (assert_clean_exit, Collector, DEADLINE_S, RELIABLE, ros_context,
                         spin_until, stamp_ns, start_executable, stop)
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import Imu
from test_rotations_support import scipy_sequence

PREFIX = '/attitude_converter/'
INPUTS = {'quaternion_in': QuaternionStamped, 'euler_in': Vector3Stamped, 'imu_in': Imu}
OUTPUTS = {'euler_out': Vector3Stamped, 'axis_angle_out': Vector3Stamped,
           'euler_rates_out': Vector3Stamped, 'quaternion_out': QuaternionStamped}
SEQUENCES = sorted(EULER_SEQUENCES)
TIMEOUT_S = DEADLINE_S


class Rig:
    """The node under test, a probe node publishing its inputs and collecting its outputs."""

    def __init__(self, context, executor, **parameters):
        self.executor = executor
        self.node = ConversionNode(context=context, parameter_overrides=[
            Parameter(name, value=value) for name, value in parameters.items()])
        self.probe = rclpy.create_node('probe', context=context)
        self.got = Collector(self.probe, {PREFIX + t: kind for t, kind in OUTPUTS.items()})
        self.publishers = {t: self.probe.create_publisher(kind, PREFIX + t, RELIABLE)
                           for t, kind in INPUTS.items()}
        executor.add_node(self.node)
        executor.add_node(self.probe)
        # Both directions matched before anything is sent: a volatile reliable message
        # published before discovery is lost, which would look like a drop by the node.
        spin_until(executor, lambda: all(
            p.get_subscription_count() > 0 for p in self.publishers.values()) and all(
            s.get_publisher_count() > 0 for s in self.probe.subscriptions), TIMEOUT_S,
            'discovery')

    def messages(self, topic):
        return self.got.messages[PREFIX + topic]

    def count(self, topic):
        return self.got.count(PREFIX + topic)

    def send(self, topic, message, expect=()):
        """Publish ``message``; spin until every topic in ``expect`` got one more message."""
        targets = {t: self.count(t) + 1 for t in expect}
        self.publishers[topic].publish(message)
        spin_until(self.executor, lambda: all(self.count(t) >= n for t, n in targets.items()),
                   TIMEOUT_S, f'{sorted(targets)} after {topic}')

    def set_parameters(self, **parameters):
        return self.node.set_parameters([Parameter(k, value=v) for k, v in parameters.items()])


def stamped(kind, k, values=None):
    """Make a ``kind`` message stamped ``k`` ms with frame ``f<k>``, its main field set."""
    message = kind()
    message.header.stamp.sec, message.header.stamp.nanosec = divmod(k * 1_000_000, 10**9)
    message.header.frame_id = f'f{k}'
    if values is not None:
        if kind is QuaternionStamped:
            q = message.quaternion
            q.x, q.y, q.z, q.w = (float(v) for v in values)
        elif kind is Vector3Stamped:
            v = message.vector
            v.x, v.y, v.z = (float(v) for v in values)
    return message


def imu(k, quaternion, omega=(0.0, 0.0, 0.0)):
    message = stamped(Imu, k)
    o, w = message.orientation, message.angular_velocity
    o.x, o.y, o.z, o.w = (float(v) for v in quaternion)
    w.x, w.y, w.z = (float(v) for v in omega)
    return message


def xyz(message):
    if isinstance(message, QuaternionStamped):
        q = message.quaternion
        return np.array([q.x, q.y, q.z, q.w])
    return np.array([message.vector.x, message.vector.y, message.vector.z])


def assert_header(message, k):
    assert stamp_ns(message) == k * 1_000_000 and message.header.frame_id == f'f{k}'


def body_rates(rotation_of, angles, rates, h=1e-6):
    """Body rates from Euler rates by differencing scipy's rotations: R^T dR/dt = [w x]."""
    before = rotation_of(np.asarray(angles) - h * np.asarray(rates))
    after = rotation_of(np.asarray(angles) + h * np.asarray(rates))
    return (before.inv() * after).as_rotvec() / (2 * h)


CASES = [(s, False) for s in SEQUENCES] + [('321', True), ('313', True), ('132', True)]


@pytest.mark.parametrize('sequence, degrees', CASES)
def test_every_input_output_pair_matches_scipy(sequence, degrees):
    axes = scipy_sequence(sequence)
    scale = 180.0 / math.pi if degrees else 1.0
    rng = np.random.default_rng(int(sequence) + degrees)
    rotations = Rotation.random(8, random_state=rng)
    with ros_context() as (context, executor):
        rig = Rig(context, executor, sequence=sequence, degrees=degrees)
        for k, rotation in enumerate(rotations):
            truth = rotation.as_euler(axes)  # digit order, rad
            # quaternion_in: any norm, either sign -> euler_out, axis_angle_out.
            q = rotation.as_quat() * rng.uniform(0.5, 2.0) * rng.choice([-1.0, 1.0])
            rig.send('quaternion_in', stamped(QuaternionStamped, 3 * k, q),
                     expect=('euler_out', 'axis_angle_out'))
            euler, axis_angle = rig.messages('euler_out')[-1], rig.messages('axis_angle_out')[-1]
            assert_header(euler, 3 * k)
            assert_header(axis_angle, 3 * k)
            assert np.allclose(xyz(euler), truth[::-1] * scale, rtol=0, atol=1e-9 * scale)
            assert np.allclose(xyz(axis_angle), rotation.as_rotvec(), rtol=0, atol=1e-12)
            # euler_in (x = third rotation) -> quaternion_out, w >= 0.
            rig.send('euler_in', stamped(Vector3Stamped, 3 * k + 1, truth[::-1] * scale),
                     expect=('quaternion_out',))
            out = rig.messages('quaternion_out')[-1]
            assert_header(out, 3 * k + 1)
            expected = rotation.as_quat() * np.sign(rotation.as_quat()[3])
            assert np.allclose(xyz(out), expected, rtol=0, atol=1e-12)
            # imu_in -> euler_out and Euler rates (eq. 31) from the body rates.
            rates = rng.normal(size=3)
            omega = body_rates(lambda a: Rotation.from_euler(axes, a), truth, rates)
            rig.send('imu_in', imu(3 * k + 2, rotation.as_quat(), omega),
                     expect=('euler_out', 'euler_rates_out'))
            euler, euler_rates = rig.messages('euler_out')[-1], rig.messages('euler_rates_out')[-1]
            assert_header(euler, 3 * k + 2)
            assert_header(euler_rates, 3 * k + 2)
            assert np.allclose(xyz(euler), truth[::-1] * scale, rtol=0, atol=1e-9 * scale)
            assert np.allclose(xyz(euler_rates), rates[::-1] * scale, rtol=0, atol=1e-6 * scale)
    # Exactly one output per input on each topic: nothing extra, nothing duplicated.
    assert [rig.count(t) for t in OUTPUTS] == [16, 8, 8, 8]


def test_parameters_change_at_run_time_and_bad_values_are_refused():
    rotation = Rotation.from_euler('ZXZ', [0.3, 0.5, -0.2])
    with ros_context() as (context, executor):
        rig = Rig(context, executor)
        assert rig.node.get_parameter('sequence').value == '321'
        assert rig.node.get_parameter('degrees').value is False

        def euler_of(k):
            rig.send('quaternion_in', stamped(QuaternionStamped, k, rotation.as_quat()),
                     expect=('euler_out',))
            return xyz(rig.messages('euler_out')[-1])

        assert np.allclose(euler_of(0), rotation.as_euler('ZYX')[::-1], atol=1e-12)
        assert all(r.successful for r in rig.set_parameters(sequence='313', degrees=True))
        assert np.allclose(euler_of(1), rotation.as_euler('ZXZ', degrees=True)[::-1],
                           atol=1e-9)
        # `ros2 param set ... sequence 123` sends an integer: taken as '123'.
        assert rig.set_parameters(sequence=123)[0].successful
        assert np.allclose(euler_of(2), rotation.as_euler('XYZ', degrees=True)[::-1],
                           atol=1e-9)
        for bad in ('ZYX', '322', 'abc', 3.21, 0, True):
            result = rig.set_parameters(sequence=bad)[0]
            assert not result.successful, bad
            assert 'sequence' in result.reason and '321' in result.reason
        assert not rig.set_parameters(degrees='yes')[0].successful
        assert not rig.set_parameters(degrees=1)[0].successful
        # The refused values changed nothing.
        assert np.allclose(euler_of(3), rotation.as_euler('XYZ', degrees=True)[::-1],
                           atol=1e-9)
        assert rig.set_parameters(degrees=False)[0].successful
        rig.send('euler_in', stamped(Vector3Stamped, 4, rotation.as_euler('XYZ')[::-1]),
                 expect=('quaternion_out',))
        assert np.allclose(xyz(rig.messages('quaternion_out')[-1]), rotation.as_quat(),
                           atol=1e-12)


@pytest.mark.parametrize('parameters, words', [
    ({'sequence': '123x'}, ("parameter 'sequence'", "'123x'", '313')),
    ({'sequence': 0}, ("parameter 'sequence'",)),
])
def test_bad_start_up_parameters_are_one_clear_error(parameters, words):
    with ros_context() as (context, _):
        with pytest.raises(ParameterError) as raised:
            ConversionNode(context=context, parameter_overrides=[
                Parameter(k, value=v) for k, v in parameters.items()])
    message = str(raised.value)
    assert '\n' not in message and all(word in message for word in words), message


def test_malformed_input_is_dropped_and_the_node_lives_on(capfd):
    good = Rotation.from_euler('ZYX', [0.4, -0.3, 0.2])
    with ros_context() as (context, executor):
        rig = Rig(context, executor)
        # A few bad messages before each good one, so none is lost to a keep-last queue:
        # each reaches the node and must be dropped by it.
        for k, values in enumerate([(0, 0, 0, 0), (math.nan, 0, 0, 1), (0, math.inf, 0, 1),
                                    (1e308, 1e308, 1e308, -math.inf)]):
            rig.publishers['quaternion_in'].publish(stamped(QuaternionStamped, k, values))
        rig.publishers['euler_in'].publish(stamped(Vector3Stamped, 10, (0, math.nan, 0)))
        rig.publishers['euler_in'].publish(stamped(Vector3Stamped, 11, (math.inf, 0, 0)))
        no_orientation = imu(20, good.as_quat(), (0.1, 0.2, 0.3))
        no_orientation.orientation_covariance[0] = -1.0
        rig.publishers['imu_in'].publish(no_orientation)
        rig.publishers['imu_in'].publish(imu(21, (0, 0, 0, 0), (0.1, 0.2, 0.3)))
        rig.publishers['imu_in'].publish(imu(22, (math.nan, 0, 0, 1)))
        # Non-finite body rates: the attitude is still good, the rates are not published.
        rig.send('imu_in', imu(23, good.as_quat(), (math.nan, 0, 0)), expect=('euler_out',))
        no_rates = imu(24, good.as_quat(), (0.1, 0.2, 0.3))
        no_rates.angular_velocity_covariance[0] = -1.0
        rig.send('imu_in', no_rates, expect=('euler_out',))
        # Good messages after the bad ones, on every input (same topic = same order); the
        # norm of the second one overflows a float, the quaternion itself is fine.
        rig.send('quaternion_in', stamped(QuaternionStamped, 100, 3 * good.as_quat()),
                 expect=('euler_out', 'axis_angle_out'))
        rig.send('quaternion_in', stamped(QuaternionStamped, 103, 1.75e308 * good.as_quat() /
                                          np.max(np.abs(good.as_quat()))),
                 expect=('euler_out', 'axis_angle_out'))
        rig.send('euler_in', stamped(Vector3Stamped, 101, (0.2, -0.3, 0.4)),
                 expect=('quaternion_out',))
        rig.send('imu_in', imu(102, good.as_quat(), (0.1, 0.2, 0.3)),
                 expect=('euler_out', 'euler_rates_out'))
    stamps = {t: [stamp_ns(m) // 1_000_000 for m in rig.messages(t)] for t in OUTPUTS}
    assert stamps == {'euler_out': [23, 24, 100, 103, 102], 'axis_angle_out': [100, 103],
                      'quaternion_out': [101], 'euler_rates_out': [102]}
    # The non-unit quaternions (norm 3, norm > 1e308) were normalised before converting.
    for message in rig.messages('euler_out')[2:4]:
        assert np.allclose(xyz(message), [0.2, -0.3, 0.4], atol=1e-12)
    assert np.allclose(xyz(rig.messages('quaternion_out')[0]), good.as_quat(), atol=1e-12)
    for message in [m for t in OUTPUTS for m in rig.messages(t)]:
        assert np.all(np.isfinite(xyz(message)))
    log = capfd.readouterr().err
    for text in ('quaternion_in: quaternion', 'dropped', 'euler_in: non-finite',
                 'no orientation', 'imu_in: non-finite angular_velocity', 'normalised'):
        assert text in log, text


def test_finite_rates_whose_euler_rates_overflow_give_euler_out_only(capfd):
    # Near (not at) the 3-2-1 rate singularity, 1e305 rad/s has Euler rates beyond the float
    # range: the attitude is still answered, the rates are not (never inf).
    near = Rotation.from_euler('ZYX', [0.3, math.pi / 2 - 1e-5, 0.1])
    with ros_context() as (context, executor):
        rig = Rig(context, executor)
        rig.send('imu_in', imu(1, near.as_quat(), (1e305, 0.0, 1e305)), expect=('euler_out',))
        rig.send('imu_in', imu(2, near.as_quat(), (0.1, 0.0, 0.1)),
                 expect=('euler_out', 'euler_rates_out'))
    assert [stamp_ns(m) // 1_000_000 for m in rig.messages('euler_out')] == [1, 2]
    assert [stamp_ns(m) // 1_000_000 for m in rig.messages('euler_rates_out')] == [2]
    assert all(np.all(np.isfinite(xyz(m))) for t in OUTPUTS for m in rig.messages(t))
    assert 'exceed the float range' in capfd.readouterr().err


@pytest.mark.parametrize('sequence, angles', [
    ('321', (0.7, math.pi / 2, 0.2)),      # pitch +90 deg
    ('321', (-0.4, -math.pi / 2, 1.1)),    # pitch -90 deg
    ('313', (0.5, 0.0, 0.3)),              # i = 0
    ('121', (0.5, math.pi, -0.3)),         # middle angle 180 deg
])
def test_gimbal_lock_gives_the_contract_angles_and_no_rates(sequence, angles, capfd):
    axes = scipy_sequence(sequence)
    rotation = Rotation.from_euler(axes, angles)
    with ros_context() as (context, executor):
        rig = Rig(context, executor, sequence=sequence)
        rig.send('quaternion_in', stamped(QuaternionStamped, 1, rotation.as_quat()),
                 expect=('euler_out', 'axis_angle_out'))
        rig.send('imu_in', imu(2, rotation.as_quat(), (0.1, -0.2, 0.3)), expect=('euler_out',))
        # A regular attitude afterwards: rates flow again.
        regular = Rotation.from_euler(axes, [0.1, 0.6, 0.2])
        rig.send('imu_in', imu(3, regular.as_quat(), (0.1, -0.2, 0.3)),
                 expect=('euler_out', 'euler_rates_out'))
    for message in rig.messages('euler_out')[:2]:
        third, middle, first = xyz(message)
        # Third angle 0, and the angles still describe the same rotation (compare matrices).
        assert third == 0.0
        assert np.allclose(Rotation.from_euler(axes, [first, middle, third]).as_matrix(),
                           rotation.as_matrix(), atol=1e-12)
        assert abs(middle - angles[1]) < 1e-12
    assert [stamp_ns(m) // 1_000_000 for m in rig.messages('euler_rates_out')] == [3]
    log = capfd.readouterr().err
    assert 'gimbal lock' in log and 'no euler_rates_out' in log


def test_a_flood_of_mixed_input_does_not_kill_the_node(capfd):
    rng = np.random.default_rng(7)
    with ros_context() as (context, executor):
        rig = Rig(context, executor)
        for k in range(3000):
            values = rng.normal(size=4)
            values[rng.integers(4)] = rng.choice([0.0, math.nan, math.inf, 1e300, 1e-300])
            if k % 3 == 0:
                rig.publishers['quaternion_in'].publish(stamped(QuaternionStamped, k, values))
            elif k % 3 == 1:
                rig.publishers['euler_in'].publish(stamped(Vector3Stamped, k, values[:3]))
            else:
                rig.publishers['imu_in'].publish(imu(k, values, values[1:]))
            # Faster than the node takes them: its keep-last queues may overflow.
            executor.spin_once(timeout_sec=0)
        flooded = rig.count('euler_out') + rig.count('quaternion_out')
        # The node still answers: the newest message of a keep-last queue is always delivered.
        rig.send('quaternion_in', stamped(QuaternionStamped, 10_000, (0, 0, 0, 1)),
                 expect=('euler_out', 'axis_angle_out'))
        spin_until(executor, lambda: all(any(stamp_ns(m) == 10**10 for m in rig.messages(t))
                                         for t in ('euler_out', 'axis_angle_out')),
                   TIMEOUT_S, 'the answer to the last message')
    answers = [m for m in rig.messages('euler_out') if stamp_ns(m) == 10**10]
    assert len(answers) == 1 and np.array_equal(xyz(answers[0]), [0.0, 0.0, 0.0])
    assert flooded > 0  # it converted during the flood, not only after it
    for message in [m for t in OUTPUTS for m in rig.messages(t)]:
        assert np.all(np.isfinite(xyz(message)))
    assert 'dropped' in capfd.readouterr().err


def test_installed_executable_in_a_namespace_with_a_remapped_input():
    process = start_executable('conversion_node', '-r', '__ns:=/x',
                               '-r', '~/quaternion_in:=/sim/quaternion',
                               '-p', 'sequence:=313', '-p', 'degrees:=true')
    rotation = Rotation.from_euler('ZXZ', [10.0, 20.0, 30.0], degrees=True)
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            got = Collector(probe, {'/x/attitude_converter/euler_out': Vector3Stamped})
            publisher = probe.create_publisher(QuaternionStamped, '/sim/quaternion', RELIABLE)
            executor.add_node(probe)
            spin_until(executor, lambda: publisher.get_subscription_count() > 0 and all(
                s.get_publisher_count() > 0 for s in probe.subscriptions), TIMEOUT_S,
                'the node in /x, matched both ways')
            publisher.publish(stamped(QuaternionStamped, 5, rotation.as_quat()))
            spin_until(executor, lambda: got.count('/x/attitude_converter/euler_out') > 0,
                       TIMEOUT_S, 'euler_out')
            # Parameters through the parameter services, as `ros2 param set` does.
            client = AsyncParameterClient(probe, '/x/attitude_converter')
            spin_until(executor, client.services_are_ready, TIMEOUT_S, 'parameter services')
            results = []
            for parameters in ([Parameter('sequence', value='3x1')],
                               [Parameter('sequence', value='321'),
                                Parameter('degrees', value=False)]):
                future = client.set_parameters(parameters)
                spin_until(executor, future.done, TIMEOUT_S, 'set_parameters')
                results += future.result().results
            publisher.publish(stamped(QuaternionStamped, 6, rotation.as_quat()))
            spin_until(executor, lambda: got.count('/x/attitude_converter/euler_out') > 1,
                       TIMEOUT_S, 'second euler_out')
    finally:
        returncode, _, err = stop(process, signal.SIGINT)
    first, second = got.messages['/x/attitude_converter/euler_out']
    assert_header(first, 5)
    assert np.allclose(xyz(first), [30.0, 20.0, 10.0], atol=1e-9)
    assert not results[0].successful and "'3x1' is not one of" in results[0].reason
    assert '313' in results[0].reason
    assert results[1].successful and results[2].successful
    assert_header(second, 6)
    assert np.allclose(xyz(second), rotation.as_euler('ZYX')[::-1], atol=1e-12)
    assert returncode == 0, err


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_a_signal_in_the_middle_of_a_stream_is_a_clean_exit(sig):
    # The signal handler shuts the context down while the node is converting and publishing:
    # exit 0 and no traceback (it once died with "publisher's context is invalid", status 1).
    message = stamped(QuaternionStamped, 1, (0.1, 0.2, 0.3, 0.9))
    for attempt in range(6):
        process = start_executable('conversion_node')
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            got = Collector(probe, {PREFIX + 'euler_out': Vector3Stamped})
            publisher = probe.create_publisher(QuaternionStamped, PREFIX + 'quaternion_in',
                                               RELIABLE)
            executor.add_node(probe)
            # Stream until the node answers: matched both ways (endpoints of the in-process
            # nodes of earlier tests may linger in the graph, so counts alone would not say).
            deadline = time.monotonic() + TIMEOUT_S
            while got.count(PREFIX + 'euler_out') == 0:
                assert time.monotonic() < deadline, 'no euler_out from the node'
                publisher.publish(message)
                executor.spin_once(timeout_sec=0.001)
            for sent in range(4000):  # the stream goes on; the signal lands in its middle
                publisher.publish(message)
                if sent == 1000:
                    process.send_signal(sig)
                if sent % 100 == 0:
                    executor.spin_once(timeout_sec=0)
        _, err = process.communicate(timeout=TIMEOUT_S)
        # No stack at all: neither the interpreter's nor one the EventsExecutor logs as FATAL
        # for an exception it met in a callback.
        assert_clean_exit(process.returncode, err, attempt)


def test_installed_executable_refuses_a_bad_sequence_with_one_line_and_exit_2():
    process = start_executable('conversion_node', '-p', 'sequence:=322')
    _, err = process.communicate(timeout=DEADLINE_S)
    returncode = process.returncode
    lines = [line for line in err.splitlines() if line.strip()]
    assert returncode == 2 and len(lines) == 1, err
    assert "parameter 'sequence'" in lines[0] and '322' in lines[0]
