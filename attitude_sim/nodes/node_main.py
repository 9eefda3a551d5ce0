# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The ``main()`` every attitude_sim node shares, in the shape of the Jazzy ``demo_nodes_py`` mains.

Init, construct, spin; ``finally`` destroy the node and shut down. What users see:

- Ctrl-C, SIGTERM (``ros2 launch`` stopping the node) and an external shutdown: exit status 0,
  nothing on stderr.
- A start-up parameter the node refuses: one line ``<program>: parameter 'name': reason`` on
  stderr and status 2.
- Malformed ``--ros-args`` (a missing ``--params-file``, ``-p name`` without a value, a rule rcl
  cannot parse): one line ``<program>: bad --ros-args: <rcl's reason>`` and status 2.

Signals are handled here instead of by rclpy (``SignalHandlerOptions.NO``): rclpy 7.1's handler
shuts the context down from its own signal thread while the main thread may be inside a publish
or a take, which ends the process with ``RCLError: publisher's context is invalid``, a
``SystemError`` from ``service_take_request``, a FATAL log of the EventsExecutor, or a
segmentation fault. Our handler only sets a flag; the spin loop sees it within
:data:`WAKE_PERIOD_S` and the main thread shuts down between callbacks.
"""

import re
import signal
import sys
import threading

from attitude_sim.nodes.parameters import ParameterError
import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation
import rclpy.logging
from rclpy.signals import SignalHandlerOptions

#: Longest wait of one ``spin_once`` (s): how soon a signal's flag is seen when idle.
WAKE_PERIOD_S = 0.1
_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
# rcl's messages end with the C source locations of each layer: not for users.
_SOURCE_LOCATION = re.compile(r', at /\S+:\d+')


class StopRequest:
    """Set by SIGINT/SIGTERM; the spin loop ends when it is."""

    def __init__(self):
        self._event = threading.Event()

    def install(self):
        """Handle SIGINT and SIGTERM from now on in this process by setting the flag."""
        for number in _STOP_SIGNALS:
            signal.signal(number, self._on_signal)

    def _on_signal(self, number, frame):
        self._event.set()

    def is_set(self):
        """Return True once a stop was requested."""
        return self._event.is_set()


def spin_until_shutdown(node, stop, executor=None):
    """
    Spin ``node`` until ``stop`` is set or its context shuts down.

    ``executor``: a new ``SingleThreadedExecutor`` by default. It is shut down on the way out,
    before the caller destroys the node: an executor that still holds the node's entities can
    keep ``destroy_node()`` waiting for them.
    """
    executor = SingleThreadedExecutor(context=node.context) if executor is None else executor
    executor.add_node(node)
    try:
        while not stop.is_set() and node.context.ok():
            executor.spin_once(timeout_sec=WAKE_PERIOD_S)
    finally:
        executor.shutdown(timeout_sec=1.0)


def events_executor(context):
    """
    Return rclpy's C++ ``EventsExecutor`` where this rclpy has it, else the standard one.

    The ``EventsExecutor`` (``rclpy.experimental``, in Jazzy's rclpy 7.1) dispatches a message
    for about a fifth of the CPU of the Python ``SingleThreadedExecutor``. Its ``spin()`` (and
    ``spin_once()`` without a timeout) busy-waits in rclpy 7.1.5; :func:`spin_until_shutdown`
    calls ``spin_once`` with a timeout, which sleeps when idle. attitude_node does not use it:
    in rclpy 7.1.6 a subscription callback that takes the ``MessageInfo`` ends its
    ``spin_once`` with ``SystemError: null argument to internal routine``, and the plant orders
    free-running commands by their source timestamps.
    """
    try:
        from rclpy.experimental import EventsExecutor
    except ImportError:
        return SingleThreadedExecutor(context=context)
    return EventsExecutor(context=context)


def _rcl_reason(error):
    text = _SOURCE_LOCATION.sub('', str(error))
    return text.replace('failed to initialize rcl: ', '', 1)


def run_node(program, make_node, make_executor=None, args=None):
    """
    Run the node ``make_node()`` until a signal or shutdown; return the process exit status.

    Parameters
    ----------
    program : str
        Prefix of the error lines (the executable's name).
    make_node : callable
        Builds the node; raises :class:`~attitude_sim.nodes.parameters.ParameterError` for a
        bad start-up parameter.
    make_executor : callable, optional
        ``make_executor(context)``: the executor to spin on (a ``SingleThreadedExecutor`` by
        default).
    args : list of str, optional
        Command-line arguments for ``rclpy.init`` (default: ``sys.argv``).

    """
    stop = StopRequest()
    stop.install()
    # rcl logs its own "Failed to parse global arguments" before raising: the line below says it.
    rclpy.logging.set_logger_level('rcl', rclpy.logging.LoggingSeverity.FATAL)
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except rclpy_implementation.RCLError as error:
        print(f'{program}: bad --ros-args: {_rcl_reason(error)}', file=sys.stderr)
        return 2
    finally:
        rclpy.logging.set_logger_level('rcl', rclpy.logging.LoggingSeverity.UNSET)
    node = None
    try:
        node = make_node()
        executor = make_executor(node.context) if make_executor is not None else None
        spin_until_shutdown(node, stop, executor)
    except ParameterError as error:
        print(f'{program}: {error}', file=sys.stderr)
        return 2
    except ExternalShutdownException:
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
