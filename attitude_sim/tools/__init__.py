# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""Tools around the nodes: the conversion CLI, the bag recorder, the plot and the demo."""
