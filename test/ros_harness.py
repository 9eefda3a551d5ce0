# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Helpers for tests that drive nodes with rclpy: private contexts, collectors, subprocesses.

Every test gets its own ``rclpy`` context (so nodes never leak between tests) and waits with a
deadline, never a retry loop. Subprocesses inherit ROS_DOMAIN_ID and
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST from ``conftest.py``.
"""

import collections
import contextlib
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_srvs.srv import SetBool

ROOT = Path(__file__).resolve().parents[1]
EXECUTABLES = ROOT / 'install' / 'attitude_sim' / 'lib' / 'attitude_sim'
INSTALLED_SITE_PACKAGES = ROOT / 'install' / 'attitude_sim' / 'lib' / \
    f'python{sys.version_info.major}.{sys.version_info.minor}' / 'site-packages'
# Installed executables import the installed package, also when the caller's PYTHONPATH names
# only the source tree (`PYTHONPATH=.:test pytest`): their entry points need its metadata.
INSTALL_ENV = {'PYTHONPATH': os.pathsep.join(
    [str(INSTALLED_SITE_PACKAGES), os.environ.get('PYTHONPATH', '')])}
RELIABLE = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
#: How long a functional test waits for a condition (s): long enough for a loaded 2-core
#: machine running a second test suite; a passing test never waits for it.
DEADLINE_S = 60.0


@contextlib.contextmanager
def ros_context():
    """Yield ``(context, executor)``; everything created in it is torn down afterwards."""
    context = rclpy.Context()
    rclpy.init(context=context)
    executor = SingleThreadedExecutor(context=context)
    try:
        yield context, executor
    finally:
        executor.shutdown()
        for node in list(executor.get_nodes()):
            executor.remove_node(node)
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def spin_until(executor, predicate, timeout_s, what='condition'):
    """Spin until ``predicate()`` is true; fail the test after ``timeout_s`` seconds."""
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f'timed out after {timeout_s} s waiting for {what}')
        executor.spin_once(timeout_sec=0.01)


def call(executor, node, service_type, name, request):
    """Call service ``name`` from ``node`` and return the response, spinning all the while."""
    client = node.create_client(service_type, name)
    # Spinning, not Client.wait_for_service: the nodes go on meanwhile, as they do in use.
    spin_until(executor, client.service_is_ready, DEADLINE_S, f'the service {name}')
    future = client.call_async(request)
    spin_until(executor, future.done, DEADLINE_S, f'{name} answer')
    return future.result()


def spin_for(executor, seconds):
    """Spin for ``seconds`` of wall time."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.01)


class Collector:
    """Subscribes a node to topics and keeps every message received, per topic."""

    def __init__(self, node, topics):
        self.messages = collections.defaultdict(list)
        for topic, message_type in topics.items():
            node.create_subscription(message_type, topic, self._keeper(topic), RELIABLE)

    def _keeper(self, topic):
        return self.messages[topic].append

    def count(self, topic):
        """Messages received on ``topic`` so far."""
        return len(self.messages[topic])


def stamp_ns(message):
    """Return a stamped message's header stamp as integer nanoseconds."""
    return message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec


def statuses(messages, name):
    """Return the ``DiagnosticStatus`` entries named ``<node>: <name>`` in the messages."""
    return [status for message in messages for status in message.status
            if status.name.endswith(f': {name}')]


def status_values(status):
    """Return a ``DiagnosticStatus``'s values as a dict."""
    return {kv.key: kv.value for kv in status.values}


def start_executable(name, *ros_args, env=None):
    """Start an installed executable (as ``ros2 run attitude_sim <name>`` would)."""
    command = [str(EXECUTABLES / name)]
    if ros_args:
        command += ['--ros-args', *ros_args]
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, **INSTALL_ENV, **(env or {})})


#: What the interpreter prints before an uncaught exception's stack.
TRACEBACK = 'Traceback (most recent call last)'
# What a clean stop never prints: a stack (interpreter or logged), a FATAL or ERROR log line.
_UNCLEAN = (TRACEBACK, '  File "', '[FATAL]', '[ERROR]', 'SystemError', 'Segmentation')


def assert_clean_exit(returncode, err, what=''):
    """Assert exit status 0 and nothing on stderr but the node's own INFO/WARN log lines."""
    found = [marker for marker in _UNCLEAN if marker in err]
    assert returncode == 0 and not found, (what, returncode, found, err[-2000:])


def stop(process, sig=signal.SIGINT, timeout_s=DEADLINE_S):
    """Signal ``process`` and return ``(returncode, stdout, stderr)``."""
    if process.poll() is None:
        process.send_signal(sig)
    return wait_for_exit(process, timeout_s, repr(sig))


def wait_for_exit(process, timeout_s=DEADLINE_S, what='the signal it was sent'):
    """Return ``(returncode, stdout, stderr)`` once ``process`` ends (killed after the timeout)."""
    try:
        out, err = process.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
        raise AssertionError(f'process did not stop on {what}: {err}')
    return process.returncode, out, err


def run_installed_loop(processes, namespace, topics, ready, done, what, margin_s=0.0):
    """
    Collect ``topics`` from started executables (a paused plant and its controllers).

    Once the plant's ``~/pause`` answers, ``ready(probe)`` holds and the probe's subscriptions
    have their publishers, waits ``margin_s`` (wall s), un-pauses the plant in ``namespace`` and
    spins until ``done(collector)``; then stops every process and asserts each exited cleanly.
    Returns the :class:`Collector`.
    """
    try:
        with ros_context() as (context, executor):
            probe = rclpy.create_node('probe', context=context)
            executor.add_node(probe)
            got = Collector(probe, topics)
            pause = probe.create_client(SetBool, f'{namespace}/attitude_dynamics/pause')
            spin_until(executor, lambda: pause.service_is_ready() and ready(probe) and
                       all(s.get_publisher_count() > 0 for s in probe.subscriptions),
                       DEADLINE_S, 'plant and controllers')
            time.sleep(margin_s)
            pause.call_async(SetBool.Request(data=False))
            spin_until(executor, lambda: done(got), DEADLINE_S, what)
    finally:
        results = [stop(process) for process in processes]
    for returncode, _, err in results:
        assert_clean_exit(returncode, err)
    return got
