#include "turbulence_field.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "../threads.hpp"

namespace saltation {

namespace {
constexpr double state_tag = 20261221.0;  // marks a turbulence state; bump when the layout changes
// Counter word 3: which draw of a step (the steps' own, or the initial state's two).
constexpr std::uint64_t stream_step = 0, stream_initial_a = 1, stream_initial_b = 2;
const char* const column_names[7] = {"turbulence_chi", "turbulence_ux", "turbulence_uy", "turbulence_uz",
                                     "turbulence_ax",  "turbulence_ay", "turbulence_az"};
}  // namespace

TurbulenceField::TurbulenceField(const TurbulenceSetup& setup, const TracerParameters& parameters, double dt,
                                 int dimension, std::uint64_t seed)
    : setup_(setup), parameters_(parameters),
      steps_per_update_(std::max<std::uint64_t>(
          1, static_cast<std::uint64_t>(std::floor(setup.update_t_eta * parameters.t_eta_mean / dt)))),
      kernel_(TracerStep::of(parameters, static_cast<double>(steps_per_update_) * dt)), dimension_(dimension),
      // The scene's seed, with a constant of its own in the upper word ("turb"), so that the
      // tracer's numbers are not those of any other user of the seed.
      key0_(seed & 0xFFFFFFFFu), key1_(((seed >> 32) ^ 0x74757262u) & 0xFFFFFFFFu) {
  if (!(dt > 0)) throw std::invalid_argument("TurbulenceField: the time step must be > 0");
}

void TurbulenceField::add_columns(Grains& g) {
  // chi starts at <chi> for a grain that joins later (Grains::add): the mean tracer at rest.
  column_[0] = g.ensure_column(column_names[0], parameters_.chi_mean());
  for (std::size_t k = 1; k < 7; ++k) column_[k] = g.ensure_column(column_names[k], 0.0);
}

// Each tracer from the stationary law: chi ~ N(<chi>, sigma_chi^2), u ~ N(0, sigma_u^2),
// a ~ N(0, sigma^2_{a|eps}) at its chi (tracer.hpp). Two Philox calls a grain, at step 0.
void TurbulenceField::draw_stationary(Grains& g) const {
  const double sigma_chi = std::sqrt(parameters_.sigma_chi2), chi_mean = parameters_.chi_mean();
  const double sigma_u = parameters_.sigma_u;
  double* chi = g.column(column_[0]).data();
  double* u[3] = {g.column(column_[1]).data(), g.column(column_[2]).data(), g.column(column_[3]).data()};
  double* a[3] = {g.column(column_[4]).data(), g.column(column_[5]).data(), g.column(column_[6]).data()};
  for (std::size_t i = 0; i < g.size(); ++i) {
    using namespace counter_random;
    const Words w = philox({0, 0, g.id[i], stream_initial_a}, key0_, key1_);
    const Words v = philox({0, 0, g.id[i], stream_initial_b}, key0_, key1_);
    const Pair p = gaussian_pair(w.w0, w.w1), q = gaussian_pair(w.w2, w.w3), r = gaussian_pair(v.w0, v.w1),
               s = gaussian_pair(v.w2, v.w3);
    chi[i] = chi_mean + sigma_chi * p.first;
    const double sigma_a = kernel_.sigma_a(chi[i]);
    const double xu[3] = {p.second, q.first, q.second}, xa[3] = {r.first, r.second, s.first};
    for (int c = 0; c < dimension_; ++c) u[c][i] = sigma_u * xu[c], a[c][i] = sigma_a * xa[c];
  }
}

// Grains [begin, end) one step on. The arrays are locals, so that the loop vectorises with plain
// loads (simulation.cpp says why); each grain's numbers come from its id and the step count.
template <int Components, SigmaAStep Step>
void TurbulenceField::advance_block(Grains& g, std::size_t begin, std::size_t end) const {
  const TracerStep k = kernel_;
  const std::uint64_t step_lo = updates_ & 0xFFFFFFFFu, step_hi = updates_ >> 32, key0 = key0_, key1 = key1_;
  const std::uint32_t* id = g.id.data();
  double* chi = g.column(column_[0]).data();
  double *ux = g.column(column_[1]).data(), *uy = g.column(column_[2]).data(), *uz = g.column(column_[3]).data();
  double *ax = g.column(column_[4]).data(), *ay = g.column(column_[5]).data(), *az = g.column(column_[6]).data();
#pragma omp simd
  for (std::size_t i = begin; i < end; ++i) {
    using namespace counter_random;
    const Words w = philox({step_lo, step_hi, id[i], stream_step}, key0, key1);
    const Pair p = gaussian_pair(w.w0, w.w1), q = gaussian_pair(w.w2, w.w3);
    const double chi_old = chi[i], chi_new = k.chi_after(chi_old, p.first);
    const double ratio = k.sigma_a_ratio<Step>(chi_old, chi_new);
    const TracerStep::Rates r = k.rates(chi_new);
    double u = ux[i], a = ax[i];
    k.component(u, a, ratio, r, p.second);
    ux[i] = u, ax[i] = a;
    u = uy[i], a = ay[i];
    k.component(u, a, ratio, r, q.first);
    uy[i] = u, ay[i] = a;
    if constexpr (Components == 3) {
      u = uz[i], a = az[i];
      k.component(u, a, ratio, r, q.second);
      uz[i] = u, az[i] = a;
    }
    chi[i] = chi_new;
  }
}

// F = m a_t (L2412), on grains [begin, end).
void TurbulenceField::add_force_block(Grains& g, std::size_t begin, std::size_t end) const {
  const double* mass = g.mass.data();
  const double *ax = g.column(column_[4]).data(), *ay = g.column(column_[5]).data(), *az = g.column(column_[6]).data();
  double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data();
#pragma omp simd
  for (std::size_t i = begin; i < end; ++i) fx[i] += mass[i] * ax[i], fy[i] += mass[i] * ay[i];
  if (dimension_ == 3) {
#pragma omp simd
    for (std::size_t i = begin; i < end; ++i) fz[i] += mass[i] * az[i];
  }
}

void TurbulenceField::add_forces(Grains& g, const Box& /*box*/, double time) {
  if (!started_) {
    draw_stationary(g);
    started_ = true, time_ = time;
  } else if (time > time_) {
    time_ = time;
    if (++steps_ % steps_per_update_ == 0) {
      const bool exact = setup_.sigma_a_step == SigmaAStep::exact;
      const bool force = setup_.coupling == TurbulenceCoupling::force;
      // With the force coupling, each block's forces follow its tracers in the same pass.
      for_grains(g.size(), [&](std::size_t begin, std::size_t end) {
        if (dimension_ == 3) {
          if (exact) advance_block<3, SigmaAStep::exact>(g, begin, end);
          else advance_block<3, SigmaAStep::euler>(g, begin, end);
        } else {
          if (exact) advance_block<2, SigmaAStep::exact>(g, begin, end);
          else advance_block<2, SigmaAStep::euler>(g, begin, end);
        }
        if (force) add_force_block(g, begin, end);
      });
      ++updates_;
      return;
    }
  }
  if (setup_.coupling == TurbulenceCoupling::force)
    for_grains(g.size(), [&](std::size_t begin, std::size_t end) { add_force_block(g, begin, end); });
}

std::vector<double> TurbulenceField::state() const {
  // The counts as 32-bit halves: each exact in a double.
  const auto low = [](std::uint64_t v) { return static_cast<double>(v & 0xFFFFFFFFu); };
  const auto high = [](std::uint64_t v) { return static_cast<double>(v >> 32); };
  return {state_tag, started_ ? 1.0 : 0.0, low(steps_), high(steps_), low(updates_), high(updates_),
          static_cast<double>(steps_per_update_), time_};
}

void TurbulenceField::restore(const std::vector<double>& s) {
  if (s.size() != 8 || s[0] != state_tag)
    throw std::invalid_argument("turbulence state does not match this field: " + std::to_string(s.size()) +
                                " values, expected 8 (another field's state, or another layout)");
  if (s[6] != static_cast<double>(steps_per_update_))
    throw std::invalid_argument("turbulence state: " + std::to_string(s[6]) + " steps per tracer step, this field takes " +
                                std::to_string(steps_per_update_) + " (another time step or update_t_eta)");
  const auto join = [](double low, double high) { return static_cast<std::uint64_t>(low) | (static_cast<std::uint64_t>(high) << 32); };
  started_ = s[1] != 0.0;
  steps_ = join(s[2], s[3]), updates_ = join(s[4], s[5]);
  time_ = s[7];
}

}  // namespace saltation
