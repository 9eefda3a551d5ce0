# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Conversion as a service: round trip of one call through ConversionClient, against a service.

The converter is the installed ``conversion_node`` in its own process (as ``ros2 run`` starts
it). The baseline, measured in the same run, is the round trip of a standard rclpy service,
``std_srvs/Trigger``, served by a tiny server in its own process (``--trigger-server``) that
spins exactly as the converter does (:func:`attitude_sim.nodes.node_main.events_executor`:
rclpy's C++ ``EventsExecutor``, driven by ``spin_once`` with a timeout).

This process calls both, one call after the other, in blocks of ``BLOCK`` calls taking turns
(so load changes on the shared machine hit both alike):

* the helper, :class:`attitude_sim.nodes.conversion_client.ConversionClient`: the calling
  thread spins the helper's own node on an ``EventsExecutor`` until the reply is in;
* the baseline: ``Trigger`` with ``call_async``, the calling thread spinning the client's node
  on an ``EventsExecutor`` with ``spin_once`` until the future is done: the same executor and
  waiting strategy;
* for reference, ``Client.call`` with the client's node spun by a ``SingleThreadedExecutor``
  in a thread of its own (the call waits on an event its response sets).

(rclpy's documented script call, ``spin_until_future_complete``, is not measured: in rclpy
7.1 each of its inner ``spin_once`` calls adds a wake-up callback to the future, and the
wake-ups turn its wait into a busy loop of ~1000 iterations per call, tens of ms here.)

Rows: p50 and p99 of the round trip per call kind (quaternion -> Euler + rotation vector, two
replies; Euler -> quaternion, one; Imu -> Euler + rates, two) and the ratio of the p50s to the
baseline's; target: the helper's p50 at most ``TARGET_RATIO`` times the baseline's.

Run: ``make bench`` or ``source env.sh && python -m bench.bench_conversion_service
[--calls 3000]``.
"""

import argparse
import os
import sys
import threading
import time

from attitude_sim.nodes.conversion_client import ConversionClient
from attitude_sim.nodes.node_main import events_executor, run_node
from bench.bench_conversion_node import NODE, start, stop
from bench.common import print_table, start_in_own_graph
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from sensor_msgs.msg import Imu
from std_srvs.srv import Trigger

TARGET_RATIO = 1.5
BLOCK = 100
WARM_UP = 100
TIMEOUT_S = 10.0
QUATERNION = (0.1, -0.2, 0.3, 0.927361849549570)
BASELINE = 'Trigger, EventsExecutor spin_once until done'


def trigger_server():
    """Return the baseline server node: ``/trigger_server/trigger`` answers success at once."""
    node = rclpy.create_node('trigger_server')

    def on_request(_, response):
        response.success = True
        return response

    node.create_service(Trigger, '~/trigger', on_request)
    return node


class Caller:
    """Calls the converter through the helper, and the Trigger server two ways."""

    def __init__(self, context):
        self.nodes = [rclpy.create_node(f'bench_{name}', context=context)
                      for name in ('caller', 'events', 'background')]
        caller, events, background = self.nodes
        self.helper = ConversionClient(caller)
        self.triggers = [node.create_client(Trigger, '/trigger_server/trigger')
                         for node in (events, background)]
        self.executors = [events_executor(context), SingleThreadedExecutor(context=context)]
        for executor, node in zip(self.executors, (events, background)):
            executor.add_node(node)
        self._running = True
        self._thread = threading.Thread(target=self._spin_background, daemon=True)
        self._thread.start()
        for trigger in self.triggers:
            if not trigger.wait_for_service(timeout_sec=TIMEOUT_S):
                raise RuntimeError('the Trigger server did not appear')
        self.request = Trigger.Request()
        self.imu = Imu()
        o, w = self.imu.orientation, self.imu.angular_velocity
        o.x, o.y, o.z, o.w = QUATERNION
        w.x, w.y, w.z = 0.01, -0.02, 0.03
        self.calls = {
            'helper: quaternion -> euler + rotation vector':
                lambda: self.helper.convert_quaternion(QUATERNION, TIMEOUT_S),
            'helper: euler -> quaternion':
                lambda: self.helper.convert_euler((0.3, -0.2, 0.1), '321', TIMEOUT_S),
            'helper: imu -> euler + euler rates':
                lambda: self.helper.convert_imu(self.imu, TIMEOUT_S),
            BASELINE: self._trigger_spin_once,
            'Trigger, Client.call, SingleThreadedExecutor in a thread': self._trigger_call,
        }

    def _spin_background(self):
        while self._running:
            self.executors[1].spin_once(timeout_sec=0.05)

    def _trigger_spin_once(self):
        future = self.triggers[0].call_async(self.request)
        deadline = time.monotonic() + TIMEOUT_S
        while not future.done():
            if time.monotonic() > deadline:
                raise RuntimeError('Trigger timed out')
            self.executors[0].spin_once(timeout_sec=0.01)

    def _trigger_call(self):
        if not self.triggers[1].call(self.request, timeout_sec=TIMEOUT_S).success:
            raise RuntimeError('Trigger failed')

    def measure(self, calls):
        """Return name -> round-trip times in us, the kinds taking turns block by block."""
        times = {name: [] for name in self.calls}
        for call in self.calls.values():
            for _ in range(WARM_UP):
                call()
        for _ in range(max(1, calls // BLOCK)):
            for name, call in self.calls.items():
                record = times[name].append
                for _ in range(BLOCK):
                    start = time.perf_counter()
                    call()
                    record((time.perf_counter() - start) * 1e6)
        return times

    def close(self):
        self._running = False
        self._thread.join()
        self.helper.destroy()
        for executor in self.executors:
            executor.shutdown()
        for node in self.nodes:
            node.destroy_node()


def rows(times):
    """Table rows: p50, p99 per kind; for the helper the ratio of p50s to the baseline's."""
    baseline = np.percentile(times[BASELINE], 50)
    out, met = [], True
    for name, values in times.items():
        p50, p99 = np.percentile(values, 50), np.percentile(values, 99)
        ratio = f'{p50 / baseline:.2f}x'
        if name == BASELINE:
            verdict = 'baseline'
        elif name.startswith('helper'):
            ok = p50 <= TARGET_RATIO * baseline
            met = met and ok
            verdict = f'{"met" if ok else "MISSED"} (<= {TARGET_RATIO}x)'
        else:
            verdict = ''
        out.append((name, len(values), f'{p50:.0f}', f'{p99:.0f}', ratio, verdict))
    return out, met


def main(argv=None):
    """Run the benchmark and print its table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--calls', type=int, default=3000,
                        help='measured calls per kind and strategy (default 3000)')
    parser.add_argument('--trigger-server', action='store_true', help=argparse.SUPPRESS)
    options = parser.parse_args(argv)
    if options.trigger_server:
        return run_node('trigger_server', trigger_server, events_executor)
    if not start_in_own_graph(NODE):
        return 1
    processes = [start([NODE]), start([sys.executable, '-m', 'bench.bench_conversion_service',
                                       '--trigger-server'])]
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        caller = Caller(context)
        try:
            table, met = rows(caller.measure(options.calls))
        finally:
            caller.close()
    finally:
        rclpy.try_shutdown(context=context)
        for process in processes:
            stop(process)
    print_table(('call', 'calls', 'p50 us', 'p99 us', 'p50 / baseline p50', 'verdict'), table,
                title='round trip of one call, converter and server in their own processes, '
                f'load average {os.getloadavg()[0]:.2f} at the end')
    print(f'\nall targets {"met" if met else "NOT met"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
