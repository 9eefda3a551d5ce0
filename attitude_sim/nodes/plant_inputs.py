# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node's command inputs: what each topic's messages mean, checked before they act.

Every input is a :class:`CommandInput`: its topic (also its name in ``lockstep_inputs``), the
prefix of its counts in the pace status, a reader that turns a message into a command or refuses
it, and the simulator call that applies it. The node runs every input through one path (its
``_on_command``): read, then order (the command sent last is in force, by DDS source timestamps,
:class:`~attitude_sim.core.commands.SendingOrder`) or, in lockstep, classify by the header stamp
(:class:`~attitude_sim.core.lockstep.LockstepGate`), then apply.

- ``torque`` (``geometry_msgs/Vector3Stamped``, N m): ``frame_id`` empty or the body frame =
  body axes, the inertial frame = held in inertial axes; anything else, or a non-finite
  component, refused.
- ``wheels/command`` (``sensor_msgs/JointState``): ``name`` the configured wheel names, in any
  order, all or some of them (the others keep their commands), ``effort`` the motor torque of
  each, N m; with ``name`` empty, ``effort`` holds every wheel in ``wheel_names`` order.
  ``position`` and ``velocity`` are ignored. Unknown or repeated names, an ``effort`` of another
  length, non-finite values: refused whole.
- ``magnetorquers/command`` (``geometry_msgs/Vector3Stamped``, A m^2): the dipole in body axes,
  ``frame_id`` empty or the body frame; another frame or a non-finite component: refused.

A refused message changes nothing: the last good command stays in force.
"""

from attitude_sim.core.commands import SendingOrder
from attitude_sim.nodes.messages import all_finite, vector3_values


class CommandRejected(ValueError):
    """A command message that is dropped: ``str()`` says why, for the throttled warning."""


class CommandInput:
    """
    One command topic of the plant.

    Attributes
    ----------
    topic : str
        Relative topic name; also the input's name in ``lockstep_inputs``.
    prefix : str
        The pace status reports ``<prefix>_commands_rejected`` and ``<prefix>_commands_stale``.
    message_type : type
        The ROS message class.
    read : callable
        ``read(message) -> command``; raises :class:`CommandRejected`.
    apply : callable
        ``apply(command)``: hands it to the simulator (from the next step on).
    logger : rclpy logger
        Where its refusals are warned.
    refusals : Throttle
        How often (per input).
    order : SendingOrder
        Which command is in force outside lockstep.
    rejected : int
        Messages refused by ``read``.

    """

    def __init__(self, topic, prefix, message_type, read, apply, logger, refusals):
        self.topic, self.prefix, self.message_type = topic, prefix, message_type
        self.read, self.apply, self.logger, self.refusals = read, apply, logger, refusals
        self.order = SendingOrder()
        self.rejected = 0

    def counts(self):
        """Return the pace status's ``(key, value)`` pairs of this input."""
        return ((f'{self.prefix}_commands_rejected', str(self.rejected)),
                (f'{self.prefix}_commands_stale', str(self.order.stale)))


def torque_reader(body_frame, inertial_frame):
    """Return ``read(Vector3Stamped) -> (torque, inertial)`` for the ``torque`` input."""
    def read(message):
        frame = message.header.frame_id
        torque = vector3_values(message.vector)
        if frame not in ('', body_frame, inertial_frame):
            raise CommandRejected(
                f"torque in unknown frame '{frame}' (expected '{body_frame}', "
                f"'{inertial_frame}' or empty) dropped; last good torque kept")
        if not all_finite(torque):
            raise CommandRejected(f'non-finite torque {torque} dropped; last good torque kept')
        return torque, frame == inertial_frame

    return read


def wheel_command_reader(wheel_names):
    """
    Return ``read(JointState) -> {wheel index: motor torque}`` for ``wheels/command``.

    ``wheel_names`` are the configured wheels, in the simulator's order.
    """
    index = {name: k for k, name in enumerate(wheel_names)}
    kept = 'dropped; last good wheel commands kept'

    def read(message):
        names, efforts = list(message.name), [float(v) for v in message.effort]
        if not names:
            if len(efforts) != len(wheel_names):
                raise CommandRejected(
                    f'wheel command without names has {len(efforts)} efforts for '
                    f'{len(wheel_names)} wheels (one per wheel, in wheel_names order); {kept}')
            names = list(wheel_names)
        unknown = [name for name in names if name not in index]
        if unknown:
            raise CommandRejected(
                f'wheel command for unknown wheels {", ".join(map(repr, unknown))} (configured: '
                f'{", ".join(map(repr, wheel_names))}) {kept}')
        if len(set(names)) != len(names):
            raise CommandRejected(f'wheel command naming a wheel twice {names!r} {kept}')
        if len(efforts) != len(names):
            raise CommandRejected(f'wheel command with {len(names)} names and {len(efforts)} '
                                  f'efforts {kept}')
        if not all_finite(efforts):
            raise CommandRejected(f'non-finite wheel command {efforts} {kept}')
        return {index[name]: effort for name, effort in zip(names, efforts)}

    return read


def merged_wheel_command(held, command):
    """Return the held per-wheel torques with those of ``command`` ({index: N m}) replaced."""
    merged = list(held)
    for wheel, effort in command.items():
        merged[wheel] = effort
    return merged


def dipole_reader(body_frame):
    """Return ``read(Vector3Stamped) -> dipole`` for ``magnetorquers/command``."""
    def read(message):
        frame = message.header.frame_id
        dipole = vector3_values(message.vector)
        if frame not in ('', body_frame):
            raise CommandRejected(
                f"magnetorquer dipole in frame '{frame}' (expected '{body_frame}' or empty: "
                'body axes) dropped; last good dipole kept')
        if not all_finite(dipole):
            raise CommandRejected(f'non-finite magnetorquer dipole {dipole} dropped; last good '
                                  'dipole kept')
        return dipole

    return read
