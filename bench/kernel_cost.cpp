// kernel_cost: the pair-force kernel alone, on a frozen bed. The list, the records and the
// kernel's work are the same in every sweep (nothing moves), so two builds of the kernel compare
// on identical work, free of the rest of the step and of the list builds. A sweep is what one
// thread does in a step: every block's pairs, each block closed with its incoming forces.
// It prints the best of five rounds, in ns per table entry (padding included) and per grain, and
// a sum of the forces that stays the same as long as the kernel's bits do.
// --classes off|midair times the kernel under ch. 7's class rule (contact/restitution_classes.hpp)
// with the bed height at the bed's median centre, so that half of the listed pairs are mid-air
// pairs: "off" (they pass through each other) and "midair" (e = 0.9) against the uniform law on
// the same list, so that what the rule costs is the difference (bench/off_costs_nothing.sh).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <vector>

#include "contact/pair_forces.hpp"
#include "contact/restitution_classes.hpp"
#include "io/grain_file.hpp"
#include "neighbour_list.hpp"

using namespace saltation;

int main(int argc, char** argv) {
  CLI::App app{"kernel_cost: ns per pair entry of the pair-force kernel on a frozen bed"};
  std::string grain_file = "bench/beds/bed3d_4500.txt";
  int sweeps = 2000;
  app.add_option("--grains", grain_file, "grain file (diameter x y z per line, '# box:' header)");
  app.add_option("--sweeps", sweeps, "kernel sweeps per round")->check(CLI::Range(1, 10000000));
  std::string classes = "uniform";
  app.add_option("--classes", classes, "the contact rule: uniform (one law), off (mid-air pairs pass through), midair (their own e)")
      ->check(CLI::IsMember({"uniform", "off", "midair"}));
  CLI11_PARSE(app, argc, argv);
  GrainFile bed;
  try {
    bed = read_grain_file(grain_file);
  } catch (const std::exception& e) {
    std::cerr << "kernel_cost: error: " << e.what() << "\n";
    return 2;
  }
  Grains& g = bed.grains;
  NeighbourList list(0.1);  // the skin of bench_bed
  list.build(g, bed.box);
  PairForces forces;
  prepare_pair_forces(g, list, forces);
  forces.records.resize(g.size());
  pack_records(g, forces.records, 0, g.size());
  // The bench bed's contact law (bench_bed.cpp): t_c = 0.05, e = 0.7.
  const SpringDashpot law = SpringDashpot::from_contact_time(0.05, 0.7);
  std::vector<double> heights(g.y.begin(), g.y.end());
  std::nth_element(heights.begin(), heights.begin() + long(heights.size() / 2), heights.end());
  const double median_y = heights[heights.size() / 2];
  const auto close_block = [&](std::size_t b) {
    const std::size_t begin = b * work_block;
    subtract_incoming_pair_forces(list, forces, begin, std::min(g.size(), begin + work_block));
  };
  ContactTally tally;
  double best = 1e300;
  const auto time_rule = [&](const auto& rule) {
    for (int round = 0; round < 5; ++round) {
      const auto start = std::chrono::steady_clock::now();
      for (int s = 0; s < sweeps; ++s)
        tally = pair_forces_of_blocks<false>(list, bed.box, rule, forces, 0, g.size(), close_block);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  };
  if (classes == "uniform") time_rule(UniformContact{law});
  else time_rule(BedOrMidairContact{law, classes == "off" ? SpringDashpot::pass_through() : SpringDashpot::from_contact_time(0.05, 0.9), median_y});
  double force_sum = 0.0;  // weighted, so that a force moved between grains changes it
  for (std::size_t i = 0; i < g.size(); ++i)
    force_sum += (1.0 + 1e-3 * static_cast<double>(i)) * (forces.sums[i].v[0] + 2.0 * forces.sums[i].v[1] + 3.0 * forces.sums[i].v[2]);
  std::printf("classes: %s\n", classes.c_str());
  std::printf("grains: %zu  pairs: %zu  table entries: %zu  contacts: %zu  force sum: %.17g\n", g.size(),
              list.pair_count(), list.first.size(), tally.contacts, force_sum);
  const double per_sweep = best / sweeps;
  std::printf("ns per entry: %.3f  ns per grain: %.3f\n", 1e9 * per_sweep / static_cast<double>(list.first.size()),
              1e9 * per_sweep / static_cast<double>(g.size()));
  return 0;
}
