# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Throttled log lines that cost nothing while they are throttled.

rclpy's ``logger.info(text, throttle_duration_sec=...)`` identifies its call site with
``inspect`` on every call, reading the caller's source file: a line it then throttles away
still costs ~0.2 ms, more than a controller's whole cycle of work, and a flood of bad input
pays it per message. A :class:`Throttle` decides on the steady clock first; the call site logs
only when its line is due::

    if self._refusals.due():
        self.get_logger().warning(f'... {reason}')

One throttle per call site, as rclpy keeps one per call site; the logger is called from that
site itself (rclpy refuses one site that logs at two severities or for two loggers).
"""

import math
import time


class Throttle:
    """
    One log line's throttle: due at most once per ``period_s`` of wall time.

    Parameters
    ----------
    period_s : float
        Shortest time between two lines, s (the first call is always due).
    clock : callable, optional
        Monotonic time in seconds (for tests).

    """

    def __init__(self, period_s, clock=time.monotonic):
        self.period_s, self._clock = float(period_s), clock
        self._next = -math.inf

    def due(self):
        """Return whether the line may be logged now; if so, the next is due a period later."""
        now = self._clock()
        if now < self._next:
            return False
        self._next = now + self.period_s
        return True
