#!/usr/bin/env bash
# The installed package: this build's `cmake --install` into a scratch prefix, then the example
# (examples/grain_drop) configured and built against that prefix alone (its headers come only
# from there: #include <saltation/...>), and run.
#   install_test.sh <cmake> <build dir> <source dir> <scratch dir>
set -euo pipefail
cmake=$1 build=$2 source=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
"$cmake" --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -n "$(find "$work/prefix" -name saltationConfig.cmake)"
"$cmake" -S "$source/examples/grain_drop" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
"$cmake" --build "$work/example" > "$work/build.log"
OMP_NUM_THREADS=1 "$work/example/grain_drop" | tee "$work/run.log"
echo "pass: examples/grain_drop built against $work/prefix and ran"
