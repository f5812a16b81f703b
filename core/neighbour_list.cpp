#include "neighbour_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "simd.hpp"
#include "threads.hpp"

namespace saltation {

NeighbourList::Grid::Cell NeighbourList::Grid::cell_of(double px, double py, double pz) const {
  // Positions are wrapped into the box before this is called; clamping covers a grain that sits
  // slightly below the wall (it overlaps its mirror image) or exactly on a periodic edge.
  return {std::clamp(static_cast<int>(px / cell_x), 0, nx - 1),
          std::clamp(static_cast<int>((py - y_low) / cell_y), 0, ny - 1),
          std::clamp(static_cast<int>(pz / cell_z), 0, nz - 1)};
}

NeighbourList::Grid NeighbourList::make_grid(const double* y, std::size_t from, std::size_t to,
                                             const std::vector<double>& radius, const Box& box) const {
  const double r_max = radius.empty() ? 0.5 : *std::max_element(radius.begin(), radius.end());
  const double reach = 2.0 * r_max + skin_;  // no listed pair is farther apart than this
  Grid g;
  g.nx = static_cast<int>(box.length / reach);
  if (g.nx < 3) {
    // With fewer than three cells a periodic neighbour cell would be visited twice.
    std::ostringstream msg;
    msg << "domain length_D = " << box.length << " is too short for the pair search: it must be at least 3 x "
        << reach << " (largest diameter + neighbour skin)";
    throw std::invalid_argument(msg.str());
  }
  g.cell_x = box.length / g.nx;
  if (box.periodic_z()) {
    g.nz = static_cast<int>(box.width / reach);
    if (g.nz < 3) {
      std::ostringstream msg;
      msg << "domain width_D = " << box.width << " is too short for the pair search: it must be at least 3 x "
          << reach << " (largest diameter + neighbour skin)";
      throw std::invalid_argument(msg.str());
    }
    g.cell_z = box.width / g.nz;
  } else {
    g.nz = 1;
    g.cell_z = 1.0;  // every grain has z = 0
  }
  // Only the occupied height gets cells: a domain hundreds of diameters tall with a few grains in
  // flight costs as many cells as the grains span, and empty air above them costs nothing.
  double y_min = 0.0, y_max = reach;
  for (std::size_t i = from; i < to; ++i) y_min = std::min(y_min, y[i]), y_max = std::max(y_max, y[i]);
  g.y_low = y_min;
  g.ny = std::max(1, static_cast<int>((y_max - y_min) / reach));
  g.cell_y = (y_max - y_min) / g.ny * (1.0 + 1e-12);  // the top grain falls in the top cell
  return g;
}

// The cell search at reference positions: grain i's partners among the grains of a cell range,
// appended to `found` from `count` on. `half`: i is of the range, and the half stencil lists each
// pair once (partners after i); otherwise i is not of the range (a grain with the settled bed),
// and the whole stencil around i's cell lists all its partners there.
struct NeighbourList::Search {
  const double *x, *y, *z, *radius;
  double skin, Lx, Lz;
  std::vector<std::uint32_t>& found;
  std::size_t count = 0;

  // A run's candidates in SIMD packs: their distances, and the indices of those in reach
  // compressed to the front of the pack, in order. Tested one by one, each hit was a branch
  // that no predictor learns (one candidate in eight is a partner): 70% of a build.
  // The squared distance is written out with its fused multiply-adds, so that both paths
  // compare the same number. The partners found go to `found`, which keeps its length between
  // builds as room: a run of candidates writes a whole SIMD pack of indices, the ones in reach
  // first.
  void try_run(std::uint32_t i, std::uint32_t j_begin, std::uint32_t j_end, double shift_x, double shift_z) {
    if (j_begin >= j_end) return;
    if (count + (j_end - j_begin) + simd::width > found.size())
      found.resize(std::max(2 * found.size(), count + (j_end - j_begin) + simd::width + 4096));
    const double xi = x[i] + shift_x, yi = y[i], zi = z[i] + shift_z, ri = radius[i] + skin;
    std::uint32_t* out = found.data() + count;
    std::uint32_t j = j_begin;
#if defined(__AVX512F__)
    const __m512d pxi = _mm512_set1_pd(xi), pyi = _mm512_set1_pd(yi), pzi = _mm512_set1_pd(zi), pri = _mm512_set1_pd(ri);
    for (; j < j_end; j += simd::width) {
      const __mmask8 left = static_cast<__mmask8>(_bzhi_u32(0xffu, std::min<std::uint32_t>(j_end - j, simd::width)));
      const __m512d dx = _mm512_sub_pd(pxi, _mm512_maskz_loadu_pd(left, x + j));
      const __m512d dy = _mm512_sub_pd(pyi, _mm512_maskz_loadu_pd(left, y + j));
      const __m512d dz = _mm512_sub_pd(pzi, _mm512_maskz_loadu_pd(left, z + j));
      const __m512d reach = _mm512_add_pd(pri, _mm512_maskz_loadu_pd(left, radius + j));
      const __m512d d2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
      const __mmask8 near = _mm512_mask_cmp_pd_mask(left, d2, _mm512_mul_pd(reach, reach), _CMP_LT_OQ);
      const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), _mm256_maskz_compress_epi32(near, index));
      out += __builtin_popcount(near);
    }
#endif
    for (; j < j_end; ++j) {
      const double dx = xi - x[j], dy = yi - y[j], dz = zi - z[j], reach = ri + radius[j];
      if (std::fma(dz, dz, std::fma(dy, dy, dx * dx)) < reach * reach) *out++ = j;
    }
    count = static_cast<std::size_t>(out - found.data());
  }

  // Candidates across a periodic edge are seen through the image that the edge implies
  // (shift = +-L): cells are at least one reach wide and at least three per period, so that
  // image is the nearest one for any pair within reach.
  // With z fastest in memory, the cells of one (dx, dy) at dz = -1, 0, +1 are one contiguous run
  // of grains, except across the periodic z edge. The cells (jx, jy, iz + dz) for
  // dz = dz_from .. +1, in that order, from grain j_from on.
  void try_column(const CellRange& r, std::uint32_t i, std::uint32_t j_from, int jx, int jy, int iz, int dz_from,
                  double shift_x) {
    const Grid& g = r.grid;
    const auto cell_begin = [&](int jz) { return r.cell_start[g.index(jx, jy, jz)]; };
    const auto cell_end = [&](int jz) { return r.cell_start[g.index(jx, jy, jz) + 1]; };
    int low = iz + dz_from;
    const int high = std::min(iz + 1, g.nz - 1);
    if (low < 0) try_run(i, cell_begin(g.nz - 1), cell_end(g.nz - 1), shift_x, Lz), low = 0;
    try_run(i, std::max(j_from, cell_begin(low)), cell_end(high), shift_x, 0.0);
    if (g.nz > 1 && iz + 1 == g.nz) try_run(i, cell_begin(0), cell_end(0), shift_x, -Lz);
  }

  // Half stencil: the cell itself (pairs i < j) and the 13 (3D) or 4 (2D) neighbour cells that
  // come after it in (dx, dy, dz) lexicographic order, so each pair of cells is visited once:
  // five runs per grain instead of fourteen cells.
  void half(const CellRange& r, std::uint32_t i, const Grid::Cell& c) {
    const Grid& g = r.grid;
    const auto [ix, iy, iz] = c;
    const int next_x = ix + 1 < g.nx ? ix + 1 : 0;
    const double next_shift_x = ix + 1 < g.nx ? 0.0 : -Lx;
    const int dy_low = std::max(iy - 1, 0), dy_high = std::min(iy + 1, g.ny - 1);  // no periodicity in y
    if (g.nz == 1) {
      // In 2D a column of cells is a contiguous run of grains: the cell and the one above it
      // are one run, and so are the three cells at dx = +1. The same candidates, in the same
      // order, as the 3D stencil's five runs give.
      try_run(i, i + 1, r.cell_start[g.index(ix, dy_high, 0) + 1], 0.0, 0.0);
      try_run(i, r.cell_start[g.index(next_x, dy_low, 0)], r.cell_start[g.index(next_x, dy_high, 0) + 1], next_shift_x, 0.0);
    } else {
      try_column(r, i, i + 1, ix, iy, iz, 0, 0.0);                                // itself, then dz = +1
      if (iy + 1 < g.ny) try_column(r, i, 0, ix, iy + 1, iz, -1, 0.0);            // dy = +1
      for (int jy = dy_low; jy <= dy_high; ++jy) try_column(r, i, 0, next_x, jy, iz, -1, next_shift_x);  // dx = +1
    }
  }

  // Whole stencil around the cell of (wrapped) grain i in r's grid, for a grain not of r: the
  // 27 (3D) or 9 (2D) cells, by dx, then dy, then dz; none if i is more than a cell above or
  // below r's cells.
  void whole(const CellRange& r, std::uint32_t i) {
    const Grid& g = r.grid;
    if (r.first == r.end) return;
    const double row = std::floor((y[i] - g.y_low) / g.cell_y);
    if (row < -1.0 || row > g.ny) return;
    const int iy = static_cast<int>(row), dy_low = std::max(iy - 1, 0), dy_high = std::min(iy + 1, g.ny - 1);
    const Grid::Cell c = g.cell_of(x[i], y[i], z[i]);
    for (int dx = -1; dx <= 1; ++dx) {
      const int jx = (c.ix + dx + g.nx) % g.nx;
      const double shift_x = c.ix + dx < 0 ? Lx : c.ix + dx >= g.nx ? -Lx : 0.0;
      if (g.nz == 1)
        try_run(i, r.cell_start[g.index(jx, dy_low, 0)], r.cell_start[g.index(jx, dy_high, 0) + 1], shift_x, 0.0);
      else
        for (int jy = dy_low; jy <= dy_high; ++jy) try_column(r, i, 0, jx, jy, c.iz, -1, shift_x);
    }
  }
};

// Counting sort of grains [first, n) by cell (stable, so the order is a function of the positions
// only), into order_[first ..], the cells `cell` of each grain's range; the grains' arrays permuted.
namespace {
void counting_sort(const std::vector<int>& cell_of, std::size_t first, std::size_t cells,
                   std::vector<std::uint32_t>& order) {
  const std::size_t n = cell_of.size();
  std::vector<std::uint32_t> fill(cells + 1, 0);
  for (std::size_t i = first; i < n; ++i) ++fill[cell_of[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) fill[c + 1] += fill[c];
  order.resize(n - first);
  for (std::size_t i = first; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}
}  // namespace

// The whole sort: the grains marked `settling` first, by the cells of their own grid, then the
// others by theirs (with none settling, the grains by cell, as before the settled bed).
void NeighbourList::sort_by_cells(Grains& grains, const Box& box, const std::vector<std::uint8_t>& settling) {
  const std::size_t n = grains.size();
  std::vector<double> y_settling, y_active;
  for (std::size_t i = 0; i < n; ++i) (settling[i] ? y_settling : y_active).push_back(grains.y[i]);
  const Grid gs = make_grid(y_settling.data(), 0, y_settling.size(), grains.radius, box);
  const Grid ga = make_grid(y_active.data(), 0, y_active.size(), grains.radius, box);
  const int settled_cells = y_settling.empty() ? 0 : gs.nx * gs.ny * gs.nz;
  cell_of_grain_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    cell_of_grain_[i] = settling[i] ? gs.index(gs.cell_of(grains.x[i], grains.y[i], grains.z[i]))
                                    : settled_cells + ga.index(ga.cell_of(grains.x[i], grains.y[i], grains.z[i]));
  counting_sort(cell_of_grain_, 0, static_cast<std::size_t>(settled_cells + ga.nx * ga.ny * ga.nz), order_);
  grains.permute(order_);
  settled_ = y_settling.size();
}

// A rebuild that keeps the settled bed: the other grains alone wrapped and sorted by their cells.
void NeighbourList::sort_active_grains(Grains& grains, const Box& box) {
  const std::size_t n = grains.size();
  for (std::size_t i = settled_; i < n; ++i) {
    grains.x[i] = wrap_into_period(grains.x[i], box.length);
    if (box.periodic_z()) grains.z[i] = wrap_into_period(grains.z[i], box.width);
  }
  const Grid g = make_grid(grains.y.data(), settled_, n, grains.radius, box);
  cell_of_grain_.resize(n);
  for (std::size_t i = settled_; i < n; ++i) cell_of_grain_[i] = g.index(g.cell_of(grains.x[i], grains.y[i], grains.z[i]));
  counting_sort(cell_of_grain_, settled_, static_cast<std::size_t>(g.nx * g.ny * g.nz), order_);
  for (std::uint32_t& k : order_) k -= static_cast<std::uint32_t>(settled_);
  grains.permute_tail(settled_, order_);
}

// True once a settled grain has moved beyond its allowance since its build (the drift pass's
// test, on the settled grains alone): the settled bed is then chosen afresh.
bool NeighbourList::settled_grain_moved(const Grains& grains) const {
  double largest = -1.0;
#pragma omp simd reduction(max : largest)
  for (std::size_t i = 0; i < settled_; ++i) {
    const double dx = grains.x[i] - x_ref[i], dy = grains.y[i] - y_ref[i], dz = grains.z[i] - z_ref[i];
    largest = std::max(largest, dx * dx + dy * dy + dz * dz - allowance2[i]);
  }
  return largest > 0.0;
}

// The settled bed chosen afresh: the grains below settle_below_, less those with fewer than three
// partners among the others (a grain with fewer may need a searched allowance, set_allowances,
// and the settled grains' allowances must not depend on the grains around them), until every
// settled grain has three. Each round sorts the grains and lists the settled pairs; the last
// round's are the list's. Mostly one round: a grain of the bed has six or more.
void NeighbourList::choose_settled_bed(Grains& grains, const Box& box) {
  const std::size_t n = grains.size();
  std::vector<std::uint8_t> settling(n);
  for (std::size_t i = 0; i < n; ++i) settling[i] = grains.y[i] < settle_below_;
  for (;;) {
    sort_by_cells(grains, box, settling);
    std::fill(settling.begin(), settling.end(), 0);
    std::fill_n(settling.begin(), settled_, 1);
    x_ref = grains.x, y_ref = grains.y, z_ref = grains.z;
    list_settled_pairs(grains, box);
    std::vector<std::uint8_t> partners_of(settled_, 0);
    const auto count = [&](std::uint32_t i) { partners_of[i] = static_cast<std::uint8_t>(std::min(partners_of[i] + 1, 255)); };
    for (std::uint32_t i = 0; i < settled_; ++i)
      for (std::uint32_t p = settled_start_[i]; p < settled_start_[i + 1]; ++p) count(i), count(settled_partners_[p]);
    bool dropped = false;
    for (std::size_t i = 0; i < settled_; ++i)
      if (partners_of[i] <= few_partners) settling[i] = 0, dropped = true;
    if (!dropped) return;
  }
}

void NeighbourList::sort_grains(Grains& grains, const Box& box) {
  const std::size_t n = grains.size();
  tables_kept_ = 0;
  if (settled_ > 0 && settled_ <= n && x_ref.size() == n && !settled_grain_moved(grains)) {
    sort_active_grains(grains, box);
    std::copy(grains.x.begin() + static_cast<std::ptrdiff_t>(settled_), grains.x.end(), x_ref.begin() + static_cast<std::ptrdiff_t>(settled_));
    std::copy(grains.y.begin() + static_cast<std::ptrdiff_t>(settled_), grains.y.end(), y_ref.begin() + static_cast<std::ptrdiff_t>(settled_));
    std::copy(grains.z.begin() + static_cast<std::ptrdiff_t>(settled_), grains.z.end(), z_ref.begin() + static_cast<std::ptrdiff_t>(settled_));
    tables_kept_ = settled_ / work_block;  // the work blocks of settled grains alone
  } else {
    // Wrap periodic coordinates: between builds grains may leave the box by less than their allowance.
    for (std::size_t i = 0; i < n; ++i) {
      grains.x[i] = wrap_into_period(grains.x[i], box.length);
      if (box.periodic_z()) grains.z[i] = wrap_into_period(grains.z[i], box.width);
    }
    choose_settled_bed(grains, box);
    ++whole_builds_;
  }
  ++builds_;
}

void NeighbourList::build(Grains& grains, const Box& box) {
  sort_grains(grains, box);
  list_pairs(grains, box);
}

void NeighbourList::rebuild_from_reference(const Grains& grains, const Box& box, std::size_t settled) {
  if (x_ref.size() != grains.size() || settled > grains.size())
    throw std::logic_error("neighbour list reference does not match the grains");
  settled_ = settled, tables_kept_ = 0;
  list_settled_pairs(grains, box);
  list_pairs(grains, box);
}

void NeighbourList::list_pairs(const Grains& grains, const Box& box) {
  index_cells(grains, box);
  prepare_parts(1);
  search_pairs(grains, box, 0, grains.size(), 0);
  finish_pairs(grains, box, 1);
}

namespace {
// The cells of grains [r.first, r.end) at their reference positions, each grain's to `cells`.
template <class Grid, class Range, class Cell>
void index_range(Range& r, const Grid& g, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& z, std::vector<Cell>& cells) {
  r.grid = g;
  const int count = g.nx * g.ny * g.nz;
  // Grains are sorted by cell here (a build sorted them, or a checkpoint stored them sorted).
  r.cell_start.assign(count + 1, r.first);
  std::vector<std::uint32_t> per_cell(count + 1, 0);
  for (std::uint32_t i = r.first; i < r.end; ++i) cells[i] = g.cell_of(x[i], y[i], z[i]), ++per_cell[g.index(cells[i]) + 1];
  for (int c = 0; c < count; ++c) r.cell_start[c + 1] = r.cell_start[c] + per_cell[c + 1];
}
}  // namespace

// The settled grains' cells and their pairs among themselves (half stencil), from the reference
// positions: at the build that settles them, and after a checkpoint restore.
void NeighbourList::list_settled_pairs(const Grains& grains, const Box& box) {
  const std::size_t n = grains.size();
  cells_.resize(n);
  settled_cells_.first = 0, settled_cells_.end = static_cast<std::uint32_t>(settled_);
  index_range(settled_cells_, make_grid(y_ref.data(), 0, settled_, grains.radius, box), x_ref, y_ref, z_ref, cells_);
  settled_start_.assign(settled_ + 1, 0);
  Search search{x_ref.data(), y_ref.data(), z_ref.data(), grains.radius.data(), settled_skin_, box.length, box.width_periodic(),
                settled_partners_};
  for (std::uint32_t i = 0; i < settled_; ++i) {
    search.half(settled_cells_, i, cells_[i]);
    settled_start_[i + 1] = static_cast<std::uint32_t>(search.count);
  }
  settled_partners_.resize(search.count);
  settled_top_ = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < settled_; ++i) settled_top_ = std::max(settled_top_, y_ref[i]);
}

void NeighbourList::index_cells(const Grains& grains, const Box& box) {
  const std::size_t n = x_ref.size();
  cells_.resize(n);
  active_cells_.first = static_cast<std::uint32_t>(settled_), active_cells_.end = static_cast<std::uint32_t>(n);
  index_range(active_cells_, make_grid(y_ref.data(), settled_, n, grains.radius, box), x_ref, y_ref, z_ref, cells_);
  start.assign(n + 1, 0);
}

void NeighbourList::search_pairs(const Grains& grains, const Box& box, std::size_t begin, std::size_t end,
                                 std::size_t part) {
  // Grain by grain (in memory order, so by cell), not cell by cell: a tall domain has many empty
  // cells, and a saltating bed lists its pairs every few steps. The settled grains' pairs among
  // themselves are listed already (list_settled_pairs); each other grain lists its pairs with
  // the settled bed, then those with the grains after it.
  Search search{x_ref.data(), y_ref.data(), z_ref.data(), grains.radius.data(), skin_, box.length, box.width_periodic(),
                found_[part]};
  for (auto i = static_cast<std::uint32_t>(std::max(begin, settled_)); i < end; ++i) {
    const std::size_t before = search.count;
    search.skin = settled_reach();  // with the settled bed, each of its grains allowed settled_skin/2
    search.whole(settled_cells_, i);
    search.skin = skin_;
    search.half(active_cells_, i, cells_[i]);
    start[i + 1] = static_cast<std::uint32_t>(search.count - before);  // a count until finish_pairs
  }
  found_count_[part] = search.count;
}

void NeighbourList::finish_pairs(const Grains& grains, const Box& box, std::size_t parts) {
  const std::size_t n = grains.size();
  for (std::size_t i = 0; i < settled_; ++i) start[i + 1] = settled_start_[i + 1] - settled_start_[i];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  partners.resize(start[n]);
  std::size_t at = static_cast<std::size_t>(std::copy(settled_partners_.begin(), settled_partners_.end(), partners.begin()) - partners.begin());
  for (std::size_t t = 0; t < parts; ++t)
    at = static_cast<std::size_t>(std::copy_n(found_[t].begin(), found_count_[t], partners.begin() + static_cast<std::ptrdiff_t>(at)) -
                                  partners.begin());
  // The allowances first: in a large scene they list the pairs of grains in flight side by side
  // (set_allowances), which the tables must hold.
  set_allowances(grains, box);
  tabulate(n, start.data(), partners.data(), x_ref.data(), z_ref.data(), box, tables_kept_);
}

// The pairs (i, j), i < j, that set_allowances lists besides those within the skin (sorted, each
// once), merged into the CSR list: each after i's own, by ascending j.
void NeighbourList::add_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>& extra) {
  if (extra.empty()) return;
  // In place, from the last grain down to the first with an extra pair (all of them active
  // grains): the settled grains' entries before it stay where they are. A merge into a new
  // array had been a fifth of the allowances' time (bench/JOURNAL.md).
  const std::size_t n = start.size() - 1;
  std::size_t e = extra.size(), write = partners.size() + extra.size();
  partners.resize(write);
  for (auto i = static_cast<std::uint32_t>(n); i-- > 0 && e > 0;) {
    const std::uint32_t own_begin = start[i], own_end = start[i + 1];  // before the move
    start[i + 1] = static_cast<std::uint32_t>(write);
    while (e > 0 && extra[e - 1].first == i) partners[--write] = extra[--e].second;
    write -= own_end - own_begin;
    std::copy_backward(partners.begin() + own_begin, partners.begin() + own_end,
                       partners.begin() + static_cast<std::ptrdiff_t>(write + (own_end - own_begin)));
  }
}

void NeighbourList::set_allowances(const Grains& grains, const Box& box) {
  const std::size_t n = grains.size();
  const double classic = 0.25 * skin_ * skin_;  // (skin/2)^2
  allowance2.assign(n, classic);
  far_grains.clear(), far_allowance2.clear();
  std::fill_n(allowance2.begin(), settled_, 0.25 * settled_skin_ * settled_skin_);
  // Each grain's listed partners, counted (saturating: only 0 .. searched_partners matter).
  // A settled grain has three or more among the settled (choose_settled_bed), and its list holds
  // no other grain: the pairs listed at the others give theirs.
  std::vector<std::uint8_t> listed(n, 0);
  std::fill_n(listed.begin(), settled_, std::uint8_t{255});
  {
    // Through local pointers: a byte stored may alias anything, and the vectors' own pointers
    // had been reloaded at every pair.
    std::uint8_t* counts = listed.data();
    const std::uint32_t *first_of = start.data(), *partner = partners.data();
    const auto count = [counts](std::uint32_t i) { counts[i] = static_cast<std::uint8_t>(std::min(counts[i] + 1, 255)); };
    for (auto i = static_cast<std::uint32_t>(settled_); i < n; ++i) {
      const std::uint32_t own = first_of[i + 1] - first_of[i];
      counts[i] = static_cast<std::uint8_t>(std::min<std::uint32_t>(counts[i] + own, 255));
      for (std::uint32_t p = first_of[i]; p < first_of[i + 1]; ++p) count(partner[p]);
    }
  }
  std::vector<std::uint32_t> lonely;
  for (std::uint32_t i = 0; i < n; ++i)
    if (!listed[i]) lonely.push_back(i);
  if (lonely.empty()) return;
  const double *x = x_ref.data(), *y = y_ref.data(), *z = z_ref.data(), *radius = grains.radius.data();
  const double Lx = box.length, inv_Lx = box.inv_length(), Lz = box.width_periodic(), inv_Lz = box.inv_width_periodic();
  constexpr double far = std::numeric_limits<double>::infinity();
  // Brute force costs lonely x n distances a build: beyond 2e5 (a 3D bed of thousands of grains
  // with tens in flight), the cells around each grain instead (searched_allowance), and then
  // for the grains with up to searched_partners too: grains in flight side by side (a splash's
  // ejecta), whose nearest unlisted grain is mostly far. They had set off two thirds of the
  // rebuilds of the 3D scene at theta = 0.44 with half the skin each (bench/JOURNAL.md).
  if (static_cast<double>(lonely.size()) * static_cast<double>(n) > 2e5) {
    const double r_max = *std::max_element(grains.radius.begin(), grains.radius.end());
    // The grains searched, and the partners of each (up to searched_partners), which do not count.
    std::vector<std::uint32_t> slot(n, ~0u), searched;
    for (std::uint32_t i = 0; i < n; ++i)
      if (listed[i] <= searched_partners) slot[i] = static_cast<std::uint32_t>(searched.size()), searched.push_back(i);
    std::vector<std::array<std::uint32_t, searched_partners>> partners_of(searched.size());
    std::vector<std::uint8_t> known(searched.size(), 0);
    const auto note = [&](std::uint32_t i, std::uint32_t j) {
      if (slot[i] != ~0u) partners_of[slot[i]][known[slot[i]]++] = j;
    };
    for (auto i = static_cast<std::uint32_t>(settled_); i < n; ++i)  // the settled grains are not searched
      for (std::uint32_t p = start[i]; p < start[i + 1]; ++p) note(i, partners[p]), note(partners[p], i);
    // A listed pair keeps the periodic image of its build until the next one (pair_tables.hpp):
    // its two grains must not move so far that they could touch through another image, at least
    // period - |d| away along x or z at the build. Half that room to each grain.
    const auto image_room = [&](std::uint32_t i, std::uint32_t j) {
      const double dx = std::abs(minimum_image(x[i] - x[j], Lx, inv_Lx)), dz = std::abs(minimum_image(z[i] - z[j], Lz, inv_Lz));
      const double room = box.periodic_z() ? std::min(Lx - dx, Lz - dz) : Lx - dx;
      return 0.5 * (room - radius[i] - radius[j]);
    };
    // One pass over the pairs of searched grains (few: the bed's are not among them), by x
    // column of cells: memory order is x slowest, so each grain's candidates are the next ones up
    // to `far_columns` columns on, and the first ones again across the periodic edge. It finds
    // - the pairs closer than flight_reach, i < j, listed together (`extra`), and
    // - G_s, each searched grain's gap to the nearest searched grain it is not listed with, out to
    //   gap_reach: one farther (more than `far_columns` columns off) counts as at that gap (less
    //   than its own: safe). Searched with the cells, the gap to a searched grain could take half
    //   of it, and the shells had to reach twice as far for the classic grains too
    //   (searched_allowance).
    // The highest classic grain of the active range (searched_allowance), and the grains far in
    // flight above it: G_s is then split, a far grain's gap to another far one (G_f) apart from
    // its gaps to the nearer searched grains (see far_grains below).
    double classic_top = -far;
    for (std::size_t i = settled_; i < n; ++i)
      if (slot[i] == ~0u) classic_top = std::max(classic_top, y[i]);
    std::vector<std::uint8_t> in_flight(searched.size());
    for (std::size_t k = 0; k < searched.size(); ++k) in_flight[k] = y[searched[k]] > classic_top + far_height;
    // `extra` in ascending order as the window pass finds them (searched grains by index, each
    // with the later ones), but for those across the periodic x edge, found apart (`wrapped`)
    // and merged in: a sort of them all had been a twentieth of the allowances' time.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> extra, wrapped;
    std::vector<std::pair<std::uint32_t, std::uint32_t>>* found_together = &extra;
    std::vector<double> gap_s(searched.size(), far), gap_f(searched.size(), far);
    // The searched grains are never settled (three partners or more): their cells are the active range's.
    const Grid& grid = active_cells_.grid;
    const int far_columns = static_cast<int>(std::ceil((2.0 * r_max + gap_reach) / grid.cell_x));
    const bool every = 2 * far_columns + 1 >= grid.nx;  // every pair of searched grains, each once
    // The positions copied in pass order, so that a window's pairs are one SIMD loop over a run
    // of them (try_run).
    std::vector<double> xs(searched.size()), ys(searched.size()), zs(searched.size()), rs(searched.size());
    for (std::size_t k = 0; k < searched.size(); ++k) {
      const std::uint32_t i = searched[k];
      xs[k] = x[i], ys[k] = y[i], zs[k] = z[i], rs[k] = radius[i];
    }
    std::vector<double> distance2(searched.size());
    // Grain k's pairs with the searched grains [m_begin, m_end): their distances in one SIMD
    // loop, then every pair at once in SIMD lanes with no branch: closer than flight_reach they
    // are listed together, and share no gap; nor do partners; the others' gaps lower G_s, or G_f
    // for two far grains. Each gap is the expression the pair-by-pair pass took, and a minimum is
    // the same in any order, so G_s and G_f are its bits; a gap beyond the window's reach changes
    // nothing after the cap below. Pair by pair, its branches on gaps that no predictor learns
    // had made the window's pass twice as slow (bench/JOURNAL.md).
    const auto try_run = [&](std::size_t k, std::size_t m_begin, std::size_t m_end) {
      const double xk = xs[k], yk = ys[k], zk = zs[k], rk = rs[k];
      const double *xm = xs.data(), *ym = ys.data(), *zm = zs.data(), *r = rs.data();
      const std::uint32_t* id = searched.data();
      const std::uint8_t* flying = in_flight.data();
      double *d2 = distance2.data(), *to_s = gap_s.data(), *to_f = gap_f.data();
#pragma omp simd
      for (std::size_t m = m_begin; m < m_end; ++m) {
        const double dx = minimum_image(xk - xm[m], Lx, inv_Lx), dy = yk - ym[m], dz = minimum_image(zk - zm[m], Lz, inv_Lz);
        d2[m] = std::fma(dz, dz, std::fma(dy, dy, dx * dx));
      }
      const bool far_k = flying[k];
      std::array<std::uint32_t, searched_partners> partner_of_k;
      for (std::uint8_t q = 0; q < searched_partners; ++q) partner_of_k[q] = q < known[k] ? partners_of[k][q] : ~0u;
      const auto is_partner = [&](std::uint32_t j) { return std::find(partner_of_k.begin(), partner_of_k.end(), j) != partner_of_k.end(); };
      double own_s = to_s[k], own_f = to_f[k];
      const auto together = [&](std::size_t m) {
        const double listed_reach = rk + r[m] + flight_reach;
        return d2[m] < listed_reach * listed_reach;
      };
      bool any_together = false;
      std::size_t m = m_begin;
#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
      __m512d own_sv = _mm512_set1_pd(own_s), own_fv = _mm512_set1_pd(own_f);
      const __m512d pk = _mm512_set1_pd(rk), reach = _mm512_set1_pd(flight_reach);
      __m256i partner_lanes[searched_partners];
      for (std::uint8_t q = 0; q < searched_partners; ++q) partner_lanes[q] = _mm256_set1_epi32(static_cast<int>(partner_of_k[q]));
      for (; m < m_end; m += simd::width) {
        const auto left = static_cast<__mmask8>(_bzhi_u32(0xffu, static_cast<std::uint32_t>(std::min<std::size_t>(m_end - m, simd::width))));
        const __m512d dd = _mm512_maskz_loadu_pd(left, d2 + m), rm = _mm512_maskz_loadu_pd(left, r + m);
        const __m512d listed_reach = _mm512_add_pd(_mm512_add_pd(pk, rm), reach);
        const __mmask8 near = _mm512_mask_cmp_pd_mask(left, dd, _mm512_mul_pd(listed_reach, listed_reach), _CMP_LT_OQ);
        const __m256i ids = _mm256_maskz_loadu_epi32(left, id + m);
        __mmask8 partner = 0;
        for (const __m256i& q : partner_lanes) partner = static_cast<__mmask8>(partner | _mm256_cmpeq_epi32_mask(ids, q));
        const __m128i fly = _mm_maskz_loadu_epi8(left, flying + m);
        const __mmask8 both_far = far_k ? static_cast<__mmask8>(_mm_test_epi8_mask(fly, fly)) : __mmask8{0};
        const __mmask8 counts = static_cast<__mmask8>(left & ~near & ~partner);
        const __mmask8 in_s = static_cast<__mmask8>(counts & ~both_far), in_f = static_cast<__mmask8>(counts & both_far);
        const __m512d gap = _mm512_sub_pd(_mm512_sub_pd(_mm512_maskz_sqrt_pd(left, dd), pk), rm);
        // std::min(g, gap): gap where gap < g, else g.
        const auto lower = [&](double* to, __mmask8 in) {
          const __m512d g = _mm512_maskz_loadu_pd(in, to + m);
          _mm512_mask_storeu_pd(to + m, _mm512_mask_cmp_pd_mask(in, gap, g, _CMP_LT_OQ), gap);
        };
        lower(to_s, in_s), lower(to_f, in_f);
        own_sv = _mm512_mask_blend_pd(_mm512_mask_cmp_pd_mask(in_s, gap, own_sv, _CMP_LT_OQ), own_sv, gap);
        own_fv = _mm512_mask_blend_pd(_mm512_mask_cmp_pd_mask(in_f, gap, own_fv, _CMP_LT_OQ), own_fv, gap);
        any_together |= near != 0;
      }
      alignas(64) double lanes_s[simd::width], lanes_f[simd::width];
      _mm512_store_pd(lanes_s, own_sv), _mm512_store_pd(lanes_f, own_fv);
      for (std::uint32_t l = 0; l < simd::width; ++l) own_s = std::min(own_s, lanes_s[l]), own_f = std::min(own_f, lanes_f[l]);
#endif
      for (; m < m_end; ++m) {
        const bool near = together(m), partner = is_partner(id[m]);
        any_together |= near;
        if (near || partner) continue;
        const double gap = std::sqrt(d2[m]) - rk - r[m];
        if (far_k && flying[m])
          to_f[m] = std::min(to_f[m], gap), own_f = std::min(own_f, gap);
        else
          to_s[m] = std::min(to_s[m], gap), own_s = std::min(own_s, gap);
      }
      to_s[k] = own_s, to_f[k] = own_f;
      if (!any_together) return;
      for (std::size_t j = m_begin; j < m_end; ++j)  // the few listed together
        if (together(j)) found_together->emplace_back(std::min(id[k], id[j]), std::max(id[k], id[j]));
    };
    std::vector<int> column(searched.size());
    for (std::size_t k = 0; k < searched.size(); ++k) column[k] = cells_[searched[k]].ix;
    for (std::size_t k = 0, window_end = 0, wrap_end = 0; k < searched.size(); ++k) {
      const int ix = column[k];
      window_end = std::max(window_end, k + 1);
      while (window_end < searched.size() && (every || column[window_end] <= ix + far_columns)) ++window_end;
      try_run(k, k + 1, window_end);
      if (!every && ix + far_columns >= grid.nx) {
        while (wrap_end < k && column[wrap_end] <= ix + far_columns - grid.nx) ++wrap_end;
        found_together = &wrapped;
        try_run(k, 0, std::min(wrap_end, k));
        found_together = &extra;
      }
    }
    if (!wrapped.empty()) {
      std::sort(wrapped.begin(), wrapped.end());
      const std::size_t window_pairs = extra.size();
      extra.insert(extra.end(), wrapped.begin(), wrapped.end());
      std::inplace_merge(extra.begin(), extra.begin() + static_cast<std::ptrdiff_t>(window_pairs), extra.end());
    }
    // Beyond the window: x apart by more than far_columns whole columns.
    if (!every)
      for (std::vector<double>* gaps : {&gap_s, &gap_f})
        for (double& g : *gaps) g = std::min(g, far_columns * grid.cell_x - 2.0 * r_max);
    // Within the skin they are listed already: at i, or at j for a pair across the periodic x
    // edge (the half stencil lists it at the grain of the last column, which may be the later).
    const auto listed_at = [&](std::uint32_t a, std::uint32_t b) {
      return std::find(partners.begin() + start[a], partners.begin() + start[a + 1], b) != partners.begin() + start[a + 1];
    };
    std::erase_if(extra, [&](const auto& p) { return listed_at(p.first, p.second) || listed_at(p.second, p.first); });
    // Each grain's allowance for its absolute displacement, and a far grain's for its
    // displacement less the far grains' common shift: the image room of a pair of two far grains
    // goes to the second, of any other pair to the first.
    std::vector<double> allowance(searched.size()), far_allowance(searched.size());
    const auto both_far = [&](std::uint32_t i, std::uint32_t j) { return slot[j] != ~0u && in_flight[slot[i]] && in_flight[slot[j]]; };
    for (std::size_t k = 0; k < searched.size(); ++k) {
      const std::uint32_t i = searched[k];
      allowance[k] = searched_allowance(grains, box, i, slot.data(), partners_of[k].data(), known[k], r_max, gap_s[k], classic_top);
      far_allowance[k] = 0.5 * gap_f[k];
      for (std::uint8_t p = 0; p < known[k]; ++p) {
        double& a = both_far(i, partners_of[k][p]) ? far_allowance[k] : allowance[k];
        a = std::min(a, image_room(i, partners_of[k][p]));
      }
    }
    for (const auto& [i, j] : extra) {
      std::vector<double>& a = both_far(i, j) ? far_allowance : allowance;
      const double room = image_room(i, j);
      a[slot[i]] = std::min(a[slot[i]], room), a[slot[j]] = std::min(a[slot[j]], room);
    }
    // Below skin/2 an allowance is raised to it, the classic rule's: every pair unlisted here is
    // a skin apart or more (two far grains flight_reach), so skin/2 and the other grain's half
    // of their gap still fit in it.
    for (std::size_t k = 0; k < searched.size(); ++k) {
      if (allowance[k] > 0.5 * skin_) allowance2[searched[k]] = allowance[k] * allowance[k];
      if (in_flight[k]) {
        const double b = std::max(far_allowance[k], 0.5 * skin_);
        far_grains.push_back(searched[k]), far_allowance2.push_back(b * b);
      }
    }
    add_pairs(extra);
    return;
  }
  for (std::uint32_t i : lonely) {
    const double xi = x[i], yi = y[i], zi = z[i], ri = radius[i];
    double gap = far;
#pragma omp simd reduction(min : gap)
    for (std::size_t j = 0; j < n; ++j) {
      const double dx = minimum_image(xi - x[j], Lx, inv_Lx), dy = yi - y[j], dz = minimum_image(zi - z[j], Lz, inv_Lz);
      const double g = std::sqrt(dx * dx + dy * dy + dz * dz) - ri - radius[j];
      gap = std::min(gap, j == i ? far : g);
    }
    // G_i >= skin for an unlisted grain. A settled grain unlisted with i is (skin + s)/2 >= s
    // away at least (settled_reach), so G_i / 2 + s/2 still fits in its gap.
    if (gap > skin_) allowance2[i] = 0.25 * gap * gap;
  }
}

NeighbourList::Shift NeighbourList::far_shift(const double* x, const double* y, const double* z) const {
  Shift s;
  for (const std::uint32_t i : far_grains) s.add(x[i] - x_ref[i], y[i] - y_ref[i], z[i] - z_ref[i]);
  return s;
}

double NeighbourList::largest_far_excess2(const double* x, const double* y, const double* z,
                                          const std::array<double, 3>& centre) const {
  double largest = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < far_grains.size(); ++k) {
    const std::uint32_t i = far_grains[k];
    const double dx = x[i] - x_ref[i] - centre[0], dy = y[i] - y_ref[i] - centre[1], dz = z[i] - z_ref[i] - centre[2];
    largest = std::max(largest, dx * dx + dy * dy + dz * dz - far_allowance2[k]);
  }
  return largest;
}

// Grain i's allowance from the cells of the last listing (set_allowances): the nearest gap to a
// grain it is not listed with, G_s to one whose gap is searched too (slot != ~0u), G_o to one with
// the classic skin/2, and a_i = min(G_s / 2, G_o - skin/2). Safe for every unlisted pair: two
// searched grains may move G_s,i / 2 + G_s,k / 2 <= their gap, a searched and a classic one
// G_o - skin/2 + skin/2 <= theirs; to a settled grain, allowed s/2 (settled_skin), the gap
// G_settled counts as G_settled - s/2. Against the bed (classic grains) a grain in flight is then
// allowed nearly its whole gap instead of half of it; as it climbed from the bed, the halves
// made a rebuild at every 1.5-fold of its height.
// G_s comes in as `gap_searched`, from the searched grains alone (set_allowances). For G_o the
// cells are searched shell by shell around i's (Chebyshev distance r in cells, each cell once
// across the periodic edges), until no classic grain outside the shells can lower a_i (its gap
// less skin/2 at least a_i), or until the nearest such grain's gap reaches `gap_reach` (it then
// counts as the gap: smaller than the true one, so still safe): a grain in flight far above the
// bed would otherwise scan much of the column for an allowance it seldom uses up. The distances
// are the brute force's.
double NeighbourList::searched_allowance(const Grains& grains, const Box& box, std::uint32_t i, const std::uint32_t* slot,
                                         const std::uint32_t* listed, std::size_t listed_count, double r_max,
                                         double gap_searched, double classic_top) const {
  const double *x = x_ref.data(), *y = y_ref.data(), *z = z_ref.data(), *radius = grains.radius.data();
  const double Lx = box.length, inv_Lx = box.inv_length(), Lz = box.width_periodic(), inv_Lz = box.inv_width_periodic();
  const double xi = x[i], yi = y[i], zi = z[i], ri = radius[i], half_skin = 0.5 * skin_, half_settled = 0.5 * settled_skin_;
  constexpr double far = std::numeric_limits<double>::infinity();
  // G_o so far, to the other classic grains and to the settled ones, which are allowed
  // settled_skin/2 each: a_i = min(G_s / 2, G_o - skin/2, G_settled - settled_skin/2).
  double gap_other = far, gap_settled = far;
  const auto seen = [&] { return std::min({0.5 * gap_searched, gap_other - half_skin, gap_settled - half_settled}); };
  // The classic grains of range r (each allowed `half`), shell by shell around cell c: on
  // return, no grain of r unseen can lower a_i below seen(), or `gap` holds a lower bound of the
  // unseen grains' gaps. `floor`: a lower bound of every classic grain's gap in r.
  const auto search_range = [&](const CellRange& r, const Grid::Cell& c, double& gap, double half, double floor) {
    const Grid& g = r.grid;
    const auto [ix, iy, iz] = c;
    // The offsets that reach each cell once: [-(n - 1) / 2, n / 2] across a periodic direction,
    // the grid's own rows in y.
    const int x_low = (g.nx - 1) / 2, x_high = g.nx / 2, z_low = (g.nz - 1) / 2, z_high = g.nz / 2;
    const int y_low = iy, y_high = g.ny - 1 - iy;
    // Beyond the shells' first `s` cells in a direction with cells left (see below).
    const auto reach_after = [&](int s) {
      double reach = far;
      if (s < x_low || s < x_high) reach = std::min(reach, s * g.cell_x);
      if (s < y_low || s < y_high) reach = std::min(reach, s * g.cell_y);
      if (s < z_low || s < z_high) reach = std::min(reach, s * g.cell_z);
      return reach;
    };
    // The shells' loop below as it goes with no classic grain found: if it stops (returns) at a
    // shell before which every classic grain is farther than `unseen` (the floor above it), a
    // grain found would have changed neither the stop nor the result (it would lower a_i to no
    // less than unseen - half, and the stop comes where seen() is at most that, or where `gap`
    // takes `unseen`): the same bits with no cell scanned. A grain in flight far above the bed's
    // top had scanned ~(2 gap_reach / cell)^2 columns of empty cells for it (bench/JOURNAL.md).
    for (int s = 0;; ++s) {
      const double reach = reach_after(s), unseen = reach - ri - r_max;
      if (reach == far || floor <= unseen) break;  // every cell to be seen, or a grain may be nearer: scan
      if (seen() <= unseen - half) return;
      if (unseen >= gap_reach) {
        gap = std::min(gap, unseen);
        return;
      }
    }
    // The nearest gap to the classic grains [j_begin, j_end) (not searched, not listed with i),
    // into `gap`: all of them at once in SIMD lanes, the distances as the brute force's, and a
    // minimum the same in any order. A grain at a time, with a branch on each that no predictor
    // learns, searched_allowance had taken twice as long (bench/JOURNAL.md).
    std::array<std::uint32_t, searched_partners> listed_with_i;
    for (std::uint8_t q = 0; q < searched_partners; ++q) listed_with_i[q] = q < listed_count ? listed[q] : ~0u;
    const auto nearest = [&](std::uint32_t j_begin, std::uint32_t j_end) {
      double best = gap;
      std::uint32_t j = j_begin;
#if defined(__AVX512F__)
      const __m512d pxi = _mm512_set1_pd(xi), pyi = _mm512_set1_pd(yi), pzi = _mm512_set1_pd(zi), pri = _mm512_set1_pd(ri);
      const __m512d period_x = _mm512_set1_pd(Lx), per_x = _mm512_set1_pd(inv_Lx), period_z = _mm512_set1_pd(Lz), per_z = _mm512_set1_pd(inv_Lz);
      const __m256i unsearched = _mm256_set1_epi32(-1);
      __m256i listed_lanes[searched_partners];
      for (std::uint8_t q = 0; q < searched_partners; ++q) listed_lanes[q] = _mm256_set1_epi32(static_cast<int>(listed_with_i[q]));
      __m512d lanes = _mm512_set1_pd(best);
      for (; j < j_end; j += simd::width) {
        const auto left = static_cast<__mmask8>(_bzhi_u32(0xffu, std::min<std::uint32_t>(j_end - j, simd::width)));
        const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        __mmask8 listed_j = 0;
        for (const __m256i& q : listed_lanes) listed_j = static_cast<__mmask8>(listed_j | _mm256_cmpeq_epi32_mask(index, q));
        const __mmask8 counts = static_cast<__mmask8>(
            _mm256_mask_cmpeq_epi32_mask(left, _mm256_maskz_loadu_epi32(left, slot + j), unsearched) & ~listed_j);
        const __m512d ex = _mm512_sub_pd(pxi, _mm512_maskz_loadu_pd(left, x + j));
        const __m512d ez = _mm512_sub_pd(pzi, _mm512_maskz_loadu_pd(left, z + j));
        const __m512d dx = _mm512_fnmadd_pd(period_x, _mm512_maskz_roundscale_pd(left, _mm512_mul_pd(ex, per_x), _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC), ex);
        const __m512d dz = _mm512_fnmadd_pd(period_z, _mm512_maskz_roundscale_pd(left, _mm512_mul_pd(ez, per_z), _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC), ez);
        const __m512d dy = _mm512_sub_pd(pyi, _mm512_maskz_loadu_pd(left, y + j));
        const __m512d d2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
        const __m512d gap_j = _mm512_sub_pd(_mm512_sub_pd(_mm512_maskz_sqrt_pd(counts, d2), pri), _mm512_maskz_loadu_pd(counts, radius + j));
        lanes = _mm512_mask_blend_pd(_mm512_mask_cmp_pd_mask(counts, gap_j, lanes, _CMP_LT_OQ), lanes, gap_j);
      }
      alignas(64) double lane[simd::width];
      _mm512_store_pd(lane, lanes);
      for (const double l : lane) best = std::min(best, l);
#endif
      for (; j < j_end; ++j) {
        if (slot[j] != ~0u || std::find(listed_with_i.begin(), listed_with_i.end(), j) != listed_with_i.end()) continue;  // searched: in gap_searched
        const double dxj = minimum_image(xi - x[j], Lx, inv_Lx), dyj = yi - y[j], dzj = minimum_image(zi - z[j], Lz, inv_Lz);
        best = std::min(best, std::sqrt(std::fma(dzj, dzj, std::fma(dyj, dyj, dxj * dxj))) - ri - radius[j]);
      }
      gap = best;
    };
    // The cells (dx, dy, dz_from..dz_to) around c, each once: the cells of one (jx, jy) are one
    // run of grains (z fastest), in one or two pieces across the periodic z edge.
    const auto scan = [&](int dx, int dy, int dz_from, int dz_to) {
      const int jx = ix + dx < 0 ? ix + dx + g.nx : ix + dx >= g.nx ? ix + dx - g.nx : ix + dx, jy = iy + dy;
      const auto cell_begin = [&](int jz) { return r.cell_start[g.index(jx, jy, jz)]; };
      const auto cell_end = [&](int jz) { return r.cell_start[g.index(jx, jy, jz) + 1]; };
      if (cell_begin(0) == cell_end(g.nz - 1)) return;  // most are empty high up
      const int low = iz + dz_from, high = iz + dz_to;
      if (high - low + 1 >= g.nz) {
        nearest(cell_begin(0), cell_end(g.nz - 1));
      } else if (low < 0) {
        nearest(cell_begin(low + g.nz), cell_end(g.nz - 1)), nearest(cell_begin(0), cell_end(high));
      } else if (high >= g.nz) {
        nearest(cell_begin(low), cell_end(g.nz - 1)), nearest(cell_begin(0), cell_end(high - g.nz));
      } else {
        nearest(cell_begin(low), cell_end(high));
      }
    };
    for (int s = 0;; ++s) {
      // Shell s: the cells whose largest offset is s.
      for (int dx = -std::min(s, x_low); dx <= std::min(s, x_high); ++dx)
        for (int dy = -std::min(s, y_low); dy <= std::min(s, y_high); ++dy) {
          const int dz_from = -std::min(s, z_low), dz_to = std::min(s, z_high);
          if (std::max(std::abs(dx), std::abs(dy)) == s) {
            scan(dx, dy, dz_from, dz_to);
          } else {
            if (dz_from == -s) scan(dx, dy, -s, -s);
            if (dz_to == s && s > 0) scan(dx, dy, s, s);
          }
        }
      // Every grain not yet seen lies beyond shell s in a direction with cells left, at least s
      // cells from c (a grain above or below r's cells, in its top or bottom row, only farther):
      // its gap is at least `unseen`, and a classic one could lower a_i to no less than
      // unseen - half.
      const double reach = reach_after(s), unseen = reach - ri - r_max;
      if (seen() <= unseen - half) return;
      if (unseen >= gap_reach) {  // the unseen grains count as at that gap: less than theirs, so still safe
        gap = std::min(gap, unseen);
        return;
      }
      if (reach == far) return;  // every cell seen
    }
  };
  // Every classic grain of the active range lies at or below classic_top.
  search_range(active_cells_, cells_[i], gap_other, half_skin, yi - classic_top - ri - r_max);
  // The settled bed, its grains all allowed settled_skin/2 (G_settled): a grain above its top grain
  // is at least its height above it away from every one, which stands for their gaps (less than
  // theirs, so safe). Scanned shell by shell instead, a grain a few D above the bed surface
  // searched many cells of the settled bed wholly below it: 16% of the step at theta = 0.44,
  // against 9% for the whole search before the settled bed (bench/JOURNAL.md).
  if (settled_ > 0) {
    const double above = yi - settled_top_ - ri - r_max;
    if (above > 0.0)
      gap_settled = std::min(gap_settled, above);
    else
      search_range(settled_cells_, settled_cells_.grid.cell_of(xi, yi, zi), gap_settled, half_settled, above);
  }
  return seen();
}

}  // namespace saltation
