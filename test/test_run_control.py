# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Run control and the lockstep gate, without ROS: pause, step, time limit, waiting."""

from attitude_sim.core.lockstep import LockstepGate
from attitude_sim.core.run_control import RunControl

MS = 1_000_000


def test_the_gate_waits_for_every_input_then_closes_the_sample():
    gate = LockstepGate(['torque', 'wheels/command'], timeout_ns=0)
    assert gate.classify('torque', 0) == 'future'  # no sample published yet
    gate.expect(20 * MS, wall_ns=5)
    assert not gate.may_advance(10**18)  # timeout 0: waits for ever
    assert gate.classify('torque', 20 * MS) == 'current'
    assert not gate.complete() and not gate.may_advance(10)
    assert gate.classify('torque', 20 * MS) == 'current'  # the last one wins ...
    assert gate.duplicates == 1  # ... and is counted
    assert gate.classify('torque', 10 * MS) == 'stale'
    assert gate.classify('wheels/command', 40 * MS) == 'future'
    assert gate.classify('wheels/command', 20 * MS) == 'current'
    assert gate.complete() and gate.may_advance(10)
    # Integration has begun from t_k: a late answer for it no longer counts.
    assert gate.classify('torque', 20 * MS) == 'stale'
    assert (gate.stale, gate.future, gate.duplicates, gate.timeouts) == (2, 2, 1, 0)


def test_the_gate_times_out_once_per_sample():
    gate = LockstepGate(['torque'], timeout_ns=100 * MS)
    gate.expect(0, wall_ns=1_000 * MS)
    assert not gate.may_advance(1_099 * MS)
    assert gate.may_advance(1_100 * MS) and gate.may_advance(1_200 * MS)
    assert gate.timeouts == 1
    gate.expect(10 * MS, wall_ns=1_300 * MS)
    assert gate.waiting() and not gate.may_advance(1_350 * MS)
    assert gate.classify('torque', 10 * MS) == 'current' and gate.may_advance(1_350 * MS)
    assert gate.timeouts == 1


def test_free_running_has_no_limit_and_pausing_blocks():
    run = RunControl()
    assert run.allowance(0, 10 * MS, 0) == (None, None)
    run.pause()
    assert run.allowance(0, 10 * MS, 0) == ('paused', None)
    assert not RunControl().request_step()  # only a paused plant steps
    run.resume()
    assert run.allowance(0, 10 * MS, 0) == (None, None)


def test_a_step_allows_exactly_the_next_sample():
    run = RunControl(paused=True)
    assert run.request_step()
    assert run.allowance(30 * MS, 40 * MS, 0) == (None, 40 * MS)
    assert run.published(40 * MS, 0)  # the step's sample: the step is answered
    assert run.allowance(40 * MS, 50 * MS, 0) == ('paused', None)


def test_the_time_limit_pauses_after_the_last_sample_at_or_before_it():
    run = RunControl()
    run.time_limit_ns = 25 * MS
    assert run.allowance(0, 10 * MS, 0) == (None, 10 * MS)
    assert run.allowance(10 * MS, 20 * MS, 0) == (None, 20 * MS)
    assert run.allowance(20 * MS, 30 * MS, 0) == ('paused', None)
    assert run.paused and run.limit_reached
    assert run.request_step()  # a step goes past the limit
    assert run.allowance(20 * MS, 30 * MS, 0) == (None, 30 * MS)
    run.published(30 * MS, 0)
    run.time_limit_ns = 0
    run.resume()
    assert not run.limit_reached and run.allowance(30 * MS, 40 * MS, 0) == (None, None)


def test_lockstep_waits_at_each_sample_and_a_reset_waits_for_stamp_zero():
    run = RunControl(gate=LockstepGate(['torque'], timeout_ns=0))
    assert run.allowance(0, 0, 0) == (None, 0)  # t = 0 is due: publish it
    run.published(0, 0)
    assert run.allowance(0, 10 * MS, 0) == ('waiting', None)
    assert run.gate.classify('torque', 0) == 'current'
    assert run.allowance(0, 10 * MS, 0) == (None, 10 * MS)
    run.published(10 * MS, 0)
    assert run.allowance(10 * MS, 20 * MS, 0) == ('waiting', None)
    run.reset()  # back to t = 0, whose sample is published again and awaited
    assert run.allowance(0, 0, 0) == (None, 0)
    run.published(0, 0)
    assert run.gate.classify('torque', 10 * MS) == 'future'
    assert run.allowance(0, 10 * MS, 0) == ('waiting', None)
    assert run.gate.classify('torque', 0) == 'current'
    assert run.allowance(0, 10 * MS, 0) == (None, 10 * MS)


def test_the_time_limit_counts_the_truth_samples_not_the_sensor_samples_between_them():
    # With sensors the next sample (a 100 Hz gyro's) may come before the next truth sample
    # (10 Hz): the limit pauses after the last truth sample at or before it, here 90 ms.
    run = RunControl()
    run.time_limit_ns = 95 * MS
    assert run.allowance(80 * MS, 81 * MS, 0, next_truth_ns=90 * MS) == (None, 81 * MS)
    assert run.allowance(90 * MS, 91 * MS, 0, next_truth_ns=100 * MS) == ('paused', None)
    assert run.paused and run.limit_reached
    assert run.request_step()  # a step goes on to the next truth sample, through the sensors'
    assert run.allowance(90 * MS, 91 * MS, 0, next_truth_ns=100 * MS) == (None, 91 * MS)
    assert run.allowance(99 * MS, 100 * MS, 0, next_truth_ns=100 * MS) == (None, 100 * MS)
    assert run.published(100 * MS, 0)  # the truth sample answers the step
    assert run.allowance(100 * MS, 101 * MS, 0, next_truth_ns=200 * MS) == ('paused', None)


def test_the_end_of_a_lockstep_wait_is_told_once_with_its_wall_times():
    run = RunControl(gate=LockstepGate(['torque'], timeout_ns=100 * MS))
    assert run.allowance(0, 0, 5) == (None, 0) and run.wait_ended is None
    run.published(0, 5 * MS)
    assert run.allowance(0, 10 * MS, 50 * MS) == ('waiting', None) and run.wait_ended is None
    run.gate.classify('torque', 0)
    assert run.allowance(0, 10 * MS, 60 * MS) == (None, 10 * MS)
    assert run.wait_ended == (5 * MS, 60 * MS)  # answered
    assert run.allowance(5 * MS, 10 * MS, 70 * MS) == (None, 10 * MS)
    assert run.wait_ended is None  # once
    run.published(10 * MS, 80 * MS)
    assert run.allowance(10 * MS, 20 * MS, 200 * MS) == (None, 20 * MS)
    assert run.wait_ended == (80 * MS, 200 * MS)  # timed out
    assert run.gate.timeouts == 1
