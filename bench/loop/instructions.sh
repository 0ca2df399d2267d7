#!/usr/bin/env bash
# Instruction counts (valgrind callgrind) of the road benchmark's two sides, for a figure that does
# not move with the shared machine's load: the bare SUMO steps (every libsumo::Simulation::step of
# road_bare) against the whole tick loop (l2d::CoSimulation::run of road_full, LSTM AVs), both on
# the same three-lane road of N vehicles, 300 ticks x 2 iterations. Prints both counts, their ratio
# and the loop's share in SUMO's step and in the engine's road reads.
#   bench/loop/instructions.sh [BUILD_DIR] [VEHICLES]     (defaults: build, 1000; ~5 min at 1000)
# Needs valgrind (Debian package valgrind). Time ratios: loop_bench itself (README, Benchmarks).
set -euo pipefail
build=${1:-build}
n=${2:-1000}
bench="$build/bench/loop/loop_bench"
[ -x "$bench" ] || { echo "instructions.sh: $bench not found (build first: tools/build.sh)" >&2; exit 2; }
command -v valgrind > /dev/null || { echo "instructions.sh: valgrind not found (apt-get install valgrind)" >&2; exit 2; }
case "$n" in ''|*[!0-9]*) echo "instructions.sh: VEHICLES must be a whole number, not '$n'" >&2; exit 2 ;; esac
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

count() {  # count OUT TOGGLE FILTER: total instructions collected inside TOGGLE
    valgrind --tool=callgrind --callgrind-out-file="$work/$1" --toggle-collect="$2" \
        "$bench" --benchmark_filter="$3" > "$work/$1.log" 2>&1
    local n
    n=$(sed -n 's/^==[0-9]*== Collected : \([0-9]*\)$/\1/p' "$work/$1.log")
    # A benchmark that died under valgrind collects 0: say why instead of printing ratios of 0.
    # (Seen on Debian 12: valgrind 3.19 cannot decode RDTSCP, which libhwy, loaded with
    # libsumocpp through GDAL and libjxl, runs at load on CPUs that have it.)
    if [ -z "$n" ] || [ "$n" = 0 ]; then
        echo "instructions.sh: valgrind collected nothing for $3 (the benchmark did not run under valgrind):" >&2
        grep -m 3 -E 'unhandled instruction|Process terminating|rror' "$work/$1.log" >&2 || tail -n 5 "$work/$1.log" >&2
        exit 1
    fi
    echo "$n"
}
inclusive() {  # inclusive FILE SYMBOL: instructions inside SYMBOL (inclusive), 0 if absent
    callgrind_annotate --inclusive=yes "$work/$1" 2>/dev/null | grep -F "$2" | head -1 | awk '{gsub(",", "", $1); print $1}' | grep . || echo 0
}

bare=$(count bare 'libsumo::Simulation::step*' "^road_bare/$n/")
full=$(count full 'l2d::CoSimulation::run*' "^road_full/$n/0/")
step=$(inclusive full 'libsumo::Simulation::step(double)')
reads=$(inclusive full 'l2d::LibsumoEngine::read_road(')
awk -v n="$n" -v bare="$bare" -v full="$full" -v step="$step" -v reads="$reads" 'BEGIN {
    printf "3-lane road, %d vehicles, 5 %% LSTM AVs, 2 x 300 ticks (callgrind instruction counts)\n", n
    printf "  bare Simulation::step:          %15.0f\n", bare
    printf "  full loop (CoSimulation::run):  %15.0f   full / bare %.3f\n", full, full / bare
    printf "    of which Simulation::step     %15.0f   (%.3f x bare)\n", step, step / bare
    printf "    of which read_road            %15.0f   (%.1f %% of the bare steps)\n", reads, 100 * reads / bare
    printf "    the rest (control, sinks)     %15.0f\n", full - step - reads
}'
