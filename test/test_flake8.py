# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""flake8 over the package, its tests and benchmarks, as `ros2 pkg create` sets up."""

from pathlib import Path

from ament_flake8.main import main_with_errors
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    # bench/*.py only: bench/.site holds the benchmark-only Basilisk install.
    paths = [str(ROOT / p) for p in ('attitude_sim', 'test', 'launch', 'setup.py')
             if (ROOT / p).exists()] + sorted(str(p) for p in (ROOT / 'bench').glob('*.py'))
    rc, errors = main_with_errors(argv=paths)
    assert rc == 0, 'Found %d code style errors / warnings:\n' % len(errors) + '\n'.join(errors)
