# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Wall-clock pacing: exact, drift-free mapping, late steps, backlog, waits, achieved factor."""

from attitude_sim.core.lockstep import LockstepGate
from attitude_sim.core.pacing import FACTOR_WINDOW_NS, MAX_BACKLOG_NS, Pacer
from attitude_sim.core.run_control import RunControl
import pytest

HOUR_NS = 3600 * 10**9
MS = 1_000_000


def anchored(factor, wall_ns=0, sim_ns=0, allowance_ns=12 * MS):
    pacer = Pacer(factor, allowance_ns)
    pacer.anchor(wall_ns, sim_ns)
    return pacer


def test_real_time_maps_wall_to_sim_exactly_for_hours():
    pacer = anchored(1.0, wall_ns=123_456_789, sim_ns=5_000)
    for hours in (1, 10, 100):
        assert pacer.due_sim_ns(123_456_789 + hours * HOUR_NS) == 5_000 + hours * HOUR_NS


@pytest.mark.parametrize('factor', [0.5, 2.0, 50.0, 0.1])
def test_factor_scales_elapsed_time_without_accumulating_error(factor):
    pacer = anchored(factor)
    assert pacer.due_sim_ns(HOUR_NS) == pytest.approx(factor * HOUR_NS, abs=1)
    # Round trip through due_wall_ns stays within a nanosecond.
    assert abs(pacer.due_sim_ns(pacer.due_wall_ns(10**12)) - 10**12) <= 1 + factor


def test_reanchoring_continues_simulation_time_from_where_it_stood():
    pacer = anchored(1.0)
    pacer.configure(10.0, 12 * MS)
    pacer.anchor(wall_ns=5 * 10**9, sim_ns=2 * 10**9)  # e.g. resumed after a pause
    assert pacer.due_sim_ns(6 * 10**9) == 12 * 10**9


def test_late_steps_counts_only_steps_due_before_the_allowance():
    pacer = anchored(1.0)
    # Wall clock at 100 ms, steps up to 100 ms integrated now, allowance 12 ms: the steps
    # ending at 1..88 ms are late, 89..100 ms are on time.
    pacer.account(100 * MS, 0, 100 * MS, MS)
    assert pacer.steps_late == 88
    pacer.account(100 * MS, 94 * MS, 100 * MS, MS)
    assert pacer.steps_late == 88


def test_unpaced_has_no_target_and_no_late_steps():
    pacer = anchored(0.0)
    assert pacer.target_ns(10 * HOUR_NS, 0) is None
    pacer.account(HOUR_NS, 0, HOUR_NS, MS)
    assert pacer.steps_late == 0 and pacer.dropped_ns == 0


def test_a_backlog_beyond_the_limit_is_given_up_and_counted():
    pacer = anchored(100.0)
    # 3 s of wall time late at 100x: 300 s due, only 100 s (1 s of wall) is kept as backlog.
    target = pacer.target_ns(3 * 10**9, 0)
    assert target == 100 * MAX_BACKLOG_NS
    assert pacer.dropped_ns == 200 * 10**9
    # From then on the pace continues from the new anchor: 10 ms later, 1 s more is due.
    assert pacer.target_ns(3 * 10**9 + 10 * MS, target) == target + 10**9
    assert pacer.dropped_ns == 200 * 10**9
    # A backlog within the limit is caught up, not given up.
    pacer = anchored(1.0)
    assert pacer.target_ns(MAX_BACKLOG_NS, 0) == MAX_BACKLOG_NS and pacer.dropped_ns == 0


def test_only_drops_since_the_previous_report_say_the_pace_is_falling_behind_now():
    pacer = anchored(100.0)
    assert pacer.dropped_since_report() == 0
    pacer.target_ns(3 * 10**9, 0)  # 200 s given up
    assert pacer.dropped_since_report() == 200 * 10**9
    # The machine keeps up again: nothing new is given up, the total stays.
    pacer.target_ns(3 * 10**9 + 10 * MS, 100 * 10**9)
    assert pacer.dropped_since_report() == 0 and pacer.dropped_ns == 200 * 10**9


PERIOD = 100 * MS  # 10 Hz


def test_a_wait_is_owed_only_up_to_the_next_sample_s_due_time():
    pacer = anchored(1.0)
    # Sample 0 published at wall 0, answered after 30 ms: before the next sample is due, so
    # nothing changes: the pace (and the factor) is kept.
    pacer.waited(0, 30 * MS, PERIOD)
    assert pacer.target_ns(30 * MS, 0) == 30 * MS
    # Sample 100 ms published on time; no answer until a timeout at 400 ms: the next sample
    # is due now, not 300 ms of simulation later, and one period per period from then on.
    pacer.waited(100 * MS, 400 * MS, 2 * PERIOD)
    assert pacer.target_ns(400 * MS, PERIOD) == 2 * PERIOD
    assert pacer.due_wall_ns(3 * PERIOD) == 500 * MS
    # A silence longer than the backlog kept: nothing to give up either.
    pacer.waited(500 * MS, 5_500 * MS, 4 * PERIOD)
    assert pacer.target_ns(5_500 * MS, 3 * PERIOD) == 4 * PERIOD
    assert pacer.dropped_ns == 0


def test_a_plant_already_behind_when_it_began_to_wait_stays_behind_by_as_much():
    pacer = anchored(1.0)
    # Sample 0 published 50 ms after sample 100 ms fell due (a slow machine, not a wait).
    pacer.waited(150 * MS, 450 * MS, PERIOD)
    assert pacer.target_ns(450 * MS, 0) == 150 * MS  # the wait's 300 ms are not owed
    assert pacer.dropped_ns == 0


def test_an_unpaced_plant_has_nothing_to_forgive():
    pacer = anchored(0.0)
    pacer.waited(0, HOUR_NS, PERIOD)
    assert pacer.target_ns(HOUR_NS, 0) is None


def lockstep_publish_times(answered, samples, timeout_ns=300 * MS, tick_ns=10 * MS):
    """
    Return the wall times at which a plant paced at factor 1 in lockstep publishes its samples.

    The node's glue, on a virtual clock ticking every ``tick_ns``: the run control says whether
    and how far to integrate, a wait it ends goes to the pacer, the pacer says how far is due.
    Sample ``k`` is answered at the next tick when ``answered(k)``.
    """
    run = RunControl(gate=LockstepGate(['torque'], timeout_ns))
    pacer = anchored(1.0)
    sim_ns = next_sample_ns = wall_ns = 0
    published, answer_ns = [], None
    while len(published) < samples:
        if answer_ns is not None and wall_ns >= answer_ns:
            run.gate.classify('torque', run.gate.stamp_ns)
            answer_ns = None
        blocked, limit_ns = run.allowance(sim_ns, next_sample_ns, wall_ns)
        if not blocked:
            if run.wait_ended is not None:
                pacer.waited(*run.wait_ended, next_sample_ns)
            sim_ns = max(sim_ns, min(pacer.target_ns(wall_ns, sim_ns), limit_ns))
            if sim_ns == next_sample_ns:
                run.published(sim_ns, wall_ns)
                if answered(len(published)):
                    answer_ns = wall_ns + 1
                published.append(wall_ns)
                next_sample_ns += PERIOD
        wall_ns += tick_ns
    assert pacer.dropped_ns == 0
    return published


def test_after_a_silent_controller_a_lockstep_plant_never_runs_faster_than_the_factor():
    silent = range(3, 10)  # 7 timeouts of 300 ms: 2.1 s of wall time, more than the backlog
    times = lockstep_publish_times(lambda k: k not in silent, 20)
    gaps = [later - earlier for earlier, later in zip(times, times[1:])]
    assert gaps[:3] == [PERIOD] * 3  # answered at once: the factor is kept exactly
    assert gaps[3:10] == [300 * MS] * 7  # each timeout, then the next sample at once
    assert gaps[10:] == [PERIOD] * 9  # back: one period per period, no catching up


def test_achieved_factor_is_measured_over_whole_windows():
    pacer = anchored(50.0)
    assert pacer.achieved_factor is None
    pacer.account(FACTOR_WINDOW_NS // 2, 0, 10 * 10**9, MS)
    assert pacer.achieved_factor is None  # half a window: nothing measured yet
    pacer.account(FACTOR_WINDOW_NS, 10 * 10**9, 20 * 10**9, MS)
    assert pacer.achieved_factor == pytest.approx(20.0)
    pacer.account(2 * FACTOR_WINDOW_NS, 20 * 10**9, 70 * 10**9, MS)
    assert pacer.achieved_factor == pytest.approx(50.0)


def test_negative_factor_is_refused():
    with pytest.raises(ValueError):
        Pacer(-1.0, 0)
