#!/usr/bin/env bash
# The package as a ROS user builds it: the tracked tree copied into src/ of a new catkin workspace,
# built with catkin_make (on-board: -DDECKLAND_WITH_SIM=OFF, without Bullet, OSMesa and the
# benchmarks), then used from the devel space and, after `catkin_make install`, from the install
# space: rospack, roslaunch --files, rosrun of a node and of a tool, the nodelet plugin, the config
# files, mavros_msgs (ours, as no MAVROS is installed here) from C++ headers and Python.
#   test/catkin_workspace.sh SOURCE_DIR WORK_DIR    (WORK_DIR: the build tree, for the log)
set -uo pipefail
src="$1"; work="$2"
# The workspace outside the source tree (roslaunch and rospack search all of the package's folder:
# a second copy there would make its launch files ambiguous), at the same path for the same build
# tree so that ccache finds the objects of the last run; removed when the test passes.
ws="${TMPDIR:-/tmp}/deckland_catkin_ws.$(printf '%s' "$work" | md5sum | cut -c1-12)"
source "$src/scripts/common.sh"

# Nothing of the caller's ROS environment (a sourced devel space would offer its mavros_msgs).
unset ROS_PACKAGE_PATH ROS_MASTER_URI ROS_ROOT ROS_DISTRO CMAKE_PREFIX_PATH PYTHONPATH \
      LD_LIBRARY_PATH PKG_CONFIG_PATH ROS_ETC_DIR ROSLISP_PACKAGE_DIRECTORIES

fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
check() {  # check "what" command...: the command must succeed
  local what="$1"; shift
  if "$@" >/dev/null 2>&1; then ok "$what"; else bad "$what ($*)"; fi
}

rm -rf "$ws"
mkdir -p "$ws/src/deckland"
# The tracked files (and new ones not yet tracked, not the ignored build trees), as they are.
(cd "$src" && git ls-files -z --cached --others --exclude-standard \
   | xargs -0 -r sh -c 'for f; do [ -e "$f" ] && printf "%s\0" "$f"; done' sh \
   | tar --null -T - -cf -) | tar -xf - -C "$ws/src/deckland" || { echo "FAIL: copying the tree"; exit 1; }

# The build: catkin_make as in any workspace. PYTHON_EXECUTABLE: Debian's, with catkin_pkg (a
# python3 earlier on PATH may lack it).
log="$work/catkin_ws_build.log"
echo "building the workspace (log: $log)"
if ! (cd "$ws" && catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
        -DDECKLAND_WITH_SIM=OFF -DCMAKE_DISABLE_FIND_PACKAGE_Bullet=ON \
        -j"$(nproc 2>/dev/null || echo 2)") > "$log" 2>&1; then
  grep -E "error|Error" "$log" | head -20; tail -n 30 "$log"
  echo "FAIL: catkin_make"; exit 1
fi
ok "catkin_make"

# The on-board build met neither Bullet nor OSMesa, built no benchmark.
if grep -qiE '^(BULLET|OSMESA)' "$ws/build/CMakeCache.txt"; then
  bad "the on-board configure looked for Bullet or OSMesa: $(grep -iE '^(BULLET|OSMESA)' "$ws/build/CMakeCache.txt" | head -3)"
else
  ok "no Bullet or OSMesa in the on-board configure"
fi
[ ! -e "$ws/build/deckland/bench" ] && ok "no benchmark built" || bad "benchmarks built with DECKLAND_WITH_SIM=OFF"
for prog in "$ws/devel/lib/deckland/landing" "$ws/devel/lib/deckland/pad_detector" "$ws/devel/lib/libdeckland.so"; do
  if ldd "$prog" 2>/dev/null | grep -qiE 'bullet|osmesa'; then bad "$prog links Bullet or OSMesa"; fi
done
check "mavros_msgs headers in the devel space" test -f "$ws/devel/include/mavros_msgs/PositionTarget.h"

# A master of our own for the nodes that refuse to start.
port="$(deckland_free_port)"
export ROS_MASTER_URI="http://127.0.0.1:$port"
export ROS_HOME="$ws/ros_home"; mkdir -p "$ROS_HOME"
rosmaster --core -p "$port" >/dev/null 2>&1 &
master=$!
trap 'kill $master 2>/dev/null; wait $master 2>/dev/null' EXIT
for _ in $(seq 50); do rosparam list >/dev/null 2>&1 && break; sleep 0.1; done

# expect_refusal RC "what it must say" command...: exits RC ("any": not 0, no timeout) saying it.
expect_refusal() {
  local want_rc="$1" want="$2"; shift 2
  local out rc
  out=$(timeout 20 "$@" 2>&1 </dev/null); rc=$?
  if { [ "$want_rc" = any ] && { [ "$rc" -eq 0 ] || [ "$rc" -eq 124 ]; }; } \
     || { [ "$want_rc" != any ] && [ "$rc" -ne "$want_rc" ]; } || ! grep -qF -- "$want" <<<"$out"; then
    bad "'$*' exited $rc without saying '$want': $(tail -n 3 <<<"$out")"
  else
    ok "$* -> exit $rc, $(grep -F -- "$want" <<<"$out" | head -1)"
  fi
}

# space_checks SETUP PACKAGE_DIR: what a user does after `source SETUP`.
space_checks() {
  local setup="$1" pkg="$2"
  (
    set +u; source "$setup"; set -u
    local found
    found="$(rospack find deckland 2>/dev/null)"
    [ "$found" = "$pkg" ] && ok "rospack find deckland: $found" || bad "rospack find deckland: '$found', not $pkg"
    local files
    files="$(roslaunch --files deckland robot.launch 2>&1)"
    grep -qx "$pkg/launch/onboard.launch" <<<"$files" \
      && ok "roslaunch --files deckland robot.launch: $pkg/launch/onboard.launch" \
      || bad "roslaunch --files deckland robot.launch: $files"
    for f in config/landing.yaml config/pad_real.yaml config/land.mission config/scenarios/paper.yaml \
             ros/nodelet_plugins.xml; do
      check "\$(find deckland)/$f" test -f "$(rospack find deckland)/$f"
    done
    check "rosrun deckland deckland_pad --help" rosrun deckland deckland_pad --help
    check "rosrun deckland deckland_estimate --help" rosrun deckland deckland_estimate --help
    # (Private parameters stay on the master: none left from the other space.)
    rosparam delete /landing >/dev/null 2>&1
    expect_refusal 1 "missing parameter /landing/mission" rosrun deckland landing
    # The mission from the package's config directory read, the next parameter refused.
    expect_refusal 1 "/landing/rate_hz" rosrun deckland landing \
      _mission:="$(rospack find deckland)/config/land.mission" _rate_hz:=-3.0
    # The nodelet plugin found through package.xml's export, as `rosrun nodelet nodelet` does.
    local nodelet_bin
    nodelet_bin="$(catkin_find --first-only --libexec nodelet nodelet)"
    expect_refusal any "missing parameter /pad_detector/pad" \
      "$nodelet_bin" standalone deckland/PadDetectorNodelet __name:=pad_detector
    check "mavros_msgs in Python with MAVROS's MD5 sum" /usr/bin/python3 -c \
      "import mavros_msgs.msg as m, mavros_msgs.srv as s; assert m.State._md5sum == '65cd0a9fff993b062b91e354554ec7e9'; assert s.SetMode._md5sum == 'e4f18fa93379f9ff1780d270ce110203'"
    exit $fail
  ) || fail=1
}

echo "--- devel space"
space_checks "$ws/devel/setup.bash" "$ws/src/deckland"

echo "--- install space"
if ! (cd "$ws" && catkin_make install -j"$(nproc 2>/dev/null || echo 2)") >> "$log" 2>&1; then
  tail -n 30 "$log"; echo "FAIL: catkin_make install"; exit 1
fi
ok "catkin_make install"
space_checks "$ws/install/setup.bash" "$ws/install/share/deckland"
(
  set +u; source "$ws/install/setup.bash"; set -u
  [ "$(rospack find mavros_msgs 2>/dev/null)" = "$ws/install/share/mavros_msgs" ] \
    && ok "rospack find mavros_msgs: the install space's" || bad "rospack find mavros_msgs: '$(rospack find mavros_msgs 2>&1)'"
  check "mavros_msgs headers in the install space" test -f "$ws/install/include/mavros_msgs/State.h"
  check "rosrun deckland check_contracts.py --help" rosrun deckland check_contracts.py --help
  exit $fail
) || fail=1

if [ "$fail" -eq 0 ]; then
  echo "the catkin workspace builds and its package is found from devel and install"
  kill "$master" 2>/dev/null; wait "$master" 2>/dev/null
  rm -rf "$ws"
else
  echo "the workspace is left in $ws"
fi
exit $fail
