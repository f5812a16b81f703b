#!/usr/bin/env bash
# Which of the core's per-grain and per-node loops (each `#pragma omp simd`) the compiler turns
# into SIMD lanes with this build's flags (-march=native: this machine's instruction set). A loop
# the vectoriser leaves scalar still computes the same numbers, only slower (on a Zen 3 without
# AVX-512, the wind's drag pass ran grain by grain and took 41% of a bursts run: bench/JOURNAL.md,
# 2026-12-21), so nothing else would tell. Run it on a new kind of machine (a cluster's nodes)
# before long runs there. Each file is compiled once more with -fopt-info-vec-optimized; a loop
# counts as vectorised when GCC reports "loop vectorized" at a line between its pragma and the
# next one (a loop is reported at its `for` or at a statement of its body), in at least one of
# its template instantiations (a variant of the drag pass can still stay scalar: the shear lift
# with u_t in the drag, in 3D, does with GCC 12 on AVX2). Exit 1 if a loop is nowhere vectorised.
# Usage: bench/vectorised_loops.sh [build-dir]
set -euo pipefail
build=${1:-build}
flags_file=$build/core/CMakeFiles/saltation_core.dir/flags.make
cache=$build/CMakeCache.txt
[[ -f $flags_file && -f $cache ]] || { echo "vectorised_loops: $build is not a configured build directory (make configure)" >&2; exit 2; }
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$cache")
eval "flags=($(sed -n 's/^CXX_FLAGS = //p' "$flags_file") $(sed -n 's/^CXX_INCLUDES = //p' "$flags_file") $(sed -n 's/^CXX_DEFINES = //p' "$flags_file"))"
core=$(cd "$(dirname "$0")/../core" && pwd)
scalar=0 total=0
echo "loop (file:line of its pragma)	vectorised"
while IFS= read -r file; do
  report=$("$cxx" "${flags[@]}" -fopt-info-vec-optimized -c "$file" -o /dev/null 2>&1 | grep "optimized: loop vectorized" || true)
  mapfile -t pragmas < <(grep -n '^[[:space:]]*#pragma omp simd' "$file" | cut -d: -f1)
  for ((i = 0; i < ${#pragmas[@]}; ++i)); do
    first=$((pragmas[i] + 1)) last=$((i + 1 < ${#pragmas[@]} ? pragmas[i + 1] - 1 : pragmas[i] + 6))
    found=no
    for ((line = first; line <= last; ++line)); do
      if grep -q "^$file:$line:" <<<"$report"; then found=yes; break; fi
    done
    total=$((total + 1))
    [[ $found == yes ]] || scalar=$((scalar + 1))
    echo "${file#"$core"/}:${pragmas[i]}	$found"
  done
done < <(grep -rl '^[[:space:]]*#pragma omp simd' "$core" --include='*.cpp' | sort)
echo "$((total - scalar)) of $total loops vectorised with: $("$cxx" -march=native -Q --help=target 2>/dev/null | sed -n 's/^ *-march= *//p' | head -1)"
[[ $scalar == 0 ]]
