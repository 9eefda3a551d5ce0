# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_demo: the main job end to end: a closed-loop slew in lockstep, recorded and plotted.

What it does, in order:

1. records every topic of the graph (:data:`attitude_sim.tools.recorder.DEFAULT_TOPICS`) into
   ``<output-dir>/demo_<date-time>/bag`` (rosbag2, mcap), logged in simulation time;
2. starts the installed executables as subprocesses (their logs go next to the bag):
   ``attitude_node`` with the installed ``config/cubesat_adcs.yaml`` (the 12U CubeSat: four
   reaction wheels on a pyramid, 500 km sun-synchronous orbit with gravity gradient and the
   geomagnetic field, tip-off tumble, 50 Hz samples) overridden to run in **lockstep** on the
   wheel commands as fast as the loop goes (``lockstep:=true lockstep_inputs:=[wheels/command]
   real_time_factor:=0.0 publish_clock:=true``) and to start paused; ``slew_controller``
   (``use_sim_time``) with the same file (its ``/**`` section gives ``inertia``, ``max_torque``
   and the wheels, its own section ``actuator: wheels``) and the target, so it commands the
   wheels from their speeds; ``conversion_node`` (``use_sim_time``) with
   ``~/quaternion_in:=/attitude/quaternion`` (the demo runs on without it, with a warning, when
   it is not installed or dies);
3. once every subscription has matched its publishers, un-pauses the plant, so the bag holds
   the run from t = 0 without a gap. In lockstep the plant waits for the controller's answer to
   each sample: the controller acts on every state at the configuration's own control rate,
   and no sample is lost however fast the loop runs;
4. runs the plant in stretches of :data:`STRETCH_S` of simulation time (``sim_time_limit``):
   at the end of each stretch the plant pauses by itself, the demo waits until every sample of
   the stretch is in the bag, and decides, from the samples alone, whether the slew has settled
   (pointing error below :data:`SETTLED_ERROR_DEG` and body rates below
   :data:`SETTLED_RATE_DEG_S` for :data:`SETTLED_HOLD_S` of simulation time), or the
   simulation- or wall-time limit has passed. So the run stops at the same sample every time:
   two runs with the same arguments record bit-identical plant and controller messages;
5. closes the bag, stops the processes, writes ``plot.png`` next to the bag and prints where
   both are, the settling time (the simulation time from which the slew stayed inside the band)
   and the final pointing error.

The configuration's sensors (gyro at the control rate, star tracker, magnetometer, sun sensor)
publish on ``sensors/*`` and are recorded too: a stretch is complete once every output the
plant's sensor statuses count is in the bag (with ``--publish-rate`` the gyro follows it). With
``--estimator`` the loop closes on them instead of the true state: ``attitude_estimator``
(``use_sim_time``, the same parameter file, so the sensors' own numbers, and
``initial_quaternion`` the identity, the configuration's initial attitude, so that it answers
from t = 0, the first tracker measurement correcting it from the next sample on) turns the gyro
and the star tracker into ``estimate/quaternion`` and ``estimate/body_rates``; the controller is
remapped onto those (``-r attitude/quaternion:=estimate/quaternion -r
attitude/body_rates:=estimate/body_rates``). Still lockstep (the estimator answers every gyro
sample with its stamp, the controller every estimate), and still bit-identical across runs. The
bag holds ``estimate/*`` too, the plot shows truth against measured against estimated, and the
report adds the estimate's error against the truth. The settling is then judged on the *true*
pointing error (``attitude/quaternion`` against the target), not the controller's
``slew/error``, which is relative to the estimate.

Exit status 0 when the slew settled, 1 when it did not (or a process failed), 2 for bad
arguments. ``ROS_DOMAIN_ID`` and discovery settings are the caller's.
"""

import argparse
from datetime import datetime
from fractions import Fraction
import math
from pathlib import Path
import signal
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix, get_package_share_directory
from attitude_sim.nodes.messages import (nanoseconds_from_stamp, quaternion_values,
                                         vector3_values)
from attitude_sim.nodes.plant_parameters import attitude_from_parameters
from attitude_sim.tools.plot import attitude_errors, plot_bag, PlotError, read_series
from attitude_sim.tools.recorder import BagRecorder
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter, parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from std_srvs.srv import SetBool

PACKAGE = 'attitude_sim'
#: Default target: 3-2-1 Euler angles (roll, pitch, yaw), deg, from the identity start.
DEFAULT_TARGET_DEG = (30.0, -20.0, 60.0)
SETTLED_ERROR_DEG = 0.1
SETTLED_RATE_DEG_S = 0.01
SETTLED_HOLD_S = 5.0
DEFAULT_SIM_LIMIT_S = 300.0
#: Plant pace (0 = as fast as the lockstep loop goes); samples per simulated second: None
#: keeps the configuration's own.
DEFAULT_REAL_TIME_FACTOR = 0.0
DEFAULT_PUBLISH_RATE = None
DEFAULT_WALL_LIMIT_S = 50.0
#: Simulation time of one stretch between two settling decisions, s.
STRETCH_S = 5.0
#: Wall time allowed for the processes to start and discover each other, s.
STARTUP_TIMEOUT_S = 20.0
#: The recorder's own subscriptions report their matches, the other processes' only show in
#: the graph, which can run ahead of their DDS matches: wait this long (wall s) before the
#: first sample is published, or half as long as the graph took to come up if that is longer
#: (a loaded machine matches slowly too: after 4.7 s of start-up, 1 s was once too little for
#: the estimator to match the gyro), at most MAX_MATCH_MARGIN_S.
MATCH_MARGIN_S = 1.0
MAX_MATCH_MARGIN_S = 5.0
#: How long (wall s) the demo waits for a stretch's samples once the plant should have paused.
STRETCH_LIMIT_S = 30.0
#: A child that has not exited this long (wall s) after SIGINT is killed.
STOP_TIMEOUT_S = 5.0
#: The plant configuration the demo runs (installed with the package).
CONFIG = 'cubesat_adcs.yaml'
#: Topics that carry one message per sample, by the process publishing them: a stretch is
#: complete when each has its last one.
PER_SAMPLE_TOPICS = {
    'attitude_node': ('/attitude/quaternion', '/attitude/euler', '/attitude/body_rates',
                      '/attitude/imu', '/attitude/angular_momentum', '/attitude/odometry',
                      '/attitude/pose', '/clock', '/wheels/state', '/orbit/position',
                      '/orbit/velocity', '/attitude/lvlh_quaternion',
                      '/environment/magnetic_field'),
    'slew_controller': ('/wheels/command', '/slew/error'),
    'conversion_node': ('/attitude_converter/euler_out', '/attitude_converter/axis_angle_out'),
}
PLANT_TOPICS = (*PER_SAMPLE_TOPICS['attitude_node'], '/attitude/markers', '/diagnostics')
#: --estimator: the estimator's topics, one message per sample (its gyro is at the control rate).
ESTIMATOR_TOPICS = ('/estimate/quaternion', '/estimate/body_rates')
#: The estimator's inputs.
ESTIMATOR_INPUTS = ('/sensors/gyro', '/sensors/star_tracker')


class SettlingMonitor:
    """
    Decides when a slew has settled, from a stream of (time, error, rate) samples.

    Parameters
    ----------
    error_limit : float
        Pointing error band, rad.
    rate_limit : float
        Body-rate band, rad/s.
    hold : float
        How long both must stay inside, s of simulation time.

    """

    def __init__(self, error_limit, rate_limit, hold):
        self._error_limit, self._rate_limit, self._hold = error_limit, rate_limit, hold
        self.inside_since = None  # start of the current stretch inside the band, s
        self.last_time = None
        self.last_error = None

    def update(self, time_s, error, rate):
        """Add one sample (s, rad, rad/s); return True once the slew has settled."""
        self.last_time, self.last_error = time_s, error
        if error < self._error_limit and rate < self._rate_limit:
            if self.inside_since is None:
                self.inside_since = time_s
        else:
            self.inside_since = None
        return self.settled

    @property
    def settled(self):
        """Return True when the samples have stayed inside the band for ``hold``."""
        return self.inside_since is not None and \
            self.last_time - self.inside_since >= self._hold


def _arguments(argv):
    parser = argparse.ArgumentParser(
        prog='attitude_demo', description='Closed-loop slew of the attitude_sim plant, '
        'recorded into a rosbag2 bag and plotted.')
    parser.add_argument('--target-degrees', nargs=3, type=float, default=DEFAULT_TARGET_DEG,
                        metavar=('ROLL', 'PITCH', 'YAW'),
                        help='target 3-2-1 Euler angles in degrees (default: %(default)s)')
    parser.add_argument('--output-dir', type=Path, default=Path('out'),
                        help='runs go into OUTPUT_DIR/demo_<date-time>/ (default: out)')
    parser.add_argument('--natural-frequency', type=float, default=None,
                        help="controller wn, rad/s (default: the controller's)")
    parser.add_argument('--real-time-factor', type=float, default=DEFAULT_REAL_TIME_FACTOR,
                        help='plant pace, simulated s per wall s; 0 = as fast as possible '
                             '(default: %(default)s)')
    parser.add_argument('--publish-rate', type=float, default=DEFAULT_PUBLISH_RATE,
                        help='plant samples (and control steps) per simulated s, Hz '
                             '(default: as in the configuration file)')
    parser.add_argument('--sim-limit', type=float, default=DEFAULT_SIM_LIMIT_S,
                        help='give up after this much simulation time, s (default: '
                             '%(default)s)')
    parser.add_argument('--wall-limit', type=float, default=DEFAULT_WALL_LIMIT_S,
                        help='give up after this much wall time, s (default: %(default)s)')
    parser.add_argument('--estimator', action='store_true',
                        help='close the loop on attitude_estimator (gyro and star tracker) '
                             'instead of the true state')
    return parser.parse_args(argv)


def _run_directory(output_dir):
    stem = output_dir / datetime.now().strftime('demo_%Y%m%d-%H%M%S')
    run, number = stem, 1
    while run.exists():
        number += 1
        run = stem.with_name(f'{stem.name}_{number}')
    run.mkdir(parents=True)
    return run


def _ros_list(values):
    return '[' + ', '.join(repr(float(v)) for v in values) + ']'


def last_sample_index(time_ns, publish_rate):
    """Return the index of the last sample at or before ``time_ns`` (the plant's sample grid)."""
    # Samples lie on floor(k 1e9 / rate) ns: k is the largest with k 1e9 / rate < time_ns + 1.
    return math.ceil((time_ns + 1) * Fraction(publish_rate) / 1_000_000_000) - 1


class Demo:
    """The demo's ROS side: recorder, monitor, child processes; see the module docstring."""

    def __init__(self, options, run_dir):
        self.options = options
        self.run_dir = run_dir
        self.processes = {}
        self.monitor = SettlingMonitor(math.radians(SETTLED_ERROR_DEG),
                                       math.radians(SETTLED_RATE_DEG_S), SETTLED_HOLD_S)
        self.node = rclpy.create_node('attitude_demo', parameter_overrides=[
            Parameter('use_sim_time', value=True)])
        # The demo process records every message of the graph; rclpy's C++ events executor
        # costs about a quarter of SingleThreadedExecutor's CPU per message.
        self.executor = EventsExecutor()
        self.executor.add_node(self.node)
        # Rates and errors by stamp: the settling decision is a function of the samples alone,
        # those the bag holds.
        self._rates, self._errors = {}, {}
        self._judged_ns = -1
        self._plant_status_ns = -1  # stamp of the plant's newest state status in the bag
        # Sensor name -> (the plant status it came with, the outputs it counts): the statuses
        # of a simulated second follow the plant's own on /diagnostics.
        self._sensor_outputs = {}
        self.tracker_mounting = None
        # With the estimator the controller's slew/error is relative to the estimate: the
        # settling is judged on the truth instead.
        self._target = attitude_from_parameters(
            None, [math.radians(v) for v in options.target_degrees])[0]
        errors = {'/attitude/quaternion': self._on_attitude} if options.estimator else \
            {'/slew/error': self._on_error}
        self.recorder = BagRecorder(self.node, run_dir / 'bag', observers={
            '/attitude/body_rates': self._on_rates, **errors,
            '/diagnostics': self._on_diagnostics})
        self.per_sample_topics = {**PER_SAMPLE_TOPICS, 'attitude_estimator': ESTIMATOR_TOPICS}
        self.plant_topics = [*PLANT_TOPICS, *(ESTIMATOR_INPUTS if options.estimator else ())]
        self.pause = self.node.create_client(SetBool, '/attitude_dynamics/pause')
        self.plant_parameters = AsyncParameterClient(self.node, '/attitude_dynamics')

    # -- processes ----------------------------------------------------------------------------
    def start_processes(self):
        """Start plant, controller and converter; return the names of those started."""
        params = Path(get_package_share_directory(PACKAGE)) / 'config' / CONFIG
        plant = ['-p', f'real_time_factor:={self.options.real_time_factor!r}',
                 '-p', 'lockstep:=true', '-p', 'lockstep_inputs:=[wheels/command]',
                 '-p', 'publish_clock:=true',
                 '-p', 'start_paused:=true', '-p', f'sim_time_limit:={STRETCH_S!r}']
        if self.options.publish_rate is not None:
            # The gyro samples at the control rate: the estimator answers each state.
            plant += ['-p', f'publish_rate:={self.options.publish_rate!r}',
                      '-p', f'gyro.rate:={self.options.publish_rate!r}']
        controller = ['-p', 'use_sim_time:=true', '-p', 'target_euler_321:=' + _ros_list(
            math.radians(v) for v in self.options.target_degrees)]
        if self.options.natural_frequency is not None:
            controller += ['-p', f'natural_frequency:={self.options.natural_frequency!r}']
        converter = ['-p', 'use_sim_time:=true', '-r', '~/quaternion_in:=/attitude/quaternion']
        children = [('attitude_node', plant), ('slew_controller', controller),
                    ('conversion_node', converter)]
        if self.options.estimator:
            controller += ['-r', 'attitude/quaternion:=estimate/quaternion',
                           '-r', 'attitude/body_rates:=estimate/body_rates']
            children.insert(1, ('attitude_estimator', [
                '-p', 'use_sim_time:=true', '-p', 'initial_quaternion:=[0.0, 0.0, 0.0, 1.0]']))
        for name, arguments in children:
            executable = Path(get_package_prefix(PACKAGE)) / 'lib' / PACKAGE / name
            if not executable.is_file():
                self._warn(f'{executable} is not installed; running without it')
                continue
            log = (self.run_dir / f'{name}.log').open('w')
            self.processes[name] = (subprocess.Popen(
                [str(executable), '--ros-args', '--params-file', str(params), *arguments],
                stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL), log)

    def failed_process(self, optional=('conversion_node',)):
        """Return the name of a required process that has exited (or None); drop optional ones."""
        for name, (process, log) in list(self.processes.items()):
            if process.poll() is not None:
                if name not in optional:
                    return name
                self._warn(f'{name} exited with status {process.returncode}; running without '
                           f'it (see {self.run_dir / (name + ".log")})')
                log.close()
                del self.processes[name]
        return None

    def stop_processes(self):
        """SIGINT every child at once (they shut down in parallel); kill any that hangs."""
        for process, _ in self.processes.values():
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
        deadline = time.monotonic() + STOP_TIMEOUT_S
        for name, (process, log) in list(self.processes.items()):
            try:
                process.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                self._warn(f'{name} ignored SIGINT for {STOP_TIMEOUT_S:g} s; killed')
                process.kill()
                process.wait()
            log.close()
            del self.processes[name]

    # -- graph --------------------------------------------------------------------------------
    def _subscribers(self, topic):
        return {info.node_name for info in self.node.get_subscriptions_info_by_topic(topic)}

    def graph_ready(self):
        """Return True when the plant, controller and converter are all connected."""
        node = self.node
        if not self.recorder.matched(self.plant_topics):
            return False
        state = ('/estimate/quaternion', '/estimate/body_rates') if self.options.estimator \
            else ('/attitude/quaternion', '/attitude/body_rates')
        if 'slew_controller' in self.processes and not (
                node.count_publishers('/wheels/command') and
                'attitude_dynamics' in self._subscribers('/wheels/command') and
                all({'slew_controller'} <= self._subscribers(topic)
                    for topic in (*state, '/wheels/state'))):
            return False
        if 'attitude_estimator' in self.processes and not (
                self.recorder.matched(ESTIMATOR_TOPICS) and
                all({'attitude_estimator'} <= self._subscribers(topic)
                    for topic in ESTIMATOR_INPUTS)):
            return False
        if 'conversion_node' in self.processes and \
                'attitude_converter' not in self._subscribers('/attitude/quaternion'):
            return False
        return self.pause.service_is_ready() and self.plant_parameters.services_are_ready()

    def spin_until(self, predicate, timeout_s):
        """Spin until ``predicate()``; False on timeout or when a required process died."""
        deadline = time.monotonic() + timeout_s
        while not predicate():
            if time.monotonic() > deadline or self.failed_process() is not None:
                return False
            self.executor.spin_once(timeout_sec=0.01)
        return True

    def _call(self, future):
        self.executor.spin_until_future_complete(future, timeout_sec=5.0)
        return future.result() if future.done() else None

    def set_paused(self, paused):
        """Pause or resume the plant; True when it answered."""
        result = self._call(self.pause.call_async(SetBool.Request(data=paused)))
        return result is not None and result.success

    def plant_parameter(self, name):
        """Return the plant's value of parameter ``name`` (None when it does not answer)."""
        result = self._call(self.plant_parameters.get_parameters([name]))
        return None if result is None else parameter_value_to_python(result.values[0])

    def run_stretch(self, end_s):
        """Let the plant run to ``end_s`` of simulation time; True once it resumed."""
        result = self._call(self.plant_parameters.set_parameters(
            [Parameter('sim_time_limit', value=float(end_s))]))
        return result is not None and all(r.successful for r in result.results) and \
            self.set_paused(False)

    def stretch_recorded(self, samples, end_ns):
        """
        Return True when the bag has a stretch's every message.

        ``samples`` messages on every per-sample topic, the plant's state status of the last
        whole second at or before ``end_ns`` and the sensor statuses that follow it, and every
        sensor output they count (the sensors' rates and outages are theirs: counted, not
        computed here).
        """
        counts = self.recorder.counts
        second_ns = end_ns // 1_000_000_000 * 1_000_000_000
        return all(counts.get(topic, 0) >= samples for name in self.processes
                   for topic in self.per_sample_topics[name]) and \
            self._plant_status_ns >= second_ns and \
            all(status_ns >= second_ns and counts.get(f'/sensors/{name}', 0) >= outputs
                for name, (status_ns, outputs) in self._sensor_outputs.items())

    # -- monitoring ---------------------------------------------------------------------------
    def _on_rates(self, message):
        self._rates[nanoseconds_from_stamp(message.header.stamp)] = \
            math.sqrt(sum(v * v for v in vector3_values(message.vector)))

    def _on_error(self, message):
        self._errors[nanoseconds_from_stamp(message.header.stamp)] = \
            math.sqrt(sum(v * v for v in vector3_values(message.vector)))

    def _on_attitude(self, message):
        stamp_ns = nanoseconds_from_stamp(message.header.stamp)
        _, (angle,) = attitude_errors(([stamp_ns], [self._target]),
                                      ([stamp_ns], [quaternion_values(message.quaternion)]))
        self._errors[stamp_ns] = angle

    def _on_diagnostics(self, message):
        for status in message.status:
            if status.name.endswith(': attitude plant'):
                self._plant_status_ns = max(self._plant_status_ns,
                                            nanoseconds_from_stamp(message.header.stamp))
            elif ': sensor ' in status.name and status.hardware_id == '/attitude_dynamics':
                outputs = next(int(kv.value) for kv in status.values if kv.key == 'outputs')
                self._sensor_outputs[status.name.rpartition(' ')[2]] = \
                    (self._plant_status_ns, outputs)

    def judge(self, until_ns):
        """Feed the monitor every sample up to ``until_ns``, in stamp order; return settled."""
        for stamp in sorted(s for s in self._errors if self._judged_ns < s <= until_ns):
            self.monitor.update(stamp * 1e-9, self._errors.pop(stamp), self._rates.pop(stamp))
            self._judged_ns = stamp
        return self.monitor.settled

    def _warn(self, text):
        self.node.get_logger().warning(text)


def run(options):
    """Run the demo with parsed ``options``; return the exit status."""
    run_dir = _run_directory(options.output_dir)
    phases = {}  # phase name -> wall seconds, for the report
    mark = time.monotonic()
    demo = Demo(options, run_dir)
    try:
        demo.start_processes()
        if not demo.spin_until(demo.graph_ready, STARTUP_TIMEOUT_S):
            failed = demo.failed_process()
            print(f'attitude_demo: the graph did not come up in {STARTUP_TIMEOUT_S:g} s'
                  + (f' ({failed} exited; see {run_dir / (failed + ".log")})' if failed else ''),
                  file=sys.stderr)
            return 1
        rate = demo.plant_parameter('publish_rate')
        # For the plot: the bag holds the tracker's mounting only with TF (or the estimator).
        demo.tracker_mounting = demo.plant_parameter('star_tracker.mounting_quaternion')
        time.sleep(min(max(MATCH_MARGIN_S, 0.5 * (time.monotonic() - mark)), MAX_MATCH_MARGIN_S))
        phases['start-up'], mark = time.monotonic() - mark, time.monotonic()
        deadline = mark + options.wall_limit
        failed, end_s = None, 0.0
        while not demo.monitor.settled and end_s < options.sim_limit and \
                time.monotonic() < deadline:
            end_s = min(end_s + STRETCH_S, options.sim_limit)
            if not demo.run_stretch(end_s):
                print('attitude_demo: the plant did not start (~/pause false failed)',
                      file=sys.stderr)
                return 1
            end_ns = round(end_s * 1e9)
            samples = last_sample_index(end_ns, rate) + 1
            if not demo.spin_until(lambda: demo.stretch_recorded(samples, end_ns),
                                   STRETCH_LIMIT_S):
                failed = demo.failed_process() or 'the recording'
                break
            demo.judge(end_ns)
        simulated = end_s
        phases['run'], mark = time.monotonic() - mark, time.monotonic()
        demo.recorder.close()
        demo.stop_processes()
        phases['stop'], mark = time.monotonic() - mark, time.monotonic()
        _report(demo, run_dir, failed, options, simulated)
        phases['plot'] = time.monotonic() - mark
        print('  wall time: ' + ', '.join(f'{name} {seconds:.1f} s'
                                          for name, seconds in phases.items()) +
              f' for {simulated:.1f} s simulated')
        return 0 if demo.monitor.settled else 1
    finally:
        demo.recorder.close()
        demo.stop_processes()
        demo.node.destroy_node()


def _report(demo, run_dir, failed, options, simulated):
    monitor = demo.monitor
    final = math.degrees(monitor.last_error) if monitor.last_error is not None else math.nan
    if monitor.settled:
        print(f'attitude_demo: slew to roll/pitch/yaw {tuple(options.target_degrees)} deg '
              f'settled at t = {monitor.inside_since:.2f} s (simulation time); final pointing '
              f'error {final:.4f} deg')
    else:
        reason = f'{failed} exited' if failed else 'limit reached'
        print(f'attitude_demo: NOT settled ({reason}) after {simulated:.2f} s of simulation '
              f'time; final pointing error {final:.4f} deg')
    counts = demo.recorder.counts
    print(f'  bag:  {run_dir / "bag"}  ({sum(counts.values())} messages on {len(counts)} '
          'topics)')
    mounting = demo.tracker_mounting
    try:
        if options.estimator:
            print(_estimation_report(run_dir / 'bag', mounting))
        print(f'  plot: {plot_bag(run_dir / "bag", run_dir / "plot.png", None, mounting)}')
    except PlotError as error:
        print(f'  plot: not written: {error}')
    print(f'  logs: {run_dir}/*.log')


def _estimation_report(bag, mounting):
    """Return the report's line on the estimate's and the tracker's errors against the truth."""
    series = read_series(bag)
    truth = series['attitude/quaternion']
    arcsec = math.degrees(1.0) * 3600.0
    parts = []
    for name, label, q_bs in (('estimate/quaternion', 'estimate', None),
                              ('sensors/star_tracker', 'star tracker', mounting)):
        times, angles = attitude_errors(truth, series[name], *([q_bs] if q_bs else []))
        if angles:
            rms = math.sqrt(sum(a * a for a in angles) / len(angles)) * arcsec
            parts.append(f'{label} rms {rms:.1f} max {max(angles) * arcsec:.1f} arcsec over '
                         f'{len(angles)} stamps')
    return '  attitude error against the truth: ' + ('; '.join(parts) or 'none recorded')


def main(args=None):
    """Entry point of ``attitude_demo``."""
    options = _arguments(sys.argv[1:] if args is None else args)
    rclpy.init()
    try:
        return run(options)
    except (KeyboardInterrupt, ExternalShutdownException):
        print('attitude_demo: interrupted', file=sys.stderr)
        return 1
    finally:
        rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
