// Per-grain columns of the models (Grains::add_column): a column's values travel with their
// grains wherever the core moves grains (the pair search's re-sorting, Grains::add), and a
// checkpoint brings them back bit for bit (in memory order; other files hold them in id order).
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "force_field.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5.hpp"
#include "simulation.hpp"
#include "support/gas.hpp"
#include "support/same_grains.hpp"
#include "support/temp_dir.hpp"
#include "support/threads.hpp"

namespace saltation {
namespace {

// A value that no other grain holds, with bits that a careless copy would lose (a subnormal, a
// negative zero): the column of grain `id`.
double tracer_of(std::uint32_t id) {
  if (id == 3) return -0.0;
  if (id == 5) return std::numeric_limits<double>::denorm_min() * 7.0;
  return std::sqrt(2.0) * id + 1.0 / 3.0;
}
double hop_of(std::uint32_t id) { return -1.0 / (1.0 + id); }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A dense 3D gas of 400 grains (support/gas.hpp), fast enough for many pair-list builds, each
// re-sorting the grains by cell.
test::DenseGas gas(std::uint64_t seed) { return test::dense_gas(seed); }

// Grain `id`'s values in every column of `g` are f(id): checks that none was left behind.
void expect_columns_of_their_grains(const Grains& g, std::size_t tracer, std::size_t hop, const std::string& what) {
  ASSERT_EQ(g.column(tracer).size(), g.size()) << what;
  ASSERT_EQ(g.column(hop).size(), g.size()) << what;
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double t = tracer_of(g.id[i]), h = hop_of(g.id[i]);
    wrong += std::memcmp(&g.column(tracer)[i], &t, sizeof t) != 0 || g.column(hop)[i] != h;
  }
  EXPECT_EQ(wrong, 0u) << what << ": grains whose column values are another grain's";
}

TEST(GrainColumns, AddedColumnsHoldEveryGrainAndNewGrainsTakeTheInitialValue) {
  Grains g;
  g.add(1.0, 0, 1, 0), g.add(1.0, 2, 1, 0);
  const std::size_t chi = g.add_column("chi_x", 0.25);
  EXPECT_EQ(g.column(chi), (std::vector<double>{0.25, 0.25}));
  g.column(chi)[1] = 7.0;
  g.add(1.0, 4, 1, 0);
  EXPECT_EQ(g.column(chi), (std::vector<double>{0.25, 7.0, 0.25}));
  const std::size_t peak = g.add_column("hop_peak_height");
  EXPECT_EQ(g.ensure_column("hop_peak_height", 9.0), peak) << "a column held is found, not added";
  EXPECT_EQ(g.column(peak), (std::vector<double>(3, 0.0)));
  EXPECT_EQ(g.column(peak), (std::vector<double>(3, 0.0)));
  EXPECT_EQ(g.column_index("chi_x"), chi);
  EXPECT_EQ(g.column_index("hop_peak_height"), peak);
  EXPECT_TRUE(g.has_column("chi_x"));
  EXPECT_FALSE(g.has_column("chi_y"));
  EXPECT_THROW(g.column_index("chi_y"), std::out_of_range);
  EXPECT_THROW(g.add_column("chi_x"), std::invalid_argument) << "a name taken";
  EXPECT_THROW(g.add_column("chi x"), std::invalid_argument) << "not a word: it names a dataset in files";
  EXPECT_THROW(g.add_column(""), std::invalid_argument);
  g.permute({2, 0, 1});
  EXPECT_EQ(g.column(chi), (std::vector<double>{0.25, 0.25, 7.0}));
  EXPECT_EQ(g.id, (std::vector<std::uint32_t>{2, 0, 1}));
}

// Through many pair-list builds, each re-sorting the grains in memory, every grain keeps its
// values: one column added before the simulation, one after (as a model added later would), on
// one thread and on two.
TEST(GrainColumns, AColumnFollowsItsGrainThroughThePairSearchesResorting) {
  const test::SplitAmongThreads split;
  for (int threads = 1; threads <= 2; ++threads) {
    omp_set_num_threads(threads);
    test::DenseGas d = gas(3);
    const std::size_t tracer = d.start.add_column("tracer");
    for (std::size_t i = 0; i < d.start.size(); ++i) d.start.column(tracer)[i] = tracer_of(d.start.id[i]);
    Simulation sim(d.setup, d.start);
    Grains& g = sim.grains();
    const std::size_t hop = g.add_column("hop");
    for (std::size_t i = 0; i < g.size(); ++i) g.column(hop)[i] = hop_of(g.id[i]);
    const std::uint64_t builds = sim.neighbours().builds();
    sim.run(400);
    for (int s = 0; s < 100; ++s) sim.step();
    const std::string what = std::to_string(threads) + " thread(s)";
    EXPECT_GT(sim.neighbours().builds(), builds + 5) << what << ": too few rebuilds to prove anything";
    std::size_t moved = 0;
    for (std::size_t i = 0; i < g.size(); ++i) moved += g.id[i] != d.start.id[i];
    EXPECT_GT(moved, g.size() / 2) << what << ": the re-sorting barely moved the grains";
    expect_columns_of_their_grains(g, tracer, hop, what);
  }
}

// A simulation's state with columns, through a checkpoint file and into another simulation of
// the same scene: the columns come back bit for bit in memory order, and both runs then go on
// to the same state. State and restore alone do the same; a state with other columns is refused.
TEST(GrainColumns, ACheckpointRoundTripRestoresTheColumnsBitForBit) {
  test::TempDir tmp("grain-columns");
  const test::DenseGas d = gas(4);
  const auto with_columns = [&](Grains g) {
    const std::size_t tracer = g.add_column("tracer", -2.5), hop = g.add_column("hop");
    for (std::size_t i = 0; i < g.size(); ++i) g.column(tracer)[i] = tracer_of(g.id[i]), g.column(hop)[i] = hop_of(g.id[i]);
    return g;
  };
  Simulation a(d.setup, with_columns(d.start));
  a.run(300);
  {
    Checkpoint c;
    c.state = a.state();
    write_checkpoint(tmp / "checkpoint.h5", c);
  }
  const Checkpoint back = read_checkpoint(tmp / "checkpoint.h5");
  const Grains& stored = back.state.grains;
  ASSERT_EQ(stored.columns().size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(stored.columns()[k].name, a.grains().columns()[k].name);
    EXPECT_EQ(stored.columns()[k].initial, a.grains().columns()[k].initial);
    EXPECT_TRUE(same_bits(stored.column(k), a.grains().column(k))) << "column " << k;
  }
  Simulation b(d.setup, with_columns(d.start)), c(d.setup, with_columns(d.start));
  b.restore(back.state);
  c.restore(a.state());
  for (Simulation* s : {&a, &b, &c}) s->run(300);
  for (const Simulation* s : {&b, &c}) {
    const std::string what = s == &b ? "resumed from the file" : "restored in memory";
    test::expect_same_grains(a.grains(), s->grains(), what, true);
    for (std::size_t k = 0; k < 2; ++k) EXPECT_TRUE(same_bits(a.grains().column(k), s->grains().column(k))) << what;
    expect_columns_of_their_grains(s->grains(), 0, 1, what);
  }
  Simulation without(d.setup, d.start);
  EXPECT_THROW(without.restore(a.state()), std::invalid_argument) << "a model's columns are missing from the scene";
}

// A field with memory per grain, as a turbulence tracer will be: it pushes each grain along x by
// a force that follows the grain's own column, which it advances every step. Its column joins
// the grains with the field (ForceField::add_columns).
class DriftingPush : public ForceField {
 public:
  std::string name() const override { return "drifting push"; }
  void add_columns(Grains& g) override {
    const bool fresh = !g.has_column("push");  // a resumed run's grains hold it already
    push_ = g.ensure_column("push");
    if (fresh)
      for (std::size_t i = 0; i < g.size(); ++i) g.column(push_)[i] = 0.01 * std::sin(static_cast<double>(g.id[i]));
  }
  void add_forces(Grains& g, const Box&, double) override {
    std::vector<double>& push = g.column(push_);
    for (std::size_t i = 0; i < g.size(); ++i) g.fx[i] += g.mass[i] * push[i], push[i] = 0.999 * push[i] + 1e-4 * g.vy[i];
  }

 private:
  std::size_t push_ = 0;
};

// A run with such a field, stopped and resumed through a checkpoint file into a simulation built
// as the scene runner builds one (from the checkpoint's grains, the field added, then the state
// restored), is the run that never stopped, column included.
TEST(GrainColumns, AFieldsColumnsResumeWithItsRun) {
  test::TempDir tmp("grain-columns-field");
  const test::DenseGas d = gas(6);
  Simulation whole(d.setup, d.start);
  whole.add_field(std::make_unique<DriftingPush>());
  ASSERT_TRUE(whole.grains().has_column("push"));
  whole.run(200);
  {
    Checkpoint c;
    c.state = whole.state();
    write_checkpoint(tmp / "checkpoint.h5", c);
  }
  const Checkpoint back = read_checkpoint(tmp / "checkpoint.h5");
  Simulation resumed(d.setup, back.state.grains);
  resumed.add_field(std::make_unique<DriftingPush>());
  resumed.restore(back.state);
  whole.run(200), resumed.run(200);
  test::expect_same_grains(whole.grains(), resumed.grains(), "resumed", true);
  const std::size_t push = whole.grains().column_index("push");
  EXPECT_TRUE(same_bits(whole.grains().column(push), resumed.grains().column(push)));
}

// Beds and snapshots list the grains in id order, and their columns in the same order.
TEST(GrainColumns, OtherFilesHoldTheColumnsInIdOrder) {
  test::TempDir tmp("grain-columns-id-order");
  const test::DenseGas d = gas(5);
  Grains start = d.start;
  const std::size_t tracer = start.add_column("tracer"), hop = start.add_column("hop");
  for (std::size_t i = 0; i < start.size(); ++i) start.column(tracer)[i] = tracer_of(start.id[i]), start.column(hop)[i] = hop_of(start.id[i]);
  Simulation sim(d.setup, start);  // sorts the grains by cell
  {
    auto f = h5::create_file(tmp / "grains.h5");
    write_grains(f.id(), sim.grains(), /*memory_order=*/false);
  }
  auto f = h5::open_file(tmp / "grains.h5");
  const Grains read = read_grains(f.id());
  for (std::size_t k = 0; k < read.size(); ++k) ASSERT_EQ(read.id[k], k);
  expect_columns_of_their_grains(read, tracer, hop, "a file in id order");
}

}  // namespace
}  // namespace saltation
