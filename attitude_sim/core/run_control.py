# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Run control of the plant: may it integrate now, and how far? Pause, step, time limit, lockstep.

The semantics of the ``simulation_interfaces`` run controls, as a ROS-free state machine the node
consults before every stretch of integration (the pace is the pacer's business, not this one's):

- **paused**: nothing is integrated and nothing is published;
- **step** (while paused): integrate to, and publish, exactly the next sample, then stay paused;
- **time limit** ("run until"): samples are published up to the last one at or before the limit,
  then the plant pauses by itself (a step still goes past it). The limit counts the plant's own
  (``publish_rate``) samples, the *truth* samples: with sensors the simulator's grid is finer,
  and the sensor samples after the last truth sample at or before the limit are not produced;
- **lockstep** (a :class:`~attitude_sim.core.lockstep.LockstepGate`): after each sample, wait
  for its commands before integrating on, and integrate at most to the next sample.

All times are integer nanoseconds: simulation time for samples and the limit, the steady clock
for the lockstep timeout.
"""


class RunControl:
    """
    Whether and how far the plant may integrate.

    Parameters
    ----------
    paused : bool
        Start paused.
    gate : LockstepGate, optional
        Lockstep's gate; None runs free.

    Attributes
    ----------
    paused : bool
    stepping : bool
        A step was requested and its sample is not published yet.
    time_limit_ns : int
        Pause once no further truth sample lies at or before it; 0 = no limit.
    limit_reached : bool
        The plant paused itself at the time limit (cleared by :meth:`resume`).
    wait_ended : tuple of int or None
        ``(since_wall_ns, until_wall_ns)`` of the lockstep wait that the last
        :meth:`allowance` ended (answered or timed out), else None: for the pacer
        (:meth:`~attitude_sim.core.pacing.Pacer.waited`).

    """

    def __init__(self, paused=False, gate=None):
        self.paused = bool(paused)
        self.gate = gate
        self.stepping = False
        self.time_limit_ns = 0
        self.limit_reached = False
        self.wait_ended = None

    def pause(self):
        """Stop integrating (a pending step still completes)."""
        self.paused = True

    def resume(self):
        """Integrate freely again."""
        self.paused = False
        self.limit_reached = False

    def request_step(self):
        """Ask for exactly one more sample while paused; return False when not paused."""
        if not self.paused:
            return False
        self.stepping = True
        return True

    def reset(self):
        """Forget the lockstep wait (the plant is back at t = 0; it waits again after it)."""
        if self.gate is not None:
            self.gate.forget()

    def allowance(self, time_ns, next_sample_ns, wall_ns, next_truth_ns=None):
        """
        Return ``(blocked, limit_ns)``: may the plant integrate now, and how far.

        ``next_sample_ns`` is the simulator's next sample, ``next_truth_ns`` the next truth
        (``publish_rate``) sample, the one the time limit counts: later than ``next_sample_ns``
        when sensors sample in between; None (no sensors) means ``next_sample_ns``.
        ``blocked`` is None, ``'paused'`` or ``'waiting'`` (for lockstep commands);
        ``limit_ns`` the simulation time not to pass (None: no limit of run control's). Sets
        :attr:`wait_ended`.
        """
        self.wait_ended = None
        if self.paused and not self.stepping:
            return 'paused', None
        if next_truth_ns is None:
            next_truth_ns = next_sample_ns
        if not self.stepping and self.time_limit_ns and next_truth_ns > self.time_limit_ns:
            self.paused = self.limit_reached = True
            return 'paused', None
        gate = self.gate
        if gate is not None and gate.stamp_ns == time_ns and gate.waiting():
            since_ns = gate.since_ns
            if not gate.may_advance(wall_ns):
                return 'waiting', None
            self.wait_ended = (since_ns, int(wall_ns))
        if gate is not None or self.stepping or self.time_limit_ns:
            return None, next_sample_ns
        return None, None

    def published(self, time_ns, wall_ns):
        """Note a published sample; return True when it completes a requested step."""
        if self.gate is not None:
            self.gate.expect(time_ns, wall_ns)
        if self.stepping:
            self.stepping = False
            return True
        return False
