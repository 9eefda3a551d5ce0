# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
attitude_node in lockstep: every sample answered, commands held over exactly [t_k, t_{k+1}).

The truth is the pure simulator fed the same commands at the same samples (and, closed loop,
the ROS-free control law): in lockstep the node's trajectory must equal it to the bit.
"""

from attitude_sim.core.control import SlewController
from attitude_sim.core.dynamics import Inertia
from attitude_sim.core.simulator import AttitudeSimulator, SimulatorConfig
from attitude_sim.nodes.attitude_estimator import AttitudeEstimatorNode
from attitude_sim.nodes.attitude_node import AttitudeNode
from attitude_sim.nodes.slew_controller import SlewControllerNode, target_from
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import QuaternionStamped, Vector3Stamped
import pytest
import rclpy
from rclpy.parameter import Parameter
from ros_harness import (Collector, DEADLINE_S, ros_context, run_installed_loop, spin_for,
                         spin_until, stamp_ns, start_executable, status_values, statuses)
from sensor_msgs.msg import Imu
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import MarkerArray

MOMENTS = [0.185, 0.144, 0.061]
RATES = [0.02, -0.015, 0.03]
TARGET_321 = [0.5, -0.3, 1.0]  # roll, pitch, yaw, rad
GAINS = {'natural_frequency': 0.3, 'damping_ratio': 1.0, 'max_torque': 0.002}
STEP_NS = 1_000_000


def plant_settings(publish_rate, **extra):
    settings = {'inertia': MOMENTS, 'initial_body_rates': RATES, 'integration_step': 0.001,
                'publish_rate': publish_rate, 'lockstep': True, 'real_time_factor': 0.0,
                'publish_clock': True}
    settings.update(extra)
    return settings


def overrides(settings):
    return [Parameter(name, value=value) for name, value in settings.items()]


def pure_simulator(publish_rate):
    return AttitudeSimulator(SimulatorConfig(
        inertia=Inertia.from_values(MOMENTS), initial_quaternion=(0.0, 0.0, 0.0, 1.0),
        initial_body_rates=tuple(RATES), integration_step_ns=STEP_NS, integrator='rk4',
        publish_rate=publish_rate))


def closed_loop_truth(publish_rate, samples):
    """Return the states of the pure closed loop: the law's torque at t_k held to t_{k+1}."""
    simulator = pure_simulator(publish_rate)
    target = target_from({'target_quaternion': None, 'target_euler_321': TARGET_321})
    law = SlewController(MOMENTS, target, GAINS['natural_frequency'], GAINS['damping_ratio'],
                         GAINS['max_torque'])
    states = simulator.advance(0)
    while len(states) < samples:
        state = states[-1]
        simulator.set_torque_command(law.torque(state.quaternion, state.body_rates))
        states.append(simulator.advance_to_next_sample())
    return states


def quaternion(message):
    q = message.quaternion
    return (q.x, q.y, q.z, q.w)


def vector(message):
    return (message.vector.x, message.vector.y, message.vector.z)


def rates(message):
    v = message.angular_velocity
    return (v.x, v.y, v.z)


def orientation(message):
    q = message.orientation
    return (q.x, q.y, q.z, q.w)


def pace_counts(got):
    """Return the values of the last pace status (the lockstep counts)."""
    return status_values(statuses(got.messages['/diagnostics'], 'pace and inputs')[-1])


# With sensors sampling between the truth samples (a 100 Hz gyro at 50 Hz): the plant waits
# at the truth samples only, and the sensors leave the loop's trajectory as it is.
SENSORS_BETWEEN = {'sensors': ['gyro', 'star_tracker'], 'gyro.rate': 100.0,
                   'gyro.angle_random_walk': 1e-4}


# At 1 Hz a sample period (1000 steps) takes longer than one burst: the plant must go on after
# the burst that a command started.
@pytest.mark.parametrize('publish_rate, extra', [(50.0, {}), (333.0, {}), (1000.0, {}),
                                                 (50.0, SENSORS_BETWEEN), (1.0, {})])
def test_an_in_process_controller_answers_every_sample_and_the_loop_is_the_pure_one(
        publish_rate, extra):
    samples = 120
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            publish_rate, sim_time_limit=(samples - 1) / publish_rate, start_paused=True,
            **extra)))
        controller = SlewControllerNode(context=context, parameter_overrides=overrides(
            {'inertia': MOMENTS, 'target_euler_321': TARGET_321, **GAINS}))
        probe = rclpy.create_node('probe', context=context)
        topics = {'attitude/quaternion': QuaternionStamped, 'attitude/body_rates': Vector3Stamped,
                  'torque': Vector3Stamped}
        got = Collector(probe, {**topics, **({'sensors/gyro': Imu} if extra else {})})
        for node in (plant, controller, probe):
            executor.add_node(node)
        pause = probe.create_client(SetBool, '/attitude_dynamics/pause')
        readers = [*probe.subscriptions, *controller.subscriptions]
        spin_until(executor, lambda: pause.service_is_ready() and all(
            s.get_publisher_count() > 0 for s in readers), DEADLINE_S, 'matched')
        future = pause.call_async(SetBool.Request(data=False))
        spin_until(executor, lambda: got.count('attitude/quaternion') >= samples, DEADLINE_S,
                   f'{samples} samples')
        spin_until(executor, lambda: got.count('torque') >= samples, DEADLINE_S, 'answers')
        gyro_samples = 2 * samples - 1 if extra else 0
        spin_until(executor, lambda: got.count('sensors/gyro') >= gyro_samples, DEADLINE_S,
                   'gyro samples')
        assert future.done()
    truth = closed_loop_truth(publish_rate, samples)
    assert [stamp_ns(m) for m in got.messages['sensors/gyro']] == \
        [k * 10_000_000 for k in range(gyro_samples)]
    stamps = [stamp_ns(m) for m in got.messages['attitude/quaternion']]
    assert stamps == [state.time_ns for state in truth]  # none lost, none repeated
    assert [stamp_ns(m) for m in got.messages['torque']] == stamps  # every sample answered
    assert [quaternion(m) for m in got.messages['attitude/quaternion']] == \
        [state.quaternion for state in truth]
    assert [vector(m) for m in got.messages['attitude/body_rates']] == \
        [state.body_rates for state in truth]


class HandController:
    """Answers the plant's samples with scripted commands: ``script(k, stamp_ns) -> [...]``."""

    def __init__(self, context, script):
        self.node = rclpy.create_node('hand_controller', context=context)
        self.script = script
        self.publisher = self.node.create_publisher(Vector3Stamped, 'torque', 10)
        self.samples = []
        self.sent_ns = []  # each sample's DDS source timestamp: when the plant published it
        self.node.create_subscription(QuaternionStamped, 'attitude/quaternion', self._on_sample,
                                      1000)

    def _on_sample(self, message, info):
        k = len(self.samples)
        self.samples.append(message)
        self.sent_ns.append(info['source_timestamp'])
        for stamp, torque in self.script(k, stamp_ns(message)):
            command = Vector3Stamped()
            command.header.stamp.sec, command.header.stamp.nanosec = divmod(stamp, 10**9)
            command.vector.x, command.vector.y, command.vector.z = torque
            self.publisher.publish(command)


def hand_loop(context, executor, settings, script, topics):
    """
    Start a paused plant, a :class:`HandController` and a probe collecting ``topics``.

    Once everything has matched, the plant is un-paused. Returns ``(plant, hand, collector)``.
    """
    plant = AttitudeNode(context=context, parameter_overrides=overrides(settings))
    hand = HandController(context, script)
    probe = rclpy.create_node('probe', context=context)
    got = Collector(probe, topics)
    for node in (plant, hand.node, probe):
        executor.add_node(node)
    pause = probe.create_client(SetBool, '/attitude_dynamics/pause')
    spin_until(executor, lambda: pause.service_is_ready() and all(
        s.get_publisher_count() > 0 for s in [*probe.subscriptions, *hand.node.subscriptions])
        and hand.publisher.get_subscription_count() > 0, DEADLINE_S, 'matched')
    pause.call_async(SetBool.Request(data=False))
    return plant, hand, got


def test_stale_future_and_duplicate_commands_and_the_last_current_one_wins():
    # The plant moves on as soon as every lockstep input has answered; answers arriving while
    # it still waits replace each other. Here it is paused and stepped once all four answers
    # of a sample are in, so both current ones count and the second must win.
    period = 10_000_000  # 100 Hz

    def script(k, stamp):
        good = (0.001 * (k % 3), -0.0005, 0.0002 * k)
        return [(stamp - period, (1.0, 1.0, 1.0)) if k else (stamp + 5 * period, (1, 1, 1)),
                (stamp + period, (-1.0, 0.0, 0.0)),     # future: ignored
                (stamp, (0.5, 0.5, 0.5)),               # current, then replaced:
                (stamp, good)]                          # the last current one wins

    samples = 101
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            100.0, start_paused=True, lockstep_timeout=0.0)))
        hand = HandController(context, script)
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'attitude/quaternion': QuaternionStamped, 'torque': Vector3Stamped,
                                '/diagnostics': DiagnosticArray})
        for node in (plant, hand.node, probe):
            executor.add_node(node)
        step = probe.create_client(Trigger, '/attitude_dynamics/step')
        spin_until(executor, lambda: step.service_is_ready() and all(
            s.get_publisher_count() > 0 for s in [*probe.subscriptions, *hand.node.subscriptions])
            and hand.publisher.get_subscription_count() > 1, DEADLINE_S, 'matched')
        for k in range(samples):
            future = step.call_async(Trigger.Request())
            spin_until(executor, lambda: future.done() and got.count('torque') >= 4 * (k + 1),
                       DEADLINE_S, f'sample {k} and its four answers')
        # The counts of the pace status published after the last answer (once a second).
        count = got.count('/diagnostics')
        spin_until(executor, lambda: len(statuses(got.messages['/diagnostics'][count:],
                                                  'pace and inputs')) > 0, DEADLINE_S, 'pace')
    simulator = pure_simulator(100.0)
    truth = simulator.advance(0)
    for k in range(samples - 1):
        simulator.set_torque_command(script(k, truth[-1].time_ns)[-1][1])
        truth.append(simulator.advance_to_next_sample())
    assert [quaternion(m) for m in got.messages['attitude/quaternion']] == \
        [state.quaternion for state in truth]
    values = pace_counts(got)
    answered = samples  # one of each kind per answer (two futures for the first)
    assert int(values['lockstep_commands_stale']) == answered - 1
    assert int(values['lockstep_commands_future']) == answered + 1
    assert int(values['lockstep_commands_duplicate']) == answered
    assert int(values['lockstep_timeouts']) == 0


def test_step_time_limit_pause_and_reset_in_lockstep():
    def script(k, stamp):
        return [(stamp, (0.0, 0.001, 0.0))]

    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            100.0, start_paused=True, lockstep_timeout=0.0)))
        hand = HandController(context, script)
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'attitude/quaternion': QuaternionStamped})
        for node in (plant, hand.node, probe):
            executor.add_node(node)
        step = probe.create_client(Trigger, '/attitude_dynamics/step')
        pause = probe.create_client(SetBool, '/attitude_dynamics/pause')
        reset = probe.create_client(Trigger, '/attitude_dynamics/reset')
        spin_until(executor, lambda: step.service_is_ready() and pause.service_is_ready() and
                   hand.publisher.get_subscription_count() > 0 and
                   all(s.get_publisher_count() > 0 for s in probe.subscriptions), DEADLINE_S,
                   'matched')

        def call(client, request):
            future = client.call_async(request)
            spin_until(executor, future.done, DEADLINE_S, 'the answer')
            return future.result()

        # Three steps: t = 0 (nothing integrated yet), then one sample each.
        for k in range(3):
            answer = call(step, Trigger.Request())
            assert answer.success and got.count('attitude/quaternion') == k + 1, answer
        assert [stamp_ns(m) for m in got.messages['attitude/quaternion']] == \
            [0, 10_000_000, 20_000_000]
        # Paused means paused: nothing more arrives without a step.
        executor.spin_once(timeout_sec=0.2)
        assert got.count('attitude/quaternion') == 3
        # Run until 0.055 s: samples up to 0.05 s, then the plant pauses itself.
        plant.set_parameters([Parameter('sim_time_limit', value=0.055)])
        assert call(pause, SetBool.Request(data=False)).success
        spin_until(executor, lambda: got.count('attitude/quaternion') >= 6, DEADLINE_S, '0.05 s')
        executor.spin_once(timeout_sec=0.2)
        assert [stamp_ns(m) for m in got.messages['attitude/quaternion']][-1] == 50_000_000
        assert call(pause, SetBool.Request(data=True)).message == 'paused'
        # Reset: t = 0 again, and the plant waits for a command stamped 0 before going on.
        hand.samples.clear()
        assert call(reset, Trigger.Request()).success
        assert call(step, Trigger.Request()).success
        assert call(step, Trigger.Request()).success
        stamps = [stamp_ns(m) for m in got.messages['attitude/quaternion']]
        assert stamps[-2:] == [0, 10_000_000]
        # Stepping a running plant is refused.
        plant.set_parameters([Parameter('sim_time_limit', value=0.0)])
        call(pause, SetBool.Request(data=False))
        assert not call(step, Trigger.Request()).success


@pytest.mark.parametrize('before, after', [(0.2, 0.3), (0.0, 0.2), (0.2, 0.0)])
def test_a_new_lockstep_timeout_applies_to_the_wait_in_progress(before, after):
    """No controller at all: the timeouts (or the repeats of 0) go on after the change."""
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            100.0, lockstep_timeout=before, outputs=['quaternion'])))
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'attitude/quaternion': QuaternionStamped})
        for node in (plant, probe):
            executor.add_node(node)
        # Two samples (a timeout each), or with 0 the sample t = 0 repeated once.
        spin_until(executor, lambda: got.count('attitude/quaternion') >= 2, DEADLINE_S,
                   'two samples before the change')
        assert plant.set_parameters([Parameter('lockstep_timeout', value=after)])[0].successful
        count = got.count('attitude/quaternion')
        spin_until(executor, lambda: got.count('attitude/quaternion') >= count + 2, DEADLINE_S,
                   'two samples after the change')
    stamps = [stamp_ns(m) for m in got.messages['attitude/quaternion']]
    if after:  # timeouts: the plant goes on, one sample per timeout
        assert stamps[-1] > stamps[count - 1]
    else:  # for ever: the sample it waits at, repeated
        assert set(stamps[count:]) == {stamps[count - 1]}


def test_a_controller_that_goes_quiet_costs_timeouts_and_lockstep_resumes_when_it_returns():
    quiet = range(10, 20)  # the samples it does not answer

    def script(k, stamp):
        return [] if k in quiet else [(stamp, (0.0, 0.0, 0.0005))]

    samples = 101
    with ros_context() as (context, executor):
        plant, hand, got = hand_loop(context, executor, plant_settings(
            100.0, lockstep_timeout=0.2, sim_time_limit=1.0, start_paused=True), script,
            {'attitude/quaternion': QuaternionStamped, '/diagnostics': DiagnosticArray})
        spin_until(executor, lambda: got.count('attitude/quaternion') >= samples, DEADLINE_S,
                   'samples through the quiet stretch')
        count = got.count('/diagnostics')
        spin_until(executor, lambda: len(statuses(got.messages['/diagnostics'][count:],
                                                  'pace and inputs')) > 0, DEADLINE_S, 'pace')
    # The plant went on with the command it held through the quiet samples.
    simulator = pure_simulator(100.0)
    truth = simulator.advance(0)
    for k in range(samples - 1):
        if k not in quiet:
            simulator.set_torque_command((0.0, 0.0, 0.0005))
        truth.append(simulator.advance_to_next_sample())
    assert [quaternion(m) for m in got.messages['attitude/quaternion'][:samples]] == \
        [state.quaternion for state in truth]
    # One timeout per quiet sample; a loaded machine may add one where an answer took 0.2 s
    # (the commands are constant, so the trajectory is the same either way).
    timeouts = int(pace_counts(got)['lockstep_timeouts'])
    assert len(quiet) <= timeouts <= len(quiet) + 3


@pytest.mark.parametrize('factor', [1.0, 2.0])
def test_after_a_silent_controller_the_plant_never_runs_faster_than_the_factor(factor):
    # 10 unanswered samples with a 0.25 s timeout: 2.5 s of wall time the plant stood waiting,
    # more than the 1 s of backlog the pace keeps. That time is not owed: once the controller
    # answers again, the plant must not race through simulation time to catch it up, and the
    # pace status (WARN while time is given up) must come back to OK.
    quiet = range(5, 15)
    samples = 35
    period_ns = 100_000_000  # 10 Hz

    def script(k, stamp):
        return [] if k in quiet else [(stamp, (0.0, 0.0, 0.0005))]

    with ros_context() as (context, executor):
        plant, hand, got = hand_loop(context, executor, plant_settings(
            10.0, lockstep_timeout=0.25, real_time_factor=factor, start_paused=True), script,
            {'/diagnostics': DiagnosticArray})
        spin_until(executor, lambda: len(hand.samples) >= samples, DEADLINE_S,
                   'samples through the quiet stretch and after it')
        count = got.count('/diagnostics')
        spin_until(executor, lambda: len(statuses(got.messages['/diagnostics'][count:],
                                                  'pace and inputs')) >= 3, DEADLINE_S, 'pace')
    stamps = [stamp_ns(m) for m in hand.samples]
    assert stamps[:samples] == [k * period_ns for k in range(samples)]  # none lost, none repeated
    # Over any stretch of the run, simulation time advanced at most factor times the wall time
    # between the two publications (source timestamps), plus a slack for a loaded machine
    # (a sample published late, the next on time). Catching up the silence raced through about
    # a second of simulation time within a few hundredths of a wall second.
    slack_ns = 300_000_000 * factor
    lowest, excess = None, []
    for stamp, sent in zip(stamps, hand.sent_ns):
        ahead = stamp - factor * sent  # simulation time ahead of factor * wall time
        if lowest is not None:
            excess.append(ahead - lowest)
        lowest = ahead if lowest is None else min(lowest, ahead)
    assert max(excess) <= slack_ns, max(excess) * 1e-9
    # The pace status: OK again once the controller answers (no time given up meanwhile);
    # the total given up is still reported.
    pace = statuses(got.messages['/diagnostics'][count:], 'pace and inputs')
    assert any(status.level == DiagnosticStatus.OK for status in pace), \
        [(status.level, status.message) for status in pace]
    assert 'pace_dropped_s' in status_values(pace[-1])


def unique_by_stamp(messages, value):
    """Messages by stamp, first arrival kept; a repeat (lockstep waiting) must be identical."""
    kept = {}
    for message in messages:
        first = kept.setdefault(stamp_ns(message), message)
        assert value(first) == value(message), stamp_ns(message)
    return [kept[stamp] for stamp in sorted(kept)]


def test_installed_plant_and_controller_close_the_loop_in_lockstep():
    # In a namespace of their own: endpoints of the in-process nodes of earlier tests may
    # linger in this process's view of the graph. Waiting for ever: should the controller's
    # side of the match complete only after the first sample (not observable from here), the
    # plant repeats that sample after a second, so no answer is ever missing.
    samples, rate, ns = 200, 50.0, '/lockstep_loop'
    plant = start_executable('attitude_node', '-r', f'__ns:={ns}', *(
        arg for name, value in plant_settings(
            rate, sim_time_limit=(samples - 1) / rate, start_paused=True,
            lockstep_timeout=0.0).items()
        for arg in ('-p', f'{name}:={value}')))
    controller = start_executable(
        'slew_controller', '-r', f'__ns:={ns}', '-p', f'inertia:={MOMENTS}',
        '-p', f'target_euler_321:={TARGET_321}', '-p', 'use_sim_time:=true',
        *(a for k, v in GAINS.items() for a in ('-p', f'{k}:={v}')))
    quaternions, torques = f'{ns}/attitude/quaternion', f'{ns}/torque'
    # The probe's readers matched; the writers' side of those matches (the controller's torque
    # writer to this probe) completes a moment later, unobservable from here: without a margin
    # the probe may miss the first answers.
    got = run_installed_loop(
        (plant, controller), ns, {quaternions: QuaternionStamped, torques: Vector3Stamped},
        lambda probe: probe.count_subscribers(quaternions) >= 2 and
        probe.count_subscribers(torques) >= 2,
        lambda got: len({stamp_ns(m) for m in got.messages[torques]}) >= samples,
        f'{samples} answered samples', margin_s=1.0)
    truth = closed_loop_truth(rate, samples)
    answers = unique_by_stamp(got.messages[torques], vector)
    states = unique_by_stamp(got.messages[quaternions], quaternion)
    assert [stamp_ns(m) for m in answers] == [s.time_ns for s in truth]
    assert [quaternion(m) for m in states] == [state.quaternion for state in truth]


def run_with_a_late_answer(late_stamp_ns, samples):
    """
    Run a lockstep plant with sensors, waiting for ever, answered with one constant torque.

    The sample at ``late_stamp_ns`` is answered only when it comes again (the plant repeats it
    after a wall second); every other sample at once. Return the messages received.
    """
    seen = set()

    def script(k, stamp):
        if stamp == late_stamp_ns and stamp not in seen:
            seen.add(stamp)
            return []
        return [(stamp, (0.0, 0.001, -0.0005))]

    settings = plant_settings(
        50.0, **SENSORS_BETWEEN, noise_seed=11, markers_rate=2.0, lockstep_timeout=0.0,
        start_paused=True, sim_time_limit=(samples - 1) / 50.0)
    with ros_context() as (context, executor):
        plant, hand, got = hand_loop(context, executor, settings, script, {
            'attitude/quaternion': QuaternionStamped, 'sensors/gyro': Imu,
            'sensors/star_tracker': Imu, 'attitude/markers': MarkerArray})
        last_ns = (samples - 1) * 20_000_000
        spin_until(executor, lambda: last_ns in {stamp_ns(m) for m in
                                                 got.messages['attitude/quaternion']},
                   DEADLINE_S, f'{samples} samples')
        spin_for(executor, 0.2)
    return got


def test_waiting_for_ever_repeats_the_sample_with_its_sensor_messages_and_no_new_noise():
    # A controller on the sensors (the estimator on sensors/gyro) that restarts must find the
    # awaited sample's measurements in the repeat too: the same messages, no new draw, so the
    # noise afterwards is the seed's as without the repeat. The markers keep their own rate
    # (markers_rate 2 Hz: the awaited sample at 0.5 s is a markers sample; not repeated).
    late_ns, samples = 500_000_000, 30
    got = run_with_a_late_answer(late_ns, samples)
    reference = run_with_a_late_answer(None, samples)

    def repeated(topic):
        stamps = [stamp_ns(m) for m in got.messages[topic]]
        return {stamp for stamp in stamps if stamps.count(stamp) > 1}

    truth = repeated('attitude/quaternion')
    assert late_ns in truth
    for topic in ('sensors/gyro', 'sensors/star_tracker'):
        # Repeated with its sample (a sensor sample between truth samples never is).
        assert late_ns in repeated(topic) and repeated(topic) <= truth, topic
    for topic, value in (('attitude/quaternion', quaternion), ('sensors/gyro', rates),
                         ('sensors/star_tracker', orientation)):
        repeated = unique_by_stamp(got.messages[topic], value)  # a repeat is the same message
        assert [(stamp_ns(m), value(m)) for m in repeated] == \
            [(stamp_ns(m), value(m)) for m in unique_by_stamp(reference.messages[topic], value)]
    markers = [stamp_ns(m.markers[-1]) for m in got.messages['attitude/markers']]
    assert markers.count(late_ns) == 1


def test_an_estimator_and_controller_started_while_the_plant_waits_for_ever_find_its_sample():
    # The documented loop through the estimator (gyro at publish_rate), started late: the
    # plant has published sample 0 and waits for ever; the estimator answers it only from the
    # repeat's gyro message, and then every sample follows in lockstep.
    samples = 10
    with ros_context() as (context, executor):
        plant = AttitudeNode(context=context, parameter_overrides=overrides(plant_settings(
            50.0, sensors=['gyro'], lockstep_timeout=0.0, sim_time_limit=(samples - 1) / 50.0,
            **{'gyro.rate': 50.0})))
        probe = rclpy.create_node('probe', context=context)
        got = Collector(probe, {'attitude/quaternion': QuaternionStamped,
                                'torque': Vector3Stamped})
        for node in (plant, probe):
            executor.add_node(node)
        spin_until(executor, lambda: got.count('attitude/quaternion') > 0, DEADLINE_S,
                   'sample 0')
        estimator = AttitudeEstimatorNode(context=context, parameter_overrides=overrides(
            {'initial_quaternion': [0.0, 0.0, 0.0, 1.0]}))
        controller = SlewControllerNode(
            context=context, cli_args=['--ros-args', '-r',
                                       'attitude/quaternion:=estimate/quaternion', '-r',
                                       'attitude/body_rates:=estimate/body_rates'],
            parameter_overrides=overrides({'inertia': MOMENTS, 'target_euler_321': TARGET_321,
                                           **GAINS}))
        for node in (estimator, controller):
            executor.add_node(node)
        wanted = {k * 20_000_000 for k in range(samples)}
        spin_until(executor, lambda: wanted <= {stamp_ns(m) for m in got.messages['torque']},
                   DEADLINE_S, f'{samples} samples answered through the estimator')
