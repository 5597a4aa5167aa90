#!/usr/bin/env bash
# The install space on its own: `catkin_make install`, then a 30 s trial with only the install space
# sourced — no devel space and no checkout on ROS_PACKAGE_PATH or PYTHONPATH — which must find its
# worlds, URDF and configs through rospkg and write an ok trial. Run by test/run_all.sh beside the
# rostests; needs `make setup` (the venv, whose python the installed scripts name).
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
ws=$top/.ws
prefix=$ws/install
tmp=$(mktemp -d "${TMPDIR:-/tmp}/uav_explorer_install_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install space: $*"; exit 1; }

# its own build and devel folders, configured in a clean environment: a workspace configured with the
# devel space sourced would chain it into the install space's setup.bash
env -i HOME="$HOME" LANG=C.UTF-8 PATH="/usr/local/bin:/usr/bin:/bin" bash -c '
  cd "$1" && catkin_make install --build build_install -DCATKIN_DEVEL_PREFIX="$1/devel_install" \
    -DCMAKE_INSTALL_PREFIX="$2" -DPYTHON_EXECUTABLE="$3" -DCATKIN_ENABLE_TESTING=OFF -DCMAKE_BUILD_TYPE=Release
' _ "$ws" "$prefix" "$top/.venv/bin/python" > "$ws/install.log" 2>&1 \
  || { tail -30 "$ws/install.log"; fail "catkin_make install failed (.ws/install.log)"; }
for f in share/uav_explorer/launch/experiment.launch share/uav_explorer/config/sim.yaml \
         share/uav_explorer/config/worlds/single_target.yaml share/uav_explorer/urdf/quadrotor.urdf \
         share/uav_explorer/rviz/replay.rviz share/uav_explorer/msg/Processed.msg share/uav_explorer/srv/SaveMap.srv \
         lib/uav_explorer/sim lib/uav_explorer/sweep; do
  [ -e "$prefix/$f" ] || fail "$f was not installed"
done

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
out=$tmp/trial
env -i HOME="$HOME" LANG=C.UTF-8 PATH="$top/.venv/bin:/usr/local/bin:/usr/bin:/bin" ROS_HOME="$tmp/ros_home" \
    MPLBACKEND=Agg bash -c '
  source "$1/setup.bash"
  case ":$ROS_PACKAGE_PATH:${PYTHONPATH:-}:" in *"$2/src"*|*"$2/devel"*|*":$3:"*|*":$3/src:"*)
    echo "install space: the environment still names the checkout or the devel space: $ROS_PACKAGE_PATH / $PYTHONPATH"; exit 1;; esac
  where=$(rospack find uav_explorer) || exit 1
  [ "$where" = "$1/share/uav_explorer" ] || { echo "install space: rospack finds uav_explorer at $where"; exit 1; }
  code=$(python -c "import uav_explorer.core.world as w; print(w.__file__)") || exit 1
  case "$code" in "$1"/*) ;; *) echo "install space: python imports uav_explorer from $code"; exit 1;; esac
  roslaunch -p "$4" uav_explorer experiment.launch duration:=30 out:="$5" > "$6" 2>&1
' _ "$prefix" "$ws" "$top" "$port" "$out" "$tmp/trial.log" || { tail -30 "$tmp/trial.log" 2>/dev/null; fail "the trial did not run"; }

[ -f "$out/summary.json" ] || { tail -30 "$tmp/trial.log"; fail "no summary.json"; }
/usr/bin/python3 - "$out/summary.json" "$prefix" <<'PY' || { tail -30 "$tmp/trial.log"; fail "the trial is not ok"; }
import json, sys
s = json.load(open(sys.argv[1]))
assert s['status'] == 'ok', s.get('reason')
assert s['world_file'].startswith(sys.argv[2] + '/share/uav_explorer/config/worlds/'), s['world_file']
assert s['mesh_coverage'] > 0.1, s['mesh_coverage']
print('install space: a 30 s trial from %s: ok, mesh coverage %.1f %%, world %s'
      % (sys.argv[2], 100 * s['mesh_coverage'], s['world_file']))
PY
