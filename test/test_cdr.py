# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The CDR bytes the plant packs itself, checked against the middleware's own (de)serialiser.

The truth is rclpy's ``deserialize_message``: the packed bytes must read back as the message
object they were packed from (or whose values they were packed from), for every type and shape
the plant publishes (frame ids of every length mod 8 move the alignment of what follows; 0 to 4
wheels).
"""

import math
import random
import types

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.scene import BodyPose
from attitude_sim.nodes import cdr
from attitude_sim.nodes.attitude_node import AttitudeNode
from attitude_sim.nodes.cdr import (CdrLayout, check_layout, message_sender, output_sender,
                                    UnsupportedLayout)
from attitude_sim.nodes.outbox import Outbox
from attitude_sim.nodes.visualization import ArrowSet, MARKERS_CHANGING, SceneMarkers
from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped, PoseStamped, QuaternionStamped, Vector3Stamped
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message, serialize_message
from ros_harness import DEADLINE_S, RELIABLE, ros_context, spin_until
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState, MagneticField
from std_srvs.srv import SetBool
from test_adcs_example import CONFIG
from test_scene import WHEEL_AXES
from visualization_msgs.msg import MarkerArray
import yaml

AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
# Every per-sample message type of the plant with the fields its writers change.
CASES = [
    (QuaternionStamped, ('header.stamp', 'quaternion')),
    (Vector3Stamped, ('header.stamp', 'vector')),
    (PointStamped, ('header.stamp', 'point')),
    (Imu, ('header.stamp', 'orientation', 'angular_velocity')),
    (Imu, ('header.stamp', 'angular_velocity', 'angular_velocity_covariance')),
    (Imu, ('header.stamp', 'orientation', 'orientation_covariance')),
    (MagneticField, ('header.stamp', 'magnetic_field', 'magnetic_field_covariance')),
    (Odometry, ('header.stamp', 'pose.pose', 'twist.twist')),
    (PoseStamped, ('header.stamp', 'pose')),
    (JointState, ('header.stamp', 'velocity', 'effort')),
    (Clock, ('clock',)),
]


def template(message_type, frame_id, wheels=3):
    message = message_type()
    if hasattr(message, 'header'):
        message.header.frame_id = frame_id
    if message_type is Odometry:
        message.child_frame_id = frame_id[::-1] + 'x'
    if message_type is Imu:
        message.linear_acceleration_covariance[0] = -1.0
    if message_type is JointState:
        message.name = [f'wheel_{k}' * (k + 1) for k in range(wheels)]
        message.velocity = [0.0] * wheels
        message.effort = [0.0] * wheels
    return message


def refill(message, changing, rng):
    """Give every numeric field under the ``changing`` paths a new random value."""
    for path in changing:
        parent_path, _, name = path.rpartition('.')
        parent = message
        for part in filter(None, parent_path.split('.')):
            parent = getattr(parent, part)
        _randomise(parent, name, rng)


def _randomise(parent, name, rng):
    value = getattr(parent, name)
    if hasattr(value, 'get_fields_and_field_types'):
        for field in value.get_fields_and_field_types():
            _randomise(value, field, rng)
    elif isinstance(value, int):
        setattr(parent, name, rng.randrange(2**31 - 1))
    elif isinstance(value, float):
        setattr(parent, name, rng.uniform(-1e6, 1e6))
    else:  # an array or a sequence of doubles: same length
        setattr(parent, name, [rng.gauss(0.0, 1e3) for _ in range(len(value))])


@pytest.mark.parametrize('message_type, changing', CASES)
def test_the_packed_bytes_read_back_as_the_message_for_every_alignment(message_type, changing):
    rng = random.Random(7)
    for length in range(9):
        message = template(message_type, 'f' * length)
        layout = CdrLayout(message, changing)
        for _ in range(5):
            refill(message, changing, rng)
            packed = layout.serialize(message)
            assert deserialize_message(packed, message_type) == message, length
            # The middleware's own bytes of the same message differ at most in padding.
            assert deserialize_message(serialize_message(message), message_type) == message


def test_joint_state_layouts_for_zero_to_four_wheels():
    rng = random.Random(3)
    for wheels in range(5):
        message = template(JointState, 'body', wheels)
        layout = CdrLayout(message, ('header.stamp', 'velocity', 'effort'))
        refill(message, ('header.stamp', 'velocity', 'effort'), rng)
        assert deserialize_message(layout.serialize(message), JointState) == message


def test_fields_outside_the_changing_paths_keep_their_template_values():
    message = template(Vector3Stamped, 'body')
    layout = CdrLayout(message, ('header.stamp', 'vector'))
    message.header.frame_id = 'other'  # not changing: the bytes keep 'body'
    message.vector.x = 2.5
    read = deserialize_message(layout.serialize(message), Vector3Stamped)
    assert (read.header.frame_id, read.vector.x) == ('body', 2.5)


@pytest.mark.parametrize('message_type, changing', CASES)
def test_packing_flat_values_reads_back_as_the_template_given_them(message_type, changing):
    rng = random.Random(5)
    for length in range(9):
        layout = CdrLayout(template(message_type, 'g' * length), changing)
        for _ in range(3):
            # The stamp (or the clock) first: an int32 and a uint32; then doubles.
            values = [rng.randrange(2**31), rng.randrange(10**9)] + [
                rng.uniform(-1e6, 1e6) for _ in range(layout.size - 2)]
            message = layout.message_from(values)
            assert deserialize_message(layout.pack(values), message_type) == message, length
            assert layout.values_of(message) == values
            assert layout.pack(tuple(values)) == layout.serialize(message)
    with pytest.raises(ValueError, match='values for a layout'):
        layout.pack(values[:-1])


def test_flat_values_follow_the_field_order_of_the_message():
    """Hand-worked: an Imu's orientation, then (after its covariance) its angular velocity."""
    message = template(Imu, 'body')
    layout = CdrLayout(message, ('header.stamp', 'orientation', 'angular_velocity'))
    read = deserialize_message(layout.pack((3, 7, 0.1, 0.2, 0.3, 0.9, -1.0, -2.0, -3.0)), Imu)
    assert (read.header.stamp.sec, read.header.stamp.nanosec) == (3, 7)
    assert (read.orientation.x, read.orientation.y, read.orientation.z, read.orientation.w) == \
        (0.1, 0.2, 0.3, 0.9)
    assert (read.angular_velocity.x, read.angular_velocity.y, read.angular_velocity.z) == \
        (-1.0, -2.0, -3.0)
    assert read.header.frame_id == 'body' and read.linear_acceleration_covariance[0] == -1.0
    assert layout.size == 9


def test_what_cannot_be_packed_is_refused_with_the_reason():
    with pytest.raises(UnsupportedLayout, match='string cannot change'):
        CdrLayout(template(Vector3Stamped, 'body'), ('header',))
    with pytest.raises(UnsupportedLayout, match='no field'):
        CdrLayout(template(Vector3Stamped, 'body'), ('header.stamp', 'vectr'))
    with pytest.raises(UnsupportedLayout, match='not covered'):
        CdrLayout(WideText(), ('text',))
    message = template(JointState, 'body', 2)
    layout = CdrLayout(message, ('header.stamp', 'velocity', 'effort'))
    message.velocity = [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match='a sequence changed length'):
        layout.serialize(message)


def carried(message):
    """Return the message as the middleware's own bytes carry it (float32 fields rounded)."""
    return deserialize_message(serialize_message(message), type(message))


class WideText:
    """A message with a field type no plant output has (no common interface has one)."""

    text = ''

    @staticmethod
    def get_fields_and_field_types():
        return {'text': 'wstring'}


def random_pose(rng):
    orientation = [rng.gauss(0.0, 1.0) for _ in range(4)]
    norm = math.sqrt(sum(v * v for v in orientation))
    return BodyPose(tuple(rng.uniform(-7e6, 7e6) for _ in range(3)),
                    tuple(v / norm for v in orientation), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


@pytest.mark.parametrize('arrow_sets', [(), (ArrowSet('reaction_wheels', WHEEL_AXES),),
                                        (ArrowSet('w', WHEEL_AXES[:3]), ArrowSet('m', AXES))])
def test_the_scene_markers_read_back_through_a_sequence_of_messages(arrow_sets):
    """Every marker's stamp, action, pose and points, at every frame-id alignment."""
    rng = random.Random(11)
    for length in range(9):
        stamp = Time()
        scene = SceneMarkers(stamp, 'w' * length, Inertia.from_values([3.0, 4.0, 5.0]), 12.0,
                             0.0, arrow_sets)
        layout = CdrLayout(scene.array, MARKERS_CHANGING)
        assert scene.fill(random_pose(rng), (1.0, 0.0, 0.0)) is not scene.array  # DELETEALL
        for momentum in ((0.0, 0.0, 0.0), (0.3, -2.0, 1.0), (0.0, 0.0, 0.0)):
            stamp.sec, stamp.nanosec = rng.randrange(2**31), rng.randrange(10**9)
            array = scene.fill(random_pose(rng), momentum)
            assert array is scene.array
            # The colours are single precision on the wire: compared as the middleware sends.
            assert deserialize_message(layout.serialize(array), MarkerArray) == \
                carried(array), length
    # A path with an index names that element only: the others keep the template's values.
    layout = CdrLayout(scene.array, ('markers[1].points',))
    scene.array.markers[2].points[1].x = 4.5
    read = deserialize_message(layout.serialize(scene.array), MarkerArray)
    assert read.markers[1] == carried(scene.array).markers[1]
    assert read.markers[2].points[1].x != 4.5


class RecordingPublisher:
    """Bytes through its handle's raw write (as rclpy's), message objects through ``publish``."""

    topic_name = 'recorded'

    def __init__(self):
        self.published = []
        self.handle = types.SimpleNamespace(publish_raw=self.published.append)

    def publish(self, message):
        assert not isinstance(message, bytes), 'bytes written through Publisher.publish'
        self.published.append(message)


def test_the_sender_queues_bytes_and_falls_back_to_message_objects_with_a_reason(monkeypatch):
    publisher, said, outbox = RecordingPublisher(), [], Outbox()
    message = template(Vector3Stamped, 'body')
    send = output_sender(publisher, message, ('header.stamp', 'vector'), outbox, said.append)
    send((1, 2, 0.0, -4.0, 0.0))
    send((1, 3, 0.0, 7.0, 0.0))
    assert publisher.published == []  # queued, not yet written
    outbox.flush()
    assert all(isinstance(data, bytes) for data in publisher.published) and not said
    read = [deserialize_message(data, Vector3Stamped) for data in publisher.published]
    assert [(m.header.stamp.nanosec, m.vector.y) for m in read] == [(2, -4.0), (3, 7.0)]
    assert read[0].header.frame_id == 'body'
    # The template is not touched: neither the check's probe values nor the samples' go in.
    assert message.vector.y == 0.0 and message.header.stamp.sec == 0

    # A refilled message: its values are read when it is sent.
    message_send = message_sender(publisher, message, ('header.stamp', 'vector'), outbox)
    message.vector.z = 9.0
    message_send(message)
    message.vector.z = 1.0  # refilled before the outbox is flushed: what was sent stays
    outbox.flush()
    assert deserialize_message(publisher.published[-1], Vector3Stamped).vector.z == 9.0

    # A layout that does not check out: message objects, said once.
    monkeypatch.setattr(cdr, 'check_layout', lambda layout: 'broken here')
    send = output_sender(publisher, message, ('header.stamp', 'vector'), outbox, said.append)
    message_send = message_sender(publisher, message, ('header.stamp', 'vector'), outbox,
                                  said.append)
    send((4, 5, 1.0, 2.0, 3.0))
    message_send(message)
    message.vector.z = 2.0
    outbox.flush()
    sent, sent_message = publisher.published[-2:]
    assert isinstance(sent, Vector3Stamped) and (sent.header.stamp.sec, sent.vector.z) == (4, 3.0)
    assert sent.header.frame_id == 'body'
    assert sent_message is not message and sent_message.vector.z == 1.0  # a copy, when queued
    assert said == ['publishing recorded as a message object: broken here'] * 2
    # A message that cannot be laid out at all is a mistake in the plant: refused at start-up.
    with pytest.raises(UnsupportedLayout, match='not covered'):
        output_sender(publisher, WideText(), ('text',), outbox)


def test_the_check_catches_a_layout_that_packs_a_field_in_the_wrong_place():
    layout = CdrLayout(template(Vector3Stamped, 'body'), ('header.stamp', 'vector'))
    assert check_layout(layout) is None
    pack_into, offset, *rest = layout._runs[-1]
    layout._runs = layout._runs[:-1] + ((pack_into, offset - 8, *rest),)
    assert 'do not read back' in check_layout(layout)


def record_packing(monkeypatch):
    """
    Return the list that records every message packed: (type, bytes, the message it means).

    The message is the template given the values packed (:meth:`CdrLayout.message_from`), or
    the message packed from (:meth:`CdrLayout.serialize`, the markers).
    """
    packed = []
    pack = CdrLayout.pack

    def recording(layout, values):
        data = pack(layout, values)
        message = layout.message_from(values)
        packed.append((type(message), data, message))
        return data

    monkeypatch.setattr(CdrLayout, 'pack', recording)
    return packed


def packed_topic(message_type, message):
    """Which topic a packed message was: its type and frame (the sensors' frames are theirs)."""
    return (message_type.__name__, '' if message_type is Clock else
            message.markers[0].header.frame_id if message_type is MarkerArray else
            message.header.frame_id)


def subscribe_to_outputs(probe, plant):
    """Subscribe ``probe`` to every topic ``plant`` writes per sample; return 'all matched'."""
    publishers = [p for p in plant.publishers
                  if p.topic_name not in ('/parameter_events', '/tf_static')]
    for publisher in publishers:
        probe.create_subscription(publisher.msg_type, publisher.topic_name, lambda _: None,
                                  RELIABLE)
    return lambda: all(p.get_subscription_count() > 0 for p in publishers)


SENSOR_FRAMES = {'gyro': 'gyro_a', 'star_tracker': 'tracker_a', 'magnetometer': 'mag_a',
                 'sun': 'sun_a'}


def full_plant_parameters(**changes):
    """Return the overrides of the shipped CubeSat (every part and sensor), paused at t = 0."""
    with open(CONFIG) as stream:
        settings = yaml.safe_load(stream)['/**']['ros__parameters']
    assert set(settings['sensors']) == set(SENSOR_FRAMES)
    settings.update({f'{name}.frame_id': frame for name, frame in SENSOR_FRAMES.items()})
    # The sun sensor without its field of view: at t = 0 the Sun is outside the 60 deg cone;
    # the star tracker without its Sun exclusion: every sensor has an output at every instant.
    settings.update({'real_time_factor': 5.0, 'start_paused': True,
                     'sun.fov_half_angle_deg': 180.0,
                     'star_tracker.sun_exclusion_half_angle_deg': 0.0}, **changes)
    return [Parameter(name, value=value) for name, value in settings.items()]


def test_every_per_sample_topic_of_a_full_plant_goes_out_packed_and_reads_back(monkeypatch):
    """The node's own writers (fills and changing lists), every part and sensor configured."""
    packed = record_packing(monkeypatch)
    with ros_context() as (context, executor):
        node = AttitudeNode(context=context,
                            parameter_overrides=full_plant_parameters(publish_clock=True))
        packed.clear()  # the start-up checks of the layouts: every topic, but not a sample
        executor.add_node(node)
        # Written only to a subscriber (plant_outputs): a probe listens to every topic, and
        # the plant runs from t = 0 once they are all matched.
        probe = rclpy.create_node('probe', context=context)
        matched = subscribe_to_outputs(probe, node)
        pause = probe.create_client(SetBool, '/attitude_dynamics/pause')
        executor.add_node(probe)
        spin_until(executor, lambda: matched() and pause.service_is_ready(), DEADLINE_S,
                   'a subscriber on every topic')
        pause.call_async(SetBool.Request(data=False))
        spin_until(executor, lambda: len(packed) >= 400 and MarkerArray in
                   {t for t, _, _ in packed}, DEADLINE_S, '400 packed messages, markers too')
    for message_type, data, message in packed:
        assert deserialize_message(data, message_type) == carried(message), message_type.__name__
    seen = {packed_topic(t, m) for t, _, m in packed}
    assert seen == {
        ('QuaternionStamped', 'world'), ('Vector3Stamped', 'world'),  # quaternion, euler, H
        ('Vector3Stamped', 'body'), ('Imu', 'body'), ('Odometry', 'world'),  # rates, imu
        ('PoseStamped', 'world'), ('JointState', 'body'), ('PointStamped', 'world'),
        ('QuaternionStamped', 'lvlh'), ('MagneticField', 'body'), ('Imu', 'gyro_a'),
        ('Imu', 'tracker_a'), ('MagneticField', 'mag_a'), ('Vector3Stamped', 'sun_a'),
        ('MarkerArray', 'world'), ('Clock', '')}
