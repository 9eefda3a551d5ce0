# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_plot: one PNG of an attitude_sim run from any rosbag2 bag (mcap or sqlite3).

``attitude_plot BAG [-o OUT.png] [--namespace /sat1]`` reads the bag with
``rosbags.highlevel.AnyReader`` (a bag from ``attitude_record``, ``attitude_demo`` or
``ros2 bag record``) and draws, against the header stamps in seconds:

- the quaternion ``(x, y, z, w)``, the 3-2-1 Euler angles (deg) and the body rates (deg/s),
- the torque command (mN m, held between commands, as the plant applies it), if recorded, else
  the wheels' motor torque commands (``wheels/command``, mN m, held likewise), if recorded,
- ``|H|`` (from ``attitude/angular_momentum``) and the kinetic energy (from the plant's
  ``/diagnostics``, if recorded),
- the controller's pointing error ``|slew/error|`` (deg, log scale), if recorded;
- with reaction wheels (``wheels/state`` in the bag), a row more: each wheel's speed relative
  to the body (rad/s) and the torque applied to it (mN m, after saturation and friction);
- with sensors or an estimator (``sensors/gyro``, ``sensors/star_tracker``,
  ``estimate/quaternion``, ``estimate/body_rates``: any of them), a row more, truth against
  measured against estimated: the attitude error angle (deg, log scale) of the star tracker's
  body attitude and of the estimate against ``attitude/quaternion`` at the same stamps, and the
  body rates of the truth, the gyro and the estimate (deg/s).

The star tracker measures its own frame: its body attitude is ``q_IB = q_IS (x) conj(q_BS)``
with the mounting ``q_BS`` taken from, in this order, ``star_tracker_mounting`` (the option
``--star-tracker-mounting X Y Z W``), the estimator's status in ``/diagnostics``
(``star_tracker_mounting_quaternion``), the body-to-tracker transform in ``/tf_static``, or
else the identity (the panel then says so).

The plant's topics are found by suffix (``<namespace>/attitude/quaternion`` ...): a bag with one
plant in any namespace needs no option; with several, ``--namespace`` picks one. A bag without
the plant topics is refused with one message naming what is missing, exit status 2. Headless:
matplotlib draws with Agg and no pyplot state, so the module also works as a library
(:func:`plot_bag`).
"""

import argparse
import math
from pathlib import Path
import sys

from matplotlib.figure import Figure
from rosbags.highlevel import AnyReader, AnyReaderError
from rosbags.typesys import get_typestore, Stores

#: Plant topics every plot needs, relative to the plant's namespace.
REQUIRED = ('attitude/quaternion', 'attitude/euler', 'attitude/body_rates',
            'attitude/angular_momentum')
#: Drawn when present.
OPTIONAL = ('torque', 'slew/error', 'wheels/state', 'wheels/command')
#: Truth against measured against estimated: drawn (one more row) when any is present.
ESTIMATION = ('sensors/gyro', 'sensors/star_tracker', 'estimate/quaternion',
              'estimate/body_rates')
DIAGNOSTICS = '/diagnostics'
TF_STATIC = '/tf_static'
IDENTITY = (0.0, 0.0, 0.0, 1.0)
#: Stamps later than this (s) are wall-clock stamps: the axis then starts at the first sample.
WALL_CLOCK_STAMP_S = 86400.0


class PlotError(Exception):
    """A bag that cannot be plotted; ``str()`` is the one-line reason."""


def _namespace(topics, namespace):
    suffix = '/' + REQUIRED[0]
    if namespace is not None:
        return '/' + namespace.strip('/') if namespace.strip('/') else ''
    found = sorted(topic[:-len(suffix)] for topic in topics if topic.endswith(suffix))
    if len(found) > 1:
        raise PlotError(f'several plants in the bag ({", ".join(n or "/" for n in found)}); '
                        'choose one with --namespace')
    return found[0] if found else ''


def _stamp_s(message):
    return message.header.stamp.sec + message.header.stamp.nanosec * 1e-9


def read_series(bag, namespace=None):
    """
    Read the plant's series from ``bag``.

    Returns
    -------
    dict
        ``'namespace'``, per relative topic name (plus ``'kinetic_energy'``) a pair
        ``(times, rows)`` of lists: stamps in s and the values of each message (quaternions
        ``(x, y, z, w)``, vectors ``(x, y, z)``; the gyro's rates, the tracker's orientation),
        and ``'mountings'``: ``{source: q_BS}`` of the star tracker mountings found in the bag
        (``'diagnostics'``: the estimator's status; ``'tf_static'``: the transform to the
        tracker messages' frame).

    """
    bag = Path(bag)
    try:
        reader = AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY))
        reader.open()
    except (AnyReaderError, OSError, ValueError) as error:
        raise PlotError(f'cannot read {bag} as a rosbag2 bag: {error}') from None
    try:
        topics = {connection.topic for connection in reader.connections}
        namespace = _namespace(topics, namespace)
        wanted = {namespace + '/' + name: name for name in REQUIRED + OPTIONAL + ESTIMATION}
        wanted[DIAGNOSTICS] = DIAGNOSTICS
        wanted[TF_STATIC] = TF_STATIC
        mountings, transforms, tracker_frame = {}, {}, None
        missing = [topic for topic, name in wanted.items() if name in REQUIRED and
                   topic not in topics]
        if missing:
            raise PlotError(f'{bag} lacks the attitude_sim plant topics {", ".join(missing)} '
                            f'(topics in the bag: {", ".join(sorted(topics)) or "none"})')
        series = {name: ([], []) for name in wanted.values()}
        series['kinetic_energy'] = ([], [])
        connections = [c for c in reader.connections if c.topic in wanted]
        for connection, _, data in reader.messages(connections=connections):
            name = wanted[connection.topic]
            message = reader.deserialize(data, connection.msgtype)
            if name == DIAGNOSTICS:
                _read_energy(message, namespace, series['kinetic_energy'])
                _read_mounting(message, namespace, mountings)
                continue
            if name == TF_STATIC:
                for transform in message.transforms:
                    r = transform.transform.rotation
                    transforms[transform.child_frame_id] = (r.x, r.y, r.z, r.w)
                continue
            times, rows = series[name]
            times.append(_stamp_s(message))
            if name in ('attitude/quaternion', 'estimate/quaternion'):
                q = message.quaternion
                rows.append((q.x, q.y, q.z, q.w))
            elif name == 'sensors/gyro':
                w = message.angular_velocity
                rows.append((w.x, w.y, w.z))
            elif name == 'sensors/star_tracker':
                q = message.orientation
                rows.append((q.x, q.y, q.z, q.w))
                tracker_frame = message.header.frame_id
            elif name == 'wheels/state':
                rows.append((tuple(message.name), tuple(message.velocity),
                             tuple(message.effort)))
            elif name == 'wheels/command':
                rows.append((tuple(message.name), tuple(message.effort)))
            else:
                v = message.vector
                rows.append((v.x, v.y, v.z))
    finally:
        reader.close()
    if tracker_frame in transforms:
        mountings['tf_static'] = transforms[tracker_frame]
    series['namespace'] = namespace
    series['mountings'] = mountings
    return series


def _read_mounting(message, namespace, into):
    """Read the tracker mounting from the estimator's status of ``namespace`` (if any)."""
    for status in message.status:
        values = {item.key: item.value for item in status.values}
        if 'star_tracker_mounting_quaternion' in values and \
                status.hardware_id.rpartition('/')[0] == namespace:
            into['diagnostics'] = tuple(
                float(v) for v in values['star_tracker_mounting_quaternion'].split(','))


def _multiply(p, q):
    """Return the Hamilton product ``p (x) q`` of ``(x, y, z, w)`` tuples."""
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return (pw * qx + px * qw + py * qz - pz * qy, pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw, pw * qw - px * qx - py * qy - pz * qz)


def _conjugate(q):
    return (-q[0], -q[1], -q[2], q[3])


def attitude_errors(truth, measured, mounting=IDENTITY):
    """
    Return ``(times, angles)``: the error angle (rad) of ``measured`` against ``truth``.

    Both are ``(times, quaternions)`` series; only stamps present in both count. ``measured``
    is of a frame mounted with ``mounting`` (``q_BS``; the identity for a body attitude), so its
    body attitude ``q_m (x) conj(q_BS)`` is compared: the angle of ``conj(q_true) (x) q_IB``,
    ``2 atan2(|vector part|, |scalar part|)`` (accurate down to the smallest angles, unlike an
    arc cosine).
    """
    by_time = dict(zip(*truth))
    unmount = _conjugate(mounting)
    times, angles = [], []
    for time, q in zip(*measured):
        true = by_time.get(time)
        if true is None:
            continue
        x, y, z, w = _multiply(_conjugate(true), _multiply(q, unmount))
        times.append(time)
        angles.append(2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w)))
    return times, angles


def tracker_mounting(series, mounting=None):
    """Return ``(q_BS, source)``: the tracker mounting to use (see the module for the order)."""
    if mounting is not None:
        return tuple(float(v) for v in mounting), 'given'
    for source in ('diagnostics', 'tf_static'):
        if source in series['mountings']:
            return series['mountings'][source], source
    return IDENTITY, None


def _read_energy(message, namespace, into):
    """Kinetic energy from the plant's diagnostics status of ``namespace`` (if any)."""
    for status in message.status:
        values = {item.key: item.value for item in status.values}
        # hardware_id is the plant's fully qualified node name: /<namespace>/<node>.
        if 'kinetic_energy_J' in values and status.hardware_id.rpartition('/')[0] == namespace:
            into[0].append(_stamp_s(message))
            into[1].append((float(values['kinetic_energy_J']),))


def _draw(axes, series, columns, labels, scale=1.0, **style):
    times, rows = series
    for column, label in zip(columns, labels):
        axes.plot(times, [row[column] * scale for row in rows], label=label, **style)
    axes.legend(loc='upper right', fontsize='small')
    axes.grid(True, alpha=0.3)


def _absent(axes, text):
    axes.text(0.5, 0.5, text, ha='center', va='center', transform=axes.transAxes,
              color='grey')


def _draw_wheels(axes, series):
    """Wheel speeds (rad/s) and applied torques (mN m) per wheel, by the names of the first."""
    times, rows = series
    speeds, torques = axes
    speeds.set_title('reaction wheel speeds relative to the body (rad/s)')
    torques.set_title('torque applied to each wheel (mN m)')
    for index, name in enumerate(rows[0][0]):
        speeds.plot(times, [row[1][index] for row in rows], label=name)
        torques.plot(times, [row[2][index] * 1e3 for row in rows], label=name)
    for panel in axes:
        panel.legend(loc='upper right', fontsize='small')
        panel.grid(True, alpha=0.3)


def _draw_estimation(axes, series, mounting, source):
    """Attitude errors against the truth (deg, log) and body rates truth/gyro/estimate."""
    error, rates = axes
    degrees = math.degrees(1.0)
    truth = series['attitude/quaternion']
    error.set_title('attitude error against the truth (deg)')
    drawn = False
    for name, label, q_bs, style in (
            ('sensors/star_tracker', 'star tracker (body attitude)' +
             ('' if source else ', mounting assumed identity'), mounting,
             {'marker': '.', 'linestyle': 'none', 'markersize': 3}),
            ('estimate/quaternion', 'estimate', IDENTITY, {})):
        # An exact match (an estimate started from the true attitude) has no logarithm.
        points = [(t, a * degrees) for t, a in zip(*attitude_errors(truth, series[name], q_bs))
                  if a > 0.0]
        if points:
            error.semilogy(*zip(*points), label=label, **style)
            drawn = True
    if drawn:
        error.legend(loc='upper right', fontsize='small')
        error.grid(True, which='both', alpha=0.3)
    else:
        _absent(error, 'no star tracker or estimate at the truth stamps')
    rates.set_title('body rates: truth (solid), gyro (dots), estimate (dashed) (deg/s)')
    for name, style in (('attitude/body_rates', {}),
                        ('sensors/gyro', {'marker': '.', 'linestyle': 'none',
                                          'markersize': 2, 'alpha': 0.5}),
                        ('estimate/body_rates', {'linestyle': '--'})):
        times, rows = series[name]
        for column, (axis, color) in enumerate(zip('xyz', ('tab:blue', 'tab:orange',
                                                           'tab:green'))):
            rates.plot(times, [row[column] * degrees for row in rows], color=color,
                       label=axis if name == 'attitude/body_rates' else None, **style)
    rates.legend(loc='upper right', fontsize='small')
    rates.grid(True, alpha=0.3)


def plot_bag(bag, output, namespace=None, star_tracker_mounting=None):
    """
    Draw the run in ``bag`` into the PNG ``output``; return the output path.

    ``star_tracker_mounting``: ``q_BS`` (x, y, z, w) of the star tracker, if the bag does not
    say (see the module). Raises :class:`PlotError` for a bag that cannot be read or lacks the
    plant topics.
    """
    series = read_series(bag, namespace)
    first = series['attitude/quaternion'][0][0] if series['attitude/quaternion'][0] else 0.0
    offset = first if first > WALL_CLOCK_STAMP_S else 0.0
    for name, value in series.items():
        if name not in ('namespace', 'mountings'):
            value[0][:] = [t - offset for t in value[0]]
    degrees = math.degrees(1.0)

    wheels = series['wheels/state']
    estimation = any(series[name][0] for name in ESTIMATION)
    rows = 3 + bool(wheels[0]) + estimation
    figure = Figure(figsize=(13, 10 + 3 * (rows - 3)), layout='constrained')
    grid = figure.subplots(rows, 2, sharex=True)
    (quaternion, euler), (rates, torque), (energy, error) = grid[:3]
    name = '/'.join(Path(bag).resolve().parts[-2:])  # `demo_<date-time>/bag`, not just `bag`
    figure.suptitle(f'{name}: attitude_sim plant {series["namespace"] or "/"}')
    quaternion.set_title('attitude quaternion (body in inertial)')
    _draw(quaternion, series['attitude/quaternion'], range(4), 'xyzw')
    euler.set_title('3-2-1 Euler angles (deg)')
    _draw(euler, series['attitude/euler'], range(3), ('roll', 'pitch', 'yaw'), degrees)
    rates.set_title('body rates (deg/s)')
    _draw(rates, series['attitude/body_rates'], range(3), ('x', 'y', 'z'), degrees)
    torque.set_title('torque command, body axes (mN m)')
    if series['torque'][0]:
        _draw(torque, series['torque'], range(3), ('x', 'y', 'z'), 1e3, drawstyle='steps-post')
    elif series['wheels/command'][0]:
        torque.set_title('wheel motor torque commands (mN m)')
        times, rows = series['wheels/command']
        for index, name in enumerate(rows[0][0]):
            torque.plot(times, [row[1][index] * 1e3 for row in rows], label=name,
                        drawstyle='steps-post')
        torque.legend(loc='upper right', fontsize='small')
        torque.grid(True, alpha=0.3)
    else:
        _absent(torque, 'no torque commands recorded')
    energy.set_title('angular momentum |H| (N m s) and kinetic energy (J)')
    times, rows = series['attitude/angular_momentum']
    lines = energy.plot(times, [math.sqrt(sum(v * v for v in row)) for row in rows],
                        label='|H|')
    energy.grid(True, alpha=0.3)
    if series['kinetic_energy'][0]:
        twin = energy.twinx()  # J and N m s differ by orders of magnitude: two y axes
        times, rows = series['kinetic_energy']
        lines += twin.plot(times, [row[0] for row in rows], color='tab:red', marker='.',
                           label='kinetic energy (right axis)')
        twin.set_ylabel('J')
    energy.legend(handles=lines, loc='upper right', fontsize='small')
    error.set_title('pointing error |slew/error| (deg)')
    times, rows = series['slew/error']
    if times:
        error.semilogy(times, [max(math.sqrt(sum(v * v for v in row)) * degrees, 1e-9)
                               for row in rows])
        error.axhline(0.1, color='grey', linestyle='--', linewidth=0.8)
        error.grid(True, which='both', alpha=0.3)
    else:
        _absent(error, 'no controller error recorded')
    if wheels[0]:
        _draw_wheels(grid[3], wheels)
    if estimation:
        _draw_estimation(grid[-1], series, *tracker_mounting(series, star_tracker_mounting))
    label = 'time since first sample (s)' if offset else 'header stamp (s)'
    for axes in grid[-1]:
        axes.set_xlabel(label)
    output = Path(output)
    figure.savefig(output, dpi=100)
    return output


def main(args=None):
    """Write the PNG and print its path; exit 2 with one line for a bag it cannot plot."""
    parser = argparse.ArgumentParser(
        prog='attitude_plot', description='Plot an attitude_sim run from a rosbag2 bag.',
        epilog='Example: attitude_plot out/demo_20260101-120000/bag -o slew.png')
    parser.add_argument('bag', type=Path, help='rosbag2 bag directory (mcap or sqlite3)')
    parser.add_argument('-o', '--output', type=Path,
                        help='PNG to write (default: BAG.png next to the bag)')
    parser.add_argument('--namespace', help="the plant's namespace (default: auto-detect)")
    parser.add_argument('--star-tracker-mounting', nargs=4, type=float,
                        metavar=('X', 'Y', 'Z', 'W'),
                        help='the star tracker mounting q_BS (default: from the bag, else '
                             'the identity)')
    options = parser.parse_args(args)
    bag = options.bag if options.bag.name else options.bag.resolve()  # `.` has no name
    output = options.output or bag.with_suffix('.png')
    try:
        print(plot_bag(bag, output, options.namespace, options.star_tracker_mounting))
    except PlotError as error:
        print(f'attitude_plot: {error}', file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
