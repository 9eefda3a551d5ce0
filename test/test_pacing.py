# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Wall-clock pacing: exact, drift-free mapping, late steps, backlog and achieved factor."""

from attitude_sim.core.pacing import FACTOR_WINDOW_NS, MAX_BACKLOG_NS, Pacer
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
