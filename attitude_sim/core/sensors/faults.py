# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Fault injection: stuck output, bias step and dropout, each over an interval of simulation time.

A :class:`Fault` acts on every sample instant ``t`` (integer ns) with
``start_ns <= t < end_ns`` (``end_ns`` None: for ever), so it begins and ends exactly at the
configured times: the first sample affected is the first instant at or after ``start_ns``, the
first one free again the first instant at or after ``end_ns``.

Kinds, and what the sensor outputs while one is active:

- ``dropout``: nothing.
- ``stuck``: the last value the sensor output before (held, with the current stamp and the
  current covariance: the output electronics froze, the sensor does not know). Before the
  sensor has output anything there is nothing to hold: nothing.
- ``bias_step``: the measurement plus ``bias`` (3 floats, in the sensor's output frame and
  units: rad/s for the gyro, T for the magnetometer, a rotation vector in rad for the star
  tracker and the sun sensor, see each model). Overlapping bias steps add up.

Precedence when several apply: dropout, then stuck, then the sensor's own outages (eclipse, Sun
in the exclusion cone, out of the field of view), then the measurement with its bias steps.
Noise is drawn at every instant whatever the faults (see :mod:`.noise`), so a fault changes no
later noise.
"""

import math
from typing import NamedTuple, Optional

#: The fault kinds, in precedence order.
FAULT_KINDS = ('dropout', 'stuck', 'bias_step')

_NO_BIAS = (0.0, 0.0, 0.0)
_FOREVER = 2 ** 63


class Fault(NamedTuple):
    """
    One injected fault; build it with :func:`dropout`, :func:`stuck` or :func:`bias_step`.

    Attributes
    ----------
    kind : str
        One of :data:`FAULT_KINDS`.
    start_ns : int
        First instant affected: every sample at or after it (ns of simulation time, >= 0).
    end_ns : int or None
        First instant no longer affected (> ``start_ns``); None: until the end of the run.
    bias : tuple of 3 float
        ``bias_step`` only: added to the measurement, in the sensor's output frame and units.

    """

    kind: str
    start_ns: int
    end_ns: Optional[int] = None
    bias: tuple = _NO_BIAS

    def active_at(self, time_ns):
        """Say whether the fault acts on the sample at ``time_ns``."""
        return self.start_ns <= time_ns and (self.end_ns is None or time_ns < self.end_ns)


def _interval(start_ns, end_ns):
    if isinstance(start_ns, bool) or not isinstance(start_ns, int) or start_ns < 0:
        raise ValueError(f'fault start_ns must be an integer >= 0 (ns); got {start_ns!r}')
    if end_ns is not None and (isinstance(end_ns, bool) or not isinstance(end_ns, int)
                               or end_ns <= start_ns):
        raise ValueError(f'fault end_ns must be None or an integer > start_ns = {start_ns} '
                         f'(ns); got {end_ns!r}')
    return start_ns, end_ns


def dropout(start_ns, end_ns=None):
    """Return a fault: no output on ``[start_ns, end_ns)`` (ns of simulation time)."""
    return Fault('dropout', *_interval(start_ns, end_ns))


def stuck(start_ns, end_ns=None):
    """Return a fault: the last value output before is held on ``[start_ns, end_ns)``."""
    return Fault('stuck', *_interval(start_ns, end_ns))


def bias_step(bias, start_ns, end_ns=None):
    """Return a fault: ``bias`` (3 floats, output frame and units) added on ``[start, end)``."""
    values = tuple(float(v) for v in bias)
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise ValueError(f'fault bias must be 3 finite numbers; got {bias!r}')
    return Fault('bias_step', *_interval(start_ns, end_ns), values)


def checked_fault(fault):
    """Return ``fault`` re-validated (a Fault or a tuple of its fields), else raise ValueError."""
    kind, start_ns, end_ns, bias = Fault(*fault)
    if kind == 'bias_step':
        return bias_step(bias, start_ns, end_ns)
    if kind == 'dropout':
        return dropout(start_ns, end_ns)
    if kind == 'stuck':
        return stuck(start_ns, end_ns)
    raise ValueError(f'fault kind must be one of {", ".join(FAULT_KINDS)}; got {kind!r}')


class FaultState(NamedTuple):
    """What the active faults do to one sample (see the module's precedence)."""

    dropout: bool
    stuck: bool
    bias: Optional[tuple]
    kinds: tuple


#: No fault active.
NO_FAULT = FaultState(False, False, None, ())


def fault_state(faults, time_ns):
    """
    Combine the faults active at ``time_ns`` into one :class:`FaultState`.

    Returns
    -------
    state : FaultState
    start_ns, end_ns : int
        The state holds for every ``t`` with ``start_ns <= t < end_ns`` (the neighbouring
        fault boundaries; ``end_ns`` may be a large sentinel), so a caller need not look again
        before ``end_ns``.

    """
    ends = {f.end_ns for f in faults if f.end_ns is not None}
    boundaries = sorted({f.start_ns for f in faults} | ends)
    start_ns = max((b for b in boundaries if b <= time_ns), default=-1)
    end_ns = min((b for b in boundaries if b > time_ns), default=_FOREVER)
    active = [fault for fault in faults if fault.active_at(time_ns)]
    if not active:
        return NO_FAULT, start_ns, end_ns
    biases = [fault.bias for fault in active if fault.kind == 'bias_step']
    bias = tuple(math.fsum(axis) for axis in zip(*biases)) if biases else None
    kinds = tuple(kind for kind in FAULT_KINDS if any(f.kind == kind for f in active))
    return FaultState('dropout' in kinds, 'stuck' in kinds, bias, kinds), start_ns, end_ns


__all__ = ['FAULT_KINDS', 'Fault', 'FaultState', 'NO_FAULT', 'bias_step', 'checked_fault',
           'dropout', 'fault_state', 'stuck']
