# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""An output nobody subscribes to is neither filled nor written; a subscriber gets it whole."""

from attitude_sim.nodes.attitude_node import AttitudeNode
from attitude_sim.nodes.outbox import bytes_writer, Outbox
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
import rclpy
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rclpy.serialization import serialize_message
from ros_harness import Collector, DEADLINE_S, RELIABLE, ros_context, spin_until, stamp_ns
from std_srvs.srv import SetBool
from test_cdr import full_plant_parameters, packed_topic, record_packing
from visualization_msgs.msg import Marker, MarkerArray

PERIOD_NS = 10_000_000  # publish_rate 100 Hz
NAMESPACE = '/outbox_test'


def test_only_the_topics_subscribed_are_built_and_each_subscriber_gets_every_sample(monkeypatch):
    packed = record_packing(monkeypatch)
    with ros_context() as (context, executor):
        # A namespace of its own and no /clock: a subscriber another test left on the domain
        # cannot listen to its topics.
        plant = AttitudeNode(context=context, namespace=NAMESPACE, parameter_overrides=[
            Parameter('real_time_factor', value=4.0),
            Parameter('initial_body_rates', value=[0.1, -0.2, 0.3])])
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'/diagnostics': DiagnosticArray})  # always written
        executor.add_node(plant)
        executor.add_node(probe)
        packed.clear()  # the start-up checks of the layouts (cdr.check_layout)

        # Two simulated seconds with no subscriber but /diagnostics: nothing built.
        spin_until(executor, lambda: plant_time_ns(got) >= 2_000_000_000, DEADLINE_S,
                   'two simulated seconds')
        assert packed == []

        # One subscriber, on the body rates: only that topic is built, and from its first
        # message on it receives every sample.
        rates = []
        rates_subscription = probe.create_subscription(
            Vector3Stamped, f'{NAMESPACE}/attitude/body_rates', rates.append, RELIABLE)
        spin_until(executor, lambda: len(rates) >= 200, DEADLINE_S, '200 body-rate samples')
        assert {packed_topic(t, m) for t, _, m in packed} == {('Vector3Stamped', 'body')}
        stamps = [stamp_ns(m) for m in rates]
        assert all(b - a == PERIOD_NS for a, b in zip(stamps, stamps[1:])), 'a sample missed'
        assert len(packed) >= len(rates)

        # The markers, subscribed late: their first array is the one that clears the scene.
        arrays = []
        markers_subscription = probe.create_subscription(
            MarkerArray, f'{NAMESPACE}/attitude/markers', arrays.append, RELIABLE)
        spin_until(executor, lambda: len(arrays) >= 3, DEADLINE_S, 'three marker arrays')
        assert arrays[0].markers[0].action == Marker.DELETEALL
        assert all(m.action == Marker.ADD for a in arrays[1:] for m in a.markers)

        # Both gone: nothing is built any more (once the plant has seen them leave).
        probe.destroy_subscription(rates_subscription)
        probe.destroy_subscription(markers_subscription)
        left = [p for p in plant.publishers
                if p.topic_name in (f'{NAMESPACE}/attitude/body_rates',
                                    f'{NAMESPACE}/attitude/markers')]
        spin_until(executor, lambda: all(p.get_subscription_count() == 0 for p in left),
                   DEADLINE_S, 'the plant to see the subscribers leave')
        for seconds in (1, 3):  # the first: bursts under way when they left may still write
            settled = len(packed)
            until_ns = plant_time_ns(got) + seconds * 1_000_000_000
            spin_until(executor, lambda: plant_time_ns(got) >= until_ns, DEADLINE_S,
                       f'{seconds} more simulated seconds')
        assert len(packed) == settled


def plant_time_ns(got):
    """Return the newest stamp of this plant's state status (/diagnostics is a shared topic)."""
    return max((stamp_ns(m) for m in got.messages['/diagnostics']
                if m.status[0].name == f'{NAMESPACE}/attitude_dynamics: attitude plant'),
               default=-1)


def test_each_topic_of_a_full_plant_is_written_exactly_while_it_has_a_subscriber(monkeypatch):
    """Subscribed in sets by the bits of each topic's index: any two topics differ in one."""
    written = set()
    put = Outbox.put

    def recording(outbox, publish, data):
        # The Publisher or its handle (bytes_writer); None: a step answer.
        written.add(getattr(publish, '__self__', None))
        put(outbox, publish, data)

    monkeypatch.setattr(Outbox, 'put', recording)
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, namespace=NAMESPACE,
                             parameter_overrides=full_plant_parameters(
                                 start_paused=False, publish_clock=False))
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'/diagnostics': DiagnosticArray})
        executor.add_node(plant)
        executor.add_node(probe)
        publishers = sorted((p for p in plant.publishers if p.topic_name not in (
            '/parameter_events', '/diagnostics', '/tf_static')), key=lambda p: p.topic_name)
        assert len(publishers) >= 15  # the state, pose, markers, parts and sensor topics

        def run_for(seconds):
            until_ns = plant_time_ns(got) + int(seconds * 1e9)
            spin_until(executor, lambda: plant_time_ns(got) >= until_ns, DEADLINE_S,
                       f'{seconds} simulated s')

        for bit in range((len(publishers) - 1).bit_length()):
            chosen = [p for k, p in enumerate(publishers) if k >> bit & 1]
            subscriptions = [probe.create_subscription(p.msg_type, p.topic_name,
                                                       lambda _: None, RELIABLE)
                             for p in chosen]
            spin_until(executor, lambda: all(
                (p.get_subscription_count() > 0) == (p in chosen) for p in publishers),
                DEADLINE_S, f'the plant to see subscriber set {bit}')
            run_for(1.0)  # a burst under way when the set changed may still use the last
            written.clear()
            run_for(1.0)  # every topic has an output within a second (markers 5 Hz, ...)
            assert {p.topic_name for p in publishers if p in written or p.handle in written} == \
                {p.topic_name for p in chosen}, f'subscriber set {bit}'
            for subscription in subscriptions:
                probe.destroy_subscription(subscription)


def test_a_burst_of_samples_is_written_in_order_with_each_samples_own_stamps():
    """As fast as possible a burst holds many samples, written when it ends."""
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, namespace=NAMESPACE, parameter_overrides=[
            Parameter('real_time_factor', value=0.0), Parameter('publish_clock', value=True),
            Parameter('start_paused', value=True)])
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {f'{NAMESPACE}/attitude/markers': MarkerArray,
                                f'{NAMESPACE}/attitude/body_rates': Vector3Stamped})
        pause = probe.create_client(SetBool, f'{NAMESPACE}/attitude_dynamics/pause')
        executor.add_node(plant)
        executor.add_node(probe)
        spin_until(executor, lambda: pause.service_is_ready() and all(
            p.get_subscription_count() > 0 for p in plant.publishers
            if p.topic_name in got.messages), DEADLINE_S, 'the plant matched')
        pause.call_async(SetBool.Request(data=False))
        spin_until(executor, lambda: len(got.messages[f'{NAMESPACE}/attitude/markers']) >= 3,
                   DEADLINE_S, 'three marker arrays')
    arrays = got.messages[f'{NAMESPACE}/attitude/markers']
    # The first array (a copy when queued: its stamp object is refilled by every sample) has
    # the t = 0 sample's stamp, then one every 200 ms (markers_rate 5 Hz).
    assert arrays[0].markers[0].action == Marker.DELETEALL
    assert [stamp_ns(a.markers[-1]) for a in arrays[:3]] == [0, 200_000_000, 400_000_000]
    stamps = [stamp_ns(m) for m in got.messages[f'{NAMESPACE}/attitude/body_rates']]
    assert stamps and all(a < b for a, b in zip(stamps, stamps[1:]))  # in sample order


def test_bytes_writer_delivers_the_bytes_without_the_publishers_per_call_path(monkeypatch):
    """A message's CDR bytes arrive as that message, with ``Publisher.publish`` out of use."""
    sent = Vector3Stamped()
    sent.header.frame_id = 'body'
    sent.header.stamp.sec, sent.header.stamp.nanosec = 12, 345
    sent.vector.x, sent.vector.y, sent.vector.z = 0.25, -1.5, 3.0
    with ros_context() as (context, executor):
        node = rclpy.create_node('writer', context=context)
        executor.add_node(node)
        publisher = node.create_publisher(Vector3Stamped, f'{NAMESPACE}/written', RELIABLE)
        got = Collector(node, {f'{NAMESPACE}/written': Vector3Stamped})
        spin_until(executor, lambda: publisher.get_subscription_count() > 0, DEADLINE_S,
                   'the subscriber matched')
        monkeypatch.setattr(Publisher, 'publish', fail_publish)
        bytes_writer(publisher)(serialize_message(sent))
        spin_until(executor, lambda: got.messages[f'{NAMESPACE}/written'], DEADLINE_S,
                   'the message written as bytes')
    assert got.messages[f'{NAMESPACE}/written'] == [sent]


def fail_publish(*_):
    raise AssertionError('Publisher.publish called')


def test_bytes_writer_is_the_publishers_publish_when_its_handle_has_no_raw_write():
    class OlderPublisher:
        handle = object()

        def publish(self, data):
            self.published = data

    publisher = OlderPublisher()
    bytes_writer(publisher)(b'\x00\x01\x00\x00')
    assert publisher.published == b'\x00\x01\x00\x00'
