#!/usr/bin/env bash
# Runs one rostest of this package with the build's devel space sourced, on its own ROS master
# port so that it never meets a roscore of the user's.
set -euo pipefail
build="$1"; test_file="$2"
set +u; source "$build/devel/setup.bash"; set -u
export ROS_HOME="$build/test_results/ros_home"
export ROS_LOG_DIR="$ROS_HOME/log"
mkdir -p "$ROS_LOG_DIR"
exec rostest --text "$test_file"
