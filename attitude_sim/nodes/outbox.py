# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
outbox: attitude_node's writes, made only for topics with a subscriber and sent a burst at once.

Who listens. attitude_node's per-sample outputs are volatile: a message written while no
subscriber is matched reaches no one, then or later. Filling, packing and writing it would
still cost a few microseconds per topic and sample (the DDS write alone 2-6 µs), which for a
dozen topics is a large part of a sample as fast as possible. So each output asks its
:class:`Listened` before it builds a message, the way ROS 1 publishers skipped serialising for
no subscriber. The subscriber counts are read at the start of each burst of integration (at
most the node's burst budget of wall time, a few ms), not per sample: reading one costs about
1 µs. A subscriber that matches during a burst receives from the next burst on, which it
cannot tell from having matched a moment later; one that leaves is written to until the next
burst, as DDS would anyway. ``/tf_static`` and ``/diagnostics`` are always written.

When. The writes of one callback (a burst of samples, a repeated sample, a status) are queued
in order and sent when it ends (:meth:`Outbox.flush`): a write that wakes a subscriber in
another process costs 30-100 µs when it comes alone, and about 10 µs in a run of writes
(measured on the 2-core development machine, Fast DDS over shared memory). The order of the
writes is kept, and what must follow a write (a ``~/step`` answer) is queued behind it; only
their wall times move, to the end of the burst. The burst's budget counts the queued writes at
their measured cost (:meth:`Outbox.pending_s`), so integration and writing stay within it.

How. rclpy's ``Publisher.publish`` checks its argument's type and guards the publisher's handle
on every call: 1.5 of its 3.2 µs for serialised bytes, with no subscriber. The node writes
only bytes packed for each publisher's own type, from one thread, and destroys its publishers
only when it ends, so :func:`bytes_writer` hands the bytes to the handle's own raw write.
"""


import time

# Weight of the newest flush in the smoothed cost per write.
WEIGHT = 0.2
# Queued writes that are made at once, without waiting for the callback's end: a longer run
# gains little more per write, and a run of hundreds of writes overruns a slow subscriber's
# shared-memory queue and loses samples a keep-last 10 writer no longer holds to send again.
MAX_QUEUED = 64


def bytes_writer(publisher):
    """
    Return ``write(data)``: ``publisher``'s write of serialised bytes, without the per-call checks.

    ``data`` must be the CDR bytes of a message of the publisher's type. An rclpy whose handle
    has no raw write gets ``publisher.publish``, which takes bytes too.
    """
    return getattr(publisher.handle, 'publish_raw', publisher.publish)


class Listened:
    """One publisher and whether it had a matched subscriber at the last :meth:`refresh`."""

    __slots__ = ('publisher', 'heard')

    def __init__(self, publisher):
        self.publisher = publisher
        self.heard = True  # until the first refresh: written, as any publisher would

    def refresh(self):
        """Read the publisher's matched-subscriber count now."""
        self.heard = self.publisher.get_subscription_count() > 0


class Outbox:
    """The writes one callback of a node makes, and the :class:`Listened` of its outputs."""

    def __init__(self):
        self._listened = []
        self._writes = []  # (publish, data) in the order made
        self._write_s = 0.0  # wall s per write, smoothed over the flushes
        self._written_s = 0.0  # wall s in the writes since the last take_written_s()

    def track(self, publisher):
        """Return the :class:`Listened` of ``publisher``, refreshed by :meth:`refresh`."""
        listened = Listened(publisher)
        self._listened.append(listened)
        return listened

    def refresh(self):
        """Read every tracked publisher's subscriber count (once per burst)."""
        for listened in self._listened:
            listened.refresh()

    def put(self, publish, data):
        """Queue ``publish(data)``: ``data`` (bytes or a message) must not change until sent."""
        self._writes.append((publish, data))
        if len(self._writes) >= MAX_QUEUED:
            self.flush()

    def pending_s(self):
        """Return the wall time the queued writes will take, s, at their measured cost."""
        return len(self._writes) * self._write_s

    def flush(self):
        """Make the queued writes, in order (each once, whatever a write raises)."""
        writes, self._writes = self._writes, []
        if not writes:
            return
        start = time.perf_counter()
        for publish, data in writes:
            publish(data)
        elapsed = time.perf_counter() - start
        self._written_s += elapsed
        self._write_s += WEIGHT * (elapsed / len(writes) - self._write_s)

    def take_written_s(self):
        """Return the wall time the writes took since the last call, s (and start again)."""
        written, self._written_s = self._written_s, 0.0
        return written
