# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The visual outputs' messages, filled without a ROS graph: Odometry, Pose, TF, markers."""

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.scene import body_pose, equivalent_box
from attitude_sim.nodes.cdr import CdrLayout
from attitude_sim.nodes.visualization import (ArrowSet, AXES_NAMESPACE, BODY_NAMESPACE,
                                              MOMENTUM_NAMESPACE, mount_transforms,
                                              POSE_CHANGING, POSE_VALUES, PoseMessages,
                                              SceneMarkers, TF_CHANGING)
from builtin_interfaces.msg import Time
import numpy as np
from rclpy.serialization import deserialize_message
from scipy.spatial.transform import Rotation
from test_scene import a_sample, WHEEL_AXES
from visualization_msgs.msg import Marker

INERTIA = Inertia.from_values([0.185, -0.0015, 0.0008, -0.0015, 0.144, 0.0011, 0.0008, 0.0011,
                               0.061])


def xyz(vector):
    return (vector.x, vector.y, vector.z)


def xyzw(quaternion):
    return (quaternion.x, quaternion.y, quaternion.z, quaternion.w)


def filled(template, changing, values):
    """Return the message the plant's bytes carry: the template with the values packed in."""
    layout = CdrLayout(template, changing)
    return deserialize_message(layout.pack(values), type(template))


def pose_messages(messages, stamp, body):
    """Return (odometry, pose, transform) as the plant sends them for one body pose."""
    return (filled(messages.odometry, ('header.stamp', *POSE_CHANGING['odometry']),
                   POSE_VALUES['odometry'](stamp, body)),
            filled(messages.pose, ('header.stamp', *POSE_CHANGING['pose']),
                   POSE_VALUES['pose'](stamp, body)),
            # What TF world -> body sends (tf2_msgs wraps exactly this TransformStamped; its
            # paths through the TFMessage name the same fields in the same order).
            filled(messages.transform, [p.replace('transforms.', '') for p in TF_CHANGING],
                   POSE_VALUES['tf'](stamp, body)))


def test_odometry_pose_and_the_tf_transform_carry_one_body_pose_in_the_documented_frames():
    stamp = (12, 340_000_000)
    messages = PoseMessages('world', 'body')
    sample = a_sample()
    body = body_pose(sample, (7.0e6, 1.0, -2.0), (0.0, 7500.0, 1.0))
    odometry, pose, transform = pose_messages(messages, stamp, body)
    # REP 105 / nav_msgs/Odometry: pose in header.frame_id, twist in child_frame_id.
    assert (odometry.header.frame_id, odometry.child_frame_id) == ('world', 'body')
    assert (odometry.header.stamp.sec, odometry.header.stamp.nanosec) == (12, 340_000_000)
    assert xyz(odometry.pose.pose.position) == (7.0e6, 1.0, -2.0)
    assert xyzw(odometry.pose.pose.orientation) == sample.quaternion
    assert xyz(odometry.twist.twist.angular) == sample.body_rates
    assert np.allclose(xyz(odometry.twist.twist.linear), Rotation.from_quat(
        sample.quaternion).inv().apply((0.0, 7500.0, 1.0)), atol=1e-9)
    assert not odometry.pose.covariance.any() and not odometry.twist.covariance.any()
    # PoseStamped: the same pose, frame, stamp.
    assert pose.header == odometry.header and pose.pose == odometry.pose.pose
    assert (transform.header.frame_id, transform.child_frame_id) == ('world', 'body')
    assert transform.header.stamp == odometry.header.stamp
    assert xyz(transform.transform.translation) == body.position
    assert xyzw(transform.transform.rotation) == sample.quaternion
    # Another sample: all three show it; with no orbit the body sits at the origin at rest.
    later = body_pose(a_sample(seconds=2.0))
    odometry, pose, transform = pose_messages(messages, (14, 0), later)
    assert xyzw(pose.pose.orientation) == xyzw(transform.transform.rotation) == \
        xyzw(odometry.pose.pose.orientation) == later.orientation
    assert xyz(transform.transform.translation) == xyz(odometry.twist.twist.linear) == \
        (0.0, 0.0, 0.0)


def test_mounted_frames_become_static_transforms_from_the_body():
    stamp = Time(sec=0)
    mounts = [('star_tracker', (0.05, 0.0, 0.18), (0.0, 0.7071067811865476, 0.0,
                                                   0.7071067811865476)),
              ('sun_sensor', (0.0, -0.11, 0.0), (0.0, 0.0, 0.0, 1.0))]
    transforms = mount_transforms('body', mounts, stamp)
    assert [(t.header.frame_id, t.child_frame_id) for t in transforms] == \
        [('body', 'star_tracker'), ('body', 'sun_sensor')]
    for transform, (_, translation, rotation) in zip(transforms, mounts):
        assert xyz(transform.transform.translation) == translation
        assert xyzw(transform.transform.rotation) == rotation
        assert transform.header.stamp is stamp
    assert mount_transforms('body', [], stamp) == []


def markers_by_key(array):
    return {(m.ns, m.id): m for m in array.markers}


def test_markers_show_the_box_axes_momentum_and_extra_arrow_sets_in_the_inertial_frame():
    stamp = Time(sec=3, nanosec=200_000_000)
    torquers = [(1.0, 1.0, 0.0)]
    scene = SceneMarkers(stamp, 'world', INERTIA, 12.0, 0.0, [
        ArrowSet('reaction_wheels', tuple(WHEEL_AXES)),
        ArrowSet('magnetorquers', tuple(torquers), (0.8, 0.0, 0.8, 1.0), 0.5)])
    sample = a_sample()
    body = body_pose(sample)
    first = scene.fill(body, sample.angular_momentum)
    assert first.markers[0].action == Marker.DELETEALL  # clears what a viewer kept
    markers = markers_by_key(first)
    assert set(markers) == {('', 0), (BODY_NAMESPACE, 0), (AXES_NAMESPACE, 0),
                            (AXES_NAMESPACE, 1), (AXES_NAMESPACE, 2), (MOMENTUM_NAMESPACE, 0),
                            *(('reaction_wheels', k) for k in range(4)), ('magnetorquers', 0)}
    for marker in first.markers:
        assert marker.header.frame_id == 'world' and marker.header.stamp == stamp
        assert marker.pose.position.x == marker.pose.position.y == 0.0  # no orbit
    attitude = Rotation.from_quat(sample.quaternion)
    box = equivalent_box(INERTIA, 12.0)
    cube = markers[(BODY_NAMESPACE, 0)]
    assert cube.type == Marker.CUBE and xyz(cube.scale) == box.sides
    shown = Rotation.from_quat(xyzw(cube.pose.orientation))
    assert ((attitude * Rotation.from_quat(box.orientation)).inv() * shown).magnitude() < 1e-12
    length = max(box.sides)
    for axis, color in enumerate(((1.0, 0.0), (0.0, 0.8), (0.0, 0.3))):
        arrow = markers[(AXES_NAMESPACE, axis)]
        assert arrow.type == Marker.ARROW and (arrow.color.r, arrow.color.g) == color
        start, end = (np.array(xyz(p)) for p in arrow.points)
        assert np.allclose(end - start, length * attitude.as_matrix()[:, axis], atol=1e-12)
    # The momentum, direction only by default: 1.5 axes long along H_I.
    start, end = (np.array(xyz(p)) for p in markers[(MOMENTUM_NAMESPACE, 0)].points)
    momentum = np.array(sample.angular_momentum)
    assert np.allclose(end - start, 1.5 * length * momentum / np.linalg.norm(momentum),
                       atol=1e-12)
    for k, axis in enumerate(WHEEL_AXES):
        start, end = (np.array(xyz(p)) for p in markers[('reaction_wheels', k)].points)
        assert np.allclose(end - start, 0.7 * length * attitude.apply(axis) /
                           np.linalg.norm(axis), atol=1e-12)
    torquer = markers[('magnetorquers', 0)]
    assert torquer.color.b == 0.8
    start, end = (np.array(xyz(p)) for p in torquer.points)
    assert np.isclose(np.linalg.norm(end - start), 0.5 * length)
    # Later arrays: no DELETEALL; a zero momentum removes its arrow instead of pointing anywhere.
    later = scene.fill(body, (0.0, 0.0, 0.0))
    keys = markers_by_key(later)
    assert ('', 0) not in keys and keys[(MOMENTUM_NAMESPACE, 0)].action == Marker.DELETE
    assert scene.fill(body, (0.0, 0.0, 1.0)).markers[4].action == Marker.ADD
