#!/usr/bin/env bash
# Every unit test (pytest, no master) and every rostest (test/rostest/*.test, each on its own
# master), then a user's own workspace (test/user_workspace.sh) and the install-space check
# (test/install_space.sh). Ends with one summary line and a
# non-zero exit if anything failed.
# Usage: test/run_all.sh [--rostest-only | --unit-only] [rostest name filter]
set -u
cd "$(dirname "$0")/.."
mode=${1:-all}
filter=${2:-}
unit_rc=0
if [ "$mode" != "--rostest-only" ]; then
  python -m pytest -q --durations=15 test/unit  # the 15 slowest, so a run shows where its time goes
  unit_rc=$?
fi
passed=0; failed=0; failures=""
if [ "$mode" != "--unit-only" ]; then
  export ROS_HOME=${ROS_HOME:-$(pwd)/.ws/ros_home}
  for t in test/rostest/*.test; do
    name=$(basename "$t")
    [ -n "$filter" ] && [[ "$name" != *"$filter"* ]] && continue
    echo "=== rostest $name"
    start=$(date +%s)
    # rostest can exit 0 on a failed test: its summary line is what counts
    if rostest --text uav_explorer "$name" > ".ws/rostest_${name%.test}.log" 2>&1 \
        && grep -q "RESULT: SUCCESS" ".ws/rostest_${name%.test}.log"; then
      passed=$((passed + 1)); echo "    passed in $(( $(date +%s) - start )) s"
    else
      failed=$((failed + 1)); failures="$failures $name"
      echo "    FAILED in $(( $(date +%s) - start )) s; the end of its log (.ws/rostest_${name%.test}.log):"
      tail -40 ".ws/rostest_${name%.test}.log" | sed 's/^/    | /'
    fi
  done
  if [ -z "$filter" ] || [[ "user_workspace" == *"$filter"* ]]; then
    echo "=== a user's own catkin workspace (clone, venv, catkin_make, a 30 s trial, run_tests' pytest target)"
    start=$(date +%s)
    if bash test/user_workspace.sh > .ws/user_workspace.log 2>&1; then
      passed=$((passed + 1)); echo "    passed in $(( $(date +%s) - start )) s: $(tail -1 .ws/user_workspace.log)"
    else
      failed=$((failed + 1)); failures="$failures user_workspace"
      echo "    FAILED in $(( $(date +%s) - start )) s; the end of its log (.ws/user_workspace.log):"
      tail -40 .ws/user_workspace.log | sed 's/^/    | /'
    fi
  fi
  if [ -z "$filter" ] || [[ "install_space" == *"$filter"* ]]; then
    echo "=== install space (catkin_make install, a 30 s trial with only it sourced)"
    start=$(date +%s)
    if bash test/install_space.sh > .ws/install_space.log 2>&1; then
      passed=$((passed + 1)); echo "    passed in $(( $(date +%s) - start )) s: $(tail -1 .ws/install_space.log)"
    else
      failed=$((failed + 1)); failures="$failures install_space"
      echo "    FAILED in $(( $(date +%s) - start )) s; the end of its log (.ws/install_space.log):"
      tail -40 .ws/install_space.log | sed 's/^/    | /'
    fi
  fi
  echo "rostest: $passed passed, $failed failed${failures:+ (}${failures# }${failures:+)}"
fi
[ $unit_rc -eq 0 ] && [ $failed -eq 0 ]
