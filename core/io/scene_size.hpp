// What a scene will cost, checked before anything of it is allocated or run: its steps and its
// memory against limits, so that a slip of the keyboard (tau_c = 1e-300, a bed of 1e8 grains, a
// box 1e300 long) is refused with the estimate and the limit, instead of a run that never ends,
// an integer that overflows, or a bare std::bad_alloc.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace saltation {

struct Scene;

// A trillion steps: more than any scene can finish (a single grain steps at about 1e7 a second,
// so 1e12 steps take more than a day; the longest run of the thesis' cases is 5e7 steps), and far
// inside 2^53, up to which a step count and t = steps dt are exact in a double.
inline constexpr double max_steps = 1e12;

// The pair search's cell grid is indexed by int (neighbour_list.cpp): at most 2^31 - 1 cells.
inline constexpr double max_cells = 2147483647.0;

// Memory per grain, bytes: 0.52 kB measured on the 3D bed (maximum resident size from 36,000 to
// 144,000 grains, `bench_bed --replicate`), 0.41 kB in 2D; twice that for the copies a run makes
// besides (the bed it settles, the state of a checkpoint, the outputs).
inline constexpr double bytes_per_grain = 1024.0;

// The machine's physical memory, bytes: a run that needs more cannot run here.
double physical_memory_bytes();

// Steps of the run and of the settling of a generated bed, the cells of the pair search, and the
// memory of a generated bed or a [[grain]] list: std::invalid_argument naming the keys, the
// estimate and the limit. Called by parse_scene once every key is applied.
void check_scene_size(const Scene& scene);

// The memory of `grains` grains (a grain file's, once read; before the run allocates for them).
void check_grain_memory(const Scene& scene, std::size_t grains, const std::string& what);

}  // namespace saltation
