# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""The command in force is the one sent last, whatever order commands arrive in."""

from attitude_sim.core.commands import SendingOrder


def test_a_command_sent_before_the_one_in_force_is_stale():
    order = SendingOrder()
    arrivals = [100, 300, 200, 250, 300, 301, 50]  # retransmitted backlog trailing in
    admitted = [sent for sent in arrivals if order.admit(sent)]
    assert admitted == [100, 300, 300, 301]
    assert order.stale == 3


def test_after_forgetting_any_command_is_admitted_again():
    order = SendingOrder()
    assert order.admit(10**18)
    order.forget()  # e.g. a reset: the next command counts even from a slow clock
    assert order.admit(5)
    assert not order.admit(4)
