# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Which of several commands is in force: the one sent last, whatever order they arrive in.

Commands reach the plant from any number of publishers, and reliable delivery can hand over a
publisher's backlog after a newer command from another one (after a flood, retransmitted
samples trail in for a while). Arrival order is therefore not sending order; the sender's
timestamp is (the senders share the machine's clock under ``ROS_AUTOMATIC_DISCOVERY_RANGE``
``LOCALHOST``; across machines their clocks' offset bounds the error). A command sent before
the one in force is stale: dropped and counted, never applied.
"""


class SendingOrder:
    """
    Admits a command only if it was sent no earlier than the one in force.

    Attributes
    ----------
    stale : int
        Commands refused because they were sent before the one in force.

    """

    def __init__(self):
        self.stale = 0
        self._sent_ns = None

    def forget(self):
        """Accept the next command whatever its timestamp (no command is in force any more)."""
        self._sent_ns = None

    def admit(self, sent_ns):
        """Return True, and make it the one in force, if a command sent at ``sent_ns`` counts."""
        if self._sent_ns is not None and sent_ns < self._sent_ns:
            self.stale += 1
            return False
        self._sent_ns = sent_ns
        return True
