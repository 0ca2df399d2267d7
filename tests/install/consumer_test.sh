#!/bin/sh
# ctest consumer.install_build_run: installs the build into a temporary prefix outside the source
# tree, checks what was installed and that no source or build path is inside it, moves the prefix
# (it must be relocatable), then, from the moved prefix:
#   - builds tests/consumer against it with find_package(Learn2Drive) and runs it, and its ctest
#     (learn2drive_add_test: the installed binary's runs as the user's tests), and README's
#     C++ example as written (readme_snippet.sh); the controller
#     component alone configures, builds and runs with SUMO's package hidden;
#   - builds the same programs with pkg-config's flags alone and runs them; checks that
#     controller/lstm_model.h stops a compilation without the libraries' Eigen alignment;
#   - runs the installed `learn2drive` (--version, a short Euler and a short SUMO run on the
#     installed default data, from a directory outside the source tree; a 1 s reproduce with its
#     plots, where matplotlib is installed);
#   - imports the installed Python module (its type stubs installed beside it);
#   - checks that L2D_DATA_DIR overrides the data directory.
#   usage: consumer_test.sh BUILD_DIR SOURCE_DIR PYTHON_SITE_DIR_RELATIVE_TO_PREFIX|-
set -eu
build=$1 src=$2 pysite=$3
work=$(mktemp -d /tmp/l2d-consumer.XXXXXX)
fail() { echo "consumer_test: FAIL: $*" >&2; echo "(work directory kept: $work)" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || fail "cmake --install (see $work/install.log)"
for f in bin/learn2drive lib/libl2d_controller.so lib/libl2d_bridge.so lib/libl2d_common.so \
         include/learn2drive/controller/idm.h include/learn2drive/controller/follower_stopper.h \
         include/learn2drive/common/data_path.h include/learn2drive/bridge/cosim.h \
         share/learn2drive/models/lstm_svo.l2dm share/learn2drive/lead_profiles/openacc_part22_lead.csv \
         share/learn2drive/plot/l2d_plot.py share/learn2drive/python/traci_platoon.py \
         share/doc/learn2drive/README.md share/doc/learn2drive/sweep/README.md \
         lib/cmake/Learn2Drive/Learn2DriveConfig.cmake \
         include/learn2drive/common/version.h lib/cmake/Learn2Drive/Learn2DriveConfigVersion.cmake \
         lib/cmake/Learn2Drive/Learn2Drive_commonTargets.cmake lib/cmake/Learn2Drive/Learn2Drive_controllerTargets.cmake \
         lib/cmake/Learn2Drive/Learn2Drive_bridgeTargets.cmake lib/cmake/Learn2Drive/Learn2Drive_toolsTargets.cmake \
         lib/cmake/Learn2Drive/Learn2DriveTesting.cmake lib/pkgconfig/learn2drive.pc \
         lib/pkgconfig/learn2drive-controller.pc lib/pkgconfig/learn2drive-common.pc; do
  [ -e "$work/prefix/$f" ] || fail "not installed: $f"
done
# The libraries' SONAME carries MAJOR.MINOR of the version header (common/version.h.in).
major=$(sed -n 's/^#define L2D_VERSION_MAJOR //p' "$work/prefix/include/learn2drive/common/version.h")
minor=$(sed -n 's/^#define L2D_VERSION_MINOR //p' "$work/prefix/include/learn2drive/common/version.h")
for lib in common controller bridge; do
  soname=$(readelf -d "$work/prefix/lib/libl2d_$lib.so" | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p')
  [ "$soname" = "libl2d_$lib.so.$major.$minor" ] || fail "libl2d_$lib.so: SONAME '$soname', expected libl2d_$lib.so.$major.$minor"
  [ -e "$work/prefix/lib/$soname" ] || fail "$soname not installed"
done

# No source-tree or build-tree path compiled into, or in the run path of, an installed binary.
binaries="$work/prefix/bin/learn2drive $work/prefix/lib/libl2d_common.so $work/prefix/lib/libl2d_controller.so $work/prefix/lib/libl2d_bridge.so"
if [ "$pysite" != "-" ]; then
  module=$(ls "$work/prefix/$pysite"/learn2drive*.so 2>/dev/null | head -n 1)
  [ -n "$module" ] || fail "Python module not installed in $pysite"
  [ -s "$work/prefix/$pysite/learn2drive-stubs/__init__.pyi" ] || fail "type stubs learn2drive-stubs/__init__.pyi not installed beside the module"
  binaries="$binaries $module"
fi
for b in $binaries; do
  if strings "$b" | grep -F -e "$src" -e "$build" > "$work/paths.txt"; then
    fail "$b contains a source/build path: $(head -n 3 "$work/paths.txt")"
  fi
  rpath=$(readelf -d "$b" | grep -E 'R(UN)?PATH' || true)
  case "$rpath" in *"$src"*|*"$build"*) fail "$b: run path points into the tree: $rpath" ;; esac
  echo "$(basename "$b"): ${rpath:-no run path}"
done

# Relocatable: everything below must work from wherever the prefix ends up.
mv "$work/prefix" "$work/moved"
prefix="$work/moved"
unset L2D_DATA_DIR || true

version=$("$prefix/bin/learn2drive" --version) || fail "--version"
echo "$version" | grep -Eq '^learn2drive [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{40}(-dirty)?\)$' || fail "--version printed '$version'"
echo "$version"

# sweep --help names its guide's installed place, which the install holds.
"$prefix/bin/learn2drive" sweep --help > "$work/sweep-help.txt" || fail "sweep --help"
grep -q "PREFIX/share/doc/learn2drive/sweep/README.md" "$work/sweep-help.txt" || fail "sweep --help does not name the installed guide"
grep -q "tools/sweep/README.md" "$work/sweep-help.txt" || fail "sweep --help does not name the guide in a checkout"

cmake -S "$src/tests/consumer" -B "$work/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/consumer-configure.log" 2>&1 || fail "consumer configure: $(tail -n 20 "$work/consumer-configure.log")"
cmake --build "$work/consumer-build" > "$work/consumer-build.log" 2>&1 || fail "consumer build: $(tail -n 20 "$work/consumer-build.log")"
"$work/consumer-build/consumer" > "$work/consumer.out" || fail "consumer run: $(cat "$work/consumer.out")"
cat "$work/consumer.out"
grep -qx "model $prefix/share/learn2drive/models/lstm_svo.l2dm" "$work/consumer.out" || fail "the library's default model is not the installed one"
echo "$version" | grep -qF "learn2drive $(sed -n 's/^version \([^ ]*\) .*/\1/p' "$work/consumer.out") " || fail "--version '$version' and the header's version differ"

# learn2drive_add_test: the consumer's own ctest runs the installed binary (tests/consumer/CMakeLists.txt):
# every test passes, each wrote its outputs where OUT says, and a colliding run expected to exit 0 fails.
(cd "$work/consumer-build" && ctest -LE must_fail --output-on-failure) > "$work/consumer-ctest.log" 2>&1 \
  || fail "consumer ctest: $(tail -n 30 "$work/consumer-ctest.log")"
grep -q "100% tests passed, 0 tests failed out of 6" "$work/consumer-ctest.log" || fail "consumer ctest: $(tail -n 10 "$work/consumer-ctest.log")"
for f in learn2drive_tests/consumer.euler_run sumo-run "out dir; with space" euler-1s; do
  [ -s "$work/consumer-build/$f/summary.csv" ] || fail "learn2drive_add_test: no $f/summary.csv in the consumer's build folder"
done
if (cd "$work/consumer-build" && ctest -L must_fail --output-on-failure) > "$work/consumer-ctest-fail.log" 2>&1; then
  fail "learn2drive_add_test: a colliding run expected to exit 0 passed"
fi
grep -q "exited with '3', expected 0" "$work/consumer-ctest-fail.log" || fail "learn2drive_add_test: no exit-code message: $(tail -n 10 "$work/consumer-ctest-fail.log")"
# A rerun starts from an empty OUT in the build tree: nothing of the earlier run stays.
touch "$work/consumer-build/sumo-run/stale.txt"
(cd "$work/consumer-build" && ctest -R consumer.sumo_run --output-on-failure) > "$work/consumer-ctest-rerun.log" 2>&1 \
  || fail "consumer ctest rerun: $(tail -n 20 "$work/consumer-ctest-rerun.log")"
[ ! -e "$work/consumer-build/sumo-run/stale.txt" ] || fail "learn2drive_add_test: a file of an earlier run stayed in OUT"
[ -s "$work/consumer-build/sumo-run/summary.csv" ] || fail "learn2drive_add_test: the rerun wrote no summary.csv"
echo "learn2drive_add_test: 6 of the consumer's ctest runs passed, the one that must fail failed"

# README's example, its CMake lines and C++ snippet as written, builds and runs.
sh "$src/tests/install/readme_snippet.sh" "$src/README.md" "$prefix" "$work/readme" || fail "README's C++ example (see $work/readme)"

# The controller component alone needs no SUMO: configured with SUMO's package hidden, it builds and
# runs; the whole package (bridge) then fails to configure, naming SUMO.
cmake -S "$src/tests/consumer" -B "$work/controller-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCONSUMER_CONTROLLER_ONLY=ON -DCMAKE_DISABLE_FIND_PACKAGE_SUMO=TRUE > "$work/controller-configure.log" 2>&1 \
  || fail "controller-only consumer configure without SUMO: $(tail -n 20 "$work/controller-configure.log")"
cmake --build "$work/controller-build" > "$work/controller-build.log" 2>&1 || fail "controller-only consumer build: $(tail -n 20 "$work/controller-build.log")"
"$work/controller-build/consumer_controller" || fail "controller-only consumer run"
if cmake -S "$src/tests/consumer" -B "$work/nosumo-build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_DISABLE_FIND_PACKAGE_SUMO=TRUE \
     > "$work/nosumo-configure.log" 2>&1; then
  fail "the whole package configured without SUMO"
fi
grep -q SUMO "$work/nosumo-configure.log" || fail "configure without SUMO did not name SUMO: $(tail -n 5 "$work/nosumo-configure.log")"

# pkg-config, for builds without CMake: the moved prefix's .pc files give the version and the data
# folder, and the same user's program compiled and linked with nothing but their flags runs. The
# controller header stops a compilation that lacks the libraries' Eigen alignment.
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
pcversion=$(pkg-config --modversion learn2drive) || fail "pkg-config learn2drive: not found in $PKG_CONFIG_PATH"
echo "$version" | grep -qF "learn2drive $pcversion " || fail "pkg-config version '$pcversion', --version '$version'"
pcdata=$(pkg-config --variable=datadir learn2drive)
[ "$(cd "$pcdata" && pwd -P)" = "$(cd "$prefix/share/learn2drive" && pwd -P)" ] || fail "pkg-config datadir '$pcdata' is not the moved prefix's"
# shellcheck disable=SC2046  # the flags are words
g++ -std=c++20 -o "$work/pc-consumer" "$src/tests/consumer/main.cpp" -DCONSUMER_DATA_DIR="\"$pcdata\"" \
  $(pkg-config --cflags --libs learn2drive) > "$work/pc-build.log" 2>&1 || fail "pkg-config build: $(tail -n 20 "$work/pc-build.log")"
LD_LIBRARY_PATH="$prefix/lib" "$work/pc-consumer" > "$work/pc-consumer.out" || fail "pkg-config consumer run: $(cat "$work/pc-consumer.out")"
grep -qx "model $prefix/share/learn2drive/models/lstm_svo.l2dm" "$work/pc-consumer.out" || fail "pkg-config consumer: the default model is not the installed one: $(cat "$work/pc-consumer.out")"
# shellcheck disable=SC2046
g++ -std=c++20 -o "$work/pc-controller" "$src/tests/consumer/controller_only.cpp" $(pkg-config --cflags --libs learn2drive-controller) \
  > "$work/pc-controller.log" 2>&1 || fail "pkg-config controller build: $(tail -n 20 "$work/pc-controller.log")"
LD_LIBRARY_PATH="$prefix/lib" "$work/pc-controller" > /dev/null || fail "pkg-config controller-only run"
printf '#include <learn2drive/controller/lstm_model.h>\nint main() { return 0; }\n' > "$work/align.cpp"
# shellcheck disable=SC2046
g++ -std=c++20 -fsyntax-only "$work/align.cpp" $(pkg-config --cflags learn2drive-controller) > "$work/align.log" 2>&1 \
  || fail "lstm_model.h with pkg-config's flags: $(tail -n 5 "$work/align.log")"
# shellcheck disable=SC2046
# -march=x86-64: below AVX, where Eigen picks 16 bytes by itself (with AVX2 it picks 32, which matches).
if g++ -std=c++20 -march=x86-64 -fsyntax-only "$work/align.cpp" -I"$prefix/include" $(pkg-config --cflags eigen3) > "$work/align.log" 2>&1; then
  fail "lstm_model.h compiled without the libraries' Eigen alignment"
fi
grep -q "EIGEN_MAX_ALIGN_BYTES=32" "$work/align.log" || fail "lstm_model.h without the alignment: no message naming it: $(tail -n 5 "$work/align.log")"
echo "pkg-config: learn2drive $pcversion; a consumer and a controller-only program built with its flags ran"
unset PKG_CONFIG_PATH

cd "$work"
"$prefix/bin/learn2drive" run --engine euler --duration 5 --out out-euler > run-euler.log 2>&1 || fail "euler run: $(tail -n 5 run-euler.log)"
"$prefix/bin/learn2drive" run --duration 3 --out out-sumo > run-sumo.log 2>&1 || fail "sumo run: $(tail -n 5 run-sumo.log)"
for d in out-euler out-sumo; do
  for f in timeseries.csv summary.csv manifest.json; do [ -s "$d/$f" ] || fail "$d/$f missing"; done
  grep -q "$prefix/share/learn2drive/lead_profiles/openacc_part22_lead.csv" "$d/manifest.json" || fail "$d: default lead profile is not the installed one"
done
echo "installed learn2drive run: euler and sumo outputs written in $work"
# reproduce reads the installed data and runs the installed plotting script (share/learn2drive/plot).
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  "$prefix/bin/learn2drive" reproduce --engine euler --duration 1 --out out-reproduce > reproduce.log 2>&1 \
    || fail "installed reproduce: $(tail -n 5 reproduce.log)"
  [ -s out-reproduce/plots/phi_transition.png ] || fail "installed reproduce drew no plots: $(tail -n 5 reproduce.log)"
  echo "installed learn2drive reproduce: tables and plots written"
fi

if [ "$pysite" != "-" ]; then
  PYTHONPATH="$prefix/$pysite" /usr/bin/python3 -c "
import learn2drive as l2d
c = l2d.Controller('lstm', phi_rad=l2d.parse_angle('pi/4'))
a = c.step(20.0, 10.0, 9.0, 0.1)
assert l2d.default_lstm_model_path() == '$prefix/share/learn2drive/models/lstm_svo.l2dm', l2d.default_lstm_model_path()
print('installed python module: lstm step', a)
" || fail "installed Python module"
  # Where mypy is installed (Debian python3-mypy; not a dependency), it finds the installed stubs
  # and types a call with them; a wrong use is an error it names.
  if /usr/bin/python3 -m mypy --version > /dev/null 2>&1; then
    printf 'import learn2drive as l2d\nx: float = l2d.SafetyFilter().params.margin_m\nreveal_type(l2d.Controller("idm").step(1, 2.0, 3.0, 0.1))\n' > "$work/typed.py"
    printf 'import learn2drive as l2d\ny: str = l2d.parse_angle("pi/4")\n' > "$work/mistyped.py"
    PYTHONPATH="$prefix/$pysite" /usr/bin/python3 -m mypy --no-incremental --cache-dir=/dev/null "$work/typed.py" > "$work/mypy.log" 2>&1 \
      || fail "mypy with the installed stubs: $(cat "$work/mypy.log")"
    grep -q 'Revealed type is "builtins.float"' "$work/mypy.log" || fail "mypy did not type Controller.step from the stubs: $(cat "$work/mypy.log")"
    if PYTHONPATH="$prefix/$pysite" /usr/bin/python3 -m mypy --no-incremental --cache-dir=/dev/null "$work/mistyped.py" > "$work/mypy.log" 2>&1; then
      fail "mypy took a float for a str: the stubs were not used"
    fi
    echo "mypy: the installed stubs type the module"
  fi
fi

# L2D_DATA_DIR wins: a wrong one is reported by name (exit 2), not silently replaced.
set +e
L2D_DATA_DIR="$work/no-such-data" "$prefix/bin/learn2drive" run --engine euler --duration 1 --out out-bad > bad.log 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "L2D_DATA_DIR=missing: exit $rc, expected 2"
grep -q "no-such-data" bad.log || fail "L2D_DATA_DIR=missing: message does not name it: $(cat bad.log)"

cd /
rm -rf "$work"
echo "consumer_test: OK"
