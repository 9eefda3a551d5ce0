# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Publishing a refilled message as CDR bytes packed here: the plant's per-sample outputs.

``Publisher.publish(message)`` converts the Python message to its C struct field by field before
the middleware serialises it: about 6 µs for a ``Vector3Stamped`` and 20 µs for an ``Odometry``
(its two 36-double covariances), more than all the rest of a sample costs. ``publish(bytes)``
hands serialised bytes straight to the middleware (2 µs). The plant refills the same message
object for every sample, and only a few of its fields change: a :class:`CdrLayout` serialises
the message once, remembers where the changing fields lie, and per sample packs just those
(``struct.pack_into``) into a copy of the bytes. The message object stays what the node fills
and what the tests read; the bytes are checked against it at construction (see below).

The encoding is the one of ROS 2's DDS middlewares: a 4-byte encapsulation header (plain CDR,
little endian, ``00 01 00 00``), then the fields in declaration order, each primitive aligned
to its size (at most 8) from the end of that header (an empty sequence aligns nothing after
its count); a string is its ``uint32`` length including the terminating NUL, then its bytes
and the NUL; a sequence is its ``uint32`` count and then its elements; a fixed array its
elements (primitives or messages). Strings and sequence lengths are the template's: they must
not change afterwards (the plant's frame ids, wheel names and markers do not).

:func:`output_sender` checks a layout when it is made: it fills every changing field with a
distinct value, deserialises the packed bytes with the middleware's own serialiser and compares
the result with the message; on any difference (another middleware's encoding, a big-endian
host, a field type not covered here) its sender queues a copy of the message object instead.
"""

import copy
import operator
import re
import struct
import sys

from rclpy.serialization import deserialize_message, serialize_message

#: CDR little-endian encapsulation (representation identifier CDR_LE, no options).
CDR_LE_HEADER = b'\x00\x01\x00\x00'
# IDL primitive -> struct code (sizes are the standard ones under '<').
_PRIMITIVES = {
    'boolean': '?', 'octet': 'B', 'uint8': 'B', 'int8': 'b', 'int16': 'h', 'uint16': 'H',
    'int32': 'i', 'uint32': 'I', 'int64': 'q', 'uint64': 'Q', 'float': 'f', 'double': 'd',
}
_INDEX = re.compile(r'\[\d+\]')


class UnsupportedLayout(ValueError):
    """A message this module cannot serialise (a field type it does not cover)."""


def _split_type(type_string):
    """Return ``(element type, count)``: count None for one value, -1 for a sequence."""
    if type_string.startswith('sequence<'):
        return type_string[len('sequence<'):-1].split(',')[0].strip(), -1
    if type_string.endswith(']'):
        element, count = type_string[:-1].split('[')
        if not count:
            return element, -1
        return element, int(count)
    return type_string, None


class _Leaf:
    """One primitive value, fixed array or sequence of primitives at a byte offset."""

    def __init__(self, path, code, count, offset):
        self.path, self.code, self.count, self.offset = path, code, count, offset

    @property
    def struct_format(self):
        return self.code if self.count is None else '%d%s' % (self.count, self.code)


class CdrLayout:
    """
    Where every field of one message lies in its CDR bytes, with the template's shape.

    Parameters
    ----------
    message : a ROS message object
        The template: its strings and sequence lengths are fixed from now on.
    changing : sequence of str
        Dotted paths of the fields that change (a path naming a nested message stands for all
        of its fields), e.g. ``('header.stamp', 'vector')``. Through a sequence or array of
        messages a path names that field of every element (``'markers.pose'``), or of one
        (``'markers[2].pose'``).

    Raises
    ------
    UnsupportedLayout
        For field types outside plain CDR's primitives, strings, arrays and sequences of them,
        and nested messages; or a changing path that names nothing, or a string.

    """

    def __init__(self, message, changing):
        self._pieces = []  # (offset, struct format, values) of everything, in order
        self._leaves = []  # the leaves of the changing paths, in order
        self._changing = tuple(changing)
        size = self._walk(message, '', 0)
        self.template = bytearray(CDR_LE_HEADER + bytes(size))
        for offset, fmt, values in self._pieces:
            struct.pack_into('<' + fmt, self.template, 4 + offset, *values)
        missing = [path for path in self._changing
                   if not any(_within(leaf.path, path) for leaf in self._leaves)]
        if missing:
            raise UnsupportedLayout('no field %s in %s' % (missing, type(message).__name__))
        self._runs = self._make_runs()

    def _walk(self, message, prefix, offset):
        for name, type_string in message.get_fields_and_field_types().items():
            path = prefix + name
            value = getattr(message, name)
            element, count = _split_type(type_string)
            if element == 'string' or element.startswith('string<'):
                offset = (self._string(path, value, offset) if count is None else
                          self._each(path, value, count, offset, self._string))
            elif element in _PRIMITIVES:
                offset = self._primitive(path, _PRIMITIVES[element], value, count, offset)
            elif '/' in element:  # a message type: one, or a sequence or array of them
                offset = (self._message(path, value, offset) if count is None else
                          self._each(path, value, count, offset, self._message))
            else:  # wstring, char: not in the plant's outputs
                raise UnsupportedLayout('%s: %s is not covered' % (path, type_string))
        return offset

    def _message(self, path, value, offset):
        return self._walk(value, path + '.', offset)

    def _count(self, values, offset):
        """Write a sequence's ``uint32`` element count; return where its elements start."""
        offset += -offset % 4
        self._pieces.append((offset, 'I', (len(values),)))
        return offset + 4

    def _each(self, path, values, count, offset, write):
        """Write a sequence (count -1) or fixed array of strings or messages, in order."""
        if count == -1:
            offset = self._count(values, offset)
        for index, item in enumerate(values):
            offset = write('%s[%d]' % (path, index), item, offset)
        return offset

    def _string(self, path, value, offset):
        if any(_within(path, c) for c in self._changing):
            raise UnsupportedLayout('%s: a string cannot change (its length fixes the rest)'
                                    % path)
        data = value.encode('utf-8') + b'\0'
        offset += -offset % 4
        self._pieces.append((offset, 'I%ds' % len(data), (len(data), data)))
        return offset + 4 + len(data)

    def _primitive(self, path, code, value, count, offset):
        size = struct.calcsize('<' + code)
        if count == -1:
            offset = self._count(value, offset)
            count = len(value)
        values = (value,) if count is None else tuple(value)
        if values:  # an empty sequence ends at its count: no alignment for no element
            offset += -offset % min(size, 8)
        leaf = _Leaf(path, code, count, offset)
        self._pieces.append((offset, leaf.struct_format, values))
        if any(_within(path, c) for c in self._changing):
            self._leaves.append(leaf)
        return offset + size * len(values)

    def _make_runs(self):
        """Group the changing leaves: scalars next to each other pack with one struct."""
        runs, group = [], []
        offsets = [offset for offset, _, _ in self._pieces]
        for leaf in self._leaves:
            if leaf.count is not None:
                runs.extend(self._scalar_run(group))
                group = []
                runs.append((struct.Struct('<' + leaf.struct_format).pack_into, 4 + leaf.offset,
                             _getter(leaf.path), True, leaf.count))
                continue
            # A field in between (a string, a constant) must keep its bytes: a new run.
            if group and any(group[-1].offset < o < leaf.offset for o in offsets):
                runs.extend(self._scalar_run(group))
                group = []
            group.append(leaf)
        runs.extend(self._scalar_run(group))
        return tuple(runs)

    @staticmethod
    def _scalar_run(group):
        if not group:
            return ()
        fmt, end = '<', group[0].offset
        for leaf in group:
            fmt += 'x' * (leaf.offset - end) + leaf.code
            end = leaf.offset + struct.calcsize('<' + leaf.code)
        paths = [leaf.path for leaf in group]
        if len(group) == 1:
            single = _getter(paths[0])
            getter = lambda message: (single(message),)  # noqa: E731 (one value: a tuple too)
        elif not any('[' in path for path in paths):
            getter = operator.attrgetter(*paths)  # several paths: a tuple of their values
        else:
            getters = [_getter(path) for path in paths]
            getter = lambda message: [get(message) for get in getters]  # noqa: E731
        return ((struct.Struct(fmt).pack_into, 4 + group[0].offset, getter, False, None),)

    def serialize(self, message):
        """Return the CDR bytes of ``message`` (the template's shape, its current values)."""
        buffer = self.template
        for pack_into, offset, getter, is_array, count in self._runs:
            values = getter(message)
            if is_array and len(values) != count:
                raise ValueError('a sequence of the message changed length: %d, was %d'
                                 % (len(values), count))
            pack_into(buffer, offset, *values)
        return bytes(buffer)


def _within(path, changing):
    """Whether the field ``path`` is (inside) the changing path ``changing``."""
    return any(name == changing or name.startswith((changing + '.', changing + '['))
               for name in (path, _INDEX.sub('', path)))


def _getter(path):
    """Return ``get(message)``: the field at a dotted path, indices (``a[2].b``) included."""
    if '[' not in path:
        return operator.attrgetter(path)
    steps = []
    for part in path.split('.'):
        name, *indices = part.replace(']', '').split('[')
        steps.append(operator.attrgetter(name))
        steps.extend(operator.itemgetter(int(index)) for index in indices)

    def get(message):
        for step in steps:
            message = step(message)
        return message
    return get


def check_layout(layout, message):
    """
    Return None if ``layout`` serialises ``message`` as the middleware does, else why not.

    Every changing value of ``message`` (each element of an array too) gets a value of its own
    first (pass a copy), so a field packed in another's place shows; the packed bytes are then
    read back with the middleware's deserialiser and compared with the message as the
    middleware's own bytes carry it (a ``float`` field holds a Python float: the wire rounds
    it to single precision).
    """
    if sys.byteorder != 'little':
        return 'a big-endian host'
    if serialize_message(message)[:4] != CDR_LE_HEADER:
        return 'the middleware does not encode plain little-endian CDR'
    serial = 0
    for leaf in layout._leaves:
        parent_path, _, name = leaf.path.rpartition('.')
        parent = _getter(parent_path)(message) if parent_path else message
        values = [_probe_value(leaf.code, serial + k) for k in range(leaf.count or 1)]
        serial += len(values)
        setattr(parent, name, values[0] if leaf.count is None else values)
    carried = deserialize_message(serialize_message(message), type(message))
    if deserialize_message(layout.serialize(message), type(message)) != carried:
        return 'the packed bytes do not read back as the message'
    return None


def _probe_value(code, index):
    if code == 'd' or code == 'f':
        return 0.5 + index
    if code == '?':
        return bool(index % 2)
    if code in 'bB':  # within int8 and uint8
        return index % 100 + 1
    return index + 1


def output_sender(publisher, message, changing, outbox, log=None):
    """
    Return ``send(message)``: queue the publish of ``message`` as packed CDR bytes, or as itself.

    ``outbox`` (:class:`~attitude_sim.nodes.outbox.Outbox`) makes the writes when it is
    flushed; the message may be refilled meanwhile: the bytes, or else a copy, are queued.
    The message's current shape (strings, sequence lengths) is the template; ``changing`` as
    for :class:`CdrLayout`. When the layout cannot be made or does not check out
    (:func:`check_layout`), ``send`` queues a copy of the message object (and ``log``, if
    given, is called once with why).
    """
    try:
        layout = CdrLayout(message, changing)
        problem = check_layout(layout, copy.deepcopy(message))
    except UnsupportedLayout as error:
        problem = str(error)
    publish, put = publisher.publish, outbox.put
    if problem is not None:
        if log is not None:
            log('publishing %s as a message object: %s' % (publisher.topic_name, problem))
        return lambda filled: put(publish, copy.deepcopy(filled))
    serialize = layout.serialize
    return lambda filled: put(publish, serialize(filled))
