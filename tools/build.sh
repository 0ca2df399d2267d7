#!/usr/bin/env bash
# Configures and builds Learn2Drive (Release) into ${L2D_BUILD_DIR:-build}. Used by demo.sh and test.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${L2D_BUILD_DIR:-$root/build}"
jobs="${L2D_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$build" -j "$jobs"
