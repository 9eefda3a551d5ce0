# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The writes of attitude_node's samples with nothing else: what they alone cost from Python here.

Run by ``bench_node`` as a subprocess, beside its probe (subscribed to every topic, as for the
plant): ``python -m bench.write_floor --samples N TOPIC=EVERY ...`` creates the plant's
publishers for the topics given (names, types and QoS from the plant's own table and
:func:`~attitude_sim.nodes.plant_outputs.table_publisher`), waits until each has a subscriber,
then writes ``N`` samples as the plant would: each topic's bytes every ``EVERY``-th sample,
queued and made through the plant's :class:`~attitude_sim.nodes.outbox.Outbox`. No
integration, no filling, no packing: the bytes of each message are made once, from a message as
constructed (frame ids set; empty sequences, so a marker array of no markers: a lower bound on
the size). Prints one JSON line: the wall seconds per sample.
"""

import argparse
import json
import time

from attitude_sim.nodes.messages import message_class
from attitude_sim.nodes.outbox import bytes_writer, Outbox
from attitude_sim.nodes.plant_outputs import CLOCK_QOS, STATE_QOS, table_publisher
from attitude_sim.nodes.plant_topics import row_of
import rclpy
from rclpy.serialization import serialize_message


def topic_argument(text):
    topic, _, every = text.rpartition('=')
    return topic, int(every)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--samples', type=int, default=20000)
    parser.add_argument('topics', nargs='+', type=topic_argument, metavar='TOPIC=EVERY')
    args = parser.parse_args(argv)
    rclpy.init()
    node = rclpy.create_node('write_floor')
    outbox = Outbox()
    writes = []  # (every, write, bytes), written as the plant writes
    publishers = []
    for topic, every in args.topics:
        row = row_of(topic)
        message = message_class(row.type_name)()
        if hasattr(message, 'header'):
            message.header.frame_id = row.frame  # the kind's name, about a default id's length
        publisher = table_publisher(node, row, CLOCK_QOS if topic == '/clock' else STATE_QOS)
        publishers.append(publisher)
        writes.append((every, bytes_writer(publisher), serialize_message(message)))
    deadline = time.monotonic() + 30.0
    while any(p.get_subscription_count() == 0 for p in publishers):
        if time.monotonic() > deadline:
            raise SystemExit('write_floor: no subscriber on every topic within 30 s')
        time.sleep(0.05)
    time.sleep(0.5)  # the probe's readers matched too, not only this side's count
    start = time.perf_counter()
    for sample in range(args.samples):
        for every, write, data in writes:
            if sample % every == 0:
                outbox.put(write, data)
    outbox.flush()
    wall_s = time.perf_counter() - start
    print(json.dumps({'wall_s_per_sample': wall_s / args.samples}), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == '__main__':
    main()
