# Source me: `source env.sh` gives a shell where roslaunch/rosrun/rostest and the venv's python
# (which sees rospy) work. Made by `make setup`.
_uav_top="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ ! -f "$_uav_top/.ws/devel/setup.bash" ] || [ ! -x "$_uav_top/.venv/bin/python" ]; then
  echo "env.sh: run 'make setup' first" >&2
else
  source "$_uav_top/.ws/devel/setup.bash"
  export VIRTUAL_ENV="$_uav_top/.venv"
  case ":$PATH:" in *":$VIRTUAL_ENV/bin:"*) ;; *) export PATH="$VIRTUAL_ENV/bin:$PATH" ;; esac
  # rviz (and other Debian ROS packages) live under /usr/share.
  case ":$ROS_PACKAGE_PATH:" in *":/usr/share:"*) ;; *) export ROS_PACKAGE_PATH="$ROS_PACKAGE_PATH:/usr/share" ;; esac
  export UAV_EXPLORER_ROOT="$_uav_top"
  export MPLBACKEND=Agg
fi
unset _uav_top
