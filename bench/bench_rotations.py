# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of :mod:`attitude_sim.core.rotations` against ``scipy.spatial.transform.Rotation``.

Run ``python -m bench.bench_rotations`` from the repository root. Each row times the same
conversion both ways in the same run (the baseline); targets: one rotation at least 5x faster
than scipy, a batch of 1e5 no slower. Each conversion is one kernel, run on plain floats for
one rotation and on numpy columns for a batch (:mod:`attitude_sim.core.rotations._dispatch`).
scipy's quaternions are ``(x, y, z, w)`` like ours, its ``as_matrix()`` is ``R = C^T``, and its
intrinsic ``'ZYX'`` is our ``'321'``; axis-angle has no scipy function, so its baseline is
``as_rotvec`` split into axis and angle.
"""

import sys

from attitude_sim.core import rotations as rot
from bench.common import microseconds_per_call, print_table
import numpy as np
from scipy.spatial.transform import Rotation

SINGLE_TARGET = 5.0    # ours at least this many times faster for one rotation
BATCH_TARGET = 1.0     # ours at least as fast for a batch
BATCH_SIZE = 100_000


def _scipy_axis_angle(rotation):
    rotvec = rotation.as_rotvec()
    angle = np.linalg.norm(rotvec, axis=-1)
    return rotvec / np.where(angle > 0.0, angle, 1.0)[..., None], angle


def _cases(q, C, angles, axis, angle):
    """(name, ours, scipy) for one input set: single rotations or batches alike."""
    R = np.swapaxes(C, -1, -2)
    rotvec = axis * np.asarray(angle)[..., None]
    return [
        ('quaternion -> 3-2-1 Euler', lambda: rot.quaternion_to_euler(q),
         lambda: Rotation.from_quat(q).as_euler('ZYX')),
        ('quaternion -> DCM C', lambda: rot.quaternion_to_dcm(q),
         lambda: np.swapaxes(Rotation.from_quat(q).as_matrix(), -1, -2)),
        ('DCM C -> quaternion', lambda: rot.dcm_to_quaternion(C),
         lambda: Rotation.from_matrix(R).as_quat()),
        ('3-2-1 Euler -> quaternion', lambda: rot.euler_to_quaternion(angles),
         lambda: Rotation.from_euler('ZYX', angles).as_quat()),
        ('quaternion -> axis-angle', lambda: rot.quaternion_to_axis_angle(q),
         lambda: _scipy_axis_angle(Rotation.from_quat(q))),
        ('DCM C -> axis-angle', lambda: rot.dcm_to_axis_angle(C),
         lambda: _scipy_axis_angle(Rotation.from_matrix(R))),
        ('axis-angle -> quaternion', lambda: rot.axis_angle_to_quaternion(axis, angle),
         lambda: Rotation.from_rotvec(rotvec).as_quat()),
        ('quaternion -> rotation vector', lambda: rot.quaternion_to_rotation_vector(q),
         lambda: Rotation.from_quat(q).as_rotvec()),
    ]


def _inputs(count=None, seed=20260101):
    rotation = Rotation.random(count, random_state=seed)
    q = rotation.as_quat()
    axis, angle, _ = rot.quaternion_to_axis_angle(q)
    return q, rot.quaternion_to_dcm(q), rot.quaternion_to_euler(q), axis, angle


def _paired(ours, scipy, number, repeat):
    """
    Best-of-``repeat`` us/call of both, alternating, so that load drift hits both alike.

    Many short samples (a few ms each) rather than a few long ones: on a shared machine a burst
    of load spoils a sample, and the best of many is likelier to have found a quiet moment.
    """
    best_ours = best_scipy = float('inf')
    for _ in range(repeat):
        best_ours = min(best_ours, microseconds_per_call(ours, number, 1))
        best_scipy = min(best_scipy, microseconds_per_call(scipy, number, 1))
    return best_ours, best_scipy


def _verdict(speedup, target):
    return ('met' if speedup >= target else 'NOT met') + f' (>= {target:g}x)'


def single_rows(number=1000, repeat=25):
    """Time one-rotation calls; return table rows."""
    rows = []
    for name, ours, scipy in _cases(*_inputs()):
        ours_us, scipy_us = _paired(ours, scipy, number, repeat)
        speedup = scipy_us / ours_us
        rows.append((name, f'{ours_us:.2f}', f'{scipy_us:.2f}', f'{speedup:.1f}x',
                     _verdict(speedup, SINGLE_TARGET)))
    return rows


def batch_rows(count=BATCH_SIZE, number=3, repeat=7):
    """Time batches of ``count`` rotations; return table rows."""
    rows = []
    for name, ours, scipy in _cases(*_inputs(count)):
        ours_ms, scipy_ms = (t / 1e3 for t in _paired(ours, scipy, number, repeat))
        speedup = scipy_ms / ours_ms
        rows.append((name, f'{ours_ms:.2f}', f'{scipy_ms:.2f}', f'{speedup:.2f}x',
                     _verdict(speedup, BATCH_TARGET)))
    return rows


def main(argv=None):
    """Print both tables; return 0 (targets are reported, not enforced)."""
    print(f'numpy {np.__version__}, scipy '
          f'{sys.modules["scipy"].__version__}, python {sys.version.split()[0]}')
    print_table(('conversion', 'ours us/call', 'scipy us/call', 'speedup', 'target'),
                single_rows(), title='One rotation')
    print_table(('conversion', 'ours ms', 'scipy ms', 'speedup', 'target'),
                batch_rows(), title=f'Batch of {BATCH_SIZE:,} rotations')
    return 0


if __name__ == '__main__':
    sys.exit(main())
