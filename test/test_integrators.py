# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Integrators against independent truth.

Jacobi-elliptic rates and attitude, a tight DOP853, conservation laws, closed-form torque
responses and the theoretical orders of convergence.
"""

import math

from attitude_sim.core.analytic import asymmetric_solution, intermediate_axis_flip_period
from attitude_sim.core.dynamics import AttitudeModel, Inertia, Inputs
from attitude_sim.core.integrators import (DEFAULT_INTEGRATION_STEP, DEFAULT_INTEGRATOR,
                                           INTEGRATORS, make_stepper, step_source)
from attitude_sim.core.rotations import quaternion_angle_between
from attitude_sim.core.torques import InertialTorque
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

Q0 = tuple(float(v) for v in np.array([0.1, -0.3, 0.2, 0.9]) / math.sqrt(0.95))
W0 = (0.3, 0.1, 0.2)  # rad/s; with diag(4, 7, 9): minor-axis tumble, rate period 54 s
DIAGONAL = Inertia.from_values([4.0, 7.0, 9.0])
ZERO = (0.0, 0.0, 0.0)


def rotated_body(seed=3):
    """diag(4, 7, 9) seen from body axes turned by a random A: the tensor and A."""
    a = Rotation.random(random_state=seed)
    matrix = a.as_matrix()
    return Inertia.from_values((matrix @ np.diag([4.0, 7.0, 9.0]) @ matrix.T).ravel()), a


def stepper_for(name, inertia, inertial=False):
    """Return a rigid-body stepper, with the inertial-torque term when ``inertial``."""
    model = AttitudeModel(inertia)
    return make_stepper(name, model.with_torques(InertialTorque()) if inertial else model)


def held(torque, inertial=False):
    """Return inputs that hold ``torque`` in body or in inertial axes."""
    return Inputs(torque_inertial=torque) if inertial else Inputs(torque)


def run(stepper, state, dt, steps, every, torque=ZERO, inertial=False):
    """Take ``steps`` steps, recording the state every ``every`` steps (and at the start)."""
    step = stepper.step
    inputs = held(torque, inertial)
    state = tuple(state)
    out = [state]
    t = 0.0
    for _ in range(steps // every):
        for _ in range(every):
            state = step(t, state, dt, inputs)
            t += dt
        out.append(state)
    return np.array(out)


def body_derivative(inertia, torque=ZERO):
    """``f(t, y)`` for solve_ivp: the model's derivative with a held body torque."""
    model, inputs = AttitudeModel(inertia), Inputs(torque)
    return lambda t, y: model.derivative(t, tuple(y), inputs)


def inertial_torque_reference(inertia, state, torque_inertial, times):
    """DOP853 with the inertial torque rotated into body axes by scipy at every evaluation."""
    model = AttitudeModel(inertia)

    def rhs(t, y):
        body = Rotation.from_quat(y[:4]).inv().apply(torque_inertial)
        return model.derivative(t, tuple(y), Inputs(tuple(body)))

    solution = solve_ivp(rhs, (0.0, times[-1]), state, method='DOP853', rtol=1e-13, atol=1e-15,
                         t_eval=times)
    assert solution.success
    return solution.y.T


def invariants(inertia, states):
    """Kinetic energy and |H_I| of an (N, 7) batch."""
    model = AttitudeModel(inertia)
    return (model.kinetic_energy(states),
            np.linalg.norm(model.angular_momentum_inertial(states), axis=1))


def trajectory_error(states, reference):
    """Max over samples of the rate error and the quaternion distance (sign-insensitive)."""
    sign = np.where(np.sum(states[:, :4] * reference[:, :4], axis=1) < 0.0, -1.0, 1.0)
    return max(np.max(np.abs(states[:, 4:] - reference[:, 4:])),
               np.max(np.linalg.norm(states[:, :4] - sign[:, None] * reference[:, :4], axis=1)))


# -- registry -----------------------------------------------------------------------------------

def test_registry_and_defaults():
    assert {'rk4', 'rk8', 'cf4', 'gbs14'} <= set(INTEGRATORS)
    assert DEFAULT_INTEGRATOR in INTEGRATORS
    assert DEFAULT_INTEGRATION_STEP == 0.001
    expected = {'rk4': (4, 4), 'rk8': (8, 12), 'cf4': (4, 4), 'gbs14': (14, 50)}
    for name, (order, evaluations) in expected.items():
        method = INTEGRATORS[name]
        assert (method.order, method.evaluations) == (order, evaluations)
        stepper = stepper_for(name, [4, 7, 9])
        assert (stepper.name, stepper.order) == (name, order)
        assert method.description
    assert INTEGRATORS['cf4'].kind == 'commutator_free'
    # Five exponentials per step: one per row of its values and of its update.
    assert step_source('cf4', 7, 0).count('= exponential(') == 5


def test_unknown_name_lists_the_valid_ones():
    with pytest.raises(ValueError) as caught:
        make_stepper('euler', AttitudeModel([4, 7, 9]))
    for name in INTEGRATORS:
        assert repr(name) in str(caught.value)


def test_bad_inertia_is_refused_by_the_model():
    with pytest.raises(ValueError, match='triangle'):
        AttitudeModel([1, 2, 4])


@pytest.mark.parametrize('name', sorted(INTEGRATORS))
def test_tables_satisfy_order_conditions(name):
    # The quadrature conditions b . c^(k-1) = 1/k up to the order, and all four trees of
    # order <= 4 (they catch a mistyped coefficient that a convergence run might hide).
    method = INTEGRATORS[name]
    a, b, c = (np.array(x) for x in method.butcher_tableau())
    for k in range(1, method.order + 1):
        assert b @ c ** (k - 1) == pytest.approx(1.0 / k, rel=1e-12, abs=1e-14), k
    assert b @ a @ c == pytest.approx(1 / 6, abs=1e-13)
    assert b @ (c * (a @ c)) == pytest.approx(1 / 8, abs=1e-13)
    assert b @ a @ (c * c) == pytest.approx(1 / 12, abs=1e-13)
    assert b @ a @ a @ c == pytest.approx(1 / 24, abs=1e-13)
    np.testing.assert_allclose(a.sum(axis=1), c, atol=1e-14)
    assert np.all(np.triu(a) == 0.0)  # explicit
    compile(step_source(method, 7, 0), name, 'exec')


# -- the default: 600 s torque-free tumble --------------------------------------------------------

@pytest.mark.parametrize('form', ['diagonal', 'full tensor'])
def test_default_method_holds_a_600_s_tumble(form):
    inertia, a = (DIAGONAL, None) if form == 'diagonal' else rotated_body()
    # The same physical tumble in the body axes at hand.
    omega0 = tuple(W0) if a is None else tuple(float(v) for v in a.apply(W0))
    q0 = Q0 if a is None else tuple(float(v) for v in (Rotation.from_quat(Q0) * a.inv()).as_quat())
    dt = DEFAULT_INTEGRATION_STEP
    every = int(round(0.1 / dt))
    states = run(stepper_for(DEFAULT_INTEGRATOR, inertia), q0 + omega0, dt, int(round(600 / dt)),
                 every)
    times = np.arange(states.shape[0]) * (every * dt)
    assert times[-1] == pytest.approx(600.0)
    truth = asymmetric_solution(omega0, inertia, q0)
    rate_error = np.max(np.abs(states[:, 4:] - truth.body_rates(times)))
    assert rate_error <= 1e-11
    reference = solve_ivp(body_derivative(inertia), (0.0, 600.0), np.r_[q0, omega0],
                          method='DOP853', rtol=1e-13, atol=1e-15, t_eval=times).y.T
    assert np.max(quaternion_angle_between(states[:, :4], reference[:, :4])) <= 1e-10
    assert np.max(quaternion_angle_between(states[:, :4], truth.attitude(times))) <= 1e-10
    energy, momentum = invariants(inertia, states)
    assert np.max(np.abs(energy / energy[0] - 1.0)) <= 1e-12
    assert np.max(np.abs(momentum / momentum[0] - 1.0)) <= 1e-12
    assert np.max(np.abs(np.linalg.norm(states[:, :4], axis=1) - 1.0)) <= 4e-16


# -- orders of convergence -----------------------------------------------------------------

# name -> (rate scale, step counts over 20 s, tolerance on the fitted order): steps in the
# asymptotic range and errors well above rounding (1e-12..1e-3).
TORQUE_FREE_ORDER = {
    'rk4': (1.0, (20, 40, 80), 0.15),
    'cf4': (1.0, (20, 40, 80), 0.15),
    'rk8': (1.0, (8, 12, 16, 24), 0.2),
    'gbs14': (2.0, (4, 5, 6, 8, 10), 1.0),
}


def fitted_order(steps, errors):
    """Least-squares slope of log(error) against log(dt) over 20 s."""
    return np.polyfit(np.log(20.0 / np.array(steps)), np.log(errors), 1)[0]


@pytest.mark.parametrize('name', sorted(TORQUE_FREE_ORDER))
def test_torque_free_order_of_convergence(name):
    scale, counts, tolerance = TORQUE_FREE_ORDER[name]
    omega0 = tuple(scale * v for v in W0)
    truth = asymmetric_solution(omega0, DIAGONAL, Q0)
    stepper = stepper_for(name, DIAGONAL)
    errors = []
    for n in counts:
        states = run(stepper, Q0 + omega0, 20.0 / n, n, 1)
        times = np.arange(n + 1) * (20.0 / n)
        reference = np.column_stack([truth.attitude(times), truth.body_rates(times)])
        errors.append(trajectory_error(states, reference))
    order = fitted_order(counts, errors)
    assert abs(order - INTEGRATORS[name].order) <= tolerance, (errors, order)


INERTIAL_TORQUE_ORDER = {
    'rk4': (1.0, (40, 60, 120), 0.15),
    'cf4': (1.0, (40, 60, 120), 0.15),
    'rk8': (1.0, (10, 12, 15, 20, 24), 0.3),
    'gbs14': (2.0, (4, 5, 6, 8, 10, 12), 1.0),
}


@pytest.mark.parametrize('name', sorted(INERTIAL_TORQUE_ORDER))
def test_inertial_torque_order_of_convergence(name):
    # Rotating the inertial torque once per step instead of at every stage would cut every
    # method to first order; the full order shows the stage-wise rotation.
    scale, counts, tolerance = INERTIAL_TORQUE_ORDER[name]
    inertia, _ = rotated_body()
    omega0 = tuple(scale * v for v in W0)
    torque = (0.05, -0.1, 0.08)
    times = np.linspace(0.0, 20.0, 121)
    reference = inertial_torque_reference(inertia, np.r_[Q0, omega0], torque, times)
    stepper = stepper_for(name, inertia, inertial=True)
    errors = []
    for n in counts:
        states = run(stepper, Q0 + omega0, 20.0 / n, n, 1, torque, True)
        errors.append(trajectory_error(states, reference[::120 // n]))
    order = fitted_order(counts, errors)
    assert abs(order - INTEGRATORS[name].order) <= tolerance, (errors, order)


# -- torques with closed-form answers ------------------------------------------------------

@pytest.mark.parametrize('name', sorted(INTEGRATORS))
@pytest.mark.parametrize('axis', [0, 1, 2])
def test_constant_principal_torque_from_rest(name, axis):
    # From rest, M along principal axis k: w = M t / I_k exactly (the gyroscopic term stays 0)
    # and the body turns about that axis by M t^2 / (2 I_k).
    moments = (4.0, 7.0, 9.0)
    torque = [0.0, 0.0, 0.0]
    torque[axis] = 0.35
    dt, steps = 0.01, 1000
    state = run(stepper_for(name, moments), (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0), dt, steps,
                steps, tuple(torque))[-1]
    t = dt * steps
    expected = 0.35 * t / moments[axis]
    assert abs(state[4 + axis] - expected) <= steps * 4 * np.finfo(float).eps * expected
    assert all(state[4 + k] == 0.0 for k in range(3) if k != axis)
    angle = 0.35 * t * t / (2 * moments[axis])
    quaternion = [0.0, 0.0, 0.0, math.cos(angle / 2)]
    quaternion[axis] = math.sin(angle / 2)
    np.testing.assert_allclose(state[:4], quaternion, rtol=0, atol=1e-10)  # RK4: 2e-12


def test_inertial_torque_adds_to_inertial_momentum_linearly():
    # dH_I/dt = M_I for a torque constant in inertial axes, whatever the body does.
    inertia, _ = rotated_body(5)
    torque = (0.02, -0.05, 0.03)
    dt = DEFAULT_INTEGRATION_STEP
    states = run(stepper_for(DEFAULT_INTEGRATOR, inertia, inertial=True), Q0 + W0, dt, 20000,
                 1000, torque, True)
    times = np.arange(states.shape[0]) * 1000 * dt
    momentum = AttitudeModel(inertia).angular_momentum_inertial(states)
    expected = momentum[0] + np.outer(times, torque)
    assert np.max(np.abs(momentum - expected)) <= 1e-12
    # The same torque held in body axes does not do that (the test can tell them apart).
    states = run(stepper_for(DEFAULT_INTEGRATOR, inertia), Q0 + W0, dt, 20000, 1000, torque)
    momentum = AttitudeModel(inertia).angular_momentum_inertial(states)
    assert np.max(np.abs(momentum - expected)) > 1e-3


def test_inertial_torque_acts_as_its_body_frame_rotation():
    # Over one step from rest the body barely turns, so an inertial torque M_I equals the body
    # torque R(q)^T M_I up to that turn, O(dt^3).
    torque_inertial = np.array([0.3, -0.2, 0.1])
    torque_body = tuple(Rotation.from_quat(Q0).inv().apply(torque_inertial))
    rest = Q0 + (0.0, 0.0, 0.0)
    for name in INTEGRATORS:
        a = stepper_for(name, DIAGONAL, inertial=True).step(
            0.0, rest, 1e-3, held(tuple(torque_inertial), True))
        b = stepper_for(name, DIAGONAL).step(0.0, rest, 1e-3, held(torque_body))
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-11)
        assert np.max(np.abs(np.subtract(a, rest))) > 1e-5


def test_non_unit_quaternion_input_means_its_direction():
    torque = (0.3, -0.2, 0.1)
    for name in INTEGRATORS:
        scaled = tuple(2.0 * v for v in Q0) + W0
        for inertial in (False, True):
            stepper = stepper_for(name, DIAGONAL, inertial)
            np.testing.assert_allclose(stepper.step(0.0, scaled, 0.01, held(torque, inertial)),
                                       stepper.step(0.0, Q0 + W0, 0.01, held(torque, inertial)),
                                       rtol=0, atol=2e-16)


# -- geometry, forms, and the Dzhanibekov flip ---------------------------------------------

def test_quaternion_norm_never_drifts():
    # A coarse step makes the linear methods leave |q| = 1 within the step (norm_error shows
    # it) while the output is renormalised; the Lie-group method stays on the sphere.
    for name in INTEGRATORS:
        stepper = stepper_for(name, DIAGONAL)
        state = Q0 + (1.0, 2.0, 3.0)
        for _ in range(200):
            state = stepper.step(0.0, state, 0.2, held((0.1, 0.0, 0.0)))
            assert abs(math.fsum(v * v for v in state[:4]) - 1.0) <= 4.5e-16
        if name == 'cf4':
            assert stepper.norm_error <= 4.5e-16
        elif name in ('rk4', 'rk8'):
            assert stepper.norm_error > 1e-12
    assert stepper_for('rk4', DIAGONAL).norm_error == 0.0


@pytest.mark.parametrize('name', sorted(INTEGRATORS))
def test_full_tensor_path_agrees_with_principal_path(name):
    inertia, a = rotated_body(11)
    q_rotated = tuple(float(v) for v in (Rotation.from_quat(Q0) * a.inv()).as_quat())
    torque = np.array([0.01, 0.02, -0.03])
    for inertial in (False, True):
        body_torque = tuple(torque if inertial else a.apply(torque))
        full = run(stepper_for(name, inertia, inertial), q_rotated + tuple(a.apply(W0)), 0.05,
                   200, 200, body_torque, inertial)[-1]
        principal = run(stepper_for(name, DIAGONAL, inertial), Q0 + W0, 0.05, 200, 200,
                        tuple(torque), inertial)[-1]
        np.testing.assert_allclose(full[4:], a.apply(principal[4:]), rtol=0, atol=1e-13)
        back = (Rotation.from_quat(full[:4]) * a).as_quat()
        assert quaternion_angle_between(back, principal[:4]) <= 1e-13


def test_dzhanibekov_flip_period_matches_the_elliptic_value():
    omega0 = (0.05, 1.0, 0.05)  # close to the intermediate axis of diag(4, 7, 9)
    period = intermediate_axis_flip_period(omega0, DIAGONAL)
    assert 20.0 < period < 25.0
    step = stepper_for(DEFAULT_INTEGRATOR, DIAGONAL).step
    dt = DEFAULT_INTEGRATION_STEP
    state = (0.0, 0.0, 0.0, 1.0) + omega0
    crossings = []
    inputs = Inputs()
    for k in range(int(round(70.0 / dt))):
        new = step(k * dt, state, dt, inputs)
        if (new[5] > 0.0) != (state[5] > 0.0):
            crossings.append((k + state[5] / (state[5] - new[5])) * dt)
        state = new
    assert len(crossings) == 3
    np.testing.assert_allclose(np.diff(crossings), period, rtol=1e-9)


def test_negative_step_runs_backwards():
    stepper = stepper_for(DEFAULT_INTEGRATOR, DIAGONAL)
    forward = run(stepper, Q0 + W0, 0.01, 1000, 1000, (0.01, 0.0, 0.02))[-1]
    back = run(stepper, tuple(forward), -0.01, 1000, 1000, (0.01, 0.0, 0.02))[-1]
    np.testing.assert_allclose(back, Q0 + W0, rtol=0, atol=1e-11)


def test_step_returns_float_tuples():
    state = stepper_for('rk4', [4, 7, 9]).step(0.0, Q0 + W0, 0.01, Inputs())
    assert isinstance(state, tuple) and len(state) == 7
    assert all(type(v) is float for v in state)


# -- the stepping routine on a model that is not an attitude -------------------------------------

class Oscillator:
    """``x' = -w y, y' = w x``: the linear test equation ``z' = i w z`` in plain coordinates."""

    size = 2
    manifold = None

    def __init__(self, frequency):
        self.frequency = frequency

    def derivative(self, t, state, inputs):
        x, y = state
        return (-self.frequency * y, self.frequency * x)


@pytest.mark.parametrize('name', ['rk4', 'rk8', 'gbs14'])
def test_the_stepping_routine_integrates_any_model(name):
    # cos/sin are the truth; the routine never looks inside the state.
    stepper = make_stepper(name, Oscillator(2.0))
    state, dt = (1.0, 0.0), 0.005
    for k in range(1000):
        state = stepper.step(k * dt, state, dt, None)
    np.testing.assert_allclose(state, (math.cos(10.0), math.sin(10.0)), rtol=0, atol=1e-9)


def test_a_commutator_free_method_needs_a_quaternion_block():
    with pytest.raises(ValueError, match='quaternion block'):
        make_stepper('cf4', Oscillator(1.0))


@pytest.mark.parametrize('name', ['rk4', 'rk8', 'gbs14'])
def test_stability_limit_bounds_the_growth_per_step(name):
    # One step of the oscillator multiplies the amplitude by |R(i w dt)|: at most 1 (+ the
    # documented 1e-9 slack) up to the limit, more beyond it.
    method = INTEGRATORS[name]
    limit = method.stability_limit

    def growth(w_dt):
        x, y = make_stepper(name, Oscillator(w_dt)).step(0.0, (1.0, 0.0), 1.0, None)
        return math.hypot(x, y)

    for fraction in (0.1, 0.5, 0.9, 0.999):
        assert growth(fraction * limit) <= 1.0 + 1e-9, fraction
    assert growth(limit + 0.01) > 1.0 + 1e-9


def test_stability_limits_known_in_closed_form():
    # RK4's imaginary-axis boundary is 2 sqrt(2); cf4's linear components are RK4's.
    assert INTEGRATORS['rk4'].stability_limit == pytest.approx(2.0 * math.sqrt(2.0), abs=1e-3)
    # On the negative real axis RK4 is stable to 2.785 (the real root of |R(x)| = 1).
    assert INTEGRATORS['rk4'].real_stability_limit == pytest.approx(2.7853, abs=1e-3)
    assert INTEGRATORS['cf4'].stability_limit == INTEGRATORS['rk4'].stability_limit
    assert INTEGRATORS['rk8'].stability_limit > INTEGRATORS['rk4'].stability_limit


# -- the accuracy promise: 1e-9 rad over 10 minutes up to accurate_rate(dt) ---------------------

# A body the constants were not measured on: the default plant, axes turned, another tumble.
PROMISE_BODY, PROMISE_TURN = rotated_body(seed=8)
PROMISE_BODY = Inertia.from_values(
    (PROMISE_TURN.as_matrix() @ np.diag([0.061, 0.144, 0.185]) @ PROMISE_TURN.as_matrix().T)
    .ravel())
PROMISE_DIRECTION = np.array([0.2, 0.9, -0.4]) / np.linalg.norm([0.2, 0.9, -0.4])
PROMISE_STEPS = {'rk4': 0.01, 'cf4': 0.01, 'rk8': 0.5, 'gbs14': 2.0}


def attitude_error_over_ten_minutes(name, dt, rate):
    omega0 = tuple(float(v) for v in rate * PROMISE_DIRECTION)
    truth = asymmetric_solution(omega0, PROMISE_BODY, Q0)
    every = int(round(10.0 / dt))
    states = run(stepper_for(name, PROMISE_BODY), Q0 + omega0, dt, int(round(600.0 / dt)), every)
    times = np.arange(states.shape[0]) * 10.0
    return float(np.max(quaternion_angle_between(states[:, :4], truth.attitude(times))))


@pytest.mark.parametrize('name', sorted(PROMISE_STEPS))
def test_accuracy_promise_holds_below_the_accurate_rate_and_is_not_loose(name):
    dt = PROMISE_STEPS[name]
    rate = INTEGRATORS[name].accurate_rate(dt)
    assert attitude_error_over_ten_minutes(name, dt, 0.8 * rate) <= 1e-9
    assert attitude_error_over_ten_minutes(name, dt, 2.5 * rate) > 1e-9


def test_accurate_rate_of_the_default():
    # The documented figure: rk4 at 1 ms keeps 1e-9 rad over 10 minutes up to ~4 rad/s.
    rate = INTEGRATORS[DEFAULT_INTEGRATOR].accurate_rate(DEFAULT_INTEGRATION_STEP)
    assert 3.5 < rate < 4.5
