# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node benchmark: speed as fast as possible, and timing quality in real time.

Runs the installed ``attitude_node`` as a subprocess (as ``ros2 run`` would) and measures it
from a separate process with rclpy:

* as fast as possible (``real_time_factor: 0``, ``/clock``), 1 kHz integration, 100 Hz
  publishing: achieved real-time factor with every output (Odometry, Pose and the markers at
  their own 5 Hz included) and with only the state outputs (``outputs`` set to quaternion,
  euler, body_rates, imu, angular_momentum), side by side, against the pure simulator (the
  same stepping with no ROS) as the baseline in the same run, the probe subscribed to every
  topic (the plant writes no topic nobody subscribes to: every run with a target has each
  written), and once more with the probe on the quaternion and the body rates only; the
  machine's load average is
  printed with them; and the spacecraft of ``config/cubesat_adcs.yaml`` (four reaction wheels,
  gravity gradient, the magnetic field and magnetorquers: every one of its topics published)
  against its own pure simulator; and every output with all four sensors on at their
  typical rates (gyro 100 Hz, star tracker 4 Hz, magnetometer and sun sensor 10 Hz, with noise;
  a 500 km orbit and the field, which the magnetometer needs), side by side with the same plant
  without the sensors;
* the ceiling of each run with a target: the time per simulated second of the same plant's
  pure simulator, measured just before the run, plus that of the run's writes alone, measured
  just after it (:mod:`bench.write_floor`: the same topics, types and QoS written as bytes made
  once, to the same probe, by a process that does nothing else); a target above its run's
  ceiling cannot be met by any filling of the messages on this machine at that moment;
* and the ceiling from inside each of those runs: the node's own pace status says which share
  of its wall time went into the simulator and into the middleware's writes; the factor
  divided by their sum is what the node would reach if nothing else took any time (its writes
  as they cost there, to a reader that keeps up better than the writes alone let it);
* real time (``real_time_factor: 1``), 1 kHz / 100 Hz: CPU of the node process, publish-period
  jitter, torque-command-to-first-affected-sample latency, and drift of simulation time against
  wall time (``--drift-seconds``, 600 for the 10-minute figure). Publish times are the DDS
  source timestamps of the samples (when the plant published them); the same figures at the
  time this Python subscriber got them are printed too, for comparison.

Run: ``make bench`` or ``source env.sh && python -m bench.bench_node [--drift-seconds 600]``.
"""

import argparse
import json
import os
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix, get_package_share_directory
from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.nodes.messages import message_class
from attitude_sim.nodes.plant_parameters import build_config, check_combination, PLANT_PARAMETERS
from attitude_sim.nodes.plant_topics import (OUTPUT_NAMES, PART_TOPICS, published_topics,
                                             STATE_OUTPUTS, TF_AVAILABLE, topic_of)
from bench.common import print_table
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy

INERTIA = [4.0, 7.0, 9.0]
INITIAL_RATES = [0.3, 0.02, -0.2]  # rad/s: every run as fast as possible
COMMON = ['-p', 'inertia:=[4.0, 7.0, 9.0]', '-p', 'integration_step:=0.001',
          '-p', 'publish_rate:=100.0', '-p', 'integrator:=rk4']
QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
TARGETS = {'rtf': 45.0, 'rtf_state': 50.0, 'cpu': 15.0, 'jitter_ms': 2.0,
           'latency_ms': 10.0 + 2.0, 'drift_ms': 1.0, 'spacecraft_rtf': 40.0,
           'sensors_rtf': 40.0}
# The spacecraft run: the installed example with every part on, at the benchmark's rates.
SPACECRAFT = ['-p', 'integration_step:=0.001', '-p', 'publish_rate:=100.0',
              '-p', 'integrator:=rk4']
# The sensor runs: a free body in orbit with the field, then the same with the four sensors.
ORBIT_VALUES = {'orbit_altitude': 500000.0, 'magnetic_field': True}
IN_ORBIT = [word for name, value in ORBIT_VALUES.items()
            for word in ('-p', f'{name}:={json.dumps(value)}')]
SENSORS = ['-p', 'sensors:=[gyro, star_tracker, magnetometer, sun]',
           '-p', 'gyro.angle_random_walk:=1e-4', '-p', 'gyro.rate_random_walk:=1e-6',
           '-p', 'star_tracker.cross_boresight_noise_arcsec:=5.0',
           '-p', 'star_tracker.about_boresight_noise_arcsec:=40.0',
           '-p', 'magnetometer.noise:=[1e-7]', '-p', 'sun.angular_noise:=0.005']


def start_node(*parameters, common=COMMON):
    exe = os.path.join(get_package_prefix('attitude_sim'), 'lib', 'attitude_sim',
                       'attitude_node')
    return subprocess.Popen([exe, '--ros-args', *common, *parameters],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def spacecraft_file():
    """Return the installed ``cubesat_adcs.yaml`` (four wheels, orbit, field, torquers)."""
    return os.path.join(get_package_share_directory('attitude_sim'), 'config',
                        'cubesat_adcs.yaml')


def spacecraft_config():
    """Return the simulator configuration the node builds from the spacecraft run's values."""
    import yaml
    with open(spacecraft_file()) as stream:
        return plant_config(yaml.safe_load(stream)['/**']['ros__parameters'])


def plant_config(given):
    """Return the simulator configuration the node builds from ``given`` at the bench's rates."""
    given = dict(given, integration_step=0.001, publish_rate=100.0, integrator='rk4')
    values = {spec.name: spec.validate(given.get(spec.name, spec.default))
              for spec in PLANT_PARAMETERS}
    check_combination(values)
    return build_config(values)[0]


def in_orbit_config():
    """Return the configuration of the in-orbit runs (no sensors: they are not the simulator)."""
    return plant_config({'inertia': INERTIA, 'initial_body_rates': INITIAL_RATES,
                         **ORBIT_VALUES})


def cpu_seconds(pid):
    with open(f'/proc/{pid}/stat') as stat:
        fields = stat.read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


class Probe:
    """
    Receives the plant's samples in this process, with receive wall times.

    It subscribes to ``attitude/quaternion`` and ``attitude/body_rates``; with ``every_topic``
    to every per-sample topic of the plant too (``attitude/markers`` and ``/clock`` included),
    so that the plant writes each of them (it skips a topic nobody subscribes to).
    """

    def __init__(self, context, every_topic=False):
        self.node = rclpy.create_node('bench_probe', context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        # (receive ns, publish ns at the plant, stamp ns, wx); wall times on the system clock,
        # the publish time is DDS's source timestamp, free of this process's scheduling.
        self.rates = []
        self.quaternions = 0
        # (receive ns, wall share simulating, wall share writing) of the plant's pace statuses.
        self.shares = []
        self.node.create_subscription(Vector3Stamped, 'attitude/body_rates', self._on_rates, QOS)
        self.node.create_subscription(QuaternionStamped, 'attitude/quaternion',
                                      self._on_quaternion, QOS)
        self.torque = self.node.create_publisher(Vector3Stamped, 'torque', 10)
        if every_topic:
            for topic, type_name in published_topics().items():
                if topic not in ('attitude/quaternion', 'attitude/body_rates', '/diagnostics'):
                    self.node.create_subscription(message_class(type_name), topic,
                                                  lambda _: None, QOS)
            self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_status, QOS)

    def _on_status(self, array):
        for status in array.status:
            if status.name.endswith(': pace and inputs'):
                values = {pair.key: pair.value for pair in status.values}
                self.shares.append((time.time_ns(), float(values['wall_share_simulating']),
                                    float(values['wall_share_writing'])))

    def _on_rates(self, message, info):
        stamp = message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec
        self.rates.append((time.time_ns(), info['source_timestamp'], stamp, message.vector.x))

    def _on_quaternion(self, _):
        self.quaternions += 1

    def spin(self, seconds, every=None):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.005)
            if every is not None:
                every()

    def wait_for_samples(self, timeout_s=20):
        deadline = time.monotonic() + timeout_s
        while not self.rates:
            if time.monotonic() > deadline:
                raise RuntimeError('attitude_node published nothing')
            self.executor.spin_once(timeout_sec=0.01)


def pure_simulator_rtf(seconds=2.0, config=None):
    simulator = AttitudeSimulator(config or SimulatorConfig(
        inertia=Inertia.from_values(INERTIA), initial_quaternion=(0, 0, 0, 1),
        initial_body_rates=INITIAL_RATES, integration_step_ns=1_000_000, integrator='rk4',
        publish_rate=100.0))
    start = time.perf_counter()
    simulator.advance(int(seconds * 1e9))
    return seconds / (time.perf_counter() - start)


def outputs_argument(outputs):
    """Return the ``-p outputs:=[...]`` override selecting ``outputs``."""
    return ['-p', f'outputs:=[{", ".join(outputs)}]']


def as_fast_as_possible(context, seconds, outputs=OUTPUT_NAMES, spacecraft=False, extra=(),
                        every_topic=True):
    if spacecraft:
        node = start_node('-p', 'real_time_factor:=0.0', '-p', 'publish_clock:=true',
                          common=['--params-file', spacecraft_file(), *SPACECRAFT])
    else:
        node = start_node('-p', 'real_time_factor:=0.0', '-p', 'publish_clock:=true',
                          '-p', f'initial_body_rates:={INITIAL_RATES}',
                          *outputs_argument(outputs), *extra)
    probe = Probe(context, every_topic)
    try:
        probe.wait_for_samples()
        _, first_wall, first_stamp, _ = probe.rates[-1]
        first_cpu, first_probe_cpu = cpu_seconds(node.pid), time.process_time()
        probe.spin(seconds)
        _, last_wall, last_stamp, _ = probe.rates[-1]
        last_cpu, last_probe_cpu = cpu_seconds(node.pid), time.process_time()
        stamps = [s for _, _, s, _ in probe.rates]
        # The statuses of whole seconds within the run (each covers the second before it).
        shares = [(simulating, writing) for wall, simulating, writing in probe.shares
                  if first_wall + 1e9 <= wall <= last_wall]
    finally:
        node.terminate()
        node.wait(10)
        probe.node.destroy_node()
    gaps = int(np.count_nonzero(np.diff(stamps) != 10_000_000))
    simulated_s, wall_s = (last_stamp - first_stamp) * 1e-9, (last_wall - first_wall) * 1e-9
    # Per CPU second of the node: what it reaches with a core of its own (a loaded machine
    # takes the wall-clock figure down with it, much less this one).
    result = {'rtf': simulated_s / wall_s,
              'rtf_cpu': simulated_s / max(last_cpu - first_cpu, 1e-9), 'gaps': gaps,
              'samples': len(stamps), 'node_cores': (last_cpu - first_cpu) / wall_s,
              # This process: the probe with its middleware's threads.
              'probe_cores': (last_probe_cpu - first_probe_cpu) / wall_s}
    if every_topic:  # nan when the run held no whole second
        result['simulating'], result['writing'] = np.mean(shares, axis=0) if shares else (
            np.nan, np.nan)
        result['inner_ceiling'] = result['rtf'] / (result['simulating'] + result['writing'])
    return result


def floor_topics(outputs, sensors=False):
    """
    Return ``{topic: every}``: what a run writes, each topic every ``every``-th 100 Hz sample.

    As the runs configure the plant: the markers at 5 Hz, ``/diagnostics`` at 1 Hz (the least:
    a status change adds one); with ``sensors``, in orbit: the orbit, LVLH and field topics and
    the sensors at the rates of :data:`SENSORS` (their defaults: gyro 100 Hz, tracker 4 Hz,
    magnetometer 10 Hz) but for the sun sensor, which in these runs never has the Sun in its
    field of view and writes nothing (counted: every topic subscribed, in real time). Never
    more than the plant writes, so that the ceiling stays an upper bound.
    """
    topics = {topic_of(output).topic: 20 if output == 'markers' else 1 for output in outputs
              if output != 'tf' or TF_AVAILABLE}
    topics.update({'/clock': 1, '/diagnostics': 100})
    if sensors:  # every part's topic but the wheels'
        topics.update((topic, 1) for topic in PART_TOPICS if topic != 'wheels/state')
        topics.update({'sensors/gyro': 1, 'sensors/star_tracker': 25,
                       'sensors/magnetometer': 10})
    return topics


def write_floor(context, topics, samples=10000):
    """
    Return wall s per sample of ``topics``' writes alone (:mod:`bench.write_floor`).

    To the same probe as the plant's runs, every topic subscribed: the writes go to another
    process, as the plant's do.
    """
    probe = Probe(context, every_topic=True)
    floor = subprocess.Popen(
        [sys.executable, '-m', 'bench.write_floor', '--samples', str(samples),
         *(f'{topic}={every}' for topic, every in topics.items())],
        stdout=subprocess.PIPE, text=True, cwd=os.path.dirname(os.path.dirname(__file__)))
    try:
        while floor.poll() is None:
            probe.spin(0.1)
        output = floor.stdout.read()
        if floor.returncode:
            raise RuntimeError(f'bench.write_floor failed ({floor.returncode})')
    finally:
        if floor.poll() is None:
            floor.kill()
        probe.node.destroy_node()
    return json.loads(output.strip().splitlines()[-1])['wall_s_per_sample']


def with_ceiling(context, seconds, outputs, sensors=False):
    """
    Return :func:`as_fast_as_possible`'s figures with the run's ``ceiling`` and ``floor``.

    The ceiling: the pure simulator of the same plant just before the run and the same writes
    alone just after it (the machine's speed drifts within minutes).
    """
    pure = pure_simulator_rtf(config=in_orbit_config() if sensors else None)
    result = as_fast_as_possible(context, seconds, outputs,
                                 extra=IN_ORBIT + SENSORS if sensors else ())
    result['floor'] = write_floor(context, floor_topics(outputs, sensors))
    result['ceiling'] = ceiling(pure, result['floor'])
    return result


def ceiling(pure_rtf, floor_s_per_sample):
    """Return the real-time factor of the integration and the writes alone (100 Hz samples)."""
    return 1.0 / (1.0 / pure_rtf + 100 * floor_s_per_sample)


def real_time(context, seconds):
    node = start_node('-p', 'real_time_factor:=1.0', '-p', 'initial_body_rates:=[0.0, 0.0, 0.0]')
    probe = Probe(context, every_topic=True)
    toggles = []  # (send wall ns, new torque)
    state = {'next': 0.0, 'torque': 0.0}
    rng = np.random.default_rng(1)

    def toggle():
        now = time.monotonic()
        if now >= state['next']:
            state['torque'] = 0.4 if state['torque'] <= 0 else -0.4
            message = Vector3Stamped()
            message.vector.x = state['torque']
            toggles.append((time.time_ns(), state['torque']))
            probe.torque.publish(message)
            state['next'] = now + rng.uniform(0.15, 0.25)

    try:
        probe.wait_for_samples()
        probe.spin(1.0)  # discovery of the torque publisher
        cpu0, wall0 = cpu_seconds(node.pid), time.monotonic()
        start_index = len(probe.rates)
        probe.spin(seconds, every=toggle)
        cpu = (cpu_seconds(node.pid) - cpu0) / (time.monotonic() - wall0) * 100
    finally:
        node.terminate()
        node.wait(10)
        probe.node.destroy_node()
    samples = np.array(probe.rates[start_index:], dtype=float)
    received, walls, stamps, wx = samples[:, 0], samples[:, 1], samples[:, 2], samples[:, 3]
    period_error = np.abs(np.diff(walls) - np.diff(stamps)) / 1e6
    received_error = np.abs(np.diff(received) - np.diff(stamps)) / 1e6
    # Drift: receive time minus stamp, minimum over a window (delivery delay filtered out), at
    # the start versus at the end of the run.
    offset = walls - stamps
    window = min(500, len(offset) // 4)
    drift = (np.min(offset[-window:]) - np.min(offset[:window])) / 1e6
    latencies = first_affected_latencies(toggles, walls, wx)
    return {'cpu': cpu, 'jitter_p99': float(np.percentile(period_error, 99)),
            'received_jitter_p99': float(np.percentile(received_error, 99)),
            'received_latency_p99': float(np.percentile(
                first_affected_latencies(toggles, received, wx), 99)),
            'latency_p50': float(np.percentile(latencies, 50)),
            'latency_p99': float(np.percentile(latencies, 99)), 'drift': float(drift),
            'toggles': len(latencies), 'samples': len(walls)}


def first_affected_latencies(toggles, walls, wx):
    """
    Wall ms from each torque toggle to the first sample whose rate increment changed.

    About a principal axis from rest under a constant torque the rate grows by exactly the same
    amount every publish period, so the first increment that differs from the one before marks
    the first sample the new command touched (it may still have the old sign, when the command
    arrived late in the interval). Only samples received after the command can be touched.
    """
    latencies = []
    for sent_ns, _ in toggles:
        for k in range(max(int(np.searchsorted(walls, sent_ns)), 2), len(wx)):
            if abs((wx[k] - wx[k - 1]) - (wx[k - 1] - wx[k - 2])) > 1e-9:
                latencies.append((walls[k] - sent_ns) / 1e6)
                break
    return np.array(latencies)


def shares_text(run):
    """Return a run's wall-time shares simulating and writing as ``'34 / 45'`` (per cent)."""
    return f'{100 * run["simulating"]:.0f} / {100 * run["writing"]:.0f}'


def verdict(ok):
    return 'met' if ok else 'NOT met'


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--fast-seconds', type=float, default=10.0)
    parser.add_argument('--real-time-seconds', type=float, default=30.0)
    parser.add_argument('--drift-seconds', type=float, default=None,
                        help='length of the real-time run (default: --real-time-seconds)')
    args = parser.parse_args(argv)
    run_seconds = args.drift_seconds or args.real_time_seconds
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        baseline = pure_simulator_rtf()
        # Alternated, so that a change of the machine's load hits both alike.
        load = os.getloadavg()[0]
        every = with_ceiling(context, args.fast_seconds, OUTPUT_NAMES)
        state = with_ceiling(context, args.fast_seconds, STATE_OUTPUTS)
        every_again = with_ceiling(context, args.fast_seconds, OUTPUT_NAMES)
        every_unheard = as_fast_as_possible(context, args.fast_seconds, every_topic=False)
        load = max(load, os.getloadavg()[0])
        spacecraft_baseline = pure_simulator_rtf(config=spacecraft_config())
        spacecraft = as_fast_as_possible(context, args.fast_seconds, spacecraft=True)
        in_orbit = as_fast_as_possible(context, args.fast_seconds, extra=IN_ORBIT)
        sensors = with_ceiling(context, args.fast_seconds, OUTPUT_NAMES, sensors=True)
        sensors_state = as_fast_as_possible(context, args.fast_seconds, STATE_OUTPUTS,
                                            extra=IN_ORBIT + SENSORS)
        rt = real_time(context, run_seconds)
    finally:
        rclpy.try_shutdown(context=context)
    print_table(['measure', 'value', 'target', 'verdict'], [
        ['pure simulator, 1 kHz rk4, no ROS (baseline): real-time factor', f'{baseline:.0f}',
         '-', '-'],
        ['attitude_node as fast as possible, 1 kHz / 100 Hz, every output, each topic '
         'subscribed by the probe: real-time factor (two runs, around the next)',
         f'{every["rtf"]:.0f}, {every_again["rtf"]:.0f}', f'>= {TARGETS["rtf"]:.0f}',
         verdict(min(every['rtf'], every_again['rtf']) >= TARGETS['rtf'])],
        ['  the ceiling of each run: its pure simulator (just before) with its writes alone '
         '(just after)', f'{every["ceiling"]:.0f}, {every_again["ceiling"]:.0f}', '-', '-'],
        ['  the same with the state outputs only (outputs: ' + ', '.join(STATE_OUTPUTS) + ')',
         f'{state["rtf"]:.0f}', f'>= {TARGETS["rtf_state"]:.0f}',
         verdict(state['rtf'] >= TARGETS['rtf_state'])],
        ['  the ceiling of that run', f'{state["ceiling"]:.0f}', '-', '-'],
        ['  the writes alone (bench.write_floor: the same topics and QoS, bytes made once, '
         'nothing else; to the same probe), us per sample: every output (two runs) / state '
         'outputs', f'{every["floor"] * 1e6:.0f}, {every_again["floor"] * 1e6:.0f} / '
         f'{state["floor"] * 1e6:.0f}', '-', '-'],
        ["  inside the node (its pace status, the run's whole seconds): wall time simulating "
         '/ writing, %: every output (two runs); state outputs',
         '; '.join(shares_text(run) for run in (every, every_again, state)), '-', '-'],
        ['  the ceiling from inside: the factor if nothing but that simulating and writing took '
         'time: every output (two runs) / state outputs',
         f'{every["inner_ceiling"]:.0f}, {every_again["inner_ceiling"]:.0f} / '
         f'{state["inner_ceiling"]:.0f}', '-', '-'],
        ['  every output, the probe subscribed to quaternion and body rates only (the plant '
         'writes no topic nobody subscribes to)', f'{every_unheard["rtf"]:.0f}', '-', '-'],
        ['  per CPU second of the node: every output (two runs) / state outputs only',
         f'{every["rtf_cpu"]:.0f}, {every_again["rtf_cpu"]:.0f} / {state["rtf_cpu"]:.0f}', '-',
         '-'],
        ['  cores busy during them, the node + the probe (the machine has 2): every output '
         '(two runs) / state outputs', ' / '.join(
             f'{run["node_cores"]:.2f} + {run["probe_cores"]:.2f}'
             for run in (every, every_again, state)), '-', '-'],
        ['  load average (1 min) of the machine during these runs', f'{load:.2f}', '-', '-'],
        # A Python subscriber cannot take ~35k messages/s: gaps here measure the probe.
        ['  samples received by the Python probe / gaps in them (every output, first run)',
         f'{every["samples"]} / {every["gaps"]}', '-', '-'],
        ['pure simulator, 4 wheels + gravity gradient + field + torquers (baseline)',
         f'{spacecraft_baseline:.0f}', '-', '-'],
        ['attitude_node, the same spacecraft (cubesat_adcs.yaml), 1 kHz / 100 Hz, all topics',
         f'{spacecraft["rtf"]:.0f}', f'>= {TARGETS["spacecraft_rtf"]:.0f}',
         verdict(spacecraft['rtf'] >= TARGETS['spacecraft_rtf'])],
        ['attitude_node in orbit with the field, every output, no sensors (baseline)',
         f'{in_orbit["rtf"]:.0f}', '-', '-'],
        ['  the same with the four sensors on (gyro 100 Hz, tracker 4 Hz, magnetometer and sun '
         '10 Hz)', f'{sensors["rtf"]:.0f}', f'>= {TARGETS["sensors_rtf"]:.0f}',
         verdict(sensors['rtf'] >= TARGETS['sensors_rtf'])],
        ['  the same, state outputs only (the orbit, LVLH and field topics still published)',
         f'{sensors_state["rtf"]:.0f}', f'>= {TARGETS["sensors_rtf"]:.0f}',
         verdict(sensors_state['rtf'] >= TARGETS['sensors_rtf'])],
        ['  the ceiling of the run with the sensors (its pure simulator in orbit, without the '
         'sensors: an upper bound) / its writes alone, us per sample',
         f'{sensors["ceiling"]:.0f} / {sensors["floor"] * 1e6:.0f}', '-', '-'],
        ['  inside that run: wall time simulating / writing, % / the ceiling from inside',
         f'{shares_text(sensors)} / {sensors["inner_ceiling"]:.0f}', '-', '-'],
        ['real time, 1 kHz / 100 Hz: node CPU, % of one core', f'{rt["cpu"]:.1f}',
         f'<= {TARGETS["cpu"]:.0f}', verdict(rt['cpu'] <= TARGETS['cpu'])],
        ['  publish period jitter p99 (DDS source timestamps), ms', f'{rt["jitter_p99"]:.2f}',
         f'<= {TARGETS["jitter_ms"]:.0f}', verdict(rt['jitter_p99'] <= TARGETS['jitter_ms'])],
        ['  the same at this Python subscriber (its own scheduling added), ms',
         f'{rt["received_jitter_p99"]:.2f}', '-', '-'],
        [f'  torque -> first affected sample p50 / p99, ms ({rt["toggles"]} commands)',
         f'{rt["latency_p50"]:.2f} / {rt["latency_p99"]:.2f}',
         f'<= {TARGETS["latency_ms"]:.0f}', verdict(rt['latency_p99'] <= TARGETS['latency_ms'])],
        ['  the same p99 until received by this Python subscriber, ms',
         f'{rt["received_latency_p99"]:.2f}', '-', '-'],
        [f'  drift of simulation vs wall time over {run_seconds:g} s, ms', f'{rt["drift"]:.3f}',
         f'<= {TARGETS["drift_ms"]:.0f}', verdict(abs(rt['drift']) <= TARGETS['drift_ms'])],
    ], title='attitude_node')


if __name__ == '__main__':
    main()
