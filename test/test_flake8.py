# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""flake8 over the package, its tests and benchmarks, as `ros2 pkg create` sets up."""

from pathlib import Path
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]
# ament_flake8 runs flake8's multiprocessing pool, which forks: forking this test process once
# other tests have started DDS threads in it can deadlock, so the linter gets a process of its
# own.
LINT = ('import sys\n'
        'from ament_flake8.main import main_with_errors\n'
        'rc, errors = main_with_errors(argv=sys.argv[1:])\n'
        'print(len(errors), "errors");print("\\n".join(errors))\n'
        'sys.exit(rc)\n')


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    # bench/*.py only: bench/.site holds the benchmark-only Basilisk install.
    paths = [str(ROOT / p) for p in ('attitude_sim', 'test', 'launch', 'setup.py')
             if (ROOT / p).exists()] + sorted(str(p) for p in (ROOT / 'bench').glob('*.py'))
    result = subprocess.run([sys.executable, '-c', LINT, *paths], capture_output=True,
                            text=True, timeout=240)
    assert result.returncode == 0, 'Found code style errors / warnings:\n' + result.stdout + \
        result.stderr
    assert '0 errors' in result.stdout
