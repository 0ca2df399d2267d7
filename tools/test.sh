#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test with ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${L2D_BUILD_DIR:-$root/build}"
"$root/tools/install-deps.sh"
L2D_BUILD_DIR="$build" "$root/tools/build.sh"
cd "$build"
ctest --output-on-failure -j "${L2D_JOBS:-$(nproc)}" "$@"
