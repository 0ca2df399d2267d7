#!/bin/sh
# Builds README.md's "A C++ project uses the installed package like this" example as written: its
# ```cmake block as the project's link step, and the ```cpp block after "the snippet needs" as the
# body of main(), with the headers that paragraph names, against an installed prefix; then runs it
# (a 60 s Euler platoon: exit 0 when it gave a summary). The README linked Learn2Drive::controller
# alone while the snippet calls the bridge's l2d::run: undefined references (a documentation-truth
# review).   usage: readme_snippet.sh README PREFIX WORK_DIR     (exit 1 with the failing step's log)
set -eu
readme=$1 prefix=$2 dir=$3
mkdir -p "$dir"
awk '/^A C\+\+ project uses the installed package like this/ { f = 1 }
     f && /^```cmake/ { b = 1; next }  b && /^```/ { exit }  b { print }' "$readme" > "$dir/snippet.cmake"
awk '/the snippet needs/ { f = 1 }  f { print }  f && /^```cpp/ { exit }' "$readme" \
  | grep -o '<[A-Za-z0-9_/.]*>' | sed 's/^/#include /' > "$dir/main.cpp"
{
  echo 'int main() {'
  awk '/the snippet needs/ { f = 1 }  f && /^```cpp/ { b = 1; next }  b && /^```/ { exit }  b { print }' "$readme"
  echo '    return result.summary.empty() ? 1 : 0;'
  echo '}'
} >> "$dir/main.cpp"
grep -q find_package "$dir/snippet.cmake" || { echo "readme_snippet: no cmake block found in $readme" >&2; exit 1; }
grep -q 'l2d::run' "$dir/main.cpp" || { echo "readme_snippet: no C++ snippet found in $readme" >&2; exit 1; }
cat > "$dir/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(readme_snippet LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_executable(my_app main.cpp)
include(${CMAKE_CURRENT_SOURCE_DIR}/snippet.cmake)
CMAKE
cmake -S "$dir" -B "$dir/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$dir/configure.log" 2>&1 \
  || { tail -n 20 "$dir/configure.log" >&2; exit 1; }
cmake --build "$dir/build" > "$dir/build.log" 2>&1 || { tail -n 20 "$dir/build.log" >&2; exit 1; }
"$dir/build/my_app" > "$dir/run.log" 2>&1 || { tail -n 20 "$dir/run.log" >&2; exit 1; }
echo "README's C++ example built with its CMake lines and ran"
