# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""An output nobody subscribes to is neither filled nor written; a subscriber gets it whole."""

from attitude_sim.nodes.attitude_node import AttitudeNode
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
import rclpy
from rclpy.parameter import Parameter
from ros_harness import Collector, DEADLINE_S, RELIABLE, ros_context, spin_until, stamp_ns
from test_cdr import packed_topic, record_packing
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

        def simulated_ns():
            return max((stamp_ns(m) for m in got.messages['/diagnostics']), default=-1)

        # Two simulated seconds with no subscriber but /diagnostics: nothing built.
        spin_until(executor, lambda: simulated_ns() >= 2_000_000_000, DEADLINE_S,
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
            until_ns = simulated_ns() + seconds * 1_000_000_000
            spin_until(executor, lambda: simulated_ns() >= until_ns, DEADLINE_S,
                       f'{seconds} more simulated seconds')
        assert len(packed) == settled
