#!/usr/bin/env bash
# Every unit test (pytest, no master) and every rostest (test/rostest/*.test, each on its own
# master), then a user's own workspace (test/user_workspace.sh) and the install-space check
# (test/install_space.sh). They run UAV_EXPLORER_TEST_SLOTS at a time (default 2, this machine's
# cores): each on a master, in folders and with a process mark of its own, so none sees another's
# trials; each writes its log under .ws/ and gets its lines here when it ends. Ends with one summary
# line and a non-zero exit if anything failed.
# Usage: test/run_all.sh [--rostest-only | --unit-only] [rostest name filter]
set -u
cd "$(dirname "$0")/.."
mode=${1:-all}
filter=${2:-}
slots=${UAV_EXPLORER_TEST_SLOTS:-2}
case "$slots" in ''|*[!0-9]*|0) echo "UAV_EXPLORER_TEST_SLOTS must be a whole number >= 1, not '$slots'" >&2; exit 2;; esac
mkdir -p .ws/test_results
rm -f .ws/test_results/*
export ROS_HOME=${ROS_HOME:-$(pwd)/.ws/ros_home}
started=$(date +%s)

# What each job runs; its output goes to its log, its exit code says whether it passed.
run_unit() { python -m pytest -q --durations=15 test/unit; }  # the 15 slowest, so a run shows where its time goes
run_rostest() {
  # rostest can exit 0 on a failed test: its summary line is what counts
  rostest --text uav_explorer "$1" && grep -q "RESULT: SUCCESS" ".ws/rostest_${1%.test}.log"
}
run_script() { bash "test/$1.sh"; }

names=(); titles=(); logs=(); commands=()
add() { names+=("$1"); titles+=("$2"); logs+=("$3"); commands+=("$4"); }
wanted() { [ -z "$filter" ] || [[ "$1" == *"$filter"* ]]; }
if [ "$mode" != "--rostest-only" ]; then
  add unit "unit tests (pytest test/unit)" .ws/unit_tests.log "run_unit"
fi
if [ "$mode" != "--unit-only" ]; then
  # the long jobs first, so the slots end close together
  wanted user_workspace && add user_workspace \
    "a user's own catkin workspace (clone, venv, catkin_make, a 30 s trial, run_tests' pytest target)" \
    .ws/user_workspace.log "run_script user_workspace"
  # the rostests by the sum of their time limits, largest first: the long ones do not start last
  for t in $(for f in test/rostest/*.test; do
               echo "$(grep -o 'time-limit="[0-9]*' "$f" | grep -o '[0-9]*$' | awk '{s += $1} END {print s + 0}') $f"
             done | sort -k1,1nr -k2,2 | cut -d' ' -f2); do
    name=$(basename "$t")
    wanted "$name" && add "$name" "rostest $name" ".ws/rostest_${name%.test}.log" "run_rostest $name"
  done
  wanted install_space && add install_space "install space (catkin_make install, a 30 s trial with only it sourced)" \
    .ws/install_space.log "run_script install_space"
fi

if [ ${#names[@]} -eq 0 ]; then
  echo "no test's name holds '$filter' (the rostests: $(cd test/rostest && echo *.test); user_workspace, install_space)" >&2
  exit 2
fi

# Job i in the background; its exit code and seconds land in .ws/test_results/i.
start_job() {
  local i=$1
  ( s=$(date +%s); eval "${commands[$i]}" > "${logs[$i]}" 2>&1; rc=$?
    echo "$rc $(( $(date +%s) - s ))" > ".ws/test_results/$i" ) &
  pids[$!]=$i
}

unit_rc=0; passed=0; failed=0; failures=""
report() {
  local i=$1 rc secs
  read -r rc secs < ".ws/test_results/$i"
  echo "=== ${titles[$i]}"
  if [ "${names[$i]}" = unit ]; then
    cat "${logs[$i]}"
    unit_rc=$rc
    [ "$rc" -eq 0 ] || failures="$failures unit"
    return
  fi
  if [ "$rc" -eq 0 ]; then
    passed=$((passed + 1))
    case "${names[$i]}" in
      *.test) echo "    passed in $secs s";;
      *) echo "    passed in $secs s: $(tail -1 "${logs[$i]}")";;
    esac
  else
    failed=$((failed + 1)); failures="$failures ${names[$i]}"
    echo "    FAILED in $secs s; the end of its log (${logs[$i]}):"
    tail -40 "${logs[$i]}" | sed 's/^/    | /'
  fi
}

declare -A pids=()
next=0
while [ $next -lt ${#names[@]} ] || [ ${#pids[@]} -gt 0 ]; do
  while [ $next -lt ${#names[@]} ] && [ ${#pids[@]} -lt "$slots" ]; do
    start_job $next
    next=$((next + 1))
  done
  wait -n -p done_pid
  i=${pids[$done_pid]}
  unset "pids[$done_pid]"
  report "$i"
done

if [ "$mode" != "--unit-only" ]; then
  echo "rostest: $passed passed, $failed failed"
fi
total=$(( $(date +%s) - started ))
if [ $unit_rc -eq 0 ] && [ $failed -eq 0 ]; then
  echo "all passed in $total s ($slots at a time)"
else
  echo "FAILED:${failures} ($total s, $slots at a time)"
  exit 1
fi
