# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The ``main()`` every attitude_sim node shares, in the shape of the Jazzy ``demo_nodes_py``.

Init, construct, spin; Ctrl-C, SIGTERM and an external shutdown end quietly with status 0; a
start-up parameter the node refuses is one line on stderr and status 2, never a traceback.
"""

import signal
import sys
import time

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor


# How long an error in the spin may wait for a signal's shutdown of the context to show, s.
SHUTDOWN_GRACE_S = 1.0


def _context_shuts_down(timeout_s):
    deadline = time.monotonic() + timeout_s
    try:
        while rclpy.ok():
            if time.monotonic() > deadline:
                return False
            time.sleep(0.01)
    except KeyboardInterrupt:  # the signal's own, delivered late: it was the signal
        pass
    return True


def spin_until_shutdown(node, executor=None, wake_s=None):
    """
    Spin ``node`` on ``executor`` (a new ``SingleThreadedExecutor`` by default) until shutdown.

    ``wake_s``: wait at most this long per ``spin_once`` (None: until there is work), for an
    executor that would otherwise miss the shutdown. The executor is shut down on the way
    out, before the caller destroys the node: an executor that still holds the node's entities
    (a waitable it yielded, a callback it was running when the signal came) can keep
    ``destroy_node()`` waiting for them for ever.
    """
    executor = SingleThreadedExecutor(context=node.context) if executor is None else executor
    executor.add_node(node)
    try:
        while node.context.ok():
            executor.spin_once(timeout_sec=wake_s)
    finally:
        executor.shutdown(timeout_sec=1.0)


def run_node(program, make_node, parameter_errors=(), spin=spin_until_shutdown, args=None):
    """
    Run the node ``make_node()`` until shutdown and return the process exit status.

    Parameters
    ----------
    program : str
        Prefix of the error line (the executable's name).
    make_node : callable
        Builds the node; raises a ``parameter_errors`` type or an rclpy ``ParameterException``
        for a bad start-up parameter.
    parameter_errors : tuple of type
        The node's own exceptions for refused parameters.
    spin : callable
        ``spin(node)``; :func:`spin_until_shutdown` by default.
    args : list of str, optional
        Command-line arguments for ``rclpy.init``.

    """
    rclpy.init(args=args)
    node = None
    try:
        node = make_node()
        spin(node)
    except (ParameterException, *parameter_errors) as error:
        print(f'{program}: {error}', file=sys.stderr)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # rclpy's SIGINT/SIGTERM handler shuts the context down, possibly while a callback is
        # publishing (RCLError "publisher's context is invalid") or while the EventsExecutor
        # hands a KeyboardInterrupt back to Python (a pybind11 cast error). That shutdown may
        # still be under way here: once the context is gone this was the requested stop; if
        # it stays valid, a real failure.
        if not _context_shuts_down(SHUTDOWN_GRACE_S):
            raise
    finally:
        try:
            if node is not None:
                node.destroy_node()
            rclpy.try_shutdown()
        except KeyboardInterrupt:
            pass  # a second Ctrl-C (or the first, delivered late) cuts the clean-up short
        # Stopping now: a signal still on its way must not turn the exit into a traceback.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    return 0
