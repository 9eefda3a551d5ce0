# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Node parameters as data: one spec table shape for every node, one helper that declares them.

A node lists its parameters as :class:`ParameterSpec` rows (name, kind, default, description
with units, range, read-only) and hands them to :class:`DeclaredParameters`, which

- declares each with a ``ParameterDescriptor`` whose ``additional_constraints`` is the same range
  text the refusals quote, so ``ros2 param describe`` shows what is accepted (no rclpy
  ``floating_point_range``: rclpy would check it before the node's validator and refuse with its
  own text, and it cannot express an open bound or "0, or in [a, b]");
- validates every value with the spec, at start-up and at run time, in one on-set callback
  registered before the declarations; a start-up refusal raises :class:`ParameterError`, whose
  ``str()`` is the one line ``parameter 'name': reason`` that the executables print (exit 2);
- runs a node's combination check (parameters that must agree) on the full set of values;
- calls the node back with each accepted run-time change, already in canonical form.

Numbers are accepted as int or float wherever a double is expected (YAML ``publish_rate: 100``);
``ros2 param get`` still shows the type that was given. A parameter without a default is "not
given" until set; a ``ros2 param dump`` writes it as ``null``, which rcl's YAML parser reads back
as the string ``'null'``: that means "not given" too, and the parameter stays unset. An array
whose default is empty (``[]``: "none", e.g. no reaction wheels) reads an empty array given in
YAML or with ``-p name:=[]`` (rcl passes it on as not set) as the empty array.
"""

from dataclasses import dataclass
import math

from rcl_interfaces.msg import ParameterDescriptor, SetParametersResult
from rclpy.exceptions import InvalidParameterValueException

# What a dumped ``null`` reloads as.
_DUMPED_NULLS = ('null', 'Null', 'NULL', '~')
_KINDS = ('double', 'doubles', 'integer', 'bool', 'string', 'strings')


class ParameterError(ValueError):
    """A parameter value that cannot be used: ``str()`` is one line naming it and why."""

    def __init__(self, name, reason):
        super().__init__(f"parameter '{name}': {reason}")
        self.name = name
        self.reason = reason


def is_dumped_null(value):
    """Return True for what a dumped ``null`` reloads as (the string ``'null'``, ``'~'``)."""
    return type(value) is str and value in _DUMPED_NULLS


def _yaml_hint(value):
    """Say why a number arrived as text: YAML 1.1 reads ``1e-3`` (no point) as a string."""
    if not isinstance(value, str) or 'e' not in value.lower() or '.' in value:
        return ''
    try:
        float(value)
    except ValueError:
        return ''
    return ' (YAML reads an exponent without a decimal point as text: write e.g. 1.0e-3)'


def _number(value):
    return f'{value:g}'


@dataclass(frozen=True)
class Range:
    """
    Accepted values of a number: ``[low, high]``, optionally open at ``low``, optionally 0 too.

    ``zero_too`` accepts 0 outside the range (a switch value such as "0 = as fast as possible").
    """

    low: float
    high: float
    low_open: bool = False
    zero_too: bool = False

    def text(self):
        """Return the range as users read it, e.g. ``(0, 10000]`` or ``0, or [0.001, 10000]``."""
        interval = f'{"(" if self.low_open else "["}{_number(self.low)}, {_number(self.high)}]'
        return f'0, or {interval}' if self.zero_too else interval

    def contains(self, value):
        """Return True when ``value`` is accepted (NaN never is)."""
        if self.zero_too and value == 0:
            return True
        above_low = value > self.low if self.low_open else value >= self.low
        return above_low and value <= self.high


@dataclass(frozen=True)
class ParameterSpec:
    """
    One parameter of a node.

    Attributes
    ----------
    name : str
    kind : str
        ``'double'``, ``'doubles'`` (a list of numbers), ``'integer'``, ``'bool'``, ``'string'``
        or ``'strings'``.
    default : object
        The value when none is given; None means "not given" (the node decides what that means).
    description : str
        What it is, with units (shown by ``ros2 param describe``).
    bounds : Range, optional
        For ``'double'`` and ``'integer'``: the accepted values; for ``'doubles'``: the accepted
        values of each element.
    lengths : tuple of int, optional
        For ``'doubles'``: the accepted counts (empty: any).
    choices : tuple of str, optional
        For ``'string'``: the accepted values (empty: any string).
    integers_as_strings : bool
        For ``'string'``: accept an integer as its decimal text (``-p sequence:=313`` arrives
        as the integer 313).
    check : callable, optional
        ``check(value) -> value`` on the canonical value: further checks (raise ValueError with
        the reason) and the final canonical form.
    read_only : bool
        Fixed once the node runs.

    """

    name: str
    kind: str
    default: object
    description: str
    bounds: Range = None
    lengths: tuple = ()
    choices: tuple = ()
    check: object = None
    read_only: bool = True
    integers_as_strings: bool = False

    def __post_init__(self):
        """Refuse a malformed spec at import."""
        if self.kind not in _KINDS:
            raise ValueError(f'{self.name}: unknown parameter kind {self.kind!r}')

    def constraints(self):
        """Return the text ``ros2 param describe`` shows as the constraints."""
        parts = []
        if self.bounds is not None:
            parts.append(('each in ' if self.kind == 'doubles' else '') + self.bounds.text())
        if self.lengths:
            parts.append(' or '.join(str(n) for n in self.lengths) + ' values')
        if self.choices:
            parts.append('one of ' + ', '.join(self.choices))
        if self.default is None:
            parts.append('optional')
        return '; '.join(parts)

    def descriptor(self):
        """Return the ``ParameterDescriptor`` to declare this parameter with."""
        return ParameterDescriptor(
            name=self.name, description=self.description, read_only=self.read_only,
            additional_constraints=self.constraints(),
            # Doubles accept YAML integers, and "not given" has no type: both need dynamic
            # typing; the spec checks the type itself.
            dynamic_typing=self.kind in ('double', 'doubles') or self.default is None or
            self.integers_as_strings or self.is_empty_array())

    def is_empty_array(self):
        """Return True for an array whose default is empty ("none"; rclpy infers no type)."""
        return self.kind in ('doubles', 'strings') and self.default == []

    def validate(self, value):
        """
        Return ``value`` in canonical form (floats for numbers, lists for arrays), else raise.

        None (or a dumped ``null``) is accepted only for a parameter without a default, and
        means the empty array for an array whose default is empty.
        """
        if self.is_empty_array() and (value is None or is_dumped_null(value)):
            return []
        if value is None or (self.default is None and is_dumped_null(value)):
            if self.default is not None:
                raise ParameterError(self.name, 'a value is required')
            return None
        try:
            value = getattr(self, '_' + self.kind)(value)
            return self.check(value) if self.check is not None else value
        except ParameterError:
            raise
        except (TypeError, ValueError, ArithmeticError) as error:
            raise ParameterError(self.name, str(error)) from None

    def _in_range(self, number):
        if self.bounds is not None and not self.bounds.contains(number):
            raise ValueError(f'{number:g} is outside {self.bounds.text()}')
        return number

    def _double(self, value):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f'expected a number, got {value!r}' + _yaml_hint(value))
        number = float(value)
        if not math.isfinite(number):
            raise ValueError(f'must be finite, got {number}')
        return self._in_range(number)

    def _integer(self, value):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f'expected an integer, got {value!r}')
        return self._in_range(value)

    def _doubles(self, value):
        counts = ' or '.join(str(n) for n in self.lengths) or 'some'
        if isinstance(value, (str, bytes, bool)) or not hasattr(value, '__len__'):
            raise ValueError(f'expected a list of {counts} numbers, got {value!r}')
        if any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
            raise ValueError(f'expected a list of {counts} numbers, got {list(value)!r}')
        numbers = [float(v) for v in value]
        if self.lengths and len(numbers) not in self.lengths:
            raise ValueError(f'expected {counts} values, got {len(numbers)}')
        if not all(math.isfinite(v) for v in numbers):
            raise ValueError(f'values must be finite, got {numbers}')
        for index, number in enumerate(numbers):
            if self.bounds is not None and not self.bounds.contains(number):
                raise ValueError(f'value {index} ({number:g}) is outside {self.bounds.text()}')
        return numbers

    def _bool(self, value):
        if not isinstance(value, bool):
            raise ValueError(f'expected true or false, got {value!r}')
        return value

    def _string(self, value):
        if self.integers_as_strings and type(value) is int:
            value = str(value)
        if self.choices and (not isinstance(value, str) or value not in self.choices):
            raise ValueError(f'{value!r} is not one of {", ".join(self.choices)}')
        if not isinstance(value, str):
            raise ValueError(f'expected a string, got {value!r}')
        return value

    def _strings(self, value):
        if isinstance(value, str) or not hasattr(value, '__len__') or \
                not all(isinstance(v, str) for v in value):
            raise ValueError(f'expected a list of strings, got {value!r}')
        unknown = [v for v in value if self.choices and v not in self.choices]
        if unknown:
            raise ValueError(f'unknown {", ".join(map(repr, unknown))}; choose from '
                             f'{", ".join(self.choices)}')
        return list(value)


class DeclaredParameters:
    """
    A node's parameters: declared from specs, validated at start-up and at run time.

    Parameters
    ----------
    node : rclpy.node.Node
        The node to declare them on (in its ``__init__``).
    specs : sequence of ParameterSpec
        The node's parameters; names not among them pass the validator unchanged.
    combination : callable, optional
        ``combination(values)`` with the dict of every canonical value: raise
        :class:`ParameterError` when values that must agree do not. Run at start-up once all are
        declared, and at run time on the current values updated by the change.
    on_change : callable, optional
        ``on_change(changes)`` with the dict of accepted run-time changes (canonical values),
        after rclpy has stored them.

    Attributes
    ----------
    values : dict
        Name -> canonical value, kept current.

    Raises
    ------
    ParameterError
        From the constructor, for the first start-up value refused.

    """

    def __init__(self, node, specs, combination=None, on_change=None):
        self._specs = {spec.name: spec for spec in specs}
        self._combination = combination
        self._on_change = on_change
        self._refusal = None
        self.values = {}
        node.add_on_set_parameters_callback(self._validate)
        for spec in specs:
            self.values[spec.name] = self._declare(node, spec)
        if combination is not None:
            combination(dict(self.values))
        node.add_post_set_parameters_callback(self._changed)

    def _declare(self, node, spec):
        # A dumped null among the overrides (rcl reads it back as the string 'null') is declared
        # ignoring the override, so the parameter stays unset. So is a dumped empty array: rcl
        # reads `[]` as "not set", which would be dumped as null the next time and come back as
        # 'null'; the declared default (the empty array) stands instead. rclpy 7.1 has no public
        # read of the overrides, and a read-only parameter cannot be undeclared and declared again.
        override = getattr(node, '_parameter_overrides', {}).get(spec.name)
        ignore = override is not None and (spec.default is None or spec.is_empty_array()) and \
            (override.value is None or is_dumped_null(override.value))
        try:
            (parameter,) = node.declare_parameters(
                '', [(spec.name, spec.default, spec.descriptor())], ignore_override=ignore)
        except InvalidParameterValueException:
            # rclpy wraps the validator's reason in boilerplate; the reason alone is the line.
            raise self._refusal from None
        return spec.validate(parameter.value)

    def _validate(self, parameters):
        try:
            changes = {p.name: self._specs[p.name].validate(p.value)
                       for p in parameters if p.name in self._specs}
            if changes and self._combination is not None and \
                    self._specs.keys() <= self.values.keys():
                self._combination({**self.values, **changes})
        except ParameterError as error:
            self._refusal = error
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _changed(self, parameters):
        # Registered after the declarations: only run-time changes arrive here.
        changes = {p.name: self._specs[p.name].validate(p.value)
                   for p in parameters if p.name in self._specs}
        self.values.update(changes)
        if changes and self._on_change is not None:
            self._on_change(changes)
