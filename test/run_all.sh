#!/usr/bin/env bash
# Every unit test (pytest, no master) and every rostest (test/rostest/*.test, each on its own
# master), then a user's own workspace (test/user_workspace.sh) and the install-space check
# (test/install_space.sh). Ends with one summary line and a non-zero exit if anything failed.
#
# They run TEST_JOBS at a time (default: the machine's cores), longest first, so that the lanes end
# together. Each is independent of the others: a rostest starts its master on a free port, a trial
# its own, and every test writes into a temporary folder or a folder of its own name. Each one's
# output goes to its own log under .ws/ and is printed when it ends (a failure: the end of its log).
# Usage: test/run_all.sh [--rostest-only | --unit-only] [rostest name filter]
set -u
cd "$(dirname "$0")/.."
mode=${1:-all}
filter=${2:-}
lanes=${TEST_JOBS:-$(nproc)}
export ROS_HOME=${ROS_HOME:-$(pwd)/.ws/ros_home}
mkdir -p .ws

# longest first (their times in the last runs); a rostest not named here runs after them
order="equality unit late_join faults office user_workspace sweep replay dask_sweep exploration inputs
       roslaunch_faults install_space mapping bad_params sim"
queue=()
wanted() { [ -z "$filter" ] || [[ "$1" == *"$filter"* ]]; }
add() { local n; for n in "${queue[@]}"; do [ "$n" = "$1" ] && return; done; queue+=("$1"); }
rostests=$(for t in test/rostest/*.test; do basename "$t" .test; done)
for name in $order $rostests; do
  case $name in
    unit|equality) [ "$mode" != "--rostest-only" ] && add "$name" ;;
    user_workspace|install_space) [ "$mode" != "--unit-only" ] && wanted "$name" && add "$name" ;;
    *) [ "$mode" != "--unit-only" ] && [ -f "test/rostest/$name.test" ] && wanted "$name" && add "$name" ;;
  esac
done

log_of() {
  case $1 in
    unit|equality|user_workspace|install_space) echo ".ws/$1.log" ;;
    *) echo ".ws/rostest_$1.log" ;;
  esac
}

run() {
  local log; log=$(log_of "$1")
  case $1 in
    # the engine's equality trials are one part, the other unit tests another
    unit) python -m pytest -q test/unit --ignore=test/unit/test_engine_equality.py > "$log" 2>&1 ;;
    equality) python -m pytest -q test/unit/test_engine_equality.py > "$log" 2>&1 ;;
    user_workspace) bash test/user_workspace.sh > "$log" 2>&1 ;;
    install_space) bash test/install_space.sh > "$log" 2>&1 ;;
    # rostest can exit 0 on a failed test: its summary line is what counts
    *) rostest --text uav_explorer "$1.test" > "$log" 2>&1 && grep -q "RESULT: SUCCESS" "$log" ;;
  esac
}

title() {
  case $1 in
    unit) echo "unit tests (pytest test/unit, but for the engine's equality trials)" ;;
    equality) echo "unit tests: the engine against the graph (pytest test/unit/test_engine_equality.py)" ;;
    user_workspace) echo "a user's own catkin workspace (clone, venv, catkin_make, a 30 s trial, run_tests' pytest target)" ;;
    install_space) echo "install space (catkin_make install, a 30 s trial with only it sourced)" ;;
    *) echo "rostest $1.test" ;;
  esac
}

unit_rc=0; passed=0; failed=0; failures=""
report() {  # name rc seconds: one block, printed as the test ends
  local name=$1 rc=$2 s=$3 log; log=$(log_of "$name")
  echo "=== $(title "$name")"
  if [ "$name" = unit ] || [ "$name" = equality ]; then
    sed 's/^/    /' "$log"; [ "$rc" -eq 0 ] || unit_rc=$rc
    echo "    $([ "$rc" -eq 0 ] && echo passed || echo FAILED) in $s s"
    return
  fi
  if [ "$rc" -eq 0 ]; then
    passed=$((passed + 1))
    case $name in user_workspace|install_space) echo "    passed in $s s: $(tail -1 "$log")" ;;
                  *) echo "    passed in $s s" ;; esac
  else
    failed=$((failed + 1)); failures="$failures $name"
    echo "    FAILED in $s s; the end of its log ($log):"
    tail -40 "$log" | sed 's/^/    | /'
  fi
}

echo "make test: ${#queue[@]} parts, $lanes at a time: ${queue[*]}"
start_all=$(date +%s)
declare -A name_of=() start_of=()
reap() {
  local pid rc
  wait -n -p pid; rc=$?
  report "${name_of[$pid]}" "$rc" $(( $(date +%s) - ${start_of[$pid]} ))
  unset "name_of[$pid]"
}
for name in "${queue[@]}"; do
  while [ ${#name_of[@]} -ge "$lanes" ]; do reap; done
  run "$name" &
  name_of[$!]=$name; start_of[$!]=$(date +%s)
done
while [ ${#name_of[@]} -gt 0 ]; do reap; done

[ "$mode" != "--unit-only" ] && echo "rostest: $passed passed, $failed failed${failures:+ (}${failures# }${failures:+)}"
[ "$mode" != "--rostest-only" ] && echo "unit tests: $([ $unit_rc -eq 0 ] && echo passed || echo FAILED)"
echo "make test: $(( $(date +%s) - start_all )) s"
[ $unit_rc -eq 0 ] && [ $failed -eq 0 ]
