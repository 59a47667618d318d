# Shared by scripts/test and scripts/demo: Debian packages, build. Source it; do not run it.
# shellcheck shell=bash

DECKLAND_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DECKLAND_BUILD="${DECKLAND_BUILD:-$DECKLAND_ROOT/build}"
export DEBIAN_FRONTEND=noninteractive
# Debian's llvmpipe renders our small scenes fastest without its worker threads.
export LP_NUM_THREADS="${LP_NUM_THREADS:-0}"

# Everything deckland needs from Debian 12 (bookworm); nothing is downloaded from elsewhere.
DECKLAND_PACKAGES=(
  build-essential cmake ccache pkg-config git
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev
  libvisp-dev libapriltag-dev
  libbullet-dev libosmesa6-dev
  ros-base-dev libroscpp-dev libtf2-ros-dev libtf2-geometry-msgs-dev libtf2-eigen-dev ros-tf2-msgs libpng-dev
  libdiagnostic-updater-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev libclass-loader-dev
  libvisualization-msgs-dev rosbash
  libimage-transport-dev  # pad_detector subscribes through image_transport (raw; others as plugins)
  ros-message-generation ros-message-runtime ros-std-msgs ros-sensor-msgs ros-geometry-msgs
  ros-nav-msgs ros-diagnostic-msgs
  catkin python3-catkin-pkg python3-rostest librostest-dev python3-rospy python3-matplotlib
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-sensor-msgs
  python3-numpy python3-yaml
  clang libclang-rt-14-dev  # the libFuzzer targets of fuzz/ (build-fuzz/)
  clang-format clang-tidy   # (14) the format check of scripts/test, scripts/format, scripts/test --lint
  parallel slurm-wlm munge  # campaigns spread by GNU parallel and Slurm (test/campaign_parallel.sh, campaign_slurm.sh)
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

# A free TCP port for a ROS master of our own (never the user's roscore): a random one below the
# kernel's ephemeral range (32768 and up by default, where the local ports of open connections and
# of sockets still closing are taken), tried with a bind before it is given.
deckland_free_port() {
  /usr/bin/python3 - <<'PY'
import random, socket, sys
for _ in range(200):
    port = random.randint(20000, 32000)
    s = socket.socket()
    try:
        s.bind(("", port))
    except OSError:
        continue
    finally:
        s.close()
    print(port)
    sys.exit(0)
sys.exit("no free port found in 20000-32000")
PY
}

# Configure (once) and build. Extra arguments go to the configure step.
deckland_build() {
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  if [ ! -f "$DECKLAND_BUILD/CMakeCache.txt" ] || [ $# -gt 0 ]; then
    cmake -S "$DECKLAND_ROOT" -B "$DECKLAND_BUILD" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  fi
  deckland_log "building in $DECKLAND_BUILD"
  # (pipefail: the condition is cmake's status; grep only filters what is shown)
  if ! cmake --build "$DECKLAND_BUILD" -j "$jobs" -- --no-print-directory \
      | { grep -E "error|warning:|Error" || true; }; then
    deckland_log "the build in $DECKLAND_BUILD failed"
    return 1
  fi
}

# --- style (.clang-format, .clang-tidy) ---------------------------------------------------------
# The tracked C++ files (*.h, *.cpp), NUL-separated, relative to DECKLAND_ROOT; not the fuzz inputs.
deckland_cxx_files() {
  git -C "$DECKLAND_ROOT" ls-files -z -- '*.h' '*.cpp' ':!:fuzz/corpus/**' ':!:fuzz/regressions/**'
}

# The format check: every tracked C++ file as clang-format (.clang-format) writes it. On by
# default; DECKLAND_SKIP_FORMAT_CHECK=1 skips it (while the tree is not yet formatted).
deckland_format_check() {
  if [ "${DECKLAND_SKIP_FORMAT_CHECK:-0}" = 1 ]; then
    deckland_log "format check skipped (DECKLAND_SKIP_FORMAT_CHECK=1)"
    return 0
  fi
  command -v clang-format >/dev/null || { deckland_log "clang-format is not installed"; return 1; }
  local out bad
  # One clang-format for all: each misformatted place is a warning "FILE:LINE:COL: error: ...".
  out="$(cd "$DECKLAND_ROOT" && deckland_cxx_files | xargs -0 -r clang-format --dry-run -Werror 2>&1)" \
    && return 0 || true
  bad="$(grep -oE '^[^:]+\.(h|cpp):[0-9]+:[0-9]+: error' <<<"$out" | cut -d: -f1 | sort -u)"
  if [ -z "$bad" ]; then
    printf '%s\n' "$out" >&2
    deckland_log "clang-format failed"
    return 1
  fi
  sed 's/^/  /' <<<"$bad" >&2
  deckland_log "$(wc -l <<<"$bad") C++ file(s) above are not formatted as .clang-format says: run scripts/format (clang-format -i over them), or see the changes with: clang-format FILE | diff FILE -"
  return 1
}

# deckland_lint: clang-tidy (.clang-tidy) over the sources of libdeckland/src, ros/src and
# simulation/src that the build compiles, with its compile_commands.json; fails on any warning.
deckland_lint() {
  command -v clang-tidy >/dev/null || { deckland_log "clang-tidy is not installed"; return 1; }
  # Built first: the ROS nodes include headers generated from msg/.
  deckland_build
  local db="$DECKLAND_BUILD/compile_commands.json" f files=()
  [ -f "$db" ] || { deckland_log "$db is missing"; return 1; }
  while IFS= read -r -d '' f; do
    case "$f" in libdeckland/src/*.cpp|ros/src/*.cpp|simulation/src/*.cpp) ;; *) continue ;; esac
    # Only what this build compiles (the ROS nodes and the simulator may be off).
    grep -qF "\"file\": \"$DECKLAND_ROOT/$f\"" "$db" && files+=("$f")
  done < <(deckland_cxx_files)
  deckland_log "clang-tidy over ${#files[@]} source file(s)"
  local log="$DECKLAND_BUILD/clang-tidy.log"
  if ! (cd "$DECKLAND_ROOT" && printf '%s\0' "${files[@]}" \
        | xargs -0 -n 1 -P "${DECKLAND_LINT_JOBS:-$(nproc 2>/dev/null || echo 2)}" \
            clang-tidy -p "$DECKLAND_BUILD" --quiet) > "$log" 2>&1; then
    grep -E "(warning|error):" "$log" >&2 || tail -n 40 "$log" >&2
    deckland_log "clang-tidy found the problems above (log: $log)"
    return 1
  fi
  deckland_log "clang-tidy: no warning"
}

# --- fuzzing (fuzz/, docs/robustness.md) ----------------------------------------------------------
DECKLAND_FUZZ_BUILD="${DECKLAND_FUZZ_BUILD:-$DECKLAND_ROOT/build-fuzz}"
# Each target and the files that seed its corpus (besides fuzz/corpus/<target>/ when it exists).
DECKLAND_FUZZ_SEEDS=(
  "pad_layout:config/pad.yaml config/pad_real.yaml"
  "camera_model:config/camera.yaml"
  "scenario:config/scenarios/calm.yaml config/scenarios/faults.yaml config/scenarios/moving.yaml config/scenarios/paper.yaml config/scenarios/rough.yaml"
  "mission:config/land.mission test/ros/land_here.mission"
  "landing_config:config/landing.yaml"
  "perception_config:config/perception.yaml"
  "pad_estimator:"
  "ros_messages:"  # seeds written by build-fuzz/fuzz/deckland_fuzz_ros_messages_seeds
)

# Build the fuzz targets with clang in build-fuzz/ (only them and the library sources they need).
deckland_fuzz_build() {
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  if [ ! -f "$DECKLAND_FUZZ_BUILD/CMakeCache.txt" ]; then
    CC=clang CXX=clang++ cmake -S "$DECKLAND_ROOT" -B "$DECKLAND_FUZZ_BUILD" -DDECKLAND_FUZZ=ON \
      -DDECKLAND_WITH_ROS=OFF -DDECKLAND_WITH_SIM=OFF -DDECKLAND_BUILD_TESTS=OFF \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  fi
  deckland_log "building the fuzz targets in $DECKLAND_FUZZ_BUILD"
  if ! cmake --build "$DECKLAND_FUZZ_BUILD" --target deckland_fuzzers -j "$jobs" -- --no-print-directory \
      | { grep -E "error|warning:|Error" || true; }; then
    deckland_log "the build in $DECKLAND_FUZZ_BUILD failed"
    return 1
  fi
}

# deckland_fuzz SECONDS [TARGET...]: run each target (all by default) for SECONDS on its corpus;
# fails at the first crash, leaking or timing-out input (saved in build-fuzz/artifacts/).
deckland_fuzz() {
  local seconds="$1" entry name seeds f rc; shift
  local only=("$@")
  mkdir -p "$DECKLAND_FUZZ_BUILD/artifacts"
  for entry in "${DECKLAND_FUZZ_SEEDS[@]}"; do
    name="${entry%%:*}"
    seeds="${entry#*:}"
    if [ ${#only[@]} -gt 0 ] && [[ ! " ${only[*]} " == *" $name "* ]]; then continue; fi
    local corpus="$DECKLAND_FUZZ_BUILD/corpus/$name"
    mkdir -p "$corpus"
    for f in $seeds; do cp "$DECKLAND_ROOT/$f" "$corpus/"; done
    # A target whose seeds are made by a program (serialised messages) has it beside the target.
    if [ -x "$DECKLAND_FUZZ_BUILD/fuzz/deckland_fuzz_${name}_seeds" ]; then
      "$DECKLAND_FUZZ_BUILD/fuzz/deckland_fuzz_${name}_seeds" "$corpus"
    fi
    local args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                -artifact_prefix="$DECKLAND_FUZZ_BUILD/artifacts/$name-")
    [ -f "$DECKLAND_ROOT/fuzz/dict/$name.dict" ] && args+=(-dict="$DECKLAND_ROOT/fuzz/dict/$name.dict")
    # The estimator decodes up to 9 detections of ~60 bytes: long inputs from the start.
    [ "$name" = pad_estimator ] && args+=(-max_len=1024 -len_control=0)
    local dirs=("$corpus")
    [ -d "$DECKLAND_ROOT/fuzz/corpus/$name" ] && dirs+=("$DECKLAND_ROOT/fuzz/corpus/$name")
    [ -d "$DECKLAND_ROOT/fuzz/regressions/$name" ] && dirs+=("$DECKLAND_ROOT/fuzz/regressions/$name")
    deckland_log "fuzzing $name for ${seconds} s"
    rc=0
    "$DECKLAND_FUZZ_BUILD/fuzz/deckland_fuzz_$name" "${args[@]}" "${dirs[@]}" \
      > "$DECKLAND_FUZZ_BUILD/fuzz-$name.log" 2>&1 || rc=$?
    grep -E "^stat::(number_of_executed_units|peak_rss_mb)|^Done " "$DECKLAND_FUZZ_BUILD/fuzz-$name.log" >&2 || true
    if [ "$rc" -ne 0 ]; then
      tail -n 40 "$DECKLAND_FUZZ_BUILD/fuzz-$name.log" >&2
      deckland_log "fuzz target $name failed (log: $DECKLAND_FUZZ_BUILD/fuzz-$name.log); the input is in $DECKLAND_FUZZ_BUILD/artifacts/: add it to fuzz/regressions/$name/ and fix"
      return 1
    fi
  done
}
