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

    def momentum(self, speeds):
        """Return ``h = sum J_i W_i g_i``, N m s, body axes (floats or numpy columns)."""
        hx = hy = hz = 0.0
        for (gx, gy, gz), spin, speed in zip(self.axes, self.spin_inertias, speeds):
            along = spin * speed
            hx, hy, hz = hx + along * gx, hy + along * gy, hz + along * gz
        return hx, hy, hz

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

    """

    def __init__(self, wheels):
        self.wheels = tuple(wheels)
        if not self.wheels:
            raise ValueError('a reaction wheel array needs at least one wheel')
        super().__init__([wheel.axis for wheel in self.wheels],
                         [wheel.spin_inertia for wheel in self.wheels])
        # One flat row per wheel, with the array's axes (the wheels' own, normalised once more,
        # may differ from them in the last bit): full unpacking in the loops below (a starred
        # target would build a list per wheel per evaluation).
        self._rows = tuple(
            axis + (1.0 / wheel.spin_inertia, wheel.max_torque, wheel.max_speed,
                    wheel.viscous_friction, wheel.coulomb_friction)
            for axis, wheel in zip(self.axes, self.wheels))

    def applied_torques(self, speeds, commands):
        """
        Return the torque on each wheel ``u_i = m_i + f_i`` and where the speed limit cut it.

        The motor torque ``m_i`` is the command clipped to +-``max_torque``, cut where it would
        speed the wheel beyond ``max_speed``; friction ``f_i = -viscous W_i - coulomb
        sign(W_i)``.

        Parameters
        ----------
        speeds : sequence of float
            ``W_i``, rad/s, relative to the body.
        commands : sequence of float
            Commanded motor torques ``c_i``, N m.

        Returns
        -------
        torques : tuple of float
            ``u_i``, N m, about ``g_i``.
        speed_limited : tuple of bool
            The motor torque was cut at the speed limit.
        body_torque : tuple of 3 float
            ``-sum u_i g_i``, N m, body axes: what the body feels.

        """
        torques, speed_limited = [], []
        tx = ty = tz = 0.0
        for (gx, gy, gz, _, limit, top, viscous, coulomb), speed, command in zip(
                self._rows, speeds, commands):
            motor = limit if command > limit else -limit if command < -limit else command
            cut = motor * speed > 0.0 and (speed >= top or speed <= -top)
            friction = -viscous * speed - (
                coulomb if speed > 0.0 else -coulomb if speed < 0.0 else 0.0)
            torque = friction if cut else motor + friction
            torques.append(torque)
            speed_limited.append(cut)
            tx, ty, tz = tx - torque * gx, ty - torque * gy, tz - torque * gz
        return tuple(torques), tuple(speed_limited), (tx, ty, tz)

    def exchange(self, t, speeds, inputs):
        """Return the torque on the body ``-sum u_i g_i`` (N m) and the ``u_i``."""
        torques, _, (tx, ty, tz) = self.applied_torques(speeds, inputs.wheel_torques)
        return tx, ty, tz, torques

    def rates(self, speeds, torques, ax, ay, az):
        """Return ``dW_i/dt = u_i / J_i - g_i·dw/dt``, rad/s^2."""
        return tuple(torque * inverse - (gx * ax + gy * ay + gz * az)
                     for (gx, gy, gz, inverse, _, _, _, _), torque in zip(self._rows, torques))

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
