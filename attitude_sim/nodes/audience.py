# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
audience: which output topics have a subscriber; an output nobody receives is not built.

attitude_node's per-sample outputs are volatile: a message written while no subscriber is
matched reaches no one, then or later. Filling, packing and writing it would still cost a few
microseconds per topic and sample (the DDS write alone 2-6 µs), which for a dozen topics is a
large part of a sample as fast as possible. So each output asks its :class:`Listened` before
it builds a message, the way ROS 1 publishers skipped serialising for no subscriber.

Whether a topic is heard is read at the start of each burst of integration (at most the
node's burst budget of wall time, a few ms), not per sample: reading it costs about 1 µs a
topic. A subscriber that matches during a burst receives from the next burst on, which it
cannot tell from having matched a moment later; one that leaves is written to until the next
burst, as DDS would anyway. Transient-local topics (``/tf_static``) and ``/diagnostics`` (once
a second) are always written.
"""


class Listened:
    """One publisher and whether it had a matched subscriber at the last :meth:`refresh`."""

    __slots__ = ('publisher', 'heard')

    def __init__(self, publisher):
        self.publisher = publisher
        self.heard = True  # until the first refresh: written, as any publisher would

    def refresh(self):
        """Read the publisher's matched-subscriber count now."""
        self.heard = self.publisher.get_subscription_count() > 0


class Audience:
    """The :class:`Listened` of every lazily written output of one node."""

    def __init__(self):
        self._listened = []

    def track(self, publisher):
        """Return the :class:`Listened` of ``publisher``, refreshed by :meth:`refresh`."""
        listened = Listened(publisher)
        self._listened.append(listened)
        return listened

    def refresh(self):
        """Read every tracked publisher's subscriber count (once per burst)."""
        for listened in self._listened:
            listened.refresh()
