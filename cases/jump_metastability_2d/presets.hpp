// Presets of jump_metastability_2d: sizes of one case, from a quick CI check to the thesis' scale.
// What each costs and how far it is from the converged answer: README.md, "speed-accuracy trade".
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace saltation::cases {

struct JumpPreset {
  std::string name;
  std::size_t grains = 500;          // thesis: 500 (and 1000 for fig. 4.3)
  double tau_c = 0.05;               // contact time / sqrt(D/g)
  double steps_per_contact = 50;     // dt = t_c / n_c
  double duration_s = 10;            // per flux run
  double transient_s = 3;            // dropped before averaging the saturated flux
  std::vector<double> sweep;         // theta of the flux sweep (fig. 4.5)
  std::vector<double> series;        // theta whose q~(t) is drawn (fig. 4.2)
  std::vector<double> grain_check;   // theta run again with twice the grains (fig. 4.3)
  std::vector<double> bed_height_check;  // theta run again with the other h0 rule (the thesis' by default)
  // The metastable runs sit below the jump, at these fractions of this model's theta_c as the
  // sweep brackets it (the runs are planned once the sweep is done): the thesis puts them below
  // its own theta_c, and this model's jump lies elsewhere (README), so fixed theta would miss it.
  std::vector<double> perturbed_of_theta_c;  // run with perturbations, and without (fig. 4.6)
  double perturbed_duration_s = 10;
  std::vector<double> settling_of_theta_c;   // settling times (fig. 4.7)
  std::size_t settling_seeds = 4;    // thesis: 60
  double settling_limit_s = 10;      // a run that has not stopped by then counts as censored
};

inline JumpPreset jump_preset(const std::string& name) {
  JumpPreset p;
  p.name = name;
  if (name == "ci") {
    // A few minutes on two cores: the jump (flux off below, on above), a coarse fit, one
    // perturbed theta and a small settling ensemble. Short runs: statistical errors ~10-20%.
    p.duration_s = 4, p.transient_s = 1.5;
    // The sweep brackets this model's jump (theta ~ 0.04, README) within 0.01, and reaches below
    // the thesis' range, where the perturbed and settling runs sit, as the thesis' do.
    p.sweep = {0.02, 0.03, 0.04, 0.05, 0.07, 0.10, 0.14, 0.20};
    p.series = {0.03, 0.05, 0.07, 0.10};
    p.grain_check = {};
    p.bed_height_check = {0.10, 0.20};
    p.perturbed_of_theta_c = {0.5, 0.8}, p.perturbed_duration_s = 4;
    p.settling_of_theta_c = {0.5, 0.65}, p.settling_seeds = 3, p.settling_limit_s = 4;
  } else if (name == "paper") {
    // The figures of ch. 4.1 with errors of a few percent. tau_c = 0.02: the flux is within 3% of
    // the stiff limit there, 12-16% below it at 0.05 (README, "Speed-accuracy trade").
    p.tau_c = 0.02;
    p.duration_s = 15, p.transient_s = 4;
    // The low end keeps the jump of the normal-only dashpot (~0.011, --normal-dashpot) in range;
    // 0.035-0.055 resolve this one (~0.04).
    p.sweep = {0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.07, 0.08, 0.10, 0.14, 0.20, 0.26, 0.32};
    p.series = {0.03, 0.05, 0.07, 0.10};
    p.grain_check = {0.07, 0.32};
    p.bed_height_check = {0.07, 0.14, 0.32};
    p.perturbed_of_theta_c = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9}, p.perturbed_duration_s = 15;
    p.settling_of_theta_c = {0.5, 0.65, 0.8, 0.9}, p.settling_seeds = 10, p.settling_limit_s = 30;
  } else if (name == "thesis") {
    // The thesis' own scale: 60 runs per settling point (fig. 4.7), long flux runs.
    p.tau_c = 0.02;
    p.duration_s = 40, p.transient_s = 5;
    p.sweep = {0.005, 0.01, 0.015, 0.02, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.07, 0.10, 0.14, 0.20, 0.26, 0.32, 0.44};
    p.series = {0.03, 0.05, 0.07, 0.10};
    p.grain_check = {0.07, 0.32};
    p.bed_height_check = {0.07, 0.14, 0.32};
    p.perturbed_of_theta_c = {0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95}, p.perturbed_duration_s = 30;
    p.settling_of_theta_c = {0.5, 0.6, 0.7, 0.8, 0.9}, p.settling_seeds = 60, p.settling_limit_s = 60;
  } else {
    throw std::invalid_argument("PRESET = " + name + " is not a preset of jump_metastability_2d (ci, paper, thesis)");
  }
  return p;
}

}  // namespace saltation::cases
