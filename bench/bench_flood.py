# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Torque flood benchmark: a command sent after a flood acts at once and stays in force.

The installed ``attitude_node`` (real time, 1 kHz, 100 Hz samples, I = identity so that
``dw/dt = M``: any torque shows as changing body rates) is flooded by two publisher processes
as fast as they can for ``--seconds`` (random torques in body and world axes, and refused ones:
an unknown frame, NaN, and frame ids of up to 100 kB); then this process sends one final
command, zero torque. From the DDS source timestamps of the samples:

- **latency**: the final command's send time to the first sample whose rates no longer change;
- **stale applied**: after that, the longest a flood message was still applied (a sample whose
  rates change again), target 0;
- the node's resident memory (VmRSS) before the flood and after it (the middleware's own
  buffers for the huge frame ids grow it; reported, not hidden);
- the plant's ``torque_commands_stale`` and ``torque_commands_rejected`` counts.

Run: ``source env.sh && python -m bench.bench_flood [--seconds 10]``.
"""

import argparse
import os
import subprocess
import sys
import textwrap
import time

from ament_index_python.packages import get_package_prefix
from bench.common import print_table
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Vector3Stamped
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy

QOS = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
FLOODER = textwrap.dedent("""
    import random, sys, time
    import rclpy
    from geometry_msgs.msg import Vector3Stamped
    rclpy.init()
    node = rclpy.create_node('flooder')
    publisher = node.create_publisher(Vector3Stamped, 'torque', 10)
    while publisher.get_subscription_count() == 0:
        time.sleep(0.01)
    random.seed(int(sys.argv[2]))
    frames = ['', 'body', 'world', 'moon', 'x' * 100_000]
    message, sent, end = Vector3Stamped(), 0, time.monotonic() + float(sys.argv[1])
    while time.monotonic() < end:
        message.header.frame_id = frames[sent % len(frames)]
        message.vector.x = random.uniform(-0.01, 0.01) if sent % 7 else float('nan')
        message.vector.y, message.vector.z = random.uniform(-0.01, 0.01), 0.005
        publisher.publish(message)
        sent += 1
    print(sent, time.time_ns(), flush=True)
""")


def rss_kib(pid):
    with open(f'/proc/{pid}/status') as status:
        return next(int(line.split()[1]) for line in status if line.startswith('VmRSS'))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--seconds', type=float, default=10.0,
                        help='flood duration, wall s (default: %(default)s)')
    options = parser.parse_args(argv)
    node_exe = os.path.join(get_package_prefix('attitude_sim'), 'lib', 'attitude_sim',
                            'attitude_node')
    plant = subprocess.Popen([node_exe, '--ros-args', '-p', 'inertia:=[1.0, 1.0, 1.0]',
                              '-p', 'publish_rate:=100.0', '-p', 'real_time_factor:=1.0'],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('bench_flood', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    samples = []  # (source ns, (wx, wy, wz))
    counts = {}
    node.create_subscription(Vector3Stamped, 'attitude/body_rates', lambda m, info: samples.append(
        (info['source_timestamp'], (m.vector.x, m.vector.y, m.vector.z))), QOS)

    def on_diagnostics(message):
        for status in message.status:
            if status.name.endswith(': pace and inputs'):
                counts.update({kv.key: kv.value for kv in status.values})
    node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 100)
    final = node.create_publisher(Vector3Stamped, 'torque', 10)

    def spin(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)
    try:
        while not samples or final.get_subscription_count() == 0:
            spin(0.1)
        spin(1.0)
        rss_before = rss_kib(plant.pid)
        flooders = [subprocess.Popen([sys.executable, '-c', FLOODER, str(options.seconds),
                                      str(seed)], stdout=subprocess.PIPE, text=True)
                    for seed in (1, 2)]
        spin(options.seconds)
        results = [flooder.communicate(timeout=60)[0].split() for flooder in flooders]
        flood_end_ns = max(int(end) for _, end in results)
        sent = sum(int(count) for count, _ in results)
        final_sent_ns = time.time_ns()
        final.publish(Vector3Stamped())
        spin(3.0)
        rss_after = rss_kib(plant.pid)
    finally:
        plant.terminate()
        plant.wait(10)
        rclpy.try_shutdown(context=context)
    after = [(t, w) for t, w in samples if t > final_sent_ns]
    acts = next((after[k][0] for k in range(1, len(after)) if after[k][1] == after[k - 1][1]),
                None)
    stale = [t for k, (t, w) in enumerate(after[1:], 1)
             if acts is not None and t > acts and w != after[k - 1][1]]
    print_table(['measure', 'value'], [
        ['flood messages sent (2 publishers)', f'{sent} in {options.seconds:g} s '
         f'({sent / options.seconds:.0f} /s)'],
        ['flood end -> final command sent', f'{(final_sent_ns - flood_end_ns) * 1e-6:.1f} ms'],
        ['final command -> first sample showing it',
         'never' if acts is None else f'{(acts - final_sent_ns) * 1e-6:.1f} ms'],
        ['longest a flood message was applied after it (target 0)',
         f'{(max(stale) - acts) * 1e-6:.1f} ms' if stale else '0'],
        ['torque_commands_stale / rejected', f'{counts.get("torque_commands_stale")} / '
         f'{counts.get("torque_commands_rejected")}'],
        ['node RSS before -> after the flood', f'{rss_before / 1024:.1f} -> '
         f'{rss_after / 1024:.1f} MiB'],
    ], title='Torque flood, then one command')
    verdict = acts is not None and not stale
    print(f'\nfinal command in force and never overridden: {"met" if verdict else "NOT met"}')
    return 0


if __name__ == '__main__':
    main()
