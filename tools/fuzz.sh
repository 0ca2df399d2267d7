#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang-14 (AddressSanitizer + UBSan, -O1) in a
# build directory of their own and runs each for a bounded time, printing per target the
# executions reached and the crashes found.
#   tools/fuzz.sh                      every target, L2D_FUZZ_SECONDS (default 30) seconds each
#   tools/fuzz.sh grid lstm_model      only these targets
#   L2D_FUZZ_BUILD_DIR=DIR             build directory (default: build-fuzz next to the sources)
#   L2D_FUZZ_BUILD_ONLY=1              configure and build, run nothing (what the ctest fixture does)
#   L2D_JOBS=N                         parallel compile jobs (default: the core count)
# Exit code: 0 when no target crashed, 1 otherwise (the crash-* reproducers are kept in
# DIR/tests/fuzz/ and named on stdout), 2 when clang-14 or libFuzzer is missing.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${L2D_FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds="${L2D_FUZZ_SECONDS:-30}"
jobs="${L2D_JOBS:-$(nproc)}"
if ! command -v clang++-14 >/dev/null; then
  echo "fuzz: clang++-14 not found (tools/install-deps.sh installs clang-14 and libfuzzer-14-dev)" >&2
  exit 2
fi
cmake -S "$root" -B "$build" -DL2D_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DL2D_FUZZ_SECONDS="$seconds" >/dev/null
cmake --build "$build" -j "$jobs"
[ "${L2D_FUZZ_BUILD_ONLY:-0}" = "1" ] && exit 0

dir="$build/tests/fuzz"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(lead_profile openacc circles ared trajectory_auto lstm_model grid idm_params sumo_file)
fi
status=0
printf '%-16s %12s %8s %8s  %s\n' target executions exec/s crashes "seconds"
for t in "${targets[@]}"; do
  log="$dir/$t.log"
  mkdir -p "$dir/corpus/$t" "$dir/artifacts/$t"
  max_len=()
  case "$t" in lstm_model) ;; grid|idm_params) max_len=(-max_len=4096) ;; *) max_len=(-max_len=8192) ;; esac
  rc=0
  (cd "$dir" && "./$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
     "${max_len[@]}" -artifact_prefix="$dir/artifacts/$t/" "corpus/$t" "seeds/$t") >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  crashes=$(find "$dir/artifacts/$t" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)
  printf '%-16s %12s %8s %8s  %s\n' "$t" "${execs:-?}" "${speed:-?}" "$crashes" "$seconds"
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    status=1
    echo "fuzz: $t failed (exit $rc); log $log; reproducers:" $(find "$dir/artifacts/$t" -type f)
  fi
done
exit $status
