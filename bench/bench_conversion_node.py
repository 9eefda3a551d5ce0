# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
conversion_node benchmark: loss and in-to-out latency of a paced stream, against rclpy echo.

The node under test is the installed ``conversion_node`` in its own process (as ``ros2 run``
starts it); this process paces a publisher in one thread and receives the outputs in another
(its own executor), so the node competes with nothing of ours for its interpreter. Every
input carries its send time (``time.time_ns()``) in ``header.stamp``, which the node keeps, so
the receiver measures the whole in-to-out latency.

The baseline in the same run is the plain rclpy round trip: an echo node (also a separate
Python process, ``--echo``) that republishes each ``QuaternionStamped`` unchanged. Rows:

* the in-process CPU cost of one message per input (conversion and publish, no ROS transport);
* 2 kHz for ``--seconds``: the echoes, ``quaternion_in -> euler_out`` (+ ``axis_angle_out``)
  and ``imu_in -> euler_rates_out`` (+ ``euler_out``): messages in / out, p50 / p99 / max
  latency, CPU of the node process (its DDS threads included);
* a rate sweep, 2 to 8 kHz, of the echo with the node's executor and of ``quaternion_in``:
  lossless while messages in = out.

The node spins with rclpy's C++ EventsExecutor
(:func:`attitude_sim.nodes.node_main.events_executor`) and reads its inputs with a depth-1000
queue; the echo rows separate those two effects: the stock
``SingleThreadedExecutor`` with depth 10 (the plant's state topics'), with depth 1000, and the
node's executor.

Run: ``source env.sh && python -m bench.bench_conversion_node [--seconds 5]``.
"""

import argparse
import functools
import os
import subprocess
import sys
import threading
import time

from attitude_sim.nodes.conversion_node import ConversionNode, QOS
from attitude_sim.nodes.node_main import events_executor, run_node
from bench.common import microseconds_per_call, print_table, start_in_own_graph
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
try:
    from rclpy.experimental import EventsExecutor
except ImportError:  # older rclpy
    EventsExecutor = None
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
NODE = os.path.join(ROOT, 'install', 'attitude_sim', 'lib', 'attitude_sim', 'conversion_node')
# The echo uses the node's own QoS; the driver's side is deep so that it never drops.
DRIVER_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
RATE_HZ = 2000.0
SWEEP_HZ = (2000.0, 3000.0, 4000.0, 6000.0, 8000.0)
WARM_UP = 200
SETTLE_S = 1.0  # after the last message: everything still in flight arrives


def echo_main(executor, depth):
    """Run the baseline node: republish every QuaternionStamped on ~/in unchanged on ~/out."""
    def make_echo():
        node = rclpy.create_node('echo')
        publisher = node.create_publisher(QuaternionStamped, '~/out', QOS)
        node.create_subscription(QuaternionStamped, '~/in', publisher.publish, QoSProfile(
            depth=depth, reliability=ReliabilityPolicy.RELIABLE))
        return node

    # 'node': spun exactly as conversion_node's main() spins; else rclpy's Python executor.
    return run_node('echo', make_echo, events_executor if executor == 'node' else None)


def cpu_seconds(pid):
    with open(f'/proc/{pid}/stat') as stat:
        fields = stat.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def quaternion_message():
    message = QuaternionStamped()
    message.header.frame_id = 'world'
    q = message.quaternion
    q.x, q.y, q.z, q.w = 0.1, -0.2, 0.3, 0.927361849549570
    return message, message.header


def imu_message():
    message = Imu()
    message.header.frame_id = 'body'
    q, w = message.orientation, message.angular_velocity
    q.x, q.y, q.z, q.w = 0.1, -0.2, 0.3, 0.927361849549570
    w.x, w.y, w.z = 0.01, -0.02, 0.03
    return message, message.header


class Driver:
    """Publishes a paced stream to one topic and time-stamps what comes back on another."""

    def __init__(self, context, make_message, in_topic, in_type, out_topic, out_type):
        self.node = rclpy.create_node('bench_driver', context=context)
        self.publisher = self.node.create_publisher(in_type, in_topic, DRIVER_QOS)
        self.subscription = self.node.create_subscription(out_type, out_topic, self._on_output,
                                                          DRIVER_QOS)
        self.message, self.header = make_message()
        self.latencies_ns = []
        # The C++ EventsExecutor takes ~5x less CPU per message than SingleThreadedExecutor:
        # the receiver must not be what limits the numbers.
        self.executor = (EventsExecutor if EventsExecutor else SingleThreadedExecutor)(
            context=context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._running = True
        self._thread.start()

    def _spin(self):
        while self._running:
            self.executor.spin_once(timeout_sec=0.05)

    def _on_output(self, message):
        now = time.time_ns()
        stamp = message.header.stamp
        self.latencies_ns.append(now - (stamp.sec * 1_000_000_000 + stamp.nanosec))

    def wait_matched(self, timeout_s=20.0):
        deadline = time.monotonic() + timeout_s
        while not (self.publisher.get_subscription_count() > 0 and
                   self.subscription.get_publisher_count() > 0):
            if time.monotonic() > deadline:
                raise RuntimeError('the node under test did not appear')
            time.sleep(0.05)

    def stream(self, rate_hz, count):
        """Publish ``count`` messages at ``rate_hz`` on an absolute schedule; return the rate."""
        period_ns = int(1e9 / rate_hz)
        stamp = self.header.stamp
        start = time.monotonic_ns()
        for k in range(count):
            due = start + k * period_ns
            wait = due - time.monotonic_ns()
            # Sleep, never busy-wait: a spinning thread holds the GIL for up to the switch
            # interval and would delay our own receiver. Oversleeping (~60 us) does not
            # accumulate on an absolute schedule.
            if wait > 0:
                time.sleep(wait * 1e-9)
            stamp.sec, stamp.nanosec = divmod(time.time_ns(), 1_000_000_000)
            self.publisher.publish(self.message)
        return count / ((time.monotonic_ns() - start) * 1e-9)

    def run(self, rate_hz, seconds, pid=None):
        """Warm up, then stream ``seconds`` at ``rate_hz``; return one result dict."""
        self.stream(rate_hz, WARM_UP)
        time.sleep(SETTLE_S)
        self.latencies_ns = []
        count = int(rate_hz * seconds)
        cpu0, wall0 = (cpu_seconds(pid), time.monotonic()) if pid else (None, None)
        achieved = self.stream(rate_hz, count)
        cpu = (cpu_seconds(pid) - cpu0) / (time.monotonic() - wall0) if pid else None
        time.sleep(SETTLE_S)
        latencies = np.array(self.latencies_ns, dtype=float) * 1e-3
        return {'rate': rate_hz, 'achieved': achieved, 'in': count, 'out': len(latencies),
                'p50': np.percentile(latencies, 50) if len(latencies) else float('nan'),
                'p99': np.percentile(latencies, 99) if len(latencies) else float('nan'),
                'max': latencies.max() if len(latencies) else float('nan'), 'cpu': cpu}

    def close(self):
        self._running = False
        self._thread.join()
        self.executor.shutdown()
        self.node.destroy_node()


def start(command):
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            cwd=ROOT)


def stop(process):
    process.send_signal(2)
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def measure(context, command, make_message, topics, rates, seconds):
    process = start(command)
    driver = None
    try:
        driver = Driver(context, make_message, *topics)
        driver.wait_matched()
        return [driver.run(rate, seconds, process.pid) for rate in rates]
    finally:
        if driver is not None:
            driver.close()
        stop(process)


def row(name, result):
    cpu = '' if result['cpu'] is None else f'{100 * result["cpu"]:.0f} %'
    return (name, f'{result["achieved"]:.0f}', result['in'], result['out'],
            result['in'] - result['out'], f'{result["p50"]:.0f}', f'{result["p99"]:.0f}',
            f'{result["max"]:.0f}', cpu)


def pipelines():
    """Name -> (command, message factory, (in topic, in type, out topic, out type))."""
    echo = [sys.executable, '-m', 'bench.bench_conversion_node', '--echo']
    echo_topics = ('/echo/in', QuaternionStamped, '/echo/out', QuaternionStamped)
    prefix = '/attitude_converter/'
    depth = str(QOS.depth)
    return {
        'echo, SingleThreadedExecutor, in depth 10': (
            echo + ['stock', '10'], quaternion_message, echo_topics),
        f'echo, SingleThreadedExecutor, in depth {depth}': (
            echo + ['stock', depth], quaternion_message, echo_topics),
        'echo, conversion_node executor': (
            echo + ['node', depth], quaternion_message, echo_topics),
        'quaternion_in -> euler_out': ([NODE], quaternion_message, (
            prefix + 'quaternion_in', QuaternionStamped, prefix + 'euler_out', Vector3Stamped)),
        'imu_in -> euler_rates_out': ([NODE], imu_message, (
            prefix + 'imu_in', Imu, prefix + 'euler_rates_out', Vector3Stamped)),
    }


def callback_costs():
    """Rows of the in-process CPU cost of one message, per input, no subscribers attached."""
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = ConversionNode(context=context)
        messages = {'quaternion_in': quaternion_message()[0], 'imu_in': imu_message()[0],
                    'euler_in': Vector3Stamped()}
        messages['euler_in'].vector.x = 0.1
        rows = []
        for subscription in node.subscriptions:
            name = subscription.topic_name.rsplit('/', 1)[-1]
            cost = microseconds_per_call(functools.partial(subscription.callback, messages[name]))
            rows.append((name, f'{cost:.1f}'))
        node.destroy_node()
        return rows
    finally:
        rclpy.try_shutdown(context=context)


def main(argv=None):
    """Run the benchmark and print its tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=5.0,
                        help='measured seconds per 2 kHz row (default 5; sweep rows 2)')
    parser.add_argument('--echo', nargs=2, metavar=('EXECUTOR', 'DEPTH'),
                        help=argparse.SUPPRESS)
    options = parser.parse_args(argv)
    if options.echo:
        return echo_main(options.echo[0], int(options.echo[1]))
    if not start_in_own_graph(NODE):
        return 1
    print_table(('input', 'us per message (convert + publish)'), callback_costs(),
                title='in-process callback cost, one message, no subscribers')
    context = rclpy.Context()
    rclpy.init(context=context)
    headers = ('pipeline', 'in Hz', 'in', 'out', 'lost', 'p50 us', 'p99 us', 'max us',
               'node CPU')
    try:
        rows = [row(name, measure(context, *pipeline, [RATE_HZ], options.seconds)[0])
                for name, pipeline in pipelines().items()]
        print_table(headers, rows, title=f'in-to-out at {RATE_HZ:.0f} Hz, '
                    f'{options.seconds:g} s per row, node in its own process')
        rows = []
        for name in ('echo, conversion_node executor', 'quaternion_in -> euler_out'):
            results = measure(context, *pipelines()[name], SWEEP_HZ, min(options.seconds, 2.0))
            rows += [row(f'{name} @ {r["rate"]:.0f} Hz', r) for r in results]
        print_table(headers, rows, title='rate sweep (lossless while lost = 0)')
    finally:
        rclpy.try_shutdown(context=context)
    return 0


if __name__ == '__main__':
    sys.exit(main())
