// Bed preparation (bed.hpp): a poured and settled bed has the packing fraction of a random close
// packing of frictionless grains, and a settled bed is stored and reused bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "bed.hpp"
#include "io/hdf5.hpp"
#include "support/damage.hpp"
#include "support/same_grains.hpp"
#include "support/temp_dir.hpp"

namespace saltation {
namespace {

BedRecipe recipe(int dimension, double length, double layers, std::uint64_t seed) {
  BedRecipe r;
  Box& b = r.setup.box;
  b.dimension = dimension;
  b.length = length;
  b.width = dimension == 3 ? length : 1.3;
  b.height = 60.0;
  r.setup.contact.contact_time = 0.05;
  r.setup.contact.restitution_bed = r.setup.contact.restitution_midair = 0.7;
  r.setup.contact.restitution_wall = 0.5;
  r.grains = BedRecipe::grains_for_layers(b, layers);
  r.seed = seed;
  return r;
}

// The bulk of the bed: three diameters above the wall (whose flat surface orders the first
// layers) up to three below the highest centre (the rough free surface).
double bulk_packing_fraction(const Grains& g, const Box& box, double& low, double& high) {
  const double top = *std::max_element(g.y.begin(), g.y.end());
  low = 3.0, high = top - 3.0;
  return packing_fraction(g, box, low, high);
}

// Settles the recipe's bed and checks its bulk packing fraction against [low_phi, high_phi].
void expect_bulk_packing(const BedRecipe& r, std::size_t grains, double min_bulk_D, double low_phi, double high_phi) {
  SettleReport report;
  const Grains g = settle_bed(r, report);
  ASSERT_EQ(g.size(), grains);
  ASSERT_LT(report.kinetic_energy_per_grain, r.kinetic_energy);
  for (std::size_t i = 0; i < g.size() && r.setup.box.dimension == 2; ++i)
    ASSERT_EQ(g.z[i], 0.0) << "a 2D grain left the plane";
  double low, high;
  const double phi = bulk_packing_fraction(g, r.setup.box, low, high);
  ASSERT_GT(high - low, min_bulk_D) << "the bed is too thin to have a bulk";
  EXPECT_GE(phi, low_phi) << "packing fraction in y = [" << low << ", " << high << ")";
  EXPECT_LE(phi, high_phi) << "packing fraction in y = [" << low << ", " << high << ")";
  ::testing::Test::RecordProperty("packing_fraction", std::to_string(phi));
}

// 3D, 8 x 8 D, 12 layers (768 grains). Frictionless spheres come to rest at random close packing:
// phi_J = 0.64 for equal spheres (O'Hern et al. 2003; Scott & Kilgour 1969), raised to about
// 0.65-0.66 by a 15% Gaussian spread of diameters (small grains fill the gaps; Farr & Groot 2009,
// Desmond & Weeks 2014), and by about 3 xi / D ~ 0.005 by the soft overlaps under the bed's own
// weight (xi ~ a few g/k = 0.002 D at tau_c = 0.05). Counting grains by their centres in a slab
// ~4.5 D thick of an 8 x 8 D bed (~300 grains) cuts through layers at both faces: +-0.01.
// Accepted: 0.61 to 0.68. Below, the bed would be looser than any packing frictionless grains can
// hold up (random loose packings need friction); above, it would be ordering towards FCC (0.74)
// or overlapping more than its stiffness allows.
TEST(Bed, PackingFractionIsRandomClosePacking3D) { expect_bulk_packing(recipe(3, 8.0, 12.0, 1), 768, 3.0, 0.61, 0.68); }

// 2D, 40 D long, 15 layers (600 grains): spheres in the plane, so the packing fraction is the
// great circles' area over the slab's area. Disks jam at phi_J = 0.84 (bidisperse, O'Hern et al.
// 2003; polydisperse disks about the same); disks order more readily than spheres, and settling
// under gravity gives patches of hexagonal order (0.907 for equal disks), pushing the value up by
// a couple of hundredths; soft overlaps add ~2 xi / D = 0.004. The slab holds ~350 grains: +-0.01.
// Accepted: 0.82 to 0.88 (a monodisperse bed, i.e. the diameter spread lost, would crystallise
// towards 0.9).
TEST(Bed, PackingFractionIsRandomClosePacking2D) { expect_bulk_packing(recipe(2, 40.0, 15.0, 1), 600, 4.0, 0.82, 0.88); }

// packing_fraction's definition on a configuration whose answer is known: a square lattice of
// unit grains one diameter apart fills pi/4 of the plane in 2D (great circles) and pi/6 of space
// in 3D; exact up to round-off of the sum.
TEST(Bed, PackingFractionOfALattice) {
  for (int dim : {2, 3}) {
    Box box;
    box.dimension = dim;
    box.length = 10.0, box.width = dim == 3 ? 10.0 : 1.3;
    Grains g;
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j)
        for (int k = 0; k < (dim == 3 ? 10 : 1); ++k) g.add(1.0, i + 0.5, j + 0.5, dim == 3 ? k + 0.5 : 0.0);
    const double expected = dim == 3 ? M_PI / 6.0 : M_PI / 4.0;
    EXPECT_NEAR(packing_fraction(g, box, 2.0, 7.0), expected, 1e-12) << dim << "D";
  }
}

// A settled bed lies inside the box: x in [0, L), z in [0, W) in 3D (z = 0 in 2D), centres above
// the wall, as initial_grains requires of every scene's grains. (The pair search wraps periodic
// coordinates only at its rebuilds, so a bed taken straight from the simulation can have a grain
// just past x = L: about one bed in five did, for small beds like these, before bed.cpp wrapped
// them; 2D seed 1 and 3D seeds 9 to 12 were such beds.)
TEST(Bed, SettledBedLiesInsideTheBox) {
  for (int dim : {2, 3})
    for (std::uint64_t seed = dim == 2 ? 1 : 9, last = seed + 3; seed <= last; ++seed) {
      BedRecipe r = recipe(dim, dim == 2 ? 20.0 : 8.0, 3.0, seed);
      r.setup.box.height = 30.0;
      SettleReport report;
      const Grains g = settle_bed(r, report);
      const Box& b = r.setup.box;
      for (std::size_t i = 0; i < g.size(); ++i) {
        ASSERT_TRUE(g.x[i] >= 0.0 && g.x[i] < b.length) << dim << "D seed " << seed << ": grain " << g.id[i] << " at x = " << g.x[i];
        ASSERT_TRUE(dim == 2 ? g.z[i] == 0.0 : g.z[i] >= 0.0 && g.z[i] < b.width)
            << dim << "D seed " << seed << ": grain " << g.id[i] << " at z = " << g.z[i];
        ASSERT_GT(g.y[i], 0.0);
      }
    }
}

// settled_bed keeps the bed in the store under a name derived from the recipe and the build: the
// second call reads it (from_store) and hands back exactly the grains of the first; a different
// recipe does not pick it up.
TEST(Bed, StoreReusesTheSettledBed) {
  test::TempDir store("bed-store");
  const BedRecipe r = recipe(2, 20.0, 5.0, 3);
  SettleReport first, second, other;
  const Grains a = settled_bed(r, {store.path()}, first);
  EXPECT_FALSE(first.from_store);
  ASSERT_EQ(std::distance(std::filesystem::directory_iterator(store.path()), {}), 1) << "one bed file in the store";
  const Grains b = settled_bed(r, {store.path()}, second);
  EXPECT_TRUE(second.from_store);
  EXPECT_EQ(second.time, first.time);
  ASSERT_EQ(a.size(), r.grains);
  ASSERT_EQ(b.size(), a.size());
  // Bit for bit, grain by grain (both are in id order).
  test::expect_same_grains(a, b, "stored bed");

  BedRecipe changed = r;
  changed.seed = 4;
  const Grains c = settled_bed(changed, {store.path()}, other);
  EXPECT_FALSE(other.from_store);
  EXPECT_NE(c.x, a.x);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(store.path()), {}), 2);
}

std::ptrdiff_t files_in(const std::filesystem::path& directory) {
  return std::distance(std::filesystem::directory_iterator(directory), {});
}

// A bed records the physics fingerprint of the build that settled it, and a build reuses only its
// own: another build's bed of the same recipe (marked here by one grain moved, so that a bed read
// from it shows) is not reused but kept, this build settles its own beside it and reuses that one
// the next time, and the log says which it did. A bed from before beds recorded their build is no
// build's. With any_build the store's first bed of the recipe is reused, whichever build settled
// it, and nothing is settled.
TEST(Bed, StoreReusesOnlyABedOfThisBuildUnlessAnyBuildIsAllowed) {
  namespace fs = std::filesystem;
  test::TempDir store("bed-store-builds");
  const BedRecipe r = recipe(2, 20.0, 5.0, 3);
  const BedStore older{.directory = store.path(), .build = "00000000000000aa"};
  const BedStore newer{.directory = store.path(), .build = "00000000000000bb"};
  SettleReport settled, read;
  const Grains unmarked = settled_bed(r, older, settled);
  ASSERT_FALSE(settled.from_store);
  const fs::path older_file = settled.file;
  EXPECT_TRUE(older_file.filename().string().ends_with("-00000000000000aa.h5")) << older_file;
  // Grain 0 moved by half a diameter, inside the box.
  const double marked_x = unmarked.x[0] + (unmarked.x[0] < 0.5 * r.setup.box.length ? 0.5 : -0.5);
  // The mark leaves the file's time, when it was settled, as it was (the store's order, bed.hpp).
  const auto settled_at = fs::last_write_time(older_file);
  test::set_value(older_file, "x", 0, marked_x);
  fs::last_write_time(older_file, settled_at);
  const Grains marked = settled_bed(r, older, read);
  ASSERT_TRUE(read.from_store);
  ASSERT_EQ(marked.x[0], marked_x) << "the older build reads its own bed, mark included";

  SettleReport fresh;
  const Grains own = settled_bed(r, newer, fresh);
  EXPECT_FALSE(fresh.from_store) << "another build's bed is not reused";
  EXPECT_EQ(own.x[0], unmarked.x[0]) << "settled afresh: the same code settles the same bed, without the mark";
  EXPECT_EQ(fresh.physics, newer.build);
  EXPECT_EQ(fresh.other_physics, std::vector<std::string>{older.build});
  EXPECT_NE(fresh.file, older_file);
  EXPECT_TRUE(fs::exists(older_file)) << "the other build's bed is kept beside this build's";
  EXPECT_EQ(files_in(store.path()), 2);
  const std::string log = describe(fresh, newer);
  EXPECT_NE(log.find("settled afresh into " + fresh.file.string()), std::string::npos) << log;
  EXPECT_NE(log.find("(the store's bed of this recipe is of physics 00000000000000aa, this build is 00000000000000bb)"),
            std::string::npos) << log;

  SettleReport again;
  const Grains own_again = settled_bed(r, newer, again);
  EXPECT_TRUE(again.from_store) << "a build reuses its own bed";
  EXPECT_EQ(again.physics, newer.build);
  EXPECT_EQ(again.file, fresh.file);
  test::expect_same_grains(own, own_again, "this build's bed, reused");
  EXPECT_EQ(describe(again, newer), "reused from " + fresh.file.string());

  // Any build's bed: the first settled (the older build's, marked), read, not settled.
  const BedStore any{.directory = store.path(), .build = "00000000000000cc", .any_build = true};
  SettleReport reused;
  const Grains g = settled_bed(r, any, reused);
  EXPECT_TRUE(reused.from_store);
  EXPECT_EQ(reused.physics, older.build);
  test::expect_same_grains(g, marked, "the first bed of the recipe, of another build");
  EXPECT_EQ(files_in(store.path()), 2) << "nothing settled";
  EXPECT_NE(describe(reused, any).find("of physics 00000000000000aa (this build is 00000000000000cc; any build's bed allowed)"),
            std::string::npos) << describe(reused, any);

  // A bed from before beds recorded their build: named by its recipe alone, no `physics`.
  std::string legacy_name = older_file.filename().string();
  legacy_name.erase(legacy_name.find("-00000000000000aa"), 17);
  const fs::path legacy = store.path() / legacy_name;
  fs::rename(older_file, legacy);
  {
    h5::Handle f(H5Fopen(legacy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(H5Adelete(f.id(), "physics"), 0);
  }
  fs::last_write_time(legacy, settled_at);
  const BedStore another{.directory = store.path(), .build = "00000000000000dd"};
  SettleReport beside_legacy;
  settled_bed(r, another, beside_legacy);
  EXPECT_FALSE(beside_legacy.from_store) << "a bed of no recorded build is not this build's";
  EXPECT_EQ(beside_legacy.other_physics, (std::vector<std::string>{"", newer.build})) << "the first settled first";
  EXPECT_NE(describe(beside_legacy, another).find("of a physics not recorded"), std::string::npos);
  SettleReport legacy_reused;
  const BedStore any_of_legacy{.directory = store.path(), .build = "00000000000000dd", .any_build = true};
  test::expect_same_grains(settled_bed(r, any_of_legacy, legacy_reused), marked, "the recipe's first bed, of no build");
  EXPECT_EQ(legacy_reused.physics, "");

  EXPECT_THROW(settled_bed(r, BedStore{.directory = store.path(), .build = "../x"}, read), std::invalid_argument);
}

}  // namespace
}  // namespace saltation
