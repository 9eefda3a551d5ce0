# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Publishing a refilled message as CDR bytes packed here: the plant's per-sample outputs.

``Publisher.publish(message)`` converts the Python message to its C struct field by field before
the middleware serialises it: about 6 µs for a ``Vector3Stamped`` and 20 µs for an ``Odometry``
(its two 36-double covariances), more than all the rest of a sample costs. ``publish(bytes)``
hands serialised bytes straight to the middleware (2 µs). Only a few fields of the plant's
messages change from sample to sample: a :class:`CdrLayout` serialises a template message once,
remembers where the changing fields lie, and per sample packs just their values
(``struct.pack_into``) into a copy of those bytes. The values come straight from the sample, as
one flat tuple per message (:meth:`CdrLayout.pack`): filling a message object and reading it
back costs, through its Python properties, three times as much as packing. What they mean as a
message (:meth:`CdrLayout.message_from`) is what the tests read and what the fallback below sends.

The encoding is the one of ROS 2's DDS middlewares: a 4-byte encapsulation header (plain CDR,
little endian, ``00 01 00 00``), then the fields in declaration order, each primitive aligned
to its size (at most 8) from the end of that header (an empty sequence aligns nothing after
its count); a string is its ``uint32`` length including the terminating NUL, then its bytes
and the NUL; a sequence is its ``uint32`` count and then its elements; a fixed array its
elements (primitives or messages). Strings and sequence lengths are the template's: they must
not change afterwards (the plant's frame ids, wheel names and markers do not).

:func:`output_sender` checks a layout when it is made: it gives every changing field a distinct
value, deserialises the packed bytes with the middleware's own serialiser and compares the result
with the template given the same values; on any difference (another middleware's encoding, a
big-endian host) its sender queues message objects instead.
"""

import copy
import operator
import re
import struct
import sys

from attitude_sim.nodes.outbox import bytes_writer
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
        self.get = _getter(path)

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
        self._template_message = copy.deepcopy(message)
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
        """
        Group the changing leaves into runs ``(pack_into, offset, start, stop)``.

        ``values[start:stop]`` (the flat values, see :meth:`pack`) fill one run: scalars next
        to each other pack with one ``struct``, an array with one of its own.
        """
        runs, group, start = [], [], 0
        offsets = [offset for offset, _, _ in self._pieces]

        def close(group, start):
            if not group:
                return start
            fmt, end = '<', group[0].offset
            for leaf in group:
                fmt += 'x' * (leaf.offset - end) + leaf.code
                end = leaf.offset + struct.calcsize('<' + leaf.code)
            runs.append((struct.Struct(fmt).pack_into, 4 + group[0].offset, start,
                         start + len(group)))
            return start + len(group)

        for leaf in self._leaves:
            if leaf.count is not None:
                start = close(group, start)
                group = []
                runs.append((struct.Struct('<' + leaf.struct_format).pack_into, 4 + leaf.offset,
                             start, start + leaf.count))
                start += leaf.count
                continue
            # A field in between (a string, a constant) must keep its bytes: a new run.
            if group and any(group[-1].offset < o < leaf.offset for o in offsets):
                start = close(group, start)
                group = []
            group.append(leaf)
        self.size = close(group, start)
        return tuple(runs)

    def pack(self, values):
        """
        Return the CDR bytes of the template with the changing fields set to ``values``.

        ``values``: a sequence of the changing fields' primitive values, flat, in declaration
        order (an array or a sequence contributes its elements; a nested message its fields),
        e.g. ``(sec, nanosec, x, y, z)`` for ``Vector3Stamped`` with ``('header.stamp',
        'vector')`` changing. :attr:`size` of them.
        """
        self._check_count(values)
        buffer = self.template
        for pack_into, offset, start, stop in self._runs:
            pack_into(buffer, offset, *values[start:stop])
        return bytes(buffer)

    def _check_count(self, values):
        if len(values) != self.size:
            raise ValueError('%d values for a layout of %d (a sequence changed length?)'
                             % (len(values), self.size))

    def values_of(self, message):
        """Return the flat values :meth:`pack` takes, read from ``message`` (of its shape)."""
        values = []
        for leaf in self._leaves:
            value = leaf.get(message)
            if leaf.count is None:
                values.append(value)
            else:
                values.extend(value)
        return values

    def serialize(self, message):
        """Return the CDR bytes of ``message`` (the template's shape, its current values)."""
        return self.pack(self.values_of(message))

    def message_from(self, values):
        """
        Return a copy of the template with the changing fields set to ``values``.

        The copy is as the middleware carries the template (``float`` fields rounded to single
        precision).
        """
        self._check_count(values)
        # Through the middleware, not copy.deepcopy: a copy would keep objects the template
        # shares (the markers' one stamp), and values meant for one field would go into all.
        message = deserialize_message(serialize_message(self._template_message),
                                      type(self._template_message))
        start = 0
        for leaf in self._leaves:
            parent_path, _, name = leaf.path.rpartition('.')
            parent = _getter(parent_path)(message) if parent_path else message
            if leaf.count is None:
                setattr(parent, name, values[start])
                start += 1
            else:
                setattr(parent, name, list(values[start:start + leaf.count]))
                start += leaf.count
        return message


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


def check_layout(layout):
    """
    Return None if ``layout`` packs its values as the middleware serialises them, else why not.

    Every changing value (each element of an array too) gets a value of its own, so a field
    packed in another's place shows; the packed bytes are read back with the middleware's
    deserialiser and compared with the template given those values as the middleware's own
    bytes carry it (a ``float`` field holds a Python float: the wire rounds it to single
    precision).
    """
    if sys.byteorder != 'little':
        return 'a big-endian host'
    values, serial = [], 0
    for leaf in layout._leaves:
        values += [_probe_value(leaf.code, serial + k) for k in range(leaf.count or 1)]
        serial += leaf.count or 1
    message = layout.message_from(values)
    data = serialize_message(message)
    if data[:4] != CDR_LE_HEADER:
        return 'the middleware does not encode plain little-endian CDR'
    carried = deserialize_message(data, type(message))
    if deserialize_message(layout.pack(values), type(message)) != carried:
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
    Return ``send(values)``: queue the publish of ``message`` with ``values`` as packed CDR bytes.

    ``message`` is the template (its strings and sequence lengths are fixed from now on),
    ``changing`` and ``values`` as for :class:`CdrLayout` and :meth:`CdrLayout.pack`.
    ``outbox`` (:class:`~attitude_sim.nodes.outbox.Outbox`) makes the writes when it is
    flushed. When the layout does not check out (:func:`check_layout`: another middleware's
    encoding, a big-endian host), ``send`` queues the template with ``values`` as a message
    object instead (and ``log``, if given, is called once with why).

    Raises
    ------
    UnsupportedLayout
        When ``message`` cannot be laid out at all (a field type this module does not cover).

    """
    layout, packs = _checked_layout(publisher, message, changing, log)
    put, publish = outbox.put, _writer(publisher, packs)
    convert = layout.pack if packs else layout.message_from
    return lambda values: put(publish, convert(values))


def message_sender(publisher, message, changing, outbox, log=None):
    """
    Return ``send(message)``: as :func:`output_sender`, for a message refilled in place.

    ``send`` packs the changing fields read from the message it is given (the template's
    shape), or queues a copy of it when the layout does not check out.
    """
    layout, packs = _checked_layout(publisher, message, changing, log)
    put, publish = outbox.put, _writer(publisher, packs)
    convert = layout.serialize if packs else copy.deepcopy
    return lambda filled: put(publish, convert(filled))


def _writer(publisher, packs):
    """Return what writes the sender's data: bytes (``packs``) or message objects."""
    return bytes_writer(publisher) if packs else publisher.publish


def _checked_layout(publisher, message, changing, log):
    """Return ``(layout, whether it packs as the middleware does)``, logging why not."""
    layout = CdrLayout(message, changing)
    problem = check_layout(layout)
    if problem is not None and log is not None:
        log('publishing %s as a message object: %s' % (publisher.topic_name, problem))
    return layout, problem is None
