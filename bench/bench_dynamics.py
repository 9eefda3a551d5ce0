# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the dynamics and integrators against scipy's ``solve_ivp`` and Basilisk.

Run from the repository root: ``.venv/bin/python -m bench.bench_dynamics`` (``--no-basilisk``
skips the Basilisk runs, ``--quick`` trims the step lists, ``--install-only`` just prepares
Basilisk). Printed tables, all baselines in the same run:

1. Hot path: one RK4 step of the attitude model, its stage combination written out from the
   table (what the simulator runs), against a generic routine that loops over the same table
   (the same derivative, the same result to 1e-15): does the written-out combination pay?
2. Cost of every method: derivative evaluations and microseconds per step (body / inertial
   torque, diagonal / full tensor), time to write and compile the stage combination.
3. Per problem, for each method and a few steps: max attitude and rate errors against the
   reference over the run (sampled every 10 s), invariant drift, microseconds per step,
   simulated seconds per wall second; the same for ``solve_ivp`` and Basilisk. Problems:
   torque-free I = diag(4, 7, 9) kg m^2 (truth: Jacobi-elliptic rates and the quadrature
   attitude of :mod:`attitude_sim.core.analytic`); a tumble next to the intermediate axis (same
   truth); a full tensor with a constant body torque and a piecewise-constant body torque
   (truth: DOP853 at rtol 2.3e-14, restarted at every torque switch; its agreement with an
   independent fine integration is printed as the reference floor).
4. Verdicts: our RK4 cost per step against Basilisk's RK4 (target: at most half), and the least
   wall time at which each side holds the torque-free case to 1e-11 rad over 600 s (target:
   ours 5x less).

Basilisk (``bsk``, pinned in ``bench/requirements-bench.txt``) is installed on first use with
``pip install --target bench/.site -r bench/requirements-bench.txt`` by the interpreter running
this script (git-ignored; the runtime venv is never touched: ``--target`` writes only there)
and runs in a subprocess (``bench/basilisk_baseline.py``) with ``PYTHONPATH=bench/.site``. bsk
2.12.1 brings its own numpy 2.4 (the same as ours), so no separate venv is needed. Wall times
are the best of a few repeats; set-up (Basilisk's model construction, our stage-combination
compilation) is excluded and reported separately where it matters.
"""

import argparse
import math
import os
from pathlib import Path
import subprocess
import sys
import time

from attitude_sim.core.analytic import asymmetric_solution
from attitude_sim.core.dynamics import AttitudeModel, Inertia, Inputs
from attitude_sim.core.integrators import INTEGRATORS, make_stepper
from attitude_sim.core.rotations import quaternion_angle_between, quaternion_to_rotation_matrix
from attitude_sim.core.torques import InertialTorque
from bench.common import (BASILISK_SITE as SITE, microseconds_per_call, print_table,
                          run_basilisk_script)
import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
REQUIREMENTS = ROOT / 'bench' / 'requirements-bench.txt'
BASILISK_SCRIPT = ROOT / 'bench' / 'basilisk_baseline.py'

DURATION = 600.0
SAMPLE = 10.0
ACCURACY_TARGET = 1e-11  # rad over 600 s, torque-free case
SPEED_TARGET = 5.0       # ours at least this many times less wall time than Basilisk's best
STEP_TARGET = 0.5        # our RK4 step at most this fraction of Basilisk's
Q0 = tuple(float(v) for v in np.array([0.1, -0.3, 0.2, 0.9]) / math.sqrt(0.95))
ZERO = (0.0, 0.0, 0.0)
REFERENCE_RTOL = 2.3e-14  # scipy's floor is 100 eps

OUR_STEPS = {
    'rk4': (0.001, 0.01, 0.02, 0.05),
    'cf4': (0.001, 0.01, 0.02, 0.05),
    'rk8': (0.05, 0.1, 0.25, 0.5, 0.625, 1.0),
    'gbs14': (0.25, 0.5, 1.0, 2.0, 2.5),
}
QUICK_STEPS = {'rk4': (0.01, 0.02), 'cf4': (0.01,), 'rk8': (0.5,), 'gbs14': (2.5,)}
BASILISK_CONFIGS = [
    ('rk4', 0.01, None), ('rk4', 0.02, None), ('rk4', 0.05, None),
    ('rkf45', 0.02, None), ('rkf45', 0.05, None), ('rkf45', 1.0, 1e-12),
    ('rkf78', 0.2, None), ('rkf78', 0.25, None), ('rkf78', 0.3125, None), ('rkf78', 0.5, None),
    ('rkf78', 1.0, None), ('rkf78', 1.0, 1e-12), ('rkf78', 1.0, 1e-14), ('rkf78', 10.0, 1e-14),
]
QUICK_BASILISK = [('rk4', 0.01, None), ('rkf78', 0.25, None), ('rkf78', 0.3125, None)]
SCIPY_CONFIGS = [('DOP853', 1e-10), ('DOP853', 1e-12), ('DOP853', 1e-13), ('RK45', 1e-10)]


# -- problems -----------------------------------------------------------------------------------

def body_derivative(inertia, torque):
    """``f(t, y)`` for solve_ivp: the attitude model's derivative with a held body torque."""
    model, inputs = AttitudeModel(inertia), Inputs(torque)
    return lambda t, y: model.derivative(t, tuple(y), inputs)


class Problem:
    """One benchmark case: body, initial state, body-torque schedule and reference solution."""

    def __init__(self, name, inertia, omega0, torques=None, analytic=False,
                 threshold=ACCURACY_TARGET):
        """Build the case; ``torques`` is ``[(t_start, body torque), ...]`` every 10 s."""
        self.name = name
        self.threshold = threshold
        self.inertia = inertia
        self.omega0 = tuple(float(v) for v in omega0)
        self.torques = torques or [(0.0, ZERO)]
        self.analytic = analytic
        self.times = np.arange(0.0, DURATION + SAMPLE / 2, SAMPLE)
        self.reference, self.floor = self._reference()

    def torque_at(self, t):
        """Body torque held over the sample window starting at ``t``."""
        current = self.torques[0][1]
        for start, torque in self.torques:
            if start <= t + 1e-9:
                current = torque
        return current

    def _dop853(self, rtol):
        states = [np.r_[Q0, self.omega0]]
        state = states[0]
        for k in range(len(self.times) - 1):
            a, b = self.times[k], self.times[k + 1]
            torque = self.torque_at(a)
            solution = solve_ivp(body_derivative(self.inertia, torque), (a, b), state,
                                 method='DOP853', rtol=rtol, atol=1e-15)
            state = solution.y[:, -1]
            states.append(state)
        return np.array(states)

    def _reference(self):
        if self.analytic:
            truth = asymmetric_solution(self.omega0, self.inertia, Q0)
            reference = np.column_stack([truth.attitude(self.times),
                                         truth.body_rates(self.times)])
            check = self._dop853(REFERENCE_RTOL)
        else:
            reference = self._dop853(REFERENCE_RTOL)
            # An independent check: our 8th-order method at a step 10x finer than any run.
            check = run_ours(self, 'rk8', 0.05, repeats=1)['states']
        floor = error_of(self, check, reference)
        return reference, floor


def build_problems():
    """Return the four benchmark problems."""
    diagonal = Inertia.from_values([4.0, 7.0, 9.0])
    turn = quaternion_to_rotation_matrix(np.array([0.2, 0.4, -0.3, 0.8]) / math.sqrt(0.93))
    full = Inertia.from_values((turn @ np.diag([4.0, 7.0, 9.0]) @ turn.T).ravel())
    rng = np.random.default_rng(2026)
    piecewise = [(10.0 * k, tuple(float(v) for v in rng.uniform(-0.02, 0.02, 3)))
                 for k in range(int(DURATION / 10.0))]
    return [
        Problem('torque-free, I = diag(4, 7, 9), w0 = (0.3, 0.1, 0.2) rad/s', diagonal,
                (0.3, 0.1, 0.2), analytic=True),
        # Next to the separatrix the flip time is ill-conditioned (d period / d energy is
        # large): rounding alone spreads solutions by ~1e-11 rad over 600 s, so compare at 1e-9.
        Problem('intermediate axis (flip every 22.3 s), w0 = (0.05, 1, 0.05) rad/s', diagonal,
                (0.05, 1.0, 0.05), analytic=True, threshold=1e-9),
        Problem('full tensor, constant body torque (2, -3, 2.5) mN m', full,
                (0.1, -0.05, 0.2), torques=[(0.0, (0.002, -0.003, 0.0025))]),
        # Spinning near the major axis: random torque kicks near the separatrix would make the
        # problem chaotic-sensitive (rounding alone then spreads solutions by 1e-10 rad).
        Problem('piecewise body torque (new +-20 mN m every 10 s), diag(4, 7, 9), '
                'w0 = (0.05, 0.05, 0.4) rad/s', diagonal, (0.05, 0.05, 0.4), torques=piecewise),
    ]


# -- measurement ----------------------------------------------------------------------------------

def error_of(problem, states, reference=None):
    """Max attitude error (rad), max rate error (rad/s) and invariant drifts of ``states``."""
    reference = problem.reference if reference is None else reference
    states = np.asarray(states)
    attitude = float(np.max(quaternion_angle_between(states[:, :4], reference[:, :4])))
    rates = float(np.max(np.abs(states[:, 4:] - reference[:, 4:])))
    if problem.torques == [(0.0, ZERO)]:
        model = AttitudeModel(problem.inertia)
        energy = model.kinetic_energy(states)
        momentum = np.linalg.norm(model.angular_momentum_inertial(states), axis=1)
        drift = (float(np.max(np.abs(energy / energy[0] - 1))),
                 float(np.max(np.abs(momentum / momentum[0] - 1))))
    else:
        drift = (None, None)
    return attitude, rates, drift


def run_ours(problem, name, dt, repeats=3):
    """Integrate ``problem`` with our method; best wall time of ``repeats`` (loop only)."""
    stepper = make_stepper(name, AttitudeModel(problem.inertia))
    per_sample = int(round(SAMPLE / dt))
    assert abs(per_sample * dt - SAMPLE) < 1e-12
    held = [Inputs(problem.torque_at(t)) for t in problem.times[:-1]]
    best = math.inf
    for _ in range(repeats):
        step = stepper.step
        state = Q0 + problem.omega0
        states = [state]
        norm_error = 0.0
        start = time.perf_counter()
        for index, inputs in enumerate(held):
            t = index * SAMPLE
            for _ in range(per_sample):
                state = step(t, state, dt, inputs)
                t += dt
            states.append(state)
            norm_error = max(norm_error, stepper.norm_error)
        best = min(best, time.perf_counter() - start)
    return {'states': np.array(states), 'wall': best, 'steps': per_sample * len(held),
            'norm_error': norm_error}


def run_scipy(problem, method, rtol):
    """``solve_ivp`` restarted at every sample (exact torque switches), best of 2."""
    best = math.inf
    for _ in range(2):
        state = np.r_[Q0, problem.omega0]
        states = [state]
        evaluations = 0
        start = time.perf_counter()
        for k in range(len(problem.times) - 1):
            torque = problem.torque_at(problem.times[k])
            solution = solve_ivp(body_derivative(problem.inertia, torque),
                                 (problem.times[k], problem.times[k + 1]), state, method=method,
                                 rtol=rtol, atol=rtol * 1e-3)
            state = solution.y[:, -1]
            states.append(state)
            evaluations += solution.nfev
        best = min(best, time.perf_counter() - start)
    return {'states': np.array(states), 'wall': best, 'evaluations': evaluations}


def ensure_basilisk():
    """Install the pinned bsk into ``bench/.site`` if missing; return None or why it failed."""
    pinned = [line.split('==') for line in REQUIREMENTS.read_text().splitlines()
              if line.strip() and not line.startswith('#')]
    if all((SITE / f'{name}-{version}.dist-info').is_dir() for name, version in pinned):
        return None
    print(f'installing {REQUIREMENTS.name} into {SITE} (benchmark only) ...', flush=True)
    command = [sys.executable, '-m', 'pip', 'install', '--quiet', '--disable-pip-version-check',
               '--upgrade', '--target', str(SITE), '-r', str(REQUIREMENTS)]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode:
        return 'pip install failed (exit %d): %s' % (
            result.returncode, ' '.join(result.stderr.strip().splitlines()[-3:]))
    return None


def run_basilisk(problem, configs, repeats):
    """Run ``configs`` on ``problem`` in Basilisk's subprocess; return (version, results)."""
    job = {
        'inertia': problem.inertia.tensor.tolist(), 'q0': list(Q0),
        'omega0': list(problem.omega0), 'duration': DURATION, 'sample': SAMPLE,
        'torques': [[t, list(m)] for t, m in problem.torques], 'repeats': repeats,
        'configs': [{'integrator': i, 'dt': dt, 'rel_tol': tol,
                     'abs_tol': None if tol is None else tol * 1e-2}
                    for i, dt, tol in configs],
    }
    output = run_basilisk_script(BASILISK_SCRIPT.name, job)
    for record in output['results']:
        times = np.array(record['times'])
        if times.size != problem.times.size or np.max(np.abs(times - problem.times)) > 1e-6:
            raise RuntimeError('Basilisk samples at %s, expected every %g s'
                               % (times[:3], SAMPLE))
        record['states'] = np.column_stack([record['q'], record['omega']])
    return output['version'], output['results']


# -- tables ---------------------------------------------------------------------------------------

def fmt(value, spec='%.1e'):
    return '—' if value is None else spec % value


def table_loop_step(model, method):
    """
    Return a generic RK step: a loop over ``method``'s tableau, zip-comprehension stages.

    The baseline the written-out stage combination has to beat: the same derivative, the same
    table, the same renormalisation after the step (the model's manifold).
    """
    a, b, c = method.butcher_tableau()
    derivative, project = model.derivative, model.manifold.project

    def step(t, state, dt, inputs):
        slopes = []
        for row, fraction in zip(a, c):
            stage = state
            for coefficient, slope in zip(row, slopes):
                if coefficient:
                    scaled = coefficient * dt
                    stage = tuple([u + scaled * k for u, k in zip(stage, slope)])
            slopes.append(derivative(t + fraction * dt, stage, inputs))
        result = state
        for weight, slope in zip(b, slopes):
            if weight:
                scaled = weight * dt
                result = tuple([u + scaled * k for u, k in zip(result, slope)])
        return project(result)[0]

    return step


def hot_path_table():
    """Return the rows comparing the written-out RK4 stage combination with a table loop."""
    turn = quaternion_to_rotation_matrix(np.array([0.2, 0.4, -0.3, 0.8]) / math.sqrt(0.93))
    state = Q0 + (0.3, 0.1, 0.2)
    inputs = Inputs((0.01, -0.02, 0.005))
    rows = []
    for label, values in (('diag(4, 7, 9)', [4.0, 7.0, 9.0]),
                          ('full tensor', (turn @ np.diag([4.0, 7.0, 9.0]) @ turn.T).ravel())):
        model = AttitudeModel(values)
        written = make_stepper('rk4', model).step
        loop = table_loop_step(model, INTEGRATORS['rk4'])
        reference = written(0.0, state, 0.01, inputs)
        assert np.max(np.abs(np.subtract(loop(0.0, state, 0.01, inputs), reference))) < 1e-15
        costs = [microseconds_per_call(lambda: function(0.0, state, 0.01, inputs), number=2000)
                 for function in (written, loop)]
        derivative = microseconds_per_call(lambda: model.derivative(0.0, state, inputs))
        rows.append((label, '%.2f' % costs[0], '%.2f' % costs[1], '%.2f' % derivative,
                     '%.2f' % (costs[0] - 4 * derivative), '%.2f' % (costs[1] - 4 * derivative),
                     'yes, %.2fx' % (costs[1] / costs[0]) if costs[0] < costs[1] else 'no'))
    return rows


def cost_table():
    """Return the rows of evaluations and µs per step for every method and form."""
    turn = quaternion_to_rotation_matrix(np.array([0.2, 0.4, -0.3, 0.8]) / math.sqrt(0.93))
    forms = {'diagonal': [4.0, 7.0, 9.0],
             'full': (turn @ np.diag([4.0, 7.0, 9.0]) @ turn.T).ravel()}
    rows = []
    state = Q0 + (0.3, 0.1, 0.2)
    torque = (0.01, -0.02, 0.005)
    for name, method in INTEGRATORS.items():
        cells = [name, method.order, method.evaluations]
        compile_time = 0.0
        for values in forms.values():
            model = AttitudeModel(values)
            for inertial in (False, True):
                start = time.perf_counter()
                stepper = make_stepper(name, model.with_torques(InertialTorque())
                                       if inertial else model)
                compile_time = max(compile_time, time.perf_counter() - start)
                inputs = Inputs(torque_inertial=torque) if inertial else Inputs(torque)
                step = stepper.step
                cells.append('%.2f' % microseconds_per_call(
                    lambda: step(0.0, state, 0.01, inputs), number=1000))
        cells.append('%.3f' % (float(cells[3]) / method.evaluations))
        cells.append('%.3g' % method.stability_limit)
        cells.append('%.0f' % (compile_time * 1e3))
        rows.append(cells)
    return rows


def problem_rows(problem, ours, scipy_runs, basilisk):
    rows = []
    for (name, dt), run in ours.items():
        attitude, rates, (energy, momentum) = error_of(problem, run['states'])
        rows.append(('ours', name, '%g' % dt, '—', fmt(attitude), fmt(rates), fmt(energy),
                     fmt(momentum), '%.1e' % run['norm_error'],
                     '%.2f' % (run['wall'] / run['steps'] * 1e6), '%.1f' % (run['wall'] * 1e3),
                     '%.0f' % (DURATION / run['wall'])))
    for (method, rtol), run in scipy_runs.items():
        attitude, rates, (energy, momentum) = error_of(problem, run['states'])
        rows.append(('scipy solve_ivp', method, 'adaptive', '%.0e' % rtol, fmt(attitude),
                     fmt(rates), fmt(energy), fmt(momentum), '—',
                     '%d evals' % run['evaluations'], '%.1f' % (run['wall'] * 1e3),
                     '%.0f' % (DURATION / run['wall'])))
    for record in basilisk:
        attitude, rates, (energy, momentum) = error_of(problem, record['states'])
        rows.append(('Basilisk', record['integrator'].upper(), '%g' % record['dt'],
                     'default' if record['rel_tol'] is None else '%.0e' % record['rel_tol'],
                     fmt(attitude), fmt(rates), fmt(energy), fmt(momentum), '—',
                     '%.2f' % (record['wall'] / record['steps'] * 1e6),
                     '%.1f' % (record['wall'] * 1e3), '%.0f' % (DURATION / record['wall'])))
    return rows


def best_within(problem, candidates):
    """Cheapest (wall, label, error) among runs within the problem's attitude threshold."""
    errors = [(label, run, error_of(problem, run['states'])[0]) for label, run in candidates]
    fitting = [(run['wall'], label, error) for label, run, error in errors
               if error <= problem.threshold]
    return min(fitting) if fitting else None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--no-basilisk', action='store_true', help='skip the Basilisk runs')
    parser.add_argument('--quick', action='store_true', help='fewer steps and configurations')
    parser.add_argument('--install-only', action='store_true', help='install Basilisk, exit')
    args = parser.parse_args(argv)

    basilisk_problem = None
    if not args.no_basilisk:
        basilisk_problem = ensure_basilisk()
        if args.install_only:
            print(basilisk_problem or 'Basilisk ready in %s' % SITE)
            return 0 if basilisk_problem is None else 1
    print('# attitude_sim dynamics benchmark\n')
    print('Python %s, numpy %s; %d cores'
          % (sys.version.split()[0], np.__version__, os.cpu_count() or 0))
    print_table(('RK4 step, 7 floats, body torque', 'µs written-out combination',
                 'µs table loop', 'µs one derivative', 'µs combination (written)',
                 'µs combination (loop)', 'written-out pays?'), hot_path_table(),
                'Hot path: the stage combination written out from the table vs a loop over it '
                '(same derivative, same result to 1e-15)')
    print_table(('method', 'order', 'evaluations/step', 'µs diag body', 'µs diag inertial',
                 'µs full body', 'µs full inertial', 'µs per evaluation (diag body)',
                 'stability limit |w| dt', 'first compile ms'),
                cost_table(), 'Cost per step on the plain-float path (body / inertial torque)')

    steps = QUICK_STEPS if args.quick else OUR_STEPS
    configs = QUICK_BASILISK if args.quick else BASILISK_CONFIGS
    verdict_data = {}
    version = None
    for index, problem in enumerate(build_problems()):
        ours = {(name, dt): run_ours(problem, name, dt, repeats=1 if dt < 0.005 else 3)
                for name, dts in steps.items() for dt in dts}
        scipy_runs = {} if args.quick else {
            (method, rtol): run_scipy(problem, method, rtol) for method, rtol in SCIPY_CONFIGS}
        basilisk = []
        if basilisk_problem is None and not args.no_basilisk:
            try:
                version, basilisk = run_basilisk(problem, configs, repeats=3)
            except (RuntimeError, subprocess.TimeoutExpired, ValueError) as error:
                basilisk_problem = 'Basilisk run failed: %s' % error
        attitude_floor, rate_floor, _ = problem.floor
        print_table(
            ('solver', 'method', 'dt (s)', 'rtol', 'max att err (rad)', 'max rate err (rad/s)',
             'T drift', '|H_I| drift', 'max | |q|-1 | pre-norm', 'µs/step', 'wall (ms)',
             'sim s / wall s'),
            problem_rows(problem, ours, scipy_runs, basilisk),
            'Problem %d: %s, 600 s, sampled every 10 s (reference floor: %.1e rad, %.1e rad/s)'
            % (index + 1, problem.name, attitude_floor, rate_floor))
        verdict_data[index] = (problem, ours, basilisk)

    print('\n### Verdicts\n')
    if basilisk_problem is not None or version is None:
        print('Basilisk: not run (%s); verdicts against it skipped.'
              % (basilisk_problem or '--no-basilisk'))
        return 0
    print('Basilisk %s (bsk from PyPI, %s)' % (version, SITE))
    problem, ours, basilisk = verdict_data[0]
    # A step costs the same at any dt: the least over every RK4 run of problem 1 on each side
    # (the machine is shared; the minimum is the least disturbed measurement).
    ours_rk4 = [run['wall'] / run['steps'] * 1e6 for (name, _), run in ours.items()
                if name == 'rk4']
    theirs_rk4 = [r['wall'] / r['steps'] * 1e6 for r in basilisk if r['integrator'] == 'rk4']
    if ours_rk4 and theirs_rk4:
        mine, theirs = min(ours_rk4), min(theirs_rk4)
        print('- RK4 cost per step (problem 1, least over the dt of the table, loop with '
              'sampling): ours %.2f µs, Basilisk %.2f µs -> %s (target: ours <= %.1f x '
              'Basilisk; ours is %.2f x)' % (mine, theirs, 'PASS' if mine <= STEP_TARGET * theirs
                                             else 'FAIL', STEP_TARGET, mine / theirs))
    for index, (problem, ours, basilisk) in verdict_data.items():
        mine = best_within(problem, [('%s dt=%g' % key, run) for key, run in ours.items()])
        theirs = best_within(problem, [
            ('%s dt=%g tol=%s' % (r['integrator'].upper(), r['dt'], r['rel_tol'] or 'default'),
             r) for r in basilisk])
        label = 'torque-free (the target)' if index == 0 else 'problem %d' % (index + 1)
        if mine is None or theirs is None:
            print('- %s: within %.0e rad: ours %s, Basilisk %s' % (
                label, problem.threshold, mine and mine[1] or 'none', theirs and theirs[1] or
                'none'))
            continue
        ratio = theirs[0] / mine[0]
        verdict = ('PASS' if ratio >= SPEED_TARGET else 'FAIL') if index == 0 else 'info'
        print('- %s, least wall time within %.0e rad over 600 s: ours %s %.1f ms (%.1e rad), '
              'Basilisk %s %.1f ms (%.1e rad) -> %.1fx less -> %s%s'
              % (label, problem.threshold, mine[1], mine[0] * 1e3, mine[2], theirs[1],
                 theirs[0] * 1e3, theirs[2], ratio, verdict,
                 ' (target >= %.0fx)' % SPEED_TARGET if index == 0 else ''))
    return 0


if __name__ == '__main__':
    sys.exit(main())
