# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Throttle: at most one log line per period, decided before the logger is called."""

from attitude_sim.nodes.log_throttle import Throttle


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_the_first_line_is_due_then_one_per_period():
    clock, lines = FakeClock(), []
    throttle = Throttle(2.0, clock)
    for k in range(50):  # 0.1 s apart: 5 s in all
        clock.now = 100.0 + k / 10
        if throttle.due():
            lines.append(k)
    assert lines == [0, 20, 40]


def test_a_line_just_short_of_the_period_waits():
    clock = FakeClock()
    throttle = Throttle(1.0, clock)
    assert throttle.due() and not throttle.due()
    clock.now += 0.999
    assert not throttle.due()
    clock.now += 0.001
    assert throttle.due()


def test_sites_throttle_independently():
    clock = FakeClock()
    first, second = Throttle(5.0, clock), Throttle(5.0, clock)
    assert [first.due(), second.due(), first.due(), second.due()] == [True, True, False, False]
