# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Benchmarks of attitude_sim; each module prints its table (``python -m bench``)."""
