#!/usr/bin/env bash
# A ROS user's own workspace, outside the checkout, built the documented way: clone the repository into
# catkin_ws/src, link the sibling package it carries (packages/octomap_msgs: Debian has none), make a
# venv from Debian's python with the pinned Python packages, catkin_make with it, source
# devel/setup.bash, then roslaunch experiment.launch for 30 s on a master of its own, and
# `catkin_make run_tests`' pytest target on a few tests. Run by test/run_all.sh; the Debian packages
# are those `make setup` installed (deps/debian-packages.txt).
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/uav_explorer_user_ws_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "user workspace: $*"; exit 1; }
ws=$tmp/catkin_ws
mkdir -p "$ws/src"
git clone -q "$top" "$ws/src/uav_explorer" || fail "git clone failed"
for p in "$ws"/src/uav_explorer/packages/*/; do ln -s "${p%/}" "$ws/src/$(basename "$p")"; done
clean_env=(env -i HOME="$HOME" LANG=C.UTF-8 PATH="/usr/local/bin:/usr/bin:/bin" ROS_HOME="$tmp/ros_home")
"${clean_env[@]}" bash -c '
  set -e
  /usr/bin/python3 -m venv --system-site-packages "$1/venv"
  "$1/venv/bin/pip" install -q --disable-pip-version-check -r "$1/src/uav_explorer/requirements.txt"
  source "$1/venv/bin/activate"
  cd "$1" && catkin_make -DPYTHON_EXECUTABLE="$VIRTUAL_ENV/bin/python" -DCMAKE_BUILD_TYPE=Release
' _ "$ws" > "$tmp/build.log" 2>&1 || { tail -30 "$tmp/build.log"; fail "the build failed"; }

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
out=$tmp/trial
"${clean_env[@]}" MPLBACKEND=Agg bash -c '
  source "$1/venv/bin/activate" && source "$1/devel/setup.bash"
  where=$(rospack find uav_explorer) && [ "$where" = "$1/src/uav_explorer" ] || { echo "rospack finds $where"; exit 1; }
  rospack find octomap_msgs > /dev/null || exit 1
  roslaunch -p "$2" uav_explorer experiment.launch duration:=30 out:="$3" > "$4" 2>&1
' _ "$ws" "$port" "$out" "$tmp/trial.log" || { tail -30 "$tmp/trial.log" 2>/dev/null; fail "the trial did not run"; }
"$ws/venv/bin/python" - "$out/summary.json" "$ws" <<'PY' || { tail -30 "$tmp/trial.log"; fail "the trial is not ok"; }
import json, sys
s = json.load(open(sys.argv[1]))
assert s['status'] == 'ok', s.get('reason')
assert s['world_file'].startswith(sys.argv[2] + '/src/uav_explorer/config/worlds/'), s['world_file']
print('user workspace: a 30 s trial: ok, mesh coverage %.1f %%' % (100 * s['mesh_coverage']))
PY
[ $? -eq 0 ] || exit 1

# catkin_make run_tests runs the pytest suite too (here narrowed to two tests)
"${clean_env[@]}" PYTEST_ADDOPTS="-k 'launch_files_duration or one_sync_period'" bash -c '
  source "$1/venv/bin/activate" && source "$1/devel/setup.bash"
  cd "$1/build" && make run_tests_uav_explorer_pytest_unit
' _ "$ws" > "$tmp/run_tests.log" 2>&1 || { tail -30 "$tmp/run_tests.log"; fail "catkin run_tests' pytest target failed"; }
xml=$ws/build/test_results/uav_explorer/pytest-unit.xml
grep -q '<testcase' "$xml" 2>/dev/null || { grep -v '^s*$' "$tmp/run_tests.log" | tail -40; head -c 2000 "$xml"; fail "no pytest results in $xml"; }
echo "user workspace: built in $ws, a 30 s trial ok, catkin run_tests ran $(grep -o '<testcase' "$xml" | wc -l) pytest cases"
