// Bed preparation (bed.hpp): a poured and settled bed has the packing fraction of a random close
// packing of frictionless grains, and a settled bed is stored and reused bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "bed.hpp"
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

// settled_bed keeps the bed in the store under a name derived from the recipe: the second call
// reads it (from_store) and hands back exactly the grains of the first; a different recipe does
// not pick it up.
TEST(Bed, StoreReusesTheSettledBed) {
  test::TempDir store("bed-store");
  const BedRecipe r = recipe(2, 20.0, 5.0, 3);
  SettleReport first, second, other;
  const Grains a = settled_bed(r, store.path(), first);
  EXPECT_FALSE(first.from_store);
  ASSERT_EQ(std::distance(std::filesystem::directory_iterator(store.path()), {}), 1) << "one bed file in the store";
  const Grains b = settled_bed(r, store.path(), second);
  EXPECT_TRUE(second.from_store);
  EXPECT_EQ(second.time, first.time);
  ASSERT_EQ(a.size(), r.grains);
  ASSERT_EQ(b.size(), a.size());
  // Bit for bit, grain by grain (both are in id order).
  test::expect_same_grains(a, b, "stored bed");

  BedRecipe changed = r;
  changed.seed = 4;
  const Grains c = settled_bed(changed, store.path(), other);
  EXPECT_FALSE(other.from_store);
  EXPECT_NE(c.x, a.x);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(store.path()), {}), 2);
}

}  // namespace
}  // namespace saltation
