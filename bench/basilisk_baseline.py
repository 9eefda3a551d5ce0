# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The Basilisk side of ``bench/bench_dynamics.py``: one rigid hub, its integrators, timed.

Basilisk (PyPI ``bsk``, pinned in ``bench/requirements-bench.txt``) is a peer to beat, never a
dependency of attitude_sim: it lives in ``bench/.site`` (git-ignored, installed there by
``bench_dynamics.py`` with ``pip install --target``) and this script runs in a subprocess with
``PYTHONPATH=bench/.site``, so nothing of it reaches the runtime environment.

Protocol: a JSON job on stdin, JSON results on stdout (one line)::

    {"inertia": 3x3, "q0": [x, y, z, w], "omega0": [3], "duration": s, "sample": s,
     "torques": [[t_start, [mx, my, mz]], ...] (body axes, zero-order hold; optional),
     "configs": [{"integrator": "rk4" | "rkf45" | "rkf78", "dt": s,
                  "rel_tol": float | null, "abs_tol": float | null}, ...],
     "repeats": int}

For each configuration: the best wall time over ``repeats`` of the ``ExecuteSimulation`` calls
alone (set-up excluded), the task steps taken, and the recorded samples with Basilisk's MRP
``sigma_BN`` converted to our quaternion: Basilisk's Euler parameters ``(beta0, beta)`` of
``[BN] = C = R(q)^T`` are ``q = (beta, beta0)``, ``beta0 = (1 - |s|^2) / (1 + |s|^2)``,
``beta = 2 s / (1 + |s|^2)``. The hub is a 100 kg rigid body at its centre of mass (its
translational states ride along, as in any Basilisk spacecraft); no gravity. The adaptive RKF45
and RKF78 integrate each task step with sub-steps chosen by their tolerances; with the default
tolerances a task step of the sizes used here is one RKF step.
"""

import json
import sys
import time

import numpy as np


def mrp_from_quaternion(q):
    """Return the short-rotation MRP ``sigma_BN`` (``|sigma| <= 1``) of our quaternion."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q)
    if q[3] < 0.0:
        q = -q  # the short-rotation MRP set, |sigma| <= 1
    return q[:3] / (1.0 + q[3])


def quaternions_from_mrp(sigma):
    """Return our quaternions ``(N, 4)`` from Basilisk's MRPs ``(N, 3)``."""
    sigma = np.asarray(sigma, dtype=float)
    squared = np.sum(sigma * sigma, axis=1, keepdims=True)
    return np.hstack([2.0 * sigma / (1.0 + squared), (1.0 - squared) / (1.0 + squared)])


def timed_segments(sim, starts, duration, switch):
    """
    Run an initialised simulation to ``duration`` s, calling ``switch(k)`` at ``starts[k]``.

    Returns the wall time of the ``ExecuteSimulation`` calls alone, s.
    """
    wall = 0.0
    for k, end in enumerate(list(starts[1:]) + [duration]):
        sim.ConfigureStopTime(int(round(end * 1e9)))
        start = time.perf_counter()
        sim.ExecuteSimulation()
        wall += time.perf_counter() - start
        if k + 1 < len(starts):
            switch(k + 1)
    return wall


def run_config(job, config):
    """Build, run and time one Basilisk simulation; return its record."""
    from Basilisk.simulation import extForceTorque, spacecraft, svIntegrators
    from Basilisk.utilities import SimulationBaseClass

    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess('dynamics')
    step_ns = int(round(config['dt'] * 1e9))
    process.addTask(sim.CreateNewTask('hub', step_ns))
    craft = spacecraft.Spacecraft()
    craft.hub.mHub = 100.0
    craft.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
    craft.hub.IHubPntBc_B = [list(map(float, row)) for row in job['inertia']]
    craft.hub.sigma_BNInit = [[float(v)] for v in mrp_from_quaternion(job['q0'])]
    craft.hub.omega_BN_BInit = [[float(v)] for v in job['omega0']]
    integrator = {
        'rk4': svIntegrators.svIntegratorRK4,
        'rkf45': svIntegrators.svIntegratorRKF45,
        'rkf78': svIntegrators.svIntegratorRKF78,
    }[config['integrator']](craft)
    if config.get('rel_tol') is not None:
        integrator.relTol = float(config['rel_tol'])
    if config.get('abs_tol') is not None:
        integrator.absTol = float(config['abs_tol'])
    craft.setIntegrator(integrator)
    sim.AddModelToTask('hub', craft)
    torques = job.get('torques') or [[0.0, [0.0, 0.0, 0.0]]]
    effector = extForceTorque.ExtForceTorque()
    effector.extTorquePntB_B = [[float(v)] for v in torques[0][1]]
    craft.addDynamicEffector(effector)
    sim.AddModelToTask('hub', effector)
    recorder = craft.scStateOutMsg.recorder(int(round(job['sample'] * 1e9)))
    sim.AddModelToTask('hub', recorder)
    sim.InitializeSimulation()

    def switch(k):
        effector.extTorquePntB_B = [[float(v)] for v in torques[k][1]]

    wall = timed_segments(sim, [t for t, _ in torques], job['duration'], switch)
    return {
        'wall': wall,
        'steps': int(round(job['duration'] / config['dt'])),
        'times': (np.asarray(recorder.times()) * 1e-9).tolist(),
        'q': quaternions_from_mrp(recorder.sigma_BN).tolist(),
        'omega': np.asarray(recorder.omega_BN_B).tolist(),
    }


def main():
    """Read the job from stdin, run every configuration, print the results as JSON."""
    job = json.load(sys.stdin)
    import Basilisk
    results = []
    for config in job['configs']:
        best = None
        for _ in range(max(1, int(job.get('repeats', 1)))):
            record = run_config(job, config)
            if best is None or record['wall'] < best['wall']:
                best = record
        results.append(dict(config, **best))
    print(json.dumps({'version': getattr(Basilisk, '__version__', 'unknown'),
                      'results': results}))


if __name__ == '__main__':
    main()
