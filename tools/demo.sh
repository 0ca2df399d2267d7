#!/usr/bin/env bash
# Installs what is missing, builds (Release), runs the main job on the shipped data and prints
# its result: a 5-vehicle platoon in SUMO behind the shipped lead profile, the AV at position 2.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${L2D_BUILD_DIR:-$root/build}"
"$root/tools/install-deps.sh"
L2D_BUILD_DIR="$build" "$root/tools/build.sh"
out="${L2D_DEMO_OUT:-$root/out/demo}"
bin="$build/tools/learn2drive"
if "$bin" --help | grep -q '^  reproduce '; then
  exec "$bin" reproduce --out "$out"
fi
exec "$bin" run --scenario platoon --vehicles 5 --av 2 --engine sumo --out "$out"
