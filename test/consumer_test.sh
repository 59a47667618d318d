#!/usr/bin/env bash
# Builds examples/ as a separate project against deckland: from the build tree (deckland_DIR) and
# from a `cmake --install` prefix (CMAKE_PREFIX_PATH), and runs the program each time; runs the
# installed simulator on the installed config.
set -euo pipefail
src="$1"; build="$2"
work="$build/consumer_test"
rm -rf "$work"; mkdir -p "$work"
# The install prefix outside the package's tree: an installed launch/ inside it would give
# roslaunch two files of each name in package deckland.
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT

check_output() {
  local out="$1"
  grep -q "pad: 5 tags" <<<"$out" || { echo "unexpected output: $out"; exit 1; }
  grep -q "tag 4: 0.10 m" <<<"$out" || { echo "unexpected output: $out"; exit 1; }
}

echo "== against the build tree"
cmake -S "$src/examples" -B "$work/from_build" -Ddeckland_DIR="$build" >/dev/null
cmake --build "$work/from_build" -j2 >/dev/null
out=$("$work/from_build/pad_summary" "$src/config/pad.yaml" "$src/config/camera.yaml")
echo "$out"; check_output "$out"

echo "== against an install"
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/lib/cmake/deckland/decklandConfig.cmake"
test -f "$prefix/include/deckland/perception/pad_layout.h"
cmake -S "$src/examples" -B "$work/from_install" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/from_install" -j2 >/dev/null
grep -q "$prefix" "$work/from_install/CMakeCache.txt"
out=$("$work/from_install/pad_summary" "$prefix/share/deckland/config/pad.yaml" \
                                       "$prefix/share/deckland/config/camera.yaml")
echo "$out"; check_output "$out"
# The installed simulator reads the installed config/, not the source tree's.
if [ -x "$prefix/bin/deckland_sim" ]; then
  export LD_LIBRARY_PATH="$prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  help=$("$prefix/bin/deckland_sim" --help)
  grep -qF "$prefix/share/deckland/config/landing.yaml" <<<"$help" \
    || { echo "installed deckland_sim does not default to the installed config: $help"; exit 1; }
  "$prefix/bin/deckland_sim" --scenario "$prefix/share/deckland/config/scenarios/paper.yaml" \
    --no-render --seeds 1-1 --out "$work/installed_run" >/dev/null
  test -f "$work/installed_run/seed_000001/outcome.json"
  scripts="$prefix/lib/deckland"; [ -x "$scripts/plot_run.py" ] || scripts="$prefix/share/deckland/scripts"
  test -x "$scripts/plot_run.py"
  # campaigns.py with its module, from the install, on the installed run's outcome.
  /usr/bin/python3 "$scripts/campaigns.py" report "$work/installed_run" >/dev/null \
    || { echo "installed campaigns.py does not run"; exit 1; }
  echo "the installed deckland_sim flies from the installed config"
fi
echo "find_package(deckland) works from the build tree and from an install"
