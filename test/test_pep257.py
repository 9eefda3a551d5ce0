# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""PEP 257 docstring conventions over the package, as `ros2 pkg create` sets up."""

from pathlib import Path

from ament_pep257.main import main
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257():
    rc = main(argv=[str(ROOT / 'attitude_sim'), str(ROOT / 'test'), str(ROOT / 'bench')])
    assert rc == 0, 'Found code style errors / warnings'
