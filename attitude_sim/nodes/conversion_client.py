# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
conversion_client: one conversion by a running conversion_node, as a blocking service call.

:class:`ConversionClient` makes the converter's topics (see
:mod:`attitude_sim.nodes.conversion_node`) look like a service: it publishes one request with
a stamp of its own, waits for the reply carrying that stamp on each output the request feeds,
and returns a small named result, or raises :class:`ConversionTimeout`. It converts nothing
itself.

Stamps. The converter keeps each input's stamp and frame_id on its outputs, and every
subscriber of an output sees every caller's replies, so each request carries a stamp drawn
afresh from the operating system's random source (:mod:`secrets`) among all
``STAMP_VALUES = 2**31 * 10**9`` (~2**60.9) non-negative ``builtin_interfaces/Time`` values
(``sec`` in [0, 2**31), ``nanosec`` in [0, 10**9)), and a reply counts only if its stamp and
frame_id are those of a request of this client still waiting. Draws are independent across
requests, threads and processes (no state is shared or inherited on fork), so two requests in
flight at once share a stamp with probability ~2**-60.9; a reply that comes after its request
timed out matches nothing and is ignored. The stamps are identifiers, not times.

The converter's parameters. Its ``sequence`` and ``degrees`` decide what the Euler angles
mean. The client reads them through the converter's standard ``get_parameters`` service
before its first request (and whenever a call finds the converter unmatched, as after a
restart), then follows their changes on ``/parameter_events``; every result says which
sequence and unit it is in. A request that states a sequence or unit (``convert_euler``
always does, the others may) other than the converter's is refused with
:class:`ConversionMismatchError` before anything is sent. The events are received while a
call waits, so a change learnt during a call may postdate the check made before its request
was sent: then the reply is discarded and the request is checked and sent again in the new
terms (the converter counts both). Only a change whose event arrives after the reply remains
unseen by that call; change the parameters while no caller depends on them, and call
:meth:`ConversionClient.parameters` after restarting a converter with other ones.

Threading. The client's publishers and subscriptions live on a hidden node of its own
(``_<node>_conversion_client_<8 hex digits>``, in the context and namespace of the caller's
node), which no executor of the caller's spins: a call spins it itself, in the calling thread,
until its reply is in. So a call works alike from a script whose node nobody spins, from a
thread beside a node spun in the background, and from inside a callback of any executor, a
single-threaded one spinning the caller's node included: there is no executor for the call to
deadlock with (the call blocks its thread for up to its timeout, as any blocking call does).
Several threads may call one client at once: one spins at a time, and its spinning delivers
the others' replies too. A shutdown of the context ends a waiting call with rclpy's
``ExternalShutdownException``.

Matching. Before each request the call waits (within its timeout) until the request's
publisher and each reply subscription are matched with the converter, so the first request
is not lost to DDS discovery. The converter's outputs are keep-last 1000: keep fewer than
1000 requests in flight across all callers of one converter.

Example::

    rclpy.init()
    client = ConversionClient(rclpy.create_node('my_node'))
    result = client.convert_quaternion((0.0, 0.0, 0.3826834, 0.9238795), timeout_s=5.0)
    result.euler  # digit order of result.sequence: (yaw, pitch, roll) for '321'
"""

import math
import secrets
import threading
import time
import typing

from attitude_sim.core.rotations import body_rates_to_euler_rates
from attitude_sim.nodes.conversion_node import NO_DATA, NODE_NAME, QOS
from attitude_sim.nodes.messages import (all_finite, NANOSECONDS_PER_SECOND, quaternion_values,
                                         set_quaternion, set_vector3, stamp_from_nanoseconds,
                                         vector3_values)
from attitude_sim.nodes.node_main import events_executor
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
from rcl_interfaces.msg import ParameterEvent, ParameterType
from rcl_interfaces.srv import GetParameters
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import parameter_value_to_python
from rclpy.qos import qos_profile_parameter_events
from sensor_msgs.msg import Imu

#: Fully qualified name of the converter a client talks to by default.
DEFAULT_CONVERTER = '/' + NODE_NAME
DEFAULT_TIMEOUT_S = 5.0
#: Number of distinct request stamps: ``sec`` in [0, 2**31), ``nanosec`` in [0, 10**9).
STAMP_VALUES = 2**31 * NANOSECONDS_PER_SECOND
# Longest single wait of a thread between two looks at what it waits for, s: when nothing
# arrives (matching), or while another thread spins (which wakes it at once on its reply).
POLL_S = 0.01
PARAMETERS = ('sequence', 'degrees')

# Request kind -> (input, its type, the outputs it feeds); the outputs' types.
_KINDS = {
    'quaternion': ('quaternion_in', QuaternionStamped, ('euler_out', 'axis_angle_out')),
    'euler': ('euler_in', Vector3Stamped, ('quaternion_out',)),
    'imu': ('imu_in', Imu, ('euler_out', 'euler_rates_out')),
}
_OUTPUTS = {'euler_out': Vector3Stamped, 'axis_angle_out': Vector3Stamped,
            'euler_rates_out': Vector3Stamped, 'quaternion_out': QuaternionStamped}


class ConversionTimeout(TimeoutError):
    """No converter matched, or no complete reply, within the call's timeout."""


class ConversionMismatchError(ValueError):
    """The request's sequence or unit is not the converter's: nothing was sent."""


class QuaternionConversion(typing.NamedTuple):
    """Reply to a quaternion request (``euler_out`` and ``axis_angle_out``)."""

    #: Euler angles of ``sequence`` in digit order (first rotation first), rad or deg.
    euler: typing.Tuple[float, float, float]
    #: Rotation vector ``a * phi``, ``phi`` in [0, pi], always rad.
    rotation_vector: typing.Tuple[float, float, float]
    sequence: str
    degrees: bool


class EulerConversion(typing.NamedTuple):
    """Reply to an Euler request (``quaternion_out``)."""

    #: ``(x, y, z, w)``, unit, ``w >= 0``.
    quaternion: typing.Tuple[float, float, float, float]
    sequence: str
    degrees: bool


class ImuConversion(typing.NamedTuple):
    """Reply to an Imu request (``euler_out``, and ``euler_rates_out`` where there is one)."""

    #: Euler angles of ``sequence`` in digit order, rad or deg.
    euler: typing.Tuple[float, float, float]
    #: Euler-angle rates in digit order, rad/s or deg/s; None where the converter publishes
    #: none (no or non-finite angular velocity, Euler-rate singularity).
    euler_rates: typing.Optional[typing.Tuple[float, float, float]]
    sequence: str
    degrees: bool


def _digit_order(vector):
    """Topic order (x = third rotation) of a ``Vector3`` to digit order (first rotation)."""
    x, y, z = vector3_values(vector)
    return (z, y, x)


def _python_value(name, value):
    """Return the ``rcl_interfaces/ParameterValue`` of ``sequence`` as str, ``degrees`` bool."""
    value = parameter_value_to_python(value)
    # -p sequence:=313 makes an integer parameter; the converter reads it as '313'.
    return str(value) if name == 'sequence' else bool(value)


class _Pending:
    """One request waiting: its frame_id, its replies by output, an event set on each."""

    __slots__ = ('frame_id', 'replies', 'event')

    def __init__(self, frame_id):
        self.frame_id = frame_id
        self.replies = {}
        self.event = threading.Event()


class ConversionClient:
    """
    Blocking conversions by a running ``conversion_node``.

    Parameters
    ----------
    node : rclpy.node.Node
        The caller's node: the client's hidden node joins its context and namespace (remap
        rules given to the whole process apply to it, those of ``node`` alone do not).
    converter : str
        Fully qualified name of the converter node, ``/attitude_converter`` by default (for
        ``-r __ns:=/sat1``: ``/sat1/attitude_converter``); its topics are
        ``<converter>/quaternion_in`` and so on.

    """

    def __init__(self, node, converter=DEFAULT_CONVERTER):
        if not converter.startswith('/') or converter.endswith('/'):
            raise ValueError(f'converter {converter!r}: give the fully qualified node name, '
                             f'e.g. {DEFAULT_CONVERTER!r}')
        self._converter = converter
        self._namespace, _, self._name = converter.rpartition('/')
        self._namespace = self._namespace or '/'
        self._context = node.context
        self._node = rclpy.create_node(
            f'_{node.get_name()}_conversion_client_{secrets.token_hex(4)}',
            namespace=node.get_namespace(), context=node.context,
            start_parameter_services=False, enable_rosout=False)
        self._pending = {}  # (sec, nanosec) -> _Pending
        self._publishers = {
            kind: self._node.create_publisher(message_type, f'{converter}/{topic}', QOS)
            for kind, (topic, message_type, _) in _KINDS.items()}
        # Deep: every caller's replies arrive here, and only this client's are kept.
        self._subscriptions = {
            output: self._node.create_subscription(message_type, f'{converter}/{output}',
                                                   self._receiver(output), QOS)
            for output, message_type in _OUTPUTS.items()}
        self._parameters = None  # {'sequence': str, 'degrees': bool} once read
        self._parameter_events = 0  # events about the converter received
        self._node.create_subscription(ParameterEvent, '/parameter_events',
                                       self._on_parameter_event, qos_profile_parameter_events)
        self._get_parameters = self._node.create_client(GetParameters,
                                                        f'{converter}/get_parameters')
        self._executor = events_executor(node.context)
        self._executor.add_node(self._node)
        self._spin_lock = threading.Lock()
        self._waiting = set()  # the events of the calls waiting, to wake when one stops spinning

    # -- the three requests ------------------------------------------------------------------
    def convert_quaternion(self, quaternion, timeout_s=DEFAULT_TIMEOUT_S, *, frame_id='',
                           sequence=None, degrees=None):
        """
        Convert a quaternion into Euler angles and a rotation vector.

        Parameters
        ----------
        quaternion : sequence of 4 float
            ``(x, y, z, w)``, any non-zero norm (the converter normalises it).
        timeout_s : float
            Longest wait for the whole call (matching, parameters, reply), s.
        frame_id : str
            Sent in the request's header and required on the replies.
        sequence, degrees : str and bool, optional
            The sequence and unit the caller expects; None accepts the converter's.

        Returns
        -------
        QuaternionConversion

        Raises
        ------
        ConversionTimeout
            Nothing matched, or no reply: a zero or non-finite quaternion is dropped.
        ConversionMismatchError
            ``sequence`` or ``degrees`` given and not the converter's.

        """
        message = QuaternionStamped()
        set_quaternion(message.quaternion, quaternion)
        parameters, replies = self._call('quaternion', message, frame_id, timeout_s,
                                         sequence, degrees)
        return QuaternionConversion(_digit_order(replies['euler_out'].vector),
                                    vector3_values(replies['axis_angle_out'].vector),
                                    **parameters)

    def convert_euler(self, angles, sequence, timeout_s=DEFAULT_TIMEOUT_S, *, degrees=False,
                      frame_id=''):
        """
        Convert Euler angles of ``sequence`` into a quaternion.

        Parameters
        ----------
        angles : sequence of 3 float
            Digit order (first rotation first), rad (deg with ``degrees``).
        sequence : str
            One of the 12 sequences; must be the converter's.
        timeout_s : float
            Longest wait for the whole call, s.
        degrees : bool
            ``angles`` in deg; must match the converter's ``degrees``.
        frame_id : str
            Sent in the request's header and required on the reply.

        Returns
        -------
        EulerConversion

        Raises
        ------
        ConversionTimeout, ConversionMismatchError
            As :meth:`convert_quaternion`; non-finite angles are dropped (a timeout).

        """
        first, second, third = angles
        message = Vector3Stamped()
        set_vector3(message.vector, (third, second, first))
        parameters, replies = self._call('euler', message, frame_id, timeout_s, str(sequence),
                                         bool(degrees))
        return EulerConversion(quaternion_values(replies['quaternion_out'].quaternion),
                               **parameters)

    def convert_imu(self, imu, timeout_s=DEFAULT_TIMEOUT_S, *, sequence=None, degrees=None):
        """
        Convert an Imu's orientation and angular velocity into Euler angles and their rates.

        Parameters
        ----------
        imu : sensor_msgs.msg.Imu
            Sent with a stamp of the client's (``imu`` itself is not changed); its frame_id is
            kept and required on the replies.
        timeout_s : float
            Longest wait for the whole call, s.
        sequence, degrees : str and bool, optional
            As :meth:`convert_quaternion`.

        Returns
        -------
        ImuConversion
            ``euler_rates`` None exactly where the converter publishes no rates: no angular
            velocity (REP 145 covariance -1), a non-finite one, or the Euler-rate
            singularity of the attitude in ``euler``.

        Raises
        ------
        ConversionTimeout, ConversionMismatchError
            As :meth:`convert_quaternion`; an Imu without orientation (covariance -1) or
            with a zero or non-finite one is dropped (a timeout).

        """
        omega = vector3_values(imu.angular_velocity)
        rates = imu.angular_velocity_covariance[0] != NO_DATA and all_finite(omega)
        message = Imu(orientation=imu.orientation,
                      orientation_covariance=imu.orientation_covariance,
                      angular_velocity=imu.angular_velocity,
                      angular_velocity_covariance=imu.angular_velocity_covariance,
                      linear_acceleration=imu.linear_acceleration,
                      linear_acceleration_covariance=imu.linear_acceleration_covariance)

        def done(replies, parameters):
            if 'euler_out' not in replies:
                return False
            if 'euler_rates_out' in replies or not rates:
                return True
            # The converter withholds the rates exactly where eq. 31 is singular for the
            # angles it published (it publishes the rates first, so mostly this check runs
            # only when they are withheld).
            scale = math.radians(1.0) if parameters['degrees'] else 1.0
            angles = [a * scale for a in _digit_order(replies['euler_out'].vector)]
            return body_rates_to_euler_rates(angles, omega, parameters['sequence'],
                                             return_singular=True)[1]

        parameters, replies = self._call('imu', message, imu.header.frame_id, timeout_s,
                                         sequence, degrees, done)
        rates_message = replies.get('euler_rates_out')
        return ImuConversion(_digit_order(replies['euler_out'].vector),
                             None if rates_message is None else
                             _digit_order(rates_message.vector), **parameters)

    # -- the converter's parameters ------------------------------------------------------------
    def parameters(self, timeout_s=DEFAULT_TIMEOUT_S):
        """
        Read the converter's parameters now, through its ``get_parameters`` service.

        Returns
        -------
        dict
            ``{'sequence': str, 'degrees': bool}``; later calls are checked against it.

        """
        self._check_alive()
        self._read_parameters(time.monotonic() + timeout_s, threading.Event())
        return dict(self._parameters)

    def _on_parameter_event(self, event):
        if event.node != self._converter:
            return
        self._parameter_events += 1
        if self._parameters is not None:
            self._parameters = {**self._parameters, **{
                p.name: _python_value(p.name, p.value)
                for p in (*event.new_parameters, *event.changed_parameters)
                if p.name in PARAMETERS}}

    def _read_parameters(self, deadline, event):
        """Read the parameters through get_parameters, once their events are followed."""
        def events_followed():
            return any(info.node_name == self._name and info.node_namespace == self._namespace
                       for info in self._node.get_publishers_info_by_topic('/parameter_events'))

        self._wait(lambda: events_followed() and self._get_parameters.service_is_ready(),
                   deadline, event, f'the parameter services of {self._converter}')
        while True:
            events = self._parameter_events
            future = self._get_parameters.call_async(GetParameters.Request(names=PARAMETERS))
            self._wait(future.done, deadline, event, f'{self._converter}/get_parameters')
            values = future.result().values
            if len(values) != len(PARAMETERS) or any(
                    value.type == ParameterType.PARAMETER_NOT_SET for value in values):
                raise ConversionMismatchError(f'{self._converter} has no parameters '
                                              f'{", ".join(PARAMETERS)}: not a converter')
            # An event during the read may be newer than the values read: read again.
            if self._parameter_events == events:
                self._parameters = {name: _python_value(name, value)
                                    for name, value in zip(PARAMETERS, values)}
                return

    # -- the one path every request takes ------------------------------------------------------
    def _call(self, kind, message, frame_id, timeout_s, sequence, degrees, done=None):
        """
        Send ``message`` as a ``kind`` request; return the converter's parameters and replies.

        ``done(replies, parameters)`` says when the replies (output name -> message) are
        complete; by default when every output ``kind`` feeds has one.
        """
        self._check_alive()
        deadline = time.monotonic() + timeout_s
        topic, _, outputs = _KINDS[kind]
        publisher = self._publishers[kind]
        subscriptions = [self._subscriptions[output] for output in outputs]
        pending = _Pending(frame_id)

        def matched():
            return publisher.get_subscription_count() > 0 and all(
                s.get_publisher_count() > 0 for s in subscriptions)

        if not matched() or self._parameters is None:
            self._wait(matched, deadline, pending.event,
                       f'{self._converter} matched on {topic} and {", ".join(outputs)}')
            self._read_parameters(deadline, pending.event)
        if done is None:
            def done(replies, parameters):
                return all(output in replies for output in outputs)
        while True:
            events = self._parameter_events
            parameters = self._check(sequence, degrees)
            replies = self._request(kind, message, pending, done, parameters, deadline)
            # The parameters the converter had may have changed since they were checked.
            if self._parameter_events == events or self._parameters == parameters:
                return parameters, replies
            pending.replies.clear()

    def _check(self, sequence, degrees):
        """Return the converter's parameters; raise if ``sequence``/``degrees`` differ."""
        parameters = self._parameters
        if (sequence is not None and str(sequence) != parameters['sequence']) or \
                (degrees is not None and bool(degrees) != parameters['degrees']):
            unit = {True: 'deg', False: 'rad', None: "the converter's unit"}
            raise ConversionMismatchError(
                f'{self._converter} converts sequence {parameters["sequence"]} in '
                f'{unit[parameters["degrees"]]}, this request is sequence '
                f'{sequence or parameters["sequence"]} in {unit[degrees]}: set the '
                f"converter's parameters (ros2 param set {self._converter} sequence ...) "
                'or ask in its terms; nothing was sent')
        return parameters

    def _request(self, kind, message, pending, done, parameters, deadline):
        """Publish ``message`` with a fresh stamp; wait until ``done``; return the replies."""
        topic, _, outputs = _KINDS[kind]
        while True:
            value = secrets.randbelow(STAMP_VALUES)
            key = divmod(value, NANOSECONDS_PER_SECOND)
            if self._pending.setdefault(key, pending) is pending:
                break
        replies = pending.replies
        try:
            stamp_from_nanoseconds(value, message.header.stamp)
            message.header.frame_id = pending.frame_id
            self._publishers[kind].publish(message)
            self._wait(lambda: done(replies, parameters), deadline, pending.event, lambda: (
                f'a reply from {self._converter} on '
                f'{", ".join(o for o in outputs if o not in replies)} to the {kind} request '
                f'stamped {key[0]}.{key[1]:09d}; the converter drops zero and non-finite '
                f'input ({topic}_dropped on /diagnostics counts them, its log says why)'))
        finally:
            del self._pending[key]
        return dict(replies)

    def _receiver(self, output):
        pending_requests = self._pending

        def on_reply(message):
            stamp = message.header.stamp
            pending = pending_requests.get((stamp.sec, stamp.nanosec))
            if pending is not None and message.header.frame_id == pending.frame_id:
                pending.replies[output] = message
                pending.event.set()
        return on_reply

    def _wait(self, ready, deadline, event, what):
        """
        Spin the client's node until ``ready()``; raise ConversionTimeout at ``deadline``.

        ``deadline`` is on ``time.monotonic()``; ``event`` is the caller's, set by the reply
        callbacks and by a thread that stops spinning; ``what`` names what is waited for (a
        string, or a function that returns one).
        """
        self._waiting.add(event)
        try:
            while not ready():
                if not self._context.ok():  # the EventsExecutor raises it, the fallback not
                    raise ExternalShutdownException()
                remaining = deadline - time.monotonic()
                if remaining <= 0.0:
                    raise ConversionTimeout(
                        f'timed out waiting for {what() if callable(what) else what}')
                if self._spin_lock.acquire(blocking=False):
                    try:
                        self._executor.spin_once(timeout_sec=min(remaining, POLL_S))
                    finally:
                        self._spin_lock.release()
                else:  # another thread spins: it sets the event when our reply comes
                    event.wait(min(remaining, POLL_S))
                event.clear()
        finally:
            self._waiting.discard(event)
            for other in tuple(self._waiting):  # one of them spins next
                other.set()

    # -- clean-up ------------------------------------------------------------------------------
    def _check_alive(self):
        if self._node is None:
            raise RuntimeError('ConversionClient used after destroy()')

    def destroy(self):
        """Destroy the client's hidden node and executor once no call is under way."""
        if self._node is not None:
            self._executor.remove_node(self._node)
            self._executor.shutdown()
            self._node.destroy_node()
            self._node = None

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.destroy()
