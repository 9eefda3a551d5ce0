# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Lockstep: the plant waits for the commands of the sample it has just published.

The synchronous step of Webots' ``synchronization``, CARLA's ``synchronous_mode`` and
PX4/AirSim lockstep, for a plant whose controllers live in other processes. After publishing
sample ``k`` (stamp ``t_k``) the plant may integrate to ``t_{k+1}`` only once it holds, on each
of its lockstep inputs, a command stamped exactly ``t_k`` (the controller's answer to that
state), or once ``timeout_ns`` of wall time has passed (a controller that starts late, dies or
restarts never deadlocks the plant; it goes on with the commands it holds). The commands are
then held over ``[t_k, t_{k+1})``.

A command is classified by its stamp against the sample awaited:

- ``'current'``: stamped ``t_k`` while the plant still waits at ``t_k`` -- applied; a second
  one for the same input replaces the first (the last one wins) and counts as a duplicate;
- ``'stale'``: stamped before ``t_k`` (an answer to a state the plant has moved on from), or
  stamped ``t_k`` once the plant has begun to integrate from ``t_k`` -- ignored, counted;
- ``'future'``: stamped after ``t_k`` (no controller can have seen that state) -- ignored,
  counted.

No ROS here; all times are integer nanoseconds (stamps: simulation time; the timeout: the
steady clock).
"""


class LockstepGate:
    """
    The commands awaited for the sample last published, and the counts of the others.

    Parameters
    ----------
    inputs : sequence of str
        The inputs (topic names) whose commands the plant waits for.
    timeout_ns : int
        Wall time after which the plant goes on without them; 0 waits for ever.

    Attributes
    ----------
    stamp_ns : int or None
        The stamp commands must carry now (None before the first sample).
    since_ns : int
        The wall time at which the current (or last) wait began.
    stale, duplicates, future, timeouts : int
        Counts since the start.

    """

    def __init__(self, inputs, timeout_ns):
        self.inputs = tuple(inputs)
        self.timeout_ns = int(timeout_ns)
        self.stale = self.duplicates = self.future = self.timeouts = 0
        self.stamp_ns = None
        self._received = set()
        self.since_ns = 0
        self._open = False

    def expect(self, stamp_ns, wall_ns):
        """Wait for the commands of the sample stamped ``stamp_ns``, published at ``wall_ns``."""
        self.stamp_ns = int(stamp_ns)
        self._received = set()
        self.since_ns = int(wall_ns)
        self._open = True

    def forget(self):
        """Wait for nothing until the next :meth:`expect` (the plant was reset)."""
        self.stamp_ns = None
        self._received = set()
        self._open = False

    def classify(self, name, stamp_ns):
        """Return ``'current'``, ``'stale'`` or ``'future'`` for a command on input ``name``."""
        if self.stamp_ns is None or stamp_ns > self.stamp_ns:
            self.future += 1
            return 'future'
        if stamp_ns < self.stamp_ns or not self._open:
            self.stale += 1
            return 'stale'
        if name in self._received:
            self.duplicates += 1
        self._received.add(name)
        return 'current'

    def complete(self):
        """Return True once every input has a command for the sample awaited."""
        return self._received.issuperset(self.inputs)

    def deadline_ns(self):
        """Return the wall time at which waiting ends, or None for "never"."""
        return self.since_ns + self.timeout_ns if self.timeout_ns else None

    def waiting(self):
        """Return True while the plant waits at the sample awaited (commands still count)."""
        return self._open

    def may_advance(self, wall_ns):
        """
        Return True when the plant may integrate past the sample awaited (counts timeouts).

        From then on the sample's commands are closed: one arriving later is stale.
        """
        if not self._open:
            return True
        deadline = self.deadline_ns()
        if not self.complete():
            if deadline is None or wall_ns < deadline:
                return False
            self.timeouts += 1
        self._open = False
        return True
