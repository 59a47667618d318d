# Shared by scripts/test and scripts/demo: Debian packages, build. Source it; do not run it.
# shellcheck shell=bash

DECKLAND_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DECKLAND_BUILD="${DECKLAND_BUILD:-$DECKLAND_ROOT/build}"
export DEBIAN_FRONTEND=noninteractive
# Debian's llvmpipe renders our small scenes fastest without its worker threads.
export LP_NUM_THREADS="${LP_NUM_THREADS:-0}"

# Everything deckland needs from Debian 12 (bookworm); nothing is downloaded from elsewhere.
DECKLAND_PACKAGES=(
  build-essential cmake ccache pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev
  libvisp-dev libapriltag-dev
  libbullet-dev libosmesa6-dev
  ros-base-dev libroscpp-dev libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev ros-tf2-msgs libpng-dev
  libdiagnostic-updater-dev libnodeletlib-dev
  ros-message-generation ros-message-runtime ros-std-msgs ros-sensor-msgs ros-geometry-msgs
  ros-nav-msgs ros-diagnostic-msgs
  catkin python3-catkin-pkg python3-rostest librostest-dev python3-rospy python3-matplotlib
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-sensor-msgs
  python3-numpy python3-yaml
)

deckland_log() { printf '\033[1m[deckland]\033[0m %s\n' "$*" >&2; }

# Install the Debian packages that are missing (fast when none is).
deckland_ensure_packages() {
  local missing=() p
  for p in "${DECKLAND_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  deckland_log "installing ${#missing[@]} missing Debian package(s): ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { deckland_log "run as root, or install: ${missing[*]}"; return 1; }
    sudo="sudo"
  fi
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Configure (once) and build. Extra arguments go to the configure step.
deckland_build() {
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  if [ ! -f "$DECKLAND_BUILD/CMakeCache.txt" ] || [ $# -gt 0 ]; then
    cmake -S "$DECKLAND_ROOT" -B "$DECKLAND_BUILD" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  fi
  deckland_log "building in $DECKLAND_BUILD"
  cmake --build "$DECKLAND_BUILD" -j "$jobs" -- --no-print-directory | grep -E "error|warning:|Error" || true
  test "${PIPESTATUS[0]}" -eq 0
}
