# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the dynamics and integrators against scipy's ``solve_ivp`` and Basilisk.

Run from the repository root: ``.venv/bin/python -m bench.bench_dynamics`` (``--no-basilisk``
skips the Basilisk runs, ``--quick`` trims the step lists, ``--install-only`` just prepares
Basilisk). Printed tables, all baselines in the same run:

1. Hot path: one RK4 step on floats, written out by the table engine, against the same
   tableau run by a loop over its coefficients (float derivative) and by numpy arrays.
2. Cost of every method: derivative evaluations and microseconds per step (body / inertial
   torque, diagonal / full tensor), code generation time.
3. Per problem, for each method and a few steps: max attitude and rate errors against the
   reference over the run (sampled every 10 s), invariant drift, microseconds per step,
   simulated seconds per wall second; the same for ``solve_ivp`` and Basilisk. Problems:
   torque-free I = diag(4, 7, 9) kg m^2 (truth: Jacobi-elliptic rates and the quadrature
   attitude of :mod:`attitude_sim.core.analytic`); a tumble next to the intermediate axis (same
   truth); a full tensor with a constant body torque and a piecewise-constant body torque
   (truth: DOP853 at rtol 2.3e-14, restarted at every torque switch; its agreement with an
   independent fine integration is printed as the reference floor).
4. Verdicts: our RK4 cost per step against Basilisk's RK4, and the least wall time at which
   each side holds the torque-free case to 1e-11 rad over 600 s (target: ours 5x less).

Basilisk (``bsk``, pinned in ``bench/requirements-bench.txt``) is installed on first use with
``pip install --target bench/.site -r bench/requirements-bench.txt`` by the interpreter running
this script (git-ignored; the runtime venv is never touched: ``--target`` writes only there)
and runs in a subprocess (``bench/basilisk_baseline.py``) with ``PYTHONPATH=bench/.site``. bsk
2.12.1 brings its own numpy 2.4 (the same as ours), so no separate venv is needed. Wall times
are the best of a few repeats; set-up (Basilisk's model construction, our code generation) is
excluded and reported separately where it matters.
"""

import argparse
import json
import math
import os
from pathlib import Path
import subprocess
import sys
import time

from attitude_sim.core.analytic import asymmetric_solution
from attitude_sim.core.dynamics import (angular_momentum_inertial, Inertia, kinetic_energy,
                                        state_derivative)
from attitude_sim.core.integrators import INTEGRATORS, make_stepper
from attitude_sim.core.rotations import quaternion_angle_between, quaternion_to_rotation_matrix
from bench.common import microseconds_per_call, print_table
import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / 'bench' / '.site'
REQUIREMENTS = ROOT / 'bench' / 'requirements-bench.txt'
BASILISK_SCRIPT = ROOT / 'bench' / 'basilisk_baseline.py'

DURATION = 600.0
SAMPLE = 10.0
ACCURACY_TARGET = 1e-11  # rad over 600 s, torque-free case
SPEED_TARGET = 5.0       # ours at least this many times less wall time than Basilisk's best
Q0 = tuple(float(v) for v in np.array([0.1, -0.3, 0.2, 0.9]) / math.sqrt(0.95))
ZERO = (0.0, 0.0, 0.0)
REFERENCE_RTOL = 2.3e-14  # scipy's floor is 100 eps

OUR_STEPS = {
    'rk4': (0.001, 0.01, 0.02, 0.05),
    'cf4': (0.001, 0.01, 0.02, 0.05),
    'rk8': (0.05, 0.1, 0.25, 0.5, 1.0),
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
            solution = solve_ivp(lambda t, y: state_derivative(t, y, torque, self.inertia),
                                 (a, b), state, method='DOP853', rtol=rtol, atol=1e-15)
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
        energy = kinetic_energy(states[:, 4:], problem.inertia)
        momentum = np.linalg.norm(
            angular_momentum_inertial(states[:, :4], states[:, 4:], problem.inertia), axis=1)
        drift = (float(np.max(np.abs(energy / energy[0] - 1))),
                 float(np.max(np.abs(momentum / momentum[0] - 1))))
    else:
        drift = (None, None)
    return attitude, rates, drift


def run_ours(problem, name, dt, repeats=3):
    """Integrate ``problem`` with our method; best wall time of ``repeats`` (loop only)."""
    stepper = make_stepper(name, problem.inertia)
    per_sample = int(round(SAMPLE / dt))
    assert abs(per_sample * dt - SAMPLE) < 1e-12
    torques = [problem.torque_at(t) for t in problem.times[:-1]]
    best = math.inf
    for _ in range(repeats):
        step = stepper.step
        state = Q0 + problem.omega0
        states = [state]
        norm_error = 0.0
        start = time.perf_counter()
        for torque in torques:
            for _ in range(per_sample):
                state = step(state, dt, torque)
            states.append(state)
            norm_error = max(norm_error, stepper.norm_error)
        best = min(best, time.perf_counter() - start)
    return {'states': np.array(states), 'wall': best, 'steps': per_sample * len(torques),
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
            solution = solve_ivp(lambda t, y: state_derivative(t, y, torque, problem.inertia),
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
    environment = dict(os.environ, PYTHONPATH=str(SITE))
    result = subprocess.run([sys.executable, str(BASILISK_SCRIPT)], input=json.dumps(job),
                            capture_output=True, text=True, env=environment, timeout=1800)
    if result.returncode:
        raise RuntimeError(' '.join(result.stderr.strip().splitlines()[-3:]))
    output = json.loads(result.stdout.strip().splitlines()[-1])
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


def hot_path_table():
    """Return the rows comparing the generated RK4 step with two table-driven alternatives."""
    inertia = Inertia.from_values([4.0, 7.0, 9.0])
    i1, i2, i3 = 4.0, 7.0, 9.0
    gyro = ((i2 - i3) / i1, (i3 - i1) / i2, (i1 - i2) / i3)
    a, b, _ = INTEGRATORS['rk4'].butcher_tableau()

    def derivative(y, m):
        x, yy, z, w, p, q, r = y
        hx, hy, hz = 0.5 * p, 0.5 * q, 0.5 * r
        return (w * hx + yy * hz - z * hy, w * hy + z * hx - x * hz, w * hz + x * hy - yy * hx,
                -(x * hx + yy * hy + z * hz), m[0] + gyro[0] * q * r, m[1] + gyro[1] * r * p,
                m[2] + gyro[2] * p * q)

    def loop_step(y, dt, torque):
        m = (torque[0] / i1, torque[1] / i2, torque[2] / i3)
        slopes = []
        for i, row in enumerate(a):
            stage = list(y)
            for j in range(i):
                if row[j]:
                    stage = [u + dt * row[j] * k for u, k in zip(stage, slopes[j])]
            slopes.append(derivative(stage, m))
        out = list(y)
        for weight, slope in zip(b, slopes):
            out = [u + dt * weight * k for u, k in zip(out, slope)]
        n = 1.0 / math.sqrt(out[0] ** 2 + out[1] ** 2 + out[2] ** 2 + out[3] ** 2)
        return (out[0] * n, out[1] * n, out[2] * n, out[3] * n, out[4], out[5], out[6])

    a_array, b_array = np.array(a), np.array(b)
    gyro_array = np.array(gyro)
    moments = np.array([i1, i2, i3])

    def numpy_derivative(y, m):
        x, yy, z, w, p, q, r = y
        dq = 0.5 * np.array([w * p + yy * r - z * q, w * q + z * p - x * r,
                             w * r + x * q - yy * p, -(x * p + yy * q + z * r)])
        return np.concatenate([dq, m + gyro_array * np.array([q * r, r * p, p * q])])

    def numpy_step(y, dt, torque):
        y = np.asarray(y)
        m = np.asarray(torque) / moments
        slopes = np.empty((4, 7))
        for i in range(4):
            slopes[i] = numpy_derivative(y + dt * (a_array[i, :i] @ slopes[:i]), m)
        out = y + dt * (b_array @ slopes)
        out[:4] /= np.linalg.norm(out[:4])
        return out

    generated = make_stepper('rk4', inertia).step
    state = Q0 + (0.3, 0.1, 0.2)
    torque = (0.01, -0.02, 0.005)
    reference = generated(state, 0.01, torque)
    rows = []
    for label, function in (('table engine: generated straight-line floats', generated),
                            ('loop over the coefficient table, float derivative', loop_step),
                            ('numpy arrays (7-vectors, 4x7 stage matrix)', numpy_step)):
        assert np.max(np.abs(np.subtract(function(state, 0.01, torque), reference))) < 1e-15
        cost = microseconds_per_call(lambda: function(state, 0.01, torque),
                                     number=2000 if function is not numpy_step else 200)
        rows.append((label, '%.2f' % cost))
    rows.append(('dynamics.state_derivative alone (numpy reference model, one state)',
                 '%.2f' % microseconds_per_call(
                     lambda: state_derivative(0.0, state, torque, inertia), number=500)))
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
        generation = None
        for values in forms.values():
            start = time.perf_counter()
            stepper = make_stepper(name, values)
            generation = max(generation or 0.0, time.perf_counter() - start)
            step = stepper.step
            for inertial in (False, True):
                cells.append('%.2f' % microseconds_per_call(
                    lambda: step(state, 0.01, torque, inertial), number=1000))
        cells.append('%.3f' % (float(cells[3]) / method.evaluations))
        cells.append('%.0f' % (generation * 1e3))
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
    print_table(('RK4 step, 7 floats, I = diag(4, 7, 9)', 'µs per step'), hot_path_table(),
                'Hot path: one table, three engines (same result to 1e-15)')
    print_table(('method', 'order', 'evaluations/step', 'µs diag body', 'µs diag inertial',
                 'µs full body', 'µs full inertial', 'µs per evaluation', 'codegen ms'),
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
    ours_rk4 = [run for (name, dt), run in ours.items() if name == 'rk4' and dt == 0.01]
    theirs_rk4 = [r for r in basilisk if r['integrator'] == 'rk4' and r['dt'] == 0.01]
    if ours_rk4 and theirs_rk4:
        mine = ours_rk4[0]['wall'] / ours_rk4[0]['steps'] * 1e6
        theirs = theirs_rk4[0]['wall'] / theirs_rk4[0]['steps'] * 1e6
        print('- RK4 cost per step (problem 1, dt = 0.01 s, loop with sampling): ours %.2f µs, '
              'Basilisk %.2f µs -> %s (target: ours <= Basilisk; %.1fx)'
              % (mine, theirs, 'PASS' if mine <= theirs else 'FAIL', theirs / mine))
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
