# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""attitude_node's visual outputs and the ``outputs`` selection, in-process and as installed."""

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.scene import equivalent_box
from attitude_sim.nodes.parameters import ParameterError
from attitude_sim.nodes.plant_topics import (OUTPUT_NAMES, PART_TOPICS, PLANT_TOPICS,
                                             published_topics, SENSOR_TOPICS, TF_AVAILABLE)
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PointStamped, PoseStamped, QuaternionStamped, Vector3Stamped
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.parameter import Parameter
from ros_harness import (Collector, DEADLINE_S, ros_context, spin_for, spin_until, stamp_ns,
                         start_executable, stop)
from scipy.spatial.transform import Rotation
from std_srvs.srv import Trigger
from test_adcs_example import CONFIG
from test_attitude_node import call, FAST, MOMENTS, plant, rclpy_node, rig
from visualization_msgs.msg import MarkerArray
import yaml

VISUAL_TOPICS = {'attitude/quaternion': QuaternionStamped, 'attitude/body_rates': Vector3Stamped,
                 'attitude/angular_momentum': Vector3Stamped, 'attitude/odometry': Odometry,
                 'attitude/pose': PoseStamped, 'attitude/markers': MarkerArray,
                 '/diagnostics': DiagnosticArray}
if TF_AVAILABLE:
    from tf2_msgs.msg import TFMessage
    VISUAL_TOPICS['/tf'] = TFMessage


def visual_rig(context, executor, **parameters):
    return rig(context, executor, VISUAL_TOPICS, **parameters)


def published_by(node):
    """Return ``{topic: type}`` the node publishes (its own graph entry), rclpy's own left out."""
    return {name: types[0] for name, types in
            node.get_publisher_names_and_types_by_node(node.get_name(), node.get_namespace())
            if name not in ('/rosout', '/parameter_events')}


def by_stamp(messages):
    return {stamp_ns(m): m for m in messages}


def xyz(vector):
    return np.array([vector.x, vector.y, vector.z])


def xyzw(quaternion):
    return np.array([quaternion.x, quaternion.y, quaternion.z, quaternion.w])


def test_every_output_is_published_from_the_table_with_one_stamp_per_sample():
    with ros_context() as (context, executor):
        node, _, got = visual_rig(context, executor, **FAST)
        spin_until(executor, lambda: got.count('attitude/markers') >= 6, DEADLINE_S,
                   '6 marker arrays')
        # Each topic is its own subscription: wait until the states the arrays show are in.
        last = stamp_ns(got.messages['attitude/markers'][5].markers[0])
        spin_until(executor, lambda: all(
            got.messages[t] and stamp_ns(got.messages[t][-1]) >= last
            for t in ('attitude/quaternion', 'attitude/angular_momentum')),
            DEADLINE_S, 'the states the markers show')
        # The node's publishers are the table's topics and types (/tf_static: no mounts yet;
        # a free body has none of the spacecraft parts' topics).
        expected = {'/' + t if not t.startswith('/') else t: kind
                    for t, kind in published_topics().items()
                    if t != '/tf_static' and t not in PART_TOPICS + SENSOR_TOPICS}
        assert published_by(node) == expected
        executor.remove_node(node)
        node.destroy_node()
    quaternions = by_stamp(got.messages['attitude/quaternion'])
    rates = by_stamp(got.messages['attitude/body_rates'])
    momenta = by_stamp(got.messages['attitude/angular_momentum'])
    odometry = got.messages['attitude/odometry']
    n = min(len(odometry), got.count('attitude/pose'), len(quaternions))
    assert [stamp_ns(m) for m in odometry[:n]] == \
        [stamp_ns(m) for m in got.messages['attitude/pose'][:n]] == \
        [k * 10_000_000 for k in range(n)]
    for message, pose in zip(odometry[:n], got.messages['attitude/pose'][:n]):
        stamp = stamp_ns(message)
        assert (message.header.frame_id, message.child_frame_id) == ('world', 'body')
        assert pose.header.frame_id == 'world'
        assert list(xyzw(message.pose.pose.orientation)) == \
            list(xyzw(quaternions[stamp].quaternion)) == list(xyzw(pose.pose.orientation))
        assert list(xyz(message.twist.twist.angular)) == list(xyz(rates[stamp].vector))
        assert not xyz(message.pose.pose.position).any()  # no orbit: the origin, at rest
        assert not xyz(message.twist.twist.linear).any()
    # Markers: at markers_rate (5 Hz) of simulation time, each array one sample's stamp.
    box = equivalent_box(Inertia.from_values(MOMENTS), 12.0)  # the default marker_mass
    arrays = got.messages['attitude/markers'][:6]
    assert arrays[0].markers[0].action == 3  # DELETEALL, first only
    stamps = []
    for array in arrays:
        (stamp,) = {stamp_ns(m) for m in array.markers}
        assert {m.header.frame_id for m in array.markers} == {'world'}
        stamps.append(stamp)
        attitude = Rotation.from_quat(xyzw(quaternions[stamp].quaternion))
        cube = next(m for m in array.markers if m.ns == 'body')
        shown = Rotation.from_quat(xyzw(cube.pose.orientation))
        assert ((attitude * Rotation.from_quat(box.orientation)).inv() * shown).magnitude() < \
            1e-12
        arrow = next(m for m in array.markers if m.ns == 'angular_momentum')
        direction = xyz(arrow.points[1]) - xyz(arrow.points[0])
        momentum = xyz(momenta[stamp].vector)
        assert np.allclose(direction / np.linalg.norm(direction),
                           momentum / np.linalg.norm(momentum), atol=1e-12)
    assert stamps == [k * 200_000_000 for k in range(len(arrays))]
    if TF_AVAILABLE:
        for message in got.messages['/tf']:
            (transform,) = message.transforms
            stamp = stamp_ns(transform)
            assert (transform.header.frame_id, transform.child_frame_id) == ('world', 'body')
            assert list(xyzw(transform.transform.rotation)) == \
                list(xyzw(quaternions[stamp].quaternion))


def test_in_orbit_the_pose_topics_and_markers_carry_the_orbit_position_and_velocity():
    """REP 105 as the contract says: ECI position, the velocity in body axes in the twist."""
    topics = {'attitude/odometry': Odometry, 'attitude/pose': PoseStamped,
              'attitude/markers': MarkerArray, 'attitude/quaternion': QuaternionStamped,
              'orbit/position': PointStamped, 'orbit/velocity': Vector3Stamped}
    with ros_context() as (context, executor):
        node, _, got = rig(context, executor, topics, orbit_altitude=500e3, **FAST)
        spin_until(executor, lambda: got.count('attitude/markers') >= 3 and all(
            got.count(t) >= 30 for t in topics if t != 'attitude/markers'), DEADLINE_S,
            '30 samples in orbit')
        executor.remove_node(node)
        node.destroy_node()
    positions = {stamp_ns(m): xyz(m.point) for m in got.messages['orbit/position']}
    velocities = {stamp_ns(m): xyz(m.vector) for m in got.messages['orbit/velocity']}
    quaternions = by_stamp(got.messages['attitude/quaternion'])
    poses = by_stamp(got.messages['attitude/pose'])
    checked = 0
    for message in got.messages['attitude/odometry']:
        stamp = stamp_ns(message)
        if stamp not in positions or stamp not in quaternions or stamp not in poses:
            continue
        position = positions[stamp]
        assert 6.8e6 < np.linalg.norm(position) < 6.9e6  # 500 km up: the orbit's, not 0
        assert list(xyz(message.pose.pose.position)) == list(position)
        assert list(xyz(poses[stamp].pose.position)) == list(position)
        in_body = Rotation.from_quat(xyzw(quaternions[stamp].quaternion)).inv().apply(
            velocities[stamp])
        assert np.allclose(xyz(message.twist.twist.linear), in_body, rtol=0.0, atol=1e-9)
        checked += 1
    assert checked >= 20
    for array in got.messages['attitude/markers']:
        stamp = stamp_ns(array.markers[-1])
        cube = next(m for m in array.markers if m.ns == 'body')
        if stamp in positions:
            assert list(xyz(cube.pose.position)) == list(positions[stamp])


def test_the_first_sample_after_a_reset_shows_the_markers_again():
    """Even when the reset comes before the next marker update was due (t < 0.2 s)."""
    with ros_context() as (context, executor):
        node, probe, got = visual_rig(context, executor, start_paused=True, **FAST)
        for _ in range(2):  # t = 0 (markers), 0.01 s (none: 5 Hz)
            assert call(executor, probe, Trigger, '/attitude_dynamics/step',
                        Trigger.Request()).success
        assert call(executor, probe, Trigger, '/attitude_dynamics/reset',
                    Trigger.Request()).success
        assert call(executor, probe, Trigger, '/attitude_dynamics/step',
                    Trigger.Request()).success  # t = 0 again
        spin_until(executor, lambda: got.count('attitude/markers') >= 2 and
                   got.count('attitude/quaternion') >= 3, DEADLINE_S, 'markers after the reset')
        executor.remove_node(node)
        node.destroy_node()  # gone from the graph before the next test looks at it
    assert [stamp_ns(m) for m in got.messages['attitude/quaternion']] == [0, 10_000_000, 0]
    assert [stamp_ns(a.markers[-1]) for a in got.messages['attitude/markers']] == [0, 0]


def test_with_wheels_and_magnetorquers_the_markers_show_their_axes():
    with open(CONFIG) as stream:
        settings = yaml.safe_load(stream)['/**']['ros__parameters']
    settings.update(FAST)
    axes, count = settings['wheel_axes'], len(settings['wheel_names'])
    wheels = [axes[3 * k:3 * k + 3] for k in range(count)]
    assert len(wheels) == 4 and settings['magnetorquer_max_dipole']
    with ros_context() as (context, executor):
        node, _, got = rig(context, executor, {'attitude/markers': MarkerArray,
                                               'attitude/quaternion': QuaternionStamped},
                           **settings)
        spin_until(executor, lambda: got.count('attitude/markers') >= 2, DEADLINE_S, 'markers')
        spin_until(executor, lambda: stamp_ns(got.messages['attitude/quaternion'][-1]) >=
                   stamp_ns(got.messages['attitude/markers'][1].markers[0]), DEADLINE_S,
                   'the state they show')
        executor.remove_node(node)
        node.destroy_node()  # gone from the graph before the next test looks at it
    quaternions = by_stamp(got.messages['attitude/quaternion'])
    array = got.messages['attitude/markers'][1]
    attitude = Rotation.from_quat(xyzw(quaternions[stamp_ns(array.markers[0])].quaternion))
    box = equivalent_box(Inertia.from_values(settings['inertia']), 12.0)  # the default mass
    length = max(box.sides)
    shown = {(m.ns, m.id): m for m in array.markers}
    for namespace, axes, factor in (('reaction_wheels', wheels, 0.7),
                                    ('magnetorquers', np.eye(3), 0.5)):
        assert sorted(k for ns, k in shown if ns == namespace) == list(range(len(axes)))
        for k, axis in enumerate(axes):
            start, end = (xyz(p) for p in shown[(namespace, k)].points)
            expected = factor * length * attitude.apply(axis) / np.linalg.norm(axis)
            assert np.allclose(end - start, expected, atol=1e-12), (namespace, k)


def test_only_the_selected_outputs_are_published():
    with ros_context() as (context, executor):
        node, _, got = visual_rig(context, executor, outputs=['quaternion', 'pose', 'markers'],
                                  markers_rate=20.0, **FAST)
        spin_until(executor, lambda: got.count('attitude/markers') >= 4, DEADLINE_S,
                   'marker arrays')
        assert published_by(node) == {
            '/attitude/quaternion': 'geometry_msgs/msg/QuaternionStamped',
            '/attitude/pose': 'geometry_msgs/msg/PoseStamped',
            '/attitude/markers': 'visualization_msgs/msg/MarkerArray',
            '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
            '/clock': 'rosgraph_msgs/msg/Clock'}
        executor.remove_node(node)
        node.destroy_node()
    assert got.count('attitude/odometry') == got.count('attitude/body_rates') == 0
    # markers_rate 20 Hz of 100 Hz samples: every fifth.
    assert [stamp_ns(a.markers[-1]) for a in got.messages['attitude/markers']] == \
        [k * 50_000_000 for k in range(got.count('attitude/markers'))]


def test_the_outputs_parameter_is_validated_against_the_known_names_and_read_only():
    with ros_context() as (context, _):
        with pytest.raises(ParameterError, match=r"'outputs': unknown 'gyro'; choose from "
                                                 + ', '.join(OUTPUT_NAMES)):
            plant(context, outputs=['quaternion', 'gyro'])
        with pytest.raises(ParameterError, match="'marker_mass': 0 is outside"):
            plant(context, marker_mass=0.0)
        node = plant(context, outputs=['pose'])
        (result,) = node.set_parameters([Parameter('outputs', value=['quaternion'])])
        assert not result.successful and 'read-only' in result.reason
        node.destroy_node()


def test_nothing_visual_is_published_while_paused_and_a_step_publishes_one_sample():
    with ros_context() as (context, executor):
        _, probe, got = visual_rig(context, executor, start_paused=True, **FAST)
        spin_for(executor, 0.5)
        assert all(got.count(topic) == 0 for topic in VISUAL_TOPICS if topic != '/diagnostics')
        assert call(executor, probe, Trigger, '/attitude_dynamics/step',
                    Trigger.Request()).success
        spin_until(executor, lambda: got.count('attitude/markers') == 1 and
                   got.count('attitude/odometry') == 1, DEADLINE_S, 'the stepped sample')
        spin_for(executor, 0.3)
    assert [stamp_ns(got.messages[t][0]) for t in ('attitude/odometry', 'attitude/pose')] == \
        [0, 0]
    assert {stamp_ns(m) for m in got.messages['attitude/markers'][0].markers} == {0}
    assert got.count('attitude/odometry') == got.count('attitude/markers') == 1


def test_the_installed_node_says_once_at_start_up_whether_tf_is_on():
    process = start_executable('attitude_node', '-p', 'real_time_factor:=5.0')
    with ros_context() as (context, executor):
        probe = rclpy_node(context)
        executor.add_node(probe)
        got = Collector(probe, {'attitude/odometry': Odometry})
        spin_until(executor, lambda: got.count('attitude/odometry') >= 3, DEADLINE_S,
                   'odometry from the installed node')
    returncode, _, err = stop(process)
    assert returncode == 0, err
    lines = [line for line in err.splitlines() if 'TF o' in line]
    assert len(lines) == 1, err
    if TF_AVAILABLE:
        assert '[INFO]' in lines[0] and 'TF on: world -> body on /tf' in lines[0]
    else:
        assert '[INFO]' in lines[0] and 'TF off: tf2_msgs cannot be imported' in lines[0]


def test_a_wrong_output_name_at_start_up_exits_2_with_one_line():
    process = start_executable('attitude_node', '-p', 'outputs:=[quaternion, gyro]')
    _, err = process.communicate(timeout=DEADLINE_S)
    assert process.returncode == 2, err
    assert err.strip() == ("attitude_node: parameter 'outputs': unknown 'gyro'; choose from " +
                           ', '.join(OUTPUT_NAMES))


def test_the_table_names_every_output_and_each_topic_once():
    topics = [t.topic for t in PLANT_TOPICS]
    assert len(topics) == len(set(topics))
    assert set(OUTPUT_NAMES) == {t.output for t in PLANT_TOPICS} - {None}
