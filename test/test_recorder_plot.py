# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_record and attitude_plot: a real rosbag2 bag of the plant, and a PNG from any bag.

The bags are read back with ``rosbags`` (an implementation independent of rclpy); synthetic bags
for the plot tests are written with ``rosbags`` too, in both storage formats.
"""

import math
from pathlib import Path
import signal

from attitude_sim.nodes.attitude_node import AttitudeNode
from attitude_sim.tools import plot
from attitude_sim.tools.recorder import BagRecorder
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import pytest
import rclpy
from rclpy.parameter import Parameter
from ros_harness import (call, Collector, DEADLINE_S, RELIABLE, ros_context, spin_for,
                         spin_until, start_executable, statuses, stop)
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores
from scipy.spatial.transform import Rotation
from std_msgs.msg import String
from std_srvs.srv import SetBool
import yaml

PACKAGE = 'attitude_sim'
RATE_HZ = 20.0
PERIOD_NS = 50_000_000
SAMPLES = 200  # 10 s of simulation time
SAMPLE_TOPICS = ('/attitude/quaternion', '/attitude/euler', '/attitude/body_rates',
                 '/attitude/imu', '/attitude/angular_momentum', '/clock')
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def read_bag(path):
    """Return {topic: [(log_time_ns, message), ...]} read with rosbags."""
    messages = {}
    with AnyReader([Path(path)]) as reader:
        for connection, log_time, data in reader.messages():
            messages.setdefault(connection.topic, []).append(
                (log_time, reader.deserialize(data, connection.msgtype)))
    return messages


def stamp_of(message):
    stamp = message.clock if hasattr(message, 'clock') else message.header.stamp
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@pytest.fixture(scope='module')
def plant_bag(tmp_path_factory):
    """Record at least SAMPLES samples of the plant from t = 0; return the bag and more."""
    path = tmp_path_factory.mktemp('record') / 'bag'
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=[
            Parameter('initial_body_rates', value=[0.3, 0.02, -0.2]),
            # Paced as in the demo: a plant as fast as possible would outrun Python readers.
            Parameter('publish_rate', value=RATE_HZ), Parameter('real_time_factor', value=20.0),
            Parameter('publish_clock', value=True), Parameter('start_paused', value=True)])
        recorder_node = rclpy.create_node('recorder', context=context, parameter_overrides=[
            Parameter('use_sim_time', value=True)])
        recorder = BagRecorder(recorder_node, path)
        probe = rclpy.create_node('probe', context=context)
        collected = Collector(probe, {'attitude/quaternion': QuaternionStamped})
        for node in (plant, recorder_node, probe):
            executor.add_node(node)
        spin_until(executor, lambda: all(recorder_node.count_publishers(t)
                                         for t in SAMPLE_TOPICS), DEADLINE_S, 'the plant')
        assert call(executor, probe, SetBool, '/attitude_dynamics/pause',
                    SetBool.Request(data=False)).success
        spin_until(executor, lambda: recorder.counts.get('/attitude/quaternion', 0) >= SAMPLES,
                   20, f'{SAMPLES} samples')
        assert call(executor, probe, SetBool, '/attitude_dynamics/pause',
                    SetBool.Request(data=True)).success
        # Take what was published before the pause took effect: until nothing new arrives.
        previous = None
        while previous != recorder.counts:
            previous = dict(recorder.counts)
            spin_for(executor, 0.3)
        recorder.close()
        counts = dict(recorder.counts)
        quaternions = [(m.header.stamp.sec, m.header.stamp.nanosec, m.quaternion.x,
                        m.quaternion.y, m.quaternion.z, m.quaternion.w)
                       for m in collected.messages['attitude/quaternion']]
    return path, counts, quaternions


def test_recorded_bag_is_a_standard_rosbag2_bag_with_every_sample_once(plant_bag):
    path, counts, quaternions = plant_bag
    metadata = yaml.safe_load((path / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['version'] == 9 and metadata['storage_identifier'] == 'mcap'
    assert metadata['relative_file_paths'] == ['bag.mcap'] and (path / 'bag.mcap').is_file()
    listed = {t['topic_metadata']['name']: t for t in metadata['topics_with_message_count']}
    assert listed['/attitude/imu']['topic_metadata']['type'] == 'sensor_msgs/msg/Imu'
    offered = listed['/attitude/quaternion']['topic_metadata']['offered_qos_profiles']
    assert offered and offered[0]['reliability'] == 'reliable'
    assert listed['/attitude/quaternion']['topic_metadata']['type_description_hash'].startswith(
        'RIHS01_')

    messages = read_bag(path)
    assert {topic: len(m) for topic, m in messages.items()} == counts
    assert {topic: t['message_count'] for topic, t in listed.items()} == counts
    n = counts['/attitude/quaternion']
    assert n >= SAMPLES
    for topic in SAMPLE_TOPICS:
        # No gap, no duplicate: every sample from t = 0, exactly one publish period apart.
        assert [stamp_of(m) for _, m in messages[topic]] == \
            [k * PERIOD_NS for k in range(n)], topic
    last_s = (n - 1) * PERIOD_NS * 1e-9
    # The plant's state status once per simulated second (its pace status is on wall time).
    assert len(statuses([m for _, m in messages['/diagnostics']], 'attitude plant')) == \
        math.floor(last_s) + 1
    # The bytes are written as received: the bag holds exactly what a subscriber got.
    assert [(m.header.stamp.sec, m.header.stamp.nanosec, m.quaternion.x, m.quaternion.y,
             m.quaternion.z, m.quaternion.w)
            for _, m in messages['/attitude/quaternion']] == quaternions
    # Log times are the recorder's clock (here /clock: simulation time), never ahead of it.
    log_times = [t for t, _ in messages['/attitude/quaternion']]
    assert 0 <= min(log_times) and max(log_times) <= (n - 1) * PERIOD_NS


def test_plot_makes_a_png_of_the_recorded_run(plant_bag, tmp_path, capsys):
    output = tmp_path / 'run.png'
    assert plot.main([str(plant_bag[0]), '-o', str(output)]) == 0
    assert capsys.readouterr().out.strip() == str(output)
    data = output.read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n' and len(data) > 50_000
    width, height = int.from_bytes(data[16:20], 'big'), int.from_bytes(data[20:24], 'big')
    assert (width, height) == (1300, 1000)


def write_bag(path, topics, storage=StoragePlugin.MCAP, samples=20):
    """Write a synthetic bag: ``topics`` maps names to types; plant-like content."""
    Time = TYPESTORE.types['builtin_interfaces/msg/Time']
    Header = TYPESTORE.types['std_msgs/msg/Header']
    with Writer(path, version=9, storage_plugin=storage) as writer:
        for topic, msgtype in topics.items():
            connection = writer.add_connection(topic, msgtype, typestore=TYPESTORE)
            kind = TYPESTORE.types[msgtype]
            for k in range(samples):
                stamp = k * PERIOD_NS
                header = Header(stamp=Time(sec=stamp // 10**9, nanosec=stamp % 10**9),
                                frame_id='world')
                if msgtype.endswith('QuaternionStamped'):
                    body = TYPESTORE.types['geometry_msgs/msg/Quaternion'](
                        x=0.0, y=0.0, z=math.sin(k / 40), w=math.cos(k / 40))
                    message = kind(header=header, quaternion=body)
                elif msgtype.endswith('Vector3Stamped'):
                    message = kind(header=header, vector=TYPESTORE.types[
                        'geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.05))
                elif msgtype.endswith('JointState'):
                    message = kind(header=header, name=['rw1', 'rw2'],
                                   position=np.array([], dtype=float),
                                   velocity=np.array([float(k), -float(k)]),
                                   effort=np.array([0.001, -0.001]))
                else:
                    message = kind(data='hello')
                writer.write(connection, stamp, TYPESTORE.serialize_cdr(message, msgtype))


def plant_topics(namespace):
    return {f'{namespace}/attitude/quaternion': 'geometry_msgs/msg/QuaternionStamped',
            **{f'{namespace}/attitude/{name}': 'geometry_msgs/msg/Vector3Stamped'
               for name in ('euler', 'body_rates', 'angular_momentum')}}


def test_plot_finds_a_namespaced_plant_in_an_sqlite3_bag(tmp_path, capsys):
    bag = tmp_path / 'sat1'
    write_bag(bag, plant_topics('/sat1'), StoragePlugin.SQLITE3)
    assert plot.main([str(bag)]) == 0  # default output: BAG.png next to the bag
    assert capsys.readouterr().out.strip() == str(tmp_path / 'sat1.png')
    assert (tmp_path / 'sat1.png').stat().st_size > 20_000


def test_plot_adds_the_wheels_when_the_bag_has_them(tmp_path):
    bag = tmp_path / 'wheels'
    write_bag(bag, {**plant_topics(''), '/wheels/state': 'sensor_msgs/msg/JointState',
                    '/wheels/command': 'sensor_msgs/msg/JointState'})
    series = plot.read_series(bag)
    names, speeds, torques = series['wheels/state'][1][3]
    assert names == ('rw1', 'rw2') and speeds == (3.0, -3.0) and torques == (0.001, -0.001)
    assert series['wheels/command'][1][3] == (('rw1', 'rw2'), (0.001, -0.001))
    output = plot.plot_bag(bag, tmp_path / 'wheels.png')
    data = output.read_bytes()
    # A fourth row of panels: speeds and applied torques.
    assert (int.from_bytes(data[16:20], 'big'), int.from_bytes(data[20:24], 'big')) == \
        (1300, 1300)


def test_plot_refuses_a_bag_without_the_plant_topics_with_one_message_and_status_2(
        tmp_path, capsys):
    bag = tmp_path / 'chatter'
    write_bag(bag, {'/chatter': 'std_msgs/msg/String',
                    '/attitude/quaternion': 'geometry_msgs/msg/QuaternionStamped'})
    assert plot.main([str(bag), '-o', str(tmp_path / 'x.png')]) == 2
    captured = capsys.readouterr()
    assert captured.out == ''
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('attitude_plot: ')
    assert 'lacks the attitude_sim plant topics /attitude/euler, /attitude/body_rates, ' \
        '/attitude/angular_momentum' in lines[0]
    assert not (tmp_path / 'x.png').exists()
    # Not a bag at all, and a bag with two plants: also one line and status 2.
    assert plot.main([str(tmp_path)]) == 2
    assert 'cannot read' in capsys.readouterr().err
    both = tmp_path / 'both'
    write_bag(both, {**plant_topics('/a'), **plant_topics('/b')})
    assert plot.main([str(both)]) == 2
    assert 'several plants in the bag (/a, /b); choose one with --namespace' in \
        capsys.readouterr().err
    assert plot.main([str(both), '--namespace', 'b', '-o', str(tmp_path / 'b.png')]) == 0


def test_attitude_record_cli_records_namespaced_and_discovered_topics_until_sigint(tmp_path):
    bag = tmp_path / 'cli'
    # Options after the ROS arguments' closing `--`, as `ros2 run ... --ros-args ... --` allows.
    process = start_executable('attitude_record', '-r', '__ns:=/sat1', '--',
                               '-o', str(bag), 'torque', '/chatter')
    with ros_context() as (context, executor):
        probe = rclpy.create_node('probe', context=context)
        executor.add_node(probe)
        torque = probe.create_publisher(Vector3Stamped, '/sat1/torque', RELIABLE)
        chatter = probe.create_publisher(String, '/chatter', RELIABLE)
        # /chatter's type is found in the graph, so it is subscribed once it is published.
        spin_until(executor, lambda: probe.count_subscribers('/sat1/torque') and
                   probe.count_subscribers('/chatter'), DEADLINE_S, 'the recorder')
        for k in range(5):
            message = Vector3Stamped()
            message.vector.x = float(k)
            torque.publish(message)
            chatter.publish(String(data=f'hello {k}'))
        spin_for(executor, 1.0)  # delivery; the recorder reports nothing per message
        returncode, out, err = stop(process, signal.SIGINT)
    assert returncode == 0, err
    assert f'10 messages on 2 topics in {bag}' in out
    messages = read_bag(bag)
    assert [m.vector.x for _, m in messages['/sat1/torque']] == [0.0, 1.0, 2.0, 3.0, 4.0]
    assert [m.data for _, m in messages['/chatter']] == [f'hello {k}' for k in range(5)]


def _compose(*rotations):
    """Return the quaternion (x, y, z, w) of rotations (quaternions or rotation vectors)."""
    result = Rotation.identity()
    for r in rotations:
        result = result * (Rotation.from_quat(r) if len(r) == 4 else Rotation.from_rotvec(r))
    return tuple(result.as_quat().tolist())


MOUNTING = _compose((0.0, 0.42, 0.56))  # the tracker's q_BS in the synthetic bag (0.7 rad)
TRACKER_ERROR = 0.002  # rad, about the tracker's z axis
ESTIMATE_ERROR = 0.001  # rad, about the body x axis


def write_estimation_bag(path, status=True, samples=40):
    """
    Write the plant's topics with a gyro, a star tracker (every 4th sample) and an estimate.

    Truth as in :func:`write_bag`: a rotation about z by ``k / 20`` rad. The estimate is off by
    :data:`ESTIMATE_ERROR` about body x, the tracker by :data:`TRACKER_ERROR` about its z axis
    (mounted with :data:`MOUNTING`); the gyro reads the truth + 1e-3 rad/s on x, the estimated
    rates the truth + 1e-4. With ``status`` the estimator's diagnostics give the mounting.
    """
    types = TYPESTORE.types
    Time, Header = types['builtin_interfaces/msg/Time'], types['std_msgs/msg/Header']
    Quaternion = types['geometry_msgs/msg/Quaternion']
    Vector3 = types['geometry_msgs/msg/Vector3']
    Imu, KeyValue = types['sensor_msgs/msg/Imu'], types['diagnostic_msgs/msg/KeyValue']
    topics = {**plant_topics(''), '/sensors/gyro': 'sensor_msgs/msg/Imu',
              '/sensors/star_tracker': 'sensor_msgs/msg/Imu',
              '/estimate/quaternion': 'geometry_msgs/msg/QuaternionStamped',
              '/estimate/body_rates': 'geometry_msgs/msg/Vector3Stamped',
              '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray'}
    unknown = np.array([-1.0] + [0.0] * 8)
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connections = {topic: writer.add_connection(topic, kind, typestore=TYPESTORE)
                       for topic, kind in topics.items()}

        def write(topic, message, stamp):
            writer.write(connections[topic], stamp,
                         TYPESTORE.serialize_cdr(message, topics[topic]))

        for k in range(samples):
            stamp = k * PERIOD_NS
            header = Header(stamp=Time(sec=stamp // 10**9, nanosec=stamp % 10**9), frame_id='')
            truth = (0.0, 0.0, math.sin(k / 40), math.cos(k / 40))
            estimate = _compose(truth, (ESTIMATE_ERROR, 0.0, 0.0))
            for topic, q in (('/attitude/quaternion', truth), ('/estimate/quaternion', estimate)):
                write(topic, types[topics[topic]](header=header, quaternion=Quaternion(
                    x=q[0], y=q[1], z=q[2], w=q[3])), stamp)
            for topic, x in (('/attitude/euler', 0.0), ('/attitude/body_rates', 0.0),
                             ('/attitude/angular_momentum', 0.0),
                             ('/estimate/body_rates', 1e-4)):
                write(topic, types[topics[topic]](header=header, vector=Vector3(
                    x=x, y=0.0, z=1.0)), stamp)
            write('/sensors/gyro', Imu(
                header=header, orientation=Quaternion(x=0.0, y=0.0, z=0.0, w=1.0),
                orientation_covariance=unknown, angular_velocity=Vector3(x=1e-3, y=0.0, z=1.0),
                angular_velocity_covariance=np.zeros(9),
                linear_acceleration=Vector3(x=0.0, y=0.0, z=0.0),
                linear_acceleration_covariance=unknown), stamp)
            if k % 4 == 0:
                q = _compose(truth, MOUNTING, (0.0, 0.0, TRACKER_ERROR))
                write('/sensors/star_tracker', Imu(
                    header=header, orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]),
                    orientation_covariance=np.eye(3).ravel() * 1e-8,
                    angular_velocity=Vector3(x=0.0, y=0.0, z=0.0),
                    angular_velocity_covariance=unknown,
                    linear_acceleration=Vector3(x=0.0, y=0.0, z=0.0),
                    linear_acceleration_covariance=unknown), stamp)
            if status and k % 20 == 0:
                mounting = ', '.join(repr(v) for v in MOUNTING)
                write('/diagnostics', types['diagnostic_msgs/msg/DiagnosticArray'](
                    header=header, status=[types['diagnostic_msgs/msg/DiagnosticStatus'](
                        level=0, name='/attitude_estimator: attitude estimator',
                        message='estimating', hardware_id='/attitude_estimator',
                        values=[KeyValue(key='star_tracker_mounting_quaternion',
                                         value=mounting)])]), stamp)


def test_plot_compares_truth_measured_and_estimated_when_the_bag_has_them(tmp_path):
    bag = tmp_path / 'estimation'
    write_estimation_bag(bag)
    series = plot.read_series(bag)
    mounting, source = plot.tracker_mounting(series)
    assert source == 'diagnostics' and np.allclose(mounting, MOUNTING, rtol=0, atol=1e-15)
    truth = series['attitude/quaternion']
    times, angles = plot.attitude_errors(truth, series['sensors/star_tracker'], mounting)
    assert times == truth[0][::4] and np.allclose(angles, TRACKER_ERROR, rtol=1e-9, atol=0)
    times, angles = plot.attitude_errors(truth, series['estimate/quaternion'])
    assert times == truth[0] and np.allclose(angles, ESTIMATE_ERROR, rtol=1e-9, atol=0)
    # Without the mounting the tracker's frame is taken for the body: off by the mounting.
    _, angles = plot.attitude_errors(truth, series['sensors/star_tracker'])
    assert not np.allclose(angles, TRACKER_ERROR, rtol=0.1)
    assert series['sensors/gyro'][1][0] == (1e-3, 0.0, 1.0)
    assert series['estimate/body_rates'][1][0] == (1e-4, 0.0, 1.0)
    output = plot.plot_bag(bag, tmp_path / 'estimation.png')
    data = output.read_bytes()
    # A fourth row of panels: the errors and the three sets of rates.
    assert (int.from_bytes(data[16:20], 'big'), int.from_bytes(data[20:24], 'big')) == \
        (1300, 1300)


def test_the_tracker_mounting_can_be_given_when_the_bag_does_not_say(tmp_path, capsys):
    bag = tmp_path / 'estimation'
    write_estimation_bag(bag, status=False)
    series = plot.read_series(bag)
    assert plot.tracker_mounting(series) == (plot.IDENTITY, None)
    assert plot.tracker_mounting(series, list(MOUNTING)) == (MOUNTING, 'given')
    assert plot.main([str(bag), '--star-tracker-mounting', *map(repr, MOUNTING)]) == 0
    assert capsys.readouterr().out.strip() == str(tmp_path / 'estimation.png')
