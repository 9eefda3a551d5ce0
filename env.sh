# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
#
# Source me: `source env.sh` gives this shell the whole attitude_sim environment.
#  - ROS 2 Jazzy: /opt/ros/jazzy when it is installed (unless ATTITUDE_SIM_USE_VENV=1),
#    otherwise the PyPI wheels in .venv/ (made by `make setup`), which are a ROS prefix too.
#  - then the colcon overlay install/setup.bash (when `make setup` has built it),
#  - ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST so nothing leaves this machine,
#  - ROS_LOG_DIR defaults to log/ros/ in this checkout instead of ~/.ros/log.
# The Makefile, scripts/setup.sh and the tests all use this file: it is the one place that
# knows how the environment is put together.

ATTITUDE_SIM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)"
export ATTITUDE_SIM_ROOT

# ROS setup scripts read unset variables; don't let a caller's `set -u` break them.
_attitude_sim_nounset=0
case $- in *u*) _attitude_sim_nounset=1; set +u ;; esac

if [ -f /opt/ros/jazzy/setup.bash ] && [ "${ATTITUDE_SIM_USE_VENV:-0}" != 1 ]; then
  ATTITUDE_SIM_ROS=/opt/ros/jazzy
  # shellcheck disable=SC1091
  . /opt/ros/jazzy/setup.bash
  # The venv (made with --system-site-packages) only adds the tools the tests use.
  if [ -f "$ATTITUDE_SIM_ROOT/.venv/bin/activate" ]; then
    # shellcheck disable=SC1091
    VIRTUAL_ENV_DISABLE_PROMPT=1 . "$ATTITUDE_SIM_ROOT/.venv/bin/activate"
  fi
else
  ATTITUDE_SIM_ROS="$ATTITUDE_SIM_ROOT/.venv"
  if [ -f "$ATTITUDE_SIM_ROS/bin/activate" ]; then
    # shellcheck disable=SC1091
    VIRTUAL_ENV_DISABLE_PROMPT=1 . "$ATTITUDE_SIM_ROS/bin/activate"
    # The venv is the ROS prefix (share/ament_index, lib/): ament-index look-ups, launch and
    # ros2cli only find its packages once it is on these paths, before the overlay.
    case ":${AMENT_PREFIX_PATH:-}:" in
      *":$ATTITUDE_SIM_ROS:"*) ;;
      *) export AMENT_PREFIX_PATH="$ATTITUDE_SIM_ROS${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
    esac
    case ":${CMAKE_PREFIX_PATH:-}:" in
      *":$ATTITUDE_SIM_ROS:"*) ;;
      *) export CMAKE_PREFIX_PATH="$ATTITUDE_SIM_ROS${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}" ;;
    esac
  else
    echo "env.sh: no ROS 2 found (no /opt/ros/jazzy, no .venv); run 'make setup' first" >&2
  fi
fi
export ATTITUDE_SIM_ROS

if [ "${ATTITUDE_SIM_SKIP_OVERLAY:-0}" != 1 ] && [ -f "$ATTITUDE_SIM_ROOT/install/setup.bash" ]; then
  # shellcheck disable=SC1091
  . "$ATTITUDE_SIM_ROOT/install/setup.bash"
fi

export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ATTITUDE_SIM_ROOT/log/ros}"

[ "$_attitude_sim_nounset" = 1 ] && set -u
unset _attitude_sim_nounset
