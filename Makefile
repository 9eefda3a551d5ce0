# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
#
# The two commands a newcomer types: `make run` (the main job: the closed-loop slew demo) and
# `make test` (all tests).
# Both run `make setup` first; setup is idempotent and fast when nothing changed.

SHELL := /bin/bash
ENV := source ./env.sh &&
PYTEST_ARGS ?=
DEMO_ARGS ?=

.PHONY: setup run test bench lint clean

setup:
	@bash scripts/setup.sh

run: setup
	@$(ENV) exec "$$ATTITUDE_SIM_ROOT/install/attitude_sim/lib/attitude_sim/attitude_demo" $(DEMO_ARGS)

test: setup
	@$(ENV) pytest $(PYTEST_ARGS)

bench: setup
	@$(ENV) python -m bench

lint: setup
	@$(ENV) pytest -q test/test_flake8.py test/test_pep257.py test/test_copyright.py

clean:
	rm -rf build install log .venv bench/.site .pytest_cache
