# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
A reference attitude controller: quaternion-feedback PD with gyroscopic compensation.

No ROS here: ``slew_controller`` feeds it the plant's states and publishes what it returns, and
the tests close the loop around :class:`attitude_sim.core.simulator.AttitudeSimulator` directly.

Conventions (``docs/interface.md``): quaternions ``(x, y, z, w)``, Hamilton product, ``q`` = body
orientation in the inertial frame (``v_I = R(q) v_B``); body rates ``omega`` and torques in body
axes; SI units (rad, rad/s, N m, kg m^2).

The law
-------
With the target attitude ``q_t`` and the error quaternion ``dq = q_t^* ⊗ q`` (the body's
orientation relative to the target frame; its vector part is along the error axis, the same in
body and target axes)::

    e = 2 sign(dq_w) dq_vec                      # rad, body axes; = the rotation vector for
                                                 # small errors, |e| <= 2 for large ones
    u = -Kp e - Kd omega + omega x (I omega)     # N m, body axes
    u_i = clip(u_i, -max_torque, max_torque)     # per axis, when max_torque > 0

``sign(dq_w)`` picks the shorter of the two rotations to the target (``q`` and ``-q`` are the
same attitude), so the controller never takes the long way round. The last term cancels the
gyroscopic torque of Euler's equations ``I dw/dt = u - omega x (I omega)``; without saturation the
closed loop is then, to first order in the error, ``de/dt = omega`` and

    I (d2e/dt2 + 2 zeta wn de/dt + wn^2 e) = 0   with   Kp = wn^2 I,  Kd = 2 zeta wn I,

the full 3x3 inertia tensor ``I`` (so the three axes decouple even when the body axes are not
principal axes; for a diagonal tensor this is ``Kp_i = I_i wn^2``, ``Kd_i = 2 zeta wn I_i``).
Every axis then behaves as a second-order system of natural frequency ``wn`` (rad/s) and
damping ratio ``zeta``, and the settling time to a fraction ``f`` of the initial error is about
``-ln(f) / (zeta wn)`` once the torque is no longer saturated.

With reaction wheels (``wheels``, a :class:`~attitude_sim.core.wheels.WheelArray`) the body
feels ``-G u`` from the motor torques ``u`` and Euler's equations become
``(I - L) dw/dt = -G u - omega x (I omega + h)`` (``I`` the inertia with the wheels locked,
``L = sum J g g^T`` the part that spins with them, ``h = sum J W g`` the wheels' momentum
relative to the body, from their speeds ``W``). The same law then runs with the gains of the
rate inertia ``I - L`` and the whole momentum in the gyroscopic term,

    T = -Kp e - Kd omega + omega x (I omega + h),   Kp = wn^2 (I - L),  Kd = 2 zeta wn (I - L)

(``T`` saturated per axis), and the wheels are commanded ``u = -pinv(G) T``
(:meth:`~attitude_sim.core.wheels.WheelArray.motor_torques`), so that the body feels ``T`` and
the closed loop is the one above. Wheel friction and the wheels' own torque and speed limits act
on top, as disturbances the feedback corrects.

Saturation is what makes large slews slow: while a component is clipped the decoupling is lost
and the slew is no longer about the eigen-axis, but the D term still dissipates energy, so the
loop converges. A command delay ``tau`` (a controller running behind the plant) costs phase
``wn tau`` near crossover: with ``zeta = 1`` the delay margin is about ``0.65 / wn`` s.
"""

import math

from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.rotations import (quaternion_conjugate, quaternion_multiply,
                                         quaternion_normalize)
import numpy as np


def pd_gains(inertia, natural_frequency, damping_ratio):
    """
    Return the PD gains ``(Kp, Kd)`` for a closed loop of the given frequency and damping.

    Parameters
    ----------
    inertia : attitude_sim.core.dynamics.Inertia, sequence of float or ndarray
        Body inertia (3 principal moments or 9 row-major values), kg m^2; a ``(3, 3)`` ndarray
        is used as it is (e.g. the rate inertia ``I - L`` with wheels, positive definite).
    natural_frequency : float
        ``wn`` > 0, rad/s.
    damping_ratio : float
        ``zeta`` > 0 (1 = critically damped).

    Returns
    -------
    tuple of ndarray, shape (3, 3)
        ``Kp = wn^2 I`` in N m/rad and ``Kd = 2 zeta wn I`` in N m s/rad.

    """
    if not natural_frequency > 0.0 or not damping_ratio > 0.0:
        raise ValueError('natural_frequency and damping_ratio must be positive')
    tensor = inertia if isinstance(inertia, np.ndarray) and inertia.shape == (3, 3) else \
        _as_inertia(inertia).tensor
    return (natural_frequency ** 2 * tensor, 2.0 * damping_ratio * natural_frequency * tensor)


def attitude_error(target_quaternion, quaternion):
    """
    Return the error rotation vector from the target to the attitude, body axes.

    Parameters
    ----------
    target_quaternion, quaternion : sequence of 4 float
        ``(x, y, z, w)``, unit norm.

    Returns
    -------
    ndarray, shape (3,)
        ``phi * a``, rad: the eigen-axis ``a`` and angle ``phi`` in [0, pi] of the shorter
        rotation taking the target frame onto the body frame; its norm is the pointing error.

    """
    dq = _shorter(quaternion_multiply(quaternion_conjugate(target_quaternion), quaternion))
    sine = math.sqrt(float(dq[0] ** 2 + dq[1] ** 2 + dq[2] ** 2))
    if sine == 0.0:
        return np.zeros(3)
    return (2.0 * math.atan2(sine, float(dq[3])) / sine) * np.asarray(dq[:3], dtype=float)


class SlewController:
    """
    Quaternion-feedback PD with gyroscopic compensation and per-axis torque saturation.

    Parameters
    ----------
    inertia : attitude_sim.core.dynamics.Inertia or sequence of float
        Body inertia in body axes, kg m^2 (the plant's ``inertia`` parameter).
    target_quaternion : sequence of 4 float
        Target attitude ``(x, y, z, w)``; normalised.
    natural_frequency : float
        Closed-loop ``wn``, rad/s.
    damping_ratio : float
        Closed-loop ``zeta``.
    max_torque : float
        Per-axis saturation, N m; 0 = none.
    wheels : attitude_sim.core.wheels.WheelArray, optional
        Reaction wheels to command (:meth:`wheel_torques`); the gains then use ``I - L`` and
        the gyroscopic term the wheels' momentum (see the module docstring).

    Examples
    --------
    >>> controller = SlewController([0.185, 0.144, 0.061], (0.0, 0.0, 0.0, 1.0), 0.1, 1.0,
    ...                             max_torque=0.002)
    >>> controller.torque((0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0))
    (0.0, 0.0, 0.0)

    """

    def __init__(self, inertia, target_quaternion, natural_frequency, damping_ratio,
                 max_torque=0.0, wheels=None):
        self._inertia = _as_inertia(inertia)
        self._wheels = wheels
        # The gains act through dw/dt, whose inertia excludes what spins with the wheels.
        self._gain_inertia = self._inertia if wheels is None else \
            self._inertia.tensor - wheels.free_inertia
        self.set_target(target_quaternion)
        self.set_gains(natural_frequency, damping_ratio)
        self.set_max_torque(max_torque)

    @property
    def target_quaternion(self):
        """Return the target attitude ``(x, y, z, w)``, unit norm."""
        return self._target

    def set_target(self, target_quaternion):
        """Slew to ``target_quaternion`` ``(x, y, z, w)`` from now on (normalised)."""
        self._target = tuple(float(v) for v in quaternion_normalize(target_quaternion))

    def set_gains(self, natural_frequency, damping_ratio):
        """Use the gains of :func:`pd_gains` for ``wn`` (rad/s) and ``zeta``."""
        self._kp, self._kd = pd_gains(self._gain_inertia, natural_frequency, damping_ratio)

    def set_max_torque(self, max_torque):
        """Clip each torque component to +-``max_torque`` N m; 0 = no saturation."""
        if not max_torque >= 0.0:
            raise ValueError('max_torque must be >= 0')
        self._max_torque = float(max_torque)

    def error(self, quaternion):
        """Return the error rotation vector, rad, body axes (see :func:`attitude_error`)."""
        return attitude_error(self._target, quaternion)

    def torque(self, quaternion, body_rates, wheel_speeds=None):
        """
        Return the torque command for one state.

        Parameters
        ----------
        quaternion : sequence of 4 float
            Current attitude ``(x, y, z, w)``.
        body_rates : sequence of 3 float
            Current ``omega``, rad/s, body axes.
        wheel_speeds : sequence of float, optional
            With ``wheels``: their speeds relative to the body, rad/s, in the array's order.

        Returns
        -------
        tuple of 3 float
            Torque in body axes, N m, after saturation: the torque the body is to feel.

        """
        dq = _shorter(quaternion_multiply(quaternion_conjugate(self._target), quaternion))
        error = 2.0 * np.asarray(dq[:3], dtype=float)
        omega = np.asarray(body_rates, dtype=float)
        momentum = self._inertia.tensor @ omega
        if self._wheels is not None:
            momentum = momentum + self._wheels.momentum(wheel_speeds)
        gyroscopic = np.cross(omega, momentum)
        command = -self._kp @ error - self._kd @ omega + gyroscopic
        if self._max_torque > 0.0:
            command = np.clip(command, -self._max_torque, self._max_torque)
        # Plain floats: an exact zero stays 0.0 (never -0.0) for the message and the doctest.
        return tuple(float(v) + 0.0 for v in command)

    def wheel_torques(self, quaternion, body_rates, wheel_speeds):
        """
        Return the wheels' motor torque commands for one state, N m, in the array's order.

        ``u = -pinv(G) T`` with ``T`` = :meth:`torque` (the body feels ``T``). Requires
        ``wheels``.
        """
        if self._wheels is None:
            raise ValueError('this controller has no wheels to command')
        if len(wheel_speeds) != self._wheels.size:
            raise ValueError('%d wheel speeds for %d wheels'
                             % (len(wheel_speeds), self._wheels.size))
        return self._wheels.motor_torques(self.torque(quaternion, body_rates, wheel_speeds))


def _as_inertia(inertia):
    return inertia if isinstance(inertia, Inertia) else Inertia.from_values(inertia)


def _shorter(quaternion):
    """``q`` or ``-q``, whichever has ``w >= 0`` (the shorter rotation of the two)."""
    quaternion = np.asarray(quaternion, dtype=float)
    return -quaternion if quaternion[3] < 0.0 else quaternion


class BDotController:
    """
    B-dot detumbling: ``m = -k dB/dt``, the field's rate in body axes, clipped per axis.

    A magnetometer reading ``B`` (T, body axes) rotates in the body as the body turns,
    ``dB/dt = -w × B`` (plus the orbit's far slower change), so ``m = -k dB/dt`` gives the
    torque ``m × B = -k (w × B) × B``, which opposes the part of ``w`` across ``B``: the
    kinetic energy can only fall (``dT/dt = w · (m × B) = -k |w × B|^2 <= 0`` without
    saturation). ``dB/dt`` is the backward difference of successive readings.

    Parameters
    ----------
    gain : float
        ``k`` > 0, A m^2 s / T.
    max_dipole : float or sequence of 3 float
        Limit of the command, A m^2 (> 0): one for every body axis, or one per axis.

    """

    def __init__(self, gain, max_dipole):
        limits = (max_dipole,) * 3 if isinstance(max_dipole, (int, float)) else max_dipole
        self.max_dipole = tuple(float(v) for v in limits)
        if not gain > 0.0 or len(self.max_dipole) != 3 or \
                not all(v > 0.0 for v in self.max_dipole):
            raise ValueError('gain and max_dipole must be positive (max_dipole: 1 or 3 values)')
        self.gain = float(gain)
        self._previous = None

    def dipole(self, time_s, field_body):
        """
        Return the dipole command (A m^2, body axes) for a reading at ``time_s`` (s).

        The first reading, and one not later than the last (the readings restarted, e.g. a
        plant reset), give zero: no rate yet.
        """
        field = tuple(float(v) for v in field_body)
        previous, self._previous = self._previous, (float(time_s), field)
        if previous is None or time_s <= previous[0]:
            return (0.0, 0.0, 0.0)
        scale = -self.gain / (time_s - previous[0])
        return tuple(min(limit, max(-limit, scale * (now - before))) + 0.0
                     for now, before, limit in zip(field, previous[1], self.max_dipole))
