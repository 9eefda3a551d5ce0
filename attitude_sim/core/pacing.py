# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Wall-clock pacing of the simulation: which simulation time is due, and how late we are.

Pure integer arithmetic on nanoseconds, no ROS. The simulation time due at wall time ``w`` is
``sim_anchor + (w - wall_anchor) * real_time_factor``: it is computed from the anchor every
time, never accumulated, so it does not drift from the wall clock however long the run, and a
late timer wake-up is caught up by integrating more steps, not by stretching time.
"""

from fractions import Fraction


class Pacer:
    """Maps wall-clock nanoseconds to the simulation nanoseconds due at that instant."""

    def __init__(self, real_time_factor, wall_ns, sim_ns):
        self.anchor(real_time_factor, wall_ns, sim_ns)

    def anchor(self, real_time_factor, wall_ns, sim_ns):
        """Start pacing at ``real_time_factor`` (> 0) from (``wall_ns``, ``sim_ns``)."""
        factor = Fraction(real_time_factor)
        if not factor > 0:
            raise ValueError('real_time_factor must be positive for wall-clock pacing')
        self._factor = factor
        self._wall_anchor = int(wall_ns)
        self._sim_anchor = int(sim_ns)

    @property
    def real_time_factor(self):
        """Return the simulated seconds per wall-clock second."""
        return float(self._factor)

    def due_sim_ns(self, wall_ns):
        """Return the simulation time (ns) that should have been reached at ``wall_ns``."""
        return self._sim_anchor + int((wall_ns - self._wall_anchor) * self._factor)

    def due_wall_ns(self, sim_ns):
        """Return the wall time (ns) at which simulation time ``sim_ns`` falls due."""
        return self._wall_anchor + int((sim_ns - self._sim_anchor) / self._factor)

    def late_steps(self, first_step_end_ns, last_step_end_ns, step_ns, wall_ns, allowance_ns):
        """
        Count steps ending in [first, last] whose due wall time is over ``allowance_ns`` ago.

        A step is late when it is integrated more than ``allowance_ns`` (the timer period plus
        a margin) after it fell due: the symptom of a machine that cannot keep the pace.
        """
        cutoff_sim = self.due_sim_ns(wall_ns - allowance_ns)
        if cutoff_sim < first_step_end_ns:
            return 0
        return (min(cutoff_sim, last_step_end_ns) - first_step_end_ns) // step_ns + 1
