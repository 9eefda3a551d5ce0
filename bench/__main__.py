# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
Run every benchmark in turn: ``make bench`` or ``python -m bench [name ...]``.

Each prints its own table with its baseline measured in the same run; the README quotes them.
"""

import importlib
import sys

BENCHMARKS = ('bench_rotations', 'bench_dynamics', 'bench_spacecraft', 'bench_sensors',
              'bench_node', 'bench_lockstep', 'bench_flood', 'bench_conversion_node',
              'bench_conversion_service')


def main(argv=None):
    names = (argv if argv is not None else sys.argv[1:]) or BENCHMARKS
    for name in names:
        print(f'\n## {name}\n', flush=True)
        importlib.import_module(f'bench.{name}').main([])


if __name__ == '__main__':
    main()
