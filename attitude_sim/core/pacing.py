# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Wall-clock pacing of the simulation: how far to integrate now, how late, how fast it went.

Pure integer arithmetic on nanoseconds of the steady clock, no ROS. With a real-time factor
``f > 0`` the simulation time due at wall time ``w`` is ``sim_anchor + (w - wall_anchor) f``: it
is computed from the anchor every time, never accumulated, so it does not drift from the wall
clock however long the run, and a late wake-up is caught up by integrating more steps, not by
stretching time. With ``f = 0`` nothing is due: the node integrates as fast as it can.

Policies (the node asks, the pacer decides):

- **Late steps**: a step integrated more than ``allowance_ns`` (the wake period plus a margin)
  after it fell due counts as late: the symptom of a machine that cannot keep the pace.
- **Backlog**: when more than :data:`MAX_BACKLOG_NS` of wall time's worth of simulation is due
  but not yet integrated, the excess is given up (the pacer re-anchors at the current state):
  a machine that cannot keep the factor then runs as fast as it can, stays responsive, and does
  not race for minutes once the load is gone. The simulation time given up is counted
  (:attr:`Pacer.dropped_ns`; :meth:`Pacer.dropped_since_report` says whether it grew lately).
- **Waits** (lockstep): the time a wait blocked the plant after its next sample fell due is not
  owed (:meth:`Pacer.waited`): the pace resumes from the wait's end, so a plant whose controller
  fell silent never races to catch up; an answer within the sample period costs nothing.
- **Achieved factor**: simulated seconds per wall second over the last completed window of at
  least :data:`FACTOR_WINDOW_NS` of wall time (:attr:`Pacer.achieved_factor`).
"""

from fractions import Fraction

#: Largest backlog kept, wall ns: beyond it the pacer gives the excess up.
MAX_BACKLOG_NS = 1_000_000_000
#: Wall time over which the achieved real-time factor is measured, ns.
FACTOR_WINDOW_NS = 1_000_000_000


class Pacer:
    """
    Maps the steady clock to the simulation time due, and keeps the pace's statistics.

    Parameters
    ----------
    real_time_factor : float
        Simulated seconds per wall second (> 0), or 0 for as fast as possible.
    allowance_ns : int
        A step integrated later than this after it fell due is late (wall ns).

    """

    def __init__(self, real_time_factor, allowance_ns):
        self.steps_late = 0
        self.dropped_ns = 0
        self._dropped_reported_ns = 0
        self.achieved_factor = None
        self.configure(real_time_factor, allowance_ns)
        self.anchor(0, 0)

    def configure(self, real_time_factor, allowance_ns):
        """Pace at ``real_time_factor`` (0: unpaced) from the next :meth:`anchor` on."""
        factor = Fraction(real_time_factor)
        if factor < 0:
            raise ValueError('real_time_factor must not be negative')
        self._factor = factor
        self._allowance_ns = int(allowance_ns)

    @property
    def real_time_factor(self):
        """Return the requested simulated seconds per wall-clock second (0: unpaced)."""
        return float(self._factor)

    def anchor(self, wall_ns, sim_ns):
        """Pace from (``wall_ns``, ``sim_ns``): start, resume, reset, a new factor."""
        self._wall_anchor = int(wall_ns)
        self._sim_anchor = int(sim_ns)
        self._window = (self._wall_anchor, self._sim_anchor)

    def due_sim_ns(self, wall_ns):
        """Return the simulation time (ns) due at ``wall_ns`` (paced only)."""
        return self._sim_anchor + int((wall_ns - self._wall_anchor) * self._factor)

    def due_wall_ns(self, sim_ns):
        """Return the wall time (ns) at which simulation time ``sim_ns`` falls due (paced only)."""
        return self._wall_anchor + int((sim_ns - self._sim_anchor) / self._factor)

    def target_ns(self, wall_ns, sim_ns):
        """
        Return how far to integrate at ``wall_ns`` from ``sim_ns``: ns, or None for "no limit".

        Gives up a backlog beyond :data:`MAX_BACKLOG_NS` (re-anchoring at ``sim_ns``).
        """
        if not self._factor:
            return None
        due = self.due_sim_ns(wall_ns)
        backlog = due - sim_ns
        limit = int(MAX_BACKLOG_NS * self._factor)
        if backlog > limit:
            self.dropped_ns += backlog - limit
            self._wall_anchor, self._sim_anchor = int(wall_ns), int(sim_ns) + limit
            due = sim_ns + limit
        return due

    def waited(self, since_wall_ns, until_wall_ns, next_sample_ns):
        """
        Forgive a wait that blocked the plant from ``since_wall_ns`` to ``until_wall_ns``.

        The plant stood at the sample before ``next_sample_ns`` (lockstep: waiting for its
        commands). The part of the wait after ``next_sample_ns`` fell due (or after the wait
        began, if later) is not owed: the pace continues from ``until_wall_ns`` with what was
        due then, so nothing is caught up faster than the factor. A wait that ends before the
        next sample is due changes nothing.
        """
        if not self._factor:
            return
        owed_until = max(int(since_wall_ns), self.due_wall_ns(next_sample_ns))
        if until_wall_ns > owed_until:
            self._wall_anchor += int(until_wall_ns) - owed_until

    def dropped_since_report(self):
        """Return the simulation time (ns) given up since the previous call."""
        dropped = self.dropped_ns - self._dropped_reported_ns
        self._dropped_reported_ns = self.dropped_ns
        return dropped

    def account(self, wall_ns, start_sim_ns, end_sim_ns, step_ns):
        """
        Record that the simulation went from ``start_sim_ns`` to ``end_sim_ns`` by ``wall_ns``.

        Counts the late steps among those ending in (start, end] (paced only) and updates the
        achieved factor.
        """
        if self._factor and end_sim_ns > start_sim_ns:
            cutoff = self.due_sim_ns(wall_ns - self._allowance_ns)
            first = start_sim_ns + 1
            if cutoff >= first:
                self.steps_late += (min(cutoff, end_sim_ns) - first) // step_ns + 1
        window_wall, window_sim = self._window
        if wall_ns - window_wall >= FACTOR_WINDOW_NS:
            self.achieved_factor = (end_sim_ns - window_sim) / (wall_ns - window_wall)
            self._window = (wall_ns, end_sim_ns)
