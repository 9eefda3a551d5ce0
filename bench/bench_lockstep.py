# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Closed-loop benchmark: the installed plant and the Python ``slew_controller``, two processes.

1 kHz integration, every output topic published (this process subscribes to each: the plant
writes no topic nobody subscribes to), 50 Hz control: the plant in lockstep as fast
as the loop goes, against the same pair free-running as fast as possible (no lockstep), both
measured from a third process with the DDS source timestamps of every message (when each
process published it, free of this process's scheduling):

- closed-loop cycles per wall second (samples answered per second) and the cycle time p50/p99;
- samples the controller never answered, and answers that were late (sent after the plant had
  already published the next sample, so a state seconds old may be acted on);
- lockstep timeouts (from the plant's pace status);
- where a lockstep cycle's time goes: the plant publishing one sample's topics (first to last
  source timestamp), the controller's turnaround (the plant's last topic it needs, body rates,
  to its torque: DDS delivery + the controller's Python), and the plant's turnaround (the
  torque to the next sample's first topic: DDS delivery + integration of 20 steps).

Target: lockstep >= 500 closed-loop cycles/s (>= 10x real time at 50 Hz) with 0 samples lost
and 0 timeouts. Run: ``source env.sh && python -m bench.bench_lockstep [--seconds 60]``.
"""

import argparse
import os
import subprocess
import time

from ament_index_python.packages import get_package_prefix
from attitude_sim.nodes.messages import message_class
from attitude_sim.nodes.plant_topics import published_topics, row_of
from bench.common import print_table
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu
from std_srvs.srv import SetBool

RATE_HZ = 50.0
PERIOD_NS = int(1e9 / RATE_HZ)
TARGET_CYCLES = 500.0
PLANT = ['-p', 'inertia:=[0.185, 0.144, 0.061]', '-p', 'initial_body_rates:=[0.02, -0.015, 0.03]',
         '-p', 'integration_step:=0.001', '-p', f'publish_rate:={RATE_HZ}',
         '-p', 'real_time_factor:=0.0', '-p', 'publish_clock:=true', '-p', 'start_paused:=true',
         '-p', 'max_torque:=0.002']
CONTROLLER = ['-p', 'inertia:=[0.185, 0.144, 0.061]', '-p', 'max_torque:=0.002',
              '-p', 'target_euler_321:=[0.5236, -0.3491, 1.0472]', '-p', 'use_sim_time:=true']
# The plant's topics in the order it publishes one sample.
SAMPLE_TOPICS = {'/clock': Clock, 'attitude/quaternion': QuaternionStamped,
                 'attitude/euler': Vector3Stamped, 'attitude/body_rates': Vector3Stamped,
                 'attitude/angular_momentum': Vector3Stamped, 'attitude/imu': Imu}
QOS = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)


def executable(name):
    return os.path.join(get_package_prefix('attitude_sim'), 'lib', 'attitude_sim', name)


def stamp_of(message):
    stamp = message.clock if isinstance(message, Clock) else message.header.stamp
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class Probe:
    """Every message of the loop with its DDS source timestamp: ``sent[topic][stamp] = ns``."""

    def __init__(self, context):
        self.node = rclpy.create_node('bench_lockstep_probe', context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.sent = {topic: {} for topic in [*SAMPLE_TOPICS, 'torque']}
        self.pace = []
        for topic, kind in [*SAMPLE_TOPICS.items(), ('torque', Vector3Stamped)]:
            self.node.create_subscription(kind, topic, self._keeper(topic), QOS)
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 100)
        # The free body's other outputs too, so that it writes every one (none is, unheard).
        for topic, type_name in published_topics().items():
            if topic not in SAMPLE_TOPICS and row_of(topic).output and topic != '/tf_static':
                self.node.create_subscription(message_class(type_name), topic, lambda _: None,
                                              QOS)
        self.pause = self.node.create_client(SetBool, 'attitude_dynamics/pause')

    def _keeper(self, topic):
        sent = self.sent[topic]

        def keep(message, info):
            sent.setdefault(stamp_of(message), info['source_timestamp'])
        return keep

    def _on_diagnostics(self, message):
        for status in message.status:
            if status.name.endswith(': pace and inputs'):
                self.pace.append({kv.key: kv.value for kv in status.values})

    def spin_until(self, predicate, timeout_s):
        deadline = time.monotonic() + timeout_s
        while not predicate():
            if time.monotonic() > deadline:
                raise RuntimeError('timed out')
            self.executor.spin_once(timeout_sec=0.01)

    def call(self, future, timeout_s=20):
        self.spin_until(future.done, timeout_s)
        return future.result()


def run(context, seconds, lockstep):
    """Run plant and controller for ``seconds`` of simulation time; return the measures."""
    samples = int(seconds * RATE_HZ) + 1
    plant = subprocess.Popen(
        [executable('attitude_node'), '--ros-args', *PLANT, '-p', f'lockstep:={lockstep}',
         '-p', f'sim_time_limit:={seconds}', '-p', 'lockstep_timeout:=0.0'],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    controller = subprocess.Popen([executable('slew_controller'), '--ros-args', *CONTROLLER],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    probe = Probe(context)
    node = probe.node
    try:
        probe.spin_until(lambda: probe.pause.service_is_ready() and
                         node.count_subscribers('attitude/quaternion') >= 2 and
                         node.count_subscribers('torque') >= 2 and
                         all(s.get_publisher_count() > 0 for s in node.subscriptions), 30)
        time.sleep(1.0)  # the plant's and controller's sides of the matches
        probe.call(probe.pause.call_async(SetBool.Request(data=False)))
        if lockstep:  # every sample, or the bench has failed
            probe.spin_until(lambda: all(len(v) >= samples for k, v in probe.sent.items()
                                         if k != 'torque'), 300)
        else:  # as fast as possible this process may miss samples: until the last one
            last_ns = (samples - 1) * PERIOD_NS
            probe.spin_until(lambda: last_ns in probe.sent['/clock'] and
                             last_ns in probe.sent['attitude/body_rates'], 300)
        probe.spin_until(lambda: len(probe.sent['torque']) >= (samples if lockstep else 0), 30)
        time.sleep(0.5)
        probe.executor.spin_once(timeout_sec=0.01)
        count = len(probe.pace)
        probe.spin_until(lambda: len(probe.pace) > count, 10)
    finally:
        for process in (plant, controller):
            process.terminate()
            process.wait(10)
        node.destroy_node()
    return measures(probe, samples, lockstep)


def measures(probe, samples, lockstep):
    sent = probe.sent
    # The samples this process received on every timed topic (in lockstep: all of them).
    stamps = [k * PERIOD_NS for k in range(samples)
              if all(k * PERIOD_NS in sent[t] for t in SAMPLE_TOPICS)]
    first = np.array([sent['/clock'][s] for s in stamps], dtype=float)
    last = np.array([max(sent[t][s] for t in SAMPLE_TOPICS) for s in stamps], dtype=float)
    rates = np.array([sent['attitude/body_rates'][s] for s in stamps], dtype=float)
    answered = [k for k, s in enumerate(stamps) if s in sent['torque']]
    torque = np.array([sent['torque'][stamps[k]] for k in answered], dtype=float)
    # An answer is late when the plant published the next sample before it was sent.
    late = sum(1 for k, t in zip(answered, torque) if k + 1 < len(stamps) and t > first[k + 1])
    cycle = np.diff(first) / np.diff(stamps) * PERIOD_NS  # per sample period, over any gap
    wall_s = (first[-1] - first[0]) * 1e-9
    result = {
        'cycles_per_s': (stamps[-1] - stamps[0]) / PERIOD_NS / wall_s,
        'cycle_p50_ms': np.percentile(cycle, 50) * 1e-6,
        'cycle_p99_ms': np.percentile(cycle, 99) * 1e-6, 'unanswered': samples - len(answered),
        'late': late, 'samples': len(stamps),
        'timeouts': int(probe.pace[-1].get('lockstep_timeouts', 0)) if probe.pace else None,
        'wall_s': wall_s}
    if lockstep:
        k = np.array(answered[:-1])
        result['publish_ms'] = np.median(last - first) * 1e-6
        result['controller_ms'] = np.median(torque[:-1] - rates[k]) * 1e-6
        result['plant_ms'] = np.median(first[k + 1] - torque[:-1]) * 1e-6
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--seconds', type=float, default=60.0,
                        help='simulation time of each run, s (default: %(default)s)')
    options = parser.parse_args(argv)
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        lock = run(context, options.seconds, True)
        free = run(context, options.seconds, False)
    finally:
        rclpy.try_shutdown(context=context)
    # samples: received here on every timed topic (free-running, this process may miss some).
    print_table(['mode', 'samples', 'cycles / s', 'cycle p50 / p99 ms', 'unanswered', 'late',
                 'timeouts', 'wall s'],
                [[name, r['samples'], f'{r["cycles_per_s"]:.0f}',
                  f'{r["cycle_p50_ms"]:.2f} / {r["cycle_p99_ms"]:.2f}', r['unanswered'],
                  r['late'], r['timeouts'] if r['timeouts'] is not None else 'n/a',
                  f'{r["wall_s"]:.2f}']
                 for name, r in (('lockstep', lock), ('free-running', free))],
                title=f'Closed loop at {RATE_HZ:g} Hz control, 1 kHz integration, '
                      f'{options.seconds:g} s simulated')
    print_table(['part of a lockstep cycle (medians)', 'ms'], [
        ['plant publishes one sample (/clock to its 6th topic)', f'{lock["publish_ms"]:.3f}'],
        ['controller turnaround (DDS + Python law)', f'{lock["controller_ms"]:.3f}'],
        ['plant turnaround (DDS + 20 steps)', f'{lock["plant_ms"]:.3f}'],
        ['whole cycle', f'{lock["cycle_p50_ms"]:.3f}']], title='Where a lockstep cycle goes')
    met = lock['cycles_per_s'] >= TARGET_CYCLES and lock['unanswered'] == 0 and \
        lock['timeouts'] == 0
    print(f'\nlockstep: {lock["cycles_per_s"]:.0f} cycles/s (target >= {TARGET_CYCLES:g}), '
          f'{lock["unanswered"]} unanswered, {lock["timeouts"]} timeouts: '
          f'{"met" if met else "NOT met"}')
    return 0


if __name__ == '__main__':
    main()
