# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Reaction wheels, an internal-momentum effector of the attitude model.

Conventions
-----------
- Wheel ``i`` spins about the unit axis ``g_i`` (body axes, fixed in the body); its state is
  its speed ``W_i`` *relative to the body* about ``+g_i`` (right-handed), rad/s.
- The spacecraft inertia ``I`` given to the model is the whole spacecraft with the wheels
  locked (their mass and all their inertia included): what a mass-properties report of the
  assembled spacecraft lists, and independent of which wheels spin. Only the spin inertia
  ``J_i`` turns relative to the body, so the rate equation has ``I - sum J_i g_i g_i^T``.
- Momentum of the wheels relative to the body ``h = sum J_i W_i g_i`` (N m s, body axes); the
  total ``H = I w + h``. Kinetic energy share ``sum J_i W_i (g_i·w + W_i / 2)``.
- Torque on wheel ``i`` about ``g_i``: ``u_i = m_i + f_i`` (N m), the motor torque ``m_i`` (the
  command ``c_i``, clipped to ``+-max_torque``, and zero when the wheel is at or beyond
  ``max_speed`` and the command would speed it further) plus friction
  ``f_i = -viscous W_i - coulomb sign(W_i)``. The body feels ``-u_i g_i``; the wheel's
  relative acceleration is ``dW_i/dt = u_i / J_i - g_i·dw/dt``.
- The command is held over a step (zero-order hold, ``Inputs.wheel_torques``); the speed limit
  and the friction follow the stage's speeds. Coulomb friction switches sign where a wheel
  crosses zero speed: a step across it loses the method's order there, and a wheel held at rest
  by a motor torque below ``coulomb`` creeps around zero by ``coulomb dt / J`` instead of
  sticking (no stiction model).
- Sign convention, for a controller: a positive motor torque accelerates wheel ``i`` about
  ``+g_i`` and the body feels ``-u_i g_i``. With the axis matrix ``G = [g_1 ... g_N]`` (3 x N)
  the motor torques that make the body feel the torque ``T`` are ``u = -pinv(G) T``
  (:meth:`WheelArray.motor_torques`: the smallest ``|u|`` that does it; with fewer than three
  independent axes, the one whose reaction is closest to ``T``).
"""

from dataclasses import dataclass
import math

import numpy as np


def unit_axis(axis):
    """Return ``axis`` (3 finite numbers, not all zero) divided by its norm, as floats."""
    values = tuple(float(v) for v in axis)
    norm = math.sqrt(sum(v * v for v in values))
    if len(values) != 3 or not 0.0 < norm < math.inf:
        raise ValueError('wheel axis must be 3 finite numbers, not all zero: %r' % (axis,))
    return tuple(v / norm for v in values)


@dataclass(frozen=True)
class ReactionWheel:
    """
    One wheel's parameters (validated and the axis normalised on construction).

    Attributes
    ----------
    axis : tuple of 3 float
        Spin direction ``g`` in body axes (normalised), dimensionless.
    spin_inertia : float
        ``J`` about the spin axis, kg m^2 (> 0).
    max_torque : float
        Motor torque limit, N m (> 0).
    max_speed : float
        Speed limit relative to the body, rad/s (> 0).
    viscous_friction : float
        ``viscous`` coefficient, N m s/rad (>= 0).
    coulomb_friction : float
        ``coulomb`` friction torque, N m (>= 0).

    """

    axis: tuple
    spin_inertia: float
    max_torque: float
    max_speed: float
    viscous_friction: float = 0.0
    coulomb_friction: float = 0.0

    def __post_init__(self):
        """Check the values; store the unit axis as floats."""
        object.__setattr__(self, 'axis', unit_axis(self.axis))
        for name in ('spin_inertia', 'max_torque', 'max_speed'):
            value = float(getattr(self, name))
            if not 0.0 < value < math.inf:
                raise ValueError('wheel %s must be positive and finite, got %r' % (name, value))
            object.__setattr__(self, name, value)
        for name in ('viscous_friction', 'coulomb_friction'):
            value = float(getattr(self, name))
            if not 0.0 <= value < math.inf:
                raise ValueError('wheel %s must be >= 0 and finite, got %r' % (name, value))
            object.__setattr__(self, name, value)


# Code generation: the array's per-evaluation kernels are written once per array as straight-line
# Python with each wheel's constants in it (as the integrators write their steps): loops over
# the wheels and the unpacking of per-wheel rows cost more than the arithmetic in CPython. Each
# formula is written here once, as the template its wheels' lines are made from.

# The torque on wheel i (N m about g_i) from its speed s_i and command c_i: the motor torque m_i
# is the command clipped to +-max_torque, cut (x_i) where it would speed the wheel beyond
# max_speed; friction f_i = -viscous s_i - coulomb sign(s_i); u_i = m_i + f_i.
_WHEEL_TORQUE = (
    'm{i} = {limit!r} if c{i} > {limit!r} else {low!r} if c{i} < {low!r} else c{i}',
    'x{i} = m{i} * s{i} > 0.0 and (s{i} >= {top!r} or s{i} <= {bottom!r})',
    'f{i} = {drag!r} * s{i} - ({coulomb!r} if s{i} > 0.0 else {negative_coulomb!r} '
    'if s{i} < 0.0 else 0.0)',
    'u{i} = f{i} if x{i} else m{i} + f{i}',
)


def _names(prefix, count):
    return ', '.join('%s%d' % (prefix, i) for i in range(count))


def _compile(source, name):
    namespace = {}
    exec(compile(source, '<wheel %s>' % name, 'exec'), namespace)  # noqa: S102 - our template
    return namespace[name]


def _momentum_kernel(axes, spins):
    """Make ``momentum(speeds) -> (hx, hy, hz)``: ``sum (J_i W_i) g_i``, wheel by wheel."""
    count = len(axes)
    components = ['0.0 + ' + ' + '.join('(%r * s%d) * %r' % (spin, i, axis[k])
                                        for i, (axis, spin) in enumerate(zip(axes, spins)))
                  for k in range(3)]
    return _compile('def momentum(speeds):\n    %s, = speeds\n    return (%s)\n'
                    % (_names('s', count), ', '.join(components)), 'momentum')


def _torque_lines(wheels, axes):
    """Write the lines of every wheel's ``u_i`` and the body's ``-sum u_i g_i`` (``tx``...)."""
    lines = []
    for i, wheel in enumerate(wheels):
        lines += [line.format(i=i, limit=wheel.max_torque, low=-wheel.max_torque,
                              top=wheel.max_speed, bottom=-wheel.max_speed,
                              drag=-wheel.viscous_friction, coulomb=wheel.coulomb_friction,
                              negative_coulomb=-wheel.coulomb_friction)
                  for line in _WHEEL_TORQUE]
    for k, name in enumerate(('tx', 'ty', 'tz')):
        terms = ' - '.join('u%d * %r' % (i, axis[k]) for i, axis in enumerate(axes))
        lines.append('%s = 0.0 - %s' % (name, terms))
    return lines


def _torque_kernels(wheels, axes):
    """Make ``exchange(t, speeds, inputs)`` and ``applied_torques(speeds, commands)``."""
    count = len(wheels)
    body = '\n'.join('    ' + line for line in _torque_lines(wheels, axes))
    unpack = '    %s, = speeds\n    %s, = commands\n' % (_names('s', count), _names('c', count))
    exchange = _compile(
        'def exchange(t, speeds, inputs):\n    commands = inputs.wheel_torques\n%s%s\n'
        '    return tx, ty, tz, (%s,)\n' % (unpack, body, _names('u', count)), 'exchange')
    applied = _compile(
        'def applied_torques(speeds, commands):\n%s%s\n    return (%s,), (%s,), (tx, ty, tz)\n'
        % (unpack, body, _names('u', count), _names('x', count)), 'applied_torques')
    return exchange, applied


def _rates_kernel(axes, spins):
    """Make ``rates(speeds, torques, ax, ay, az)``: ``dW_i/dt = u_i / J_i - g_i·dw/dt``."""
    terms = ['u%d * %r - (%r * ax + %r * ay + %r * az)' % ((i, 1.0 / spin) + axis)
             for i, (axis, spin) in enumerate(zip(axes, spins))]
    return _compile('def rates(speeds, torques, ax, ay, az):\n    %s, = torques\n'
                    '    return (%s,)\n' % (_names('u', len(axes)), ', '.join(terms)), 'rates')


class WheelArray:
    """
    The geometry of a wheel array: spin axes and inertias, momentum and torque allocation.

    What a controller knows of the wheels (:class:`ReactionWheels` adds the motors' limits and
    friction for the plant).

    Parameters
    ----------
    axes : sequence of 3-sequences of float
        Spin axis ``g_i`` of each wheel, body axes (normalised here), dimensionless.
    spin_inertias : sequence of float
        ``J_i`` about each axis, kg m^2 (> 0).

    Attributes
    ----------
    axes : tuple of tuple of 3 float
        The unit axes.
    spin_inertias : tuple of float
    size : int
        ``N``, the number of wheels.
    axis_matrix : ndarray, shape (3, N)
        ``G``, column ``i`` = ``g_i``.
    free_inertia : ndarray, shape (3, 3)
        ``sum J_i g_i g_i^T``, kg m^2: the part of the spacecraft's inertia that turns relative
        to the body.
    momentum : callable
        ``momentum(speeds) -> (hx, hy, hz)``: ``h = sum J_i W_i g_i``, N m s, body axes, from
        the speeds ``W_i`` relative to the body (rad/s; floats or numpy columns).

    """

    def __init__(self, axes, spin_inertias):
        self.axes = tuple(unit_axis(axis) for axis in axes)
        self.spin_inertias = tuple(float(v) for v in spin_inertias)
        if not self.axes or len(self.axes) != len(self.spin_inertias):
            raise ValueError('a wheel array needs one spin inertia per axis and at least one '
                             'wheel, got %d axes and %d inertias'
                             % (len(self.axes), len(self.spin_inertias)))
        if not all(0.0 < v < math.inf for v in self.spin_inertias):
            raise ValueError('wheel spin_inertia must be positive and finite, got %r'
                             % (self.spin_inertias,))
        self.size = len(self.axes)
        self.axis_matrix = np.array(self.axes).T
        self.axis_matrix.setflags(write=False)
        self.free_inertia = sum((spin * np.outer(axis, axis)
                                 for axis, spin in zip(self.axes, self.spin_inertias)),
                                np.zeros((3, 3)))
        self._allocation = np.linalg.pinv(self.axis_matrix)  # (N, 3)
        self.momentum = _momentum_kernel(self.axes, self.spin_inertias)

    def motor_torques(self, body_torque):
        """
        Return the motor torques ``u = -pinv(G) T`` (N m, one per wheel) for a body torque.

        ``T`` (N m, body axes) is what the body is to feel: the reaction ``-G u`` equals it
        when the axes span the three body axes (``u`` then has the smallest norm that does
        it), else it is the nearest reachable torque.
        """
        allocated = self._allocation @ np.asarray(body_torque, dtype=float)
        return tuple(0.0 - float(v) for v in allocated)

    def __repr__(self):
        """Return ``WheelArray(axes, spin_inertias)``."""
        return 'WheelArray(%r, %r)' % (self.axes, self.spin_inertias)


class ReactionWheels(WheelArray):
    """
    The wheel array as an effector: ``size`` speeds after the body rates, in wheel order.

    Parameters
    ----------
    wheels : sequence of ReactionWheel

    Attributes
    ----------
    applied_torques : callable
        ``applied_torques(speeds, commands) -> (torques, speed_limited, body_torque)``: the
        torque on each wheel ``u_i = m_i + f_i`` (N m about ``g_i``) from the speeds ``W_i``
        (rad/s) and the commanded motor torques ``c_i`` (N m), whether the speed limit cut the
        motor torque (per wheel), and ``-sum u_i g_i`` (N m, body axes: what the body feels).
    exchange : callable
        ``exchange(t, speeds, inputs) -> (tx, ty, tz, torques)``: the same for the held
        ``inputs.wheel_torques``, for the model.
    rates : callable
        ``rates(speeds, torques, ax, ay, az)``: ``dW_i/dt = u_i / J_i - g_i·dw/dt``, rad/s^2.

    """

    def __init__(self, wheels):
        self.wheels = tuple(wheels)
        if not self.wheels:
            raise ValueError('a reaction wheel array needs at least one wheel')
        super().__init__([wheel.axis for wheel in self.wheels],
                         [wheel.spin_inertia for wheel in self.wheels])
        # Every formula of the array with the array's axes (the wheels' own, normalised once
        # more, may differ from them in the last bit).
        self.exchange, self.applied_torques = _torque_kernels(self.wheels, self.axes)
        self.rates = _rates_kernel(self.axes, self.spin_inertias)

    def saturated(self, commands):
        """Return, per wheel, whether ``|c_i| > max_torque``."""
        return tuple(abs(command) > wheel.max_torque
                     for wheel, command in zip(self.wheels, commands))

    def energy(self, w, speeds):
        """Return the wheels' kinetic-energy share ``sum J_i W_i (g_i·w + W_i / 2)``, J."""
        wx, wy, wz = w
        energy = 0.0
        for (gx, gy, gz), spin, speed in zip(self.axes, self.spin_inertias, speeds):
            energy = energy + spin * speed * (gx * wx + gy * wy + gz * wz + 0.5 * speed)
        return energy

    def __repr__(self):
        """Return ``ReactionWheels((ReactionWheel(...), ...))``."""
        return 'ReactionWheels(%r)' % (self.wheels,)
