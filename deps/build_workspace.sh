#!/usr/bin/env bash
# make setup's workspace build: .ws/src holds links to this checkout (uav_explorer: a link per top-level
# entry; each sibling package of packages/ the system lacks: a link to it), and catkin_make runs only
# when an input of the build changed since the last one. Run under make setup's lock, so two `make run`
# at once never build under each other's feet; an up-to-date workspace is not touched at all (a trial
# running from it reads through these links).
#   deps/build_workspace.sh TOP WS VENV
set -u
top=$1 ws=$2 venv=$3
pkg=$ws/src/uav_explorer
[ ! -L "$pkg" ] || rm "$pkg"   # an older layout linked the whole checkout
mkdir -p "$pkg"
link() { [ "$(readlink "$2")" = "$1" ] || ln -sfn "$1" "$2"; }   # only a missing or wrong link is made
for f in "$top"/*; do
  n=${f##*/}
  case $n in results|packages) continue;; esac
  link "$f" "$pkg/$n"
done
find "$pkg" -maxdepth 1 -xtype l -delete
for p in "$top"/packages/*/; do
  n=$(basename "$p")
  # the system's own (a clean environment: a sourced devel space on PYTHONPATH is not the system's)
  if env -i PATH=/usr/bin:/bin /usr/bin/python3 -c "import $n.msg" 2>/dev/null && [ ! -L "$ws/src/$n" ]; then continue; fi
  link "${p%/}" "$ws/src/$n"
done
stamp=$ws/.built
if [ -f "$stamp" ] && [ -f "$ws/devel/setup.bash" ] && [ -z "$(find "$top/package.xml" "$top/CMakeLists.txt" \
    "$top/setup.py" "$top/msg" "$top/srv" "$top/scripts" "$top/packages" -newer "$stamp" -print -quit)" ]; then
  exit 0
fi
cd "$ws" && catkin_make -DPYTHON_EXECUTABLE="$venv/bin/python" -DCATKIN_ENABLE_TESTING=ON \
    -DCMAKE_BUILD_TYPE=Release > "$ws/build.log" 2>&1 \
  || { tail -40 "$ws/build.log"; echo "setup: catkin_make failed (full log: .ws/build.log)"; exit 1; }
touch "$stamp"
