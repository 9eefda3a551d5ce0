# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_record: a small rosbag2 recorder for graphs without ``ros2 bag`` (PyPI-only ROS).

With rosbag2 installed, ``ros2 bag record`` does the same job; this one exists because rosbag2
is not on PyPI. It subscribes with rclpy *serialized* subscriptions (``raw=True``) and writes
the CDR bytes as received, untouched, with the ``rosbags`` writer: a real rosbag2 bag (format
version 9, as ROS 2 Jazzy writes; ``mcap`` storage by default, ``sqlite3`` on request) with a
standard ``metadata.yaml``, readable by ``ros2 bag info``/``play``, Foxglove and ``rosbags``.

- Topics: by default every topic of the attitude_sim graph (:data:`DEFAULT_TOPICS`: the plant's
  outputs from :mod:`attitude_sim.nodes.plant_topics`, those of its wheels, orbit, field and
  sensors included, the commands ``torque``, ``wheels/command`` and ``magnetorquers/command``,
  ``slew/error``, the estimator's ``estimate/quaternion`` and ``estimate/body_rates``, the
  converter's outputs).
  Relative names resolve in the recorder node's namespace, as for any node: run it with
  ``--ros-args -r __ns:=/sat1`` to record the plant in ``/sat1``. These topics are subscribed at
  start-up, before their publishers exist, so nothing a plant publishes later is missed; other
  topics are subscribed once they show up in the graph, with the type found there.
- QoS: reliable, volatile, keep-last :data:`RECORD_DEPTH`, so a plant running as fast as
  possible can get ahead of the recorder for a while without losing a message; a topic whose
  publishers are all best-effort is recorded best-effort. The publishers' offered QoS profiles
  go into the metadata (``ros2 bag play`` offers them again).
- Timestamps: each message is logged with the recorder node's clock at reception. With
  ``use_sim_time`` (``--use-sim-time``) that is the simulation time of the latest ``/clock``,
  as ``ros2 bag record --use-sim-time`` does, so a bag of an as-fast-as-possible run plays back
  at simulation pace; otherwise it is the system time. Header stamps are never changed.

As a library: ``BagRecorder(node, path)`` records on an existing node's executor; call
:meth:`BagRecorder.close` to finish the bag (``metadata.yaml`` is written then).
"""

import argparse
from datetime import datetime
from pathlib import Path
import sys
import time

from attitude_sim.nodes.messages import message_class
from attitude_sim.nodes.plant_topics import published_topics
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rclpy.utilities import remove_ros_args
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness, QosReliability,
                                QosTime)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores

#: Topics recorded by default and their types (relative names: in the recorder's namespace):
#: everything the plant publishes here (its table; TF where ``tf2_msgs`` exists), the
#: controllers', the estimator's and the converter's outputs.
DEFAULT_TOPICS = {
    **published_topics(),
    'torque': 'geometry_msgs/msg/Vector3Stamped',
    'wheels/command': 'sensor_msgs/msg/JointState',
    'magnetorquers/command': 'geometry_msgs/msg/Vector3Stamped',
    'slew/error': 'geometry_msgs/msg/Vector3Stamped',
    'estimate/quaternion': 'geometry_msgs/msg/QuaternionStamped',
    'estimate/body_rates': 'geometry_msgs/msg/Vector3Stamped',
    'attitude_converter/euler_out': 'geometry_msgs/msg/Vector3Stamped',
    'attitude_converter/axis_angle_out': 'geometry_msgs/msg/Vector3Stamped',
    'attitude_converter/quaternion_out': 'geometry_msgs/msg/QuaternionStamped',
    'attitude_converter/euler_rates_out': 'geometry_msgs/msg/Vector3Stamped',
}
#: Reader history per topic: a plant running as fast as possible publishes bursts of thousands
#: of samples per second, which DDS queues here while Python writes the bag.
RECORD_DEPTH = 5000
STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}
#: How often topics not yet in the graph are looked for, s (wall time).
DISCOVERY_PERIOD_S = 0.2


def offered_qos(endpoint_infos):
    """Return the publishers' QoS profiles (rclpy ``TopicEndpointInfo``) as ``rosbags`` ``Qos``."""
    def duration(value):
        return QosTime(*divmod(value.nanoseconds, 1_000_000_000))
    return [Qos(history=QosHistory[p.history.name], depth=p.depth,
                reliability=QosReliability[p.reliability.name],
                durability=QosDurability[p.durability.name], deadline=duration(p.deadline),
                lifespan=duration(p.lifespan), liveliness=QosLiveliness[p.liveliness.name],
                liveliness_lease_duration=duration(p.liveliness_lease_duration),
                avoid_ros_namespace_conventions=p.avoid_ros_namespace_conventions)
            for p in (info.qos_profile for info in endpoint_infos)]


class BagRecorder:
    """
    Record topics seen by ``node`` into a new rosbag2 bag at ``path``.

    Parameters
    ----------
    node : rclpy.node.Node
        Hosts the subscriptions; its executor must be spun by the caller. Its clock gives the
        log timestamps (simulation time when the node has ``use_sim_time``).
    path : str or pathlib.Path
        The bag directory to create (must not exist).
    topics : iterable of str or dict, optional
        Topic names, or names mapped to ``pkg/msg/Type`` strings; default
        :data:`DEFAULT_TOPICS`. Names without a known type are subscribed when they appear
        in the graph.
    storage : str
        ``'mcap'`` (default) or ``'sqlite3'``.
    observers : dict, optional
        Topic name -> ``callback(message)``: also called with each message of that topic as
        it is written (deserialized), so a caller acts on exactly what the bag holds.

    """

    def __init__(self, node, path, topics=None, storage='mcap', observers=None):
        if storage not in STORAGES:
            raise ValueError(f'unknown storage {storage!r}; choose one of {", ".join(STORAGES)}')
        self._node = node
        self._clock = node.get_clock()
        self._typestore = get_typestore(Stores.ROS2_JAZZY)
        self.path = Path(path)
        self._writer = Writer(self.path, version=Writer.VERSION_LATEST,
                              storage_plugin=STORAGES[storage])
        self._writer.open()
        self._subscriptions = []
        self._connections = {}  # resolved topic -> rosbags Connection
        self.counts = {}  # resolved topic -> messages written
        self._waiting = set()  # resolved topics whose type is not known yet
        self._observers = {node.resolve_topic_name(name): callback
                           for name, callback in (observers or {}).items()}
        if topics is None:
            topics = DEFAULT_TOPICS
        if not isinstance(topics, dict):
            known = {node.resolve_topic_name(name): kind for name, kind in DEFAULT_TOPICS.items()}
            topics = {name: known.get(node.resolve_topic_name(name)) for name in topics}
        for name, type_name in topics.items():
            topic = node.resolve_topic_name(name)
            if type_name is None:
                self._waiting.add(topic)
            else:
                self._subscribe(topic, type_name)
        # Steady clock: under use_sim_time a ROS-time timer would wait for /clock to move.
        self._discovery = node.create_timer(
            DISCOVERY_PERIOD_S, self._discover, clock=Clock(clock_type=ClockType.STEADY_TIME)) \
            if self._waiting else None

    def matched(self, topics):
        """
        Return True when each of ``topics`` (resolved names) has a publisher matched.

        Asked of the recording subscriptions themselves (their DDS match count), not of the
        graph cache: a caller that starts a publisher's data flow after this loses nothing.
        """
        counts = {s.topic_name: s.get_publisher_count() for s in self._subscriptions}
        return all(counts.get(topic, 0) > 0 for topic in topics)

    @property
    def topics(self):
        """Return the resolved names of the topics subscribed so far."""
        return [subscription.topic_name for subscription in self._subscriptions]

    def _discover(self):
        for topic, types in self._node.get_topic_names_and_types():
            if topic in self._waiting:
                self._waiting.discard(topic)
                self._subscribe(topic, types[0])
        if not self._waiting:
            self._discovery.cancel()

    def _subscribe(self, topic, type_name):
        try:
            message_type = message_class(type_name)
        except (ImportError, AttributeError, ValueError):
            message_type = None
        if message_type is None or type_name not in self._typestore.fielddefs:
            # The bag needs the type's definition: rosbags knows ROS 2 Jazzy's own messages.
            self._node.get_logger().warning(
                f'{topic}: type {type_name} is not a ROS 2 Jazzy message known here; not '
                'recorded')
            return
        qos = QoSProfile(depth=RECORD_DEPTH, reliability=ReliabilityPolicy.RELIABLE)
        publishers = self._node.get_publishers_info_by_topic(topic)
        if publishers and all(p.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT
                              for p in publishers):
            qos.reliability = ReliabilityPolicy.BEST_EFFORT  # a reliable reader would not match
        self._subscriptions.append(self._node.create_subscription(
            message_type, topic, self._writer_for(topic, type_name, message_type), qos,
            raw=True))

    def _writer_for(self, topic, type_name, message_type):
        observer = self._observers.get(topic)

        def write(data):
            connection = self._connections.get(topic)
            if connection is None:
                # Added at the first message: the publishers are known by then, and a topic
                # nobody published on is absent from the bag, as with `ros2 bag record`.
                connection = self._connections[topic] = self._writer.add_connection(
                    topic, type_name, typestore=self._typestore,
                    offered_qos_profiles=offered_qos(
                        self._node.get_publishers_info_by_topic(topic)))
                self.counts[topic] = 0
            self._writer.write(connection, self._clock.now().nanoseconds, data)
            self.counts[topic] += 1
            if observer is not None:
                observer(deserialize_message(data, message_type))
        return write

    def close(self):
        """Stop recording and finish the bag (writes ``metadata.yaml``); idempotent."""
        if self._writer is None:
            return
        if self._discovery is not None:
            self._node.destroy_timer(self._discovery)
        for subscription in self._subscriptions:
            self._node.destroy_subscription(subscription)
        self._subscriptions = []
        writer, self._writer = self._writer, None
        writer.close()


def _arguments(argv):
    parser = argparse.ArgumentParser(
        prog='attitude_record', description='Record ROS 2 topics into a rosbag2 bag (mcap).',
        epilog='Example: attitude_record -o run1 --duration 10 --use-sim-time. ROS arguments '
               'go after --ros-args (e.g. -r __ns:=/sat1 to record a namespaced plant).')
    parser.add_argument('topics', nargs='*', metavar='TOPIC',
                        help='topics to record (default: every attitude_sim topic)')
    parser.add_argument('-o', '--output', type=Path,
                        help='bag directory to create (default: attitude_bag_<date-time>)')
    parser.add_argument('-s', '--storage', choices=sorted(STORAGES), default='mcap')
    parser.add_argument('-d', '--duration', type=float, default=0.0,
                        help='stop after this many seconds of wall time (default: until '
                             'Ctrl-C)')
    parser.add_argument('--use-sim-time', action='store_true',
                        help='log messages with the /clock time (simulation time)')
    return parser.parse_args(remove_ros_args(argv)[1:])


def main(args=None):
    """Record until the duration passes or SIGINT/SIGTERM; the bag is always closed."""
    argv = sys.argv if args is None else ['attitude_record', *args]
    options = _arguments(argv)
    output = options.output or Path(datetime.now().strftime('attitude_bag_%Y%m%d-%H%M%S'))
    if output.exists():
        print(f'attitude_record: {output} exists already; not overwriting', file=sys.stderr)
        return 2
    rclpy.init(args=argv)
    node = recorder = None
    try:
        # Only when asked: `--ros-args -p use_sim_time:=true` works as for any node.
        node = rclpy.create_node('attitude_recorder', parameter_overrides=[
            Parameter('use_sim_time', value=True)] if options.use_sim_time else [])
        recorder = BagRecorder(node, output, options.topics or None, options.storage)
        node.get_logger().info(f'recording {len(recorder.topics)} topics into {output}')
        deadline = time.monotonic() + options.duration if options.duration > 0 else None
        while deadline is None or time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if recorder is not None:
            recorder.close()
            print(f'attitude_record: {sum(recorder.counts.values())} messages on '
                  f'{len(recorder.counts)} topics in {output}')
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
