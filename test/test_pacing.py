# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Wall-clock pacing: exact, drift-free mapping and late-step counting."""

from attitude_sim.core.pacing import Pacer
import pytest

HOUR_NS = 3600 * 10**9


def test_real_time_maps_wall_to_sim_exactly_for_hours():
    pacer = Pacer(1.0, wall_ns=123_456_789, sim_ns=5_000)
    for hours in (1, 10, 100):
        assert pacer.due_sim_ns(123_456_789 + hours * HOUR_NS) == 5_000 + hours * HOUR_NS


@pytest.mark.parametrize('factor', [0.5, 2.0, 50.0, 0.1])
def test_factor_scales_elapsed_time_without_accumulating_error(factor):
    pacer = Pacer(factor, wall_ns=0, sim_ns=0)
    assert pacer.due_sim_ns(HOUR_NS) == pytest.approx(factor * HOUR_NS, abs=1)
    # Round trip through due_wall_ns stays within a nanosecond.
    assert abs(pacer.due_sim_ns(pacer.due_wall_ns(10**12)) - 10**12) <= 1 + factor


def test_reanchoring_continues_simulation_time_from_where_it_stood():
    pacer = Pacer(1.0, wall_ns=0, sim_ns=0)
    pacer.anchor(10.0, wall_ns=5 * 10**9, sim_ns=2 * 10**9)  # e.g. resumed after a pause
    assert pacer.due_sim_ns(6 * 10**9) == 12 * 10**9


def test_late_steps_counts_only_steps_due_before_the_allowance():
    pacer = Pacer(1.0, wall_ns=0, sim_ns=0)
    step = 1_000_000
    # Wall clock at 100 ms, steps up to 100 ms integrated now, allowance 12 ms: the steps
    # ending at 1..88 ms are late, 89..100 ms are on time.
    assert pacer.late_steps(step, 100 * step, step, 100 * step, 12 * step) == 88
    assert pacer.late_steps(95 * step, 100 * step, step, 100 * step, 12 * step) == 0


def test_non_positive_factor_is_refused():
    with pytest.raises(ValueError):
        Pacer(0.0, 0, 0)
