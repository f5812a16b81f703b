// The laws of the hops' max-height pdf (thesis fig. 7.17, L4172-4179): one exponential a e^(-l h)
// (the pdf without mid-air collisions, leapers only) and two, a1 e^(-l1 h) + a2 e^(-l2 h) (leapers
// and saltons), by weighted least squares (fit.hpp, errors from the fit's covariance); and the soft
// bed's top, where the salton term overtakes the leaper term, h* = ln(a1/a2) / (l1 - l2)
// (MODEL.md s.5: 27.9 D from the thesis' own fit).
#pragma once

#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "chapter7_tables.hpp"
#include "fit.hpp"

namespace saltation::cases {

struct HopHeightFits {
  FitResult one, two;
  // Of the two-exponential fit, l1 the faster decay (leapers), whichever order the fit ended in;
  // NaN when it did not converge (as every parameter of a fit that did not).
  double a1 = NAN, l1 = NAN, l1_error = NAN, a2 = NAN, l2 = NAN, l2_error = NAN;
  double soft_bed_top = NAN;  // h*, D above h0; NaN unless a1, a2 > 0 and l1 > l2

  double parameter(const FitResult& f, std::size_t k) const { return f.converged ? f.parameters[k] : NAN; }
  double error(const FitResult& f, std::size_t k) const { return f.converged ? f.errors[k] : NAN; }
  static double chi2_per_dof(const FitResult& f) { return f.dof ? f.chi2 / double(f.dof) : NAN; }
};

// The fits to a pdf of at least five bins (the two-exponential law has four parameters). The
// starts: the one-exponential through the first bin with the thesis' decay 0.05 per D, the two
// at the thesis' rates (0.15, 0.026 per D) with the slow term a small share of the fast one
// (a2 = 0.05 a1; the thesis' fit has 0.02 / 0.6365 = 0.03, L4179).
inline HopHeightFits fit_hop_heights(const HeightPdf& pdf) {
  HopHeightFits r;
  r.one = fit(pdf.h, pdf.p, pdf.sigma, [](double h, const std::vector<double>& a) { return a[0] * std::exp(-a[1] * h); },
              {pdf.p.front() * std::exp(0.05 * pdf.h.front()), 0.05});
  r.two = fit(pdf.h, pdf.p, pdf.sigma,
              [](double h, const std::vector<double>& a) { return a[0] * std::exp(-a[1] * h) + a[2] * std::exp(-a[3] * h); },
              {pdf.p.front(), 0.15, 0.05 * pdf.p.front(), 0.026});
  const bool swap = r.two.converged && r.two.parameters[3] > r.two.parameters[1];
  const std::size_t i1 = swap ? 2 : 0, i2 = swap ? 0 : 2;
  r.a1 = r.parameter(r.two, i1), r.l1 = r.parameter(r.two, i1 + 1), r.l1_error = r.error(r.two, i1 + 1);
  r.a2 = r.parameter(r.two, i2), r.l2 = r.parameter(r.two, i2 + 1), r.l2_error = r.error(r.two, i2 + 1);
  if (r.a1 > 0 && r.a2 > 0 && r.l1 > r.l2) r.soft_bed_top = std::log(r.a1 / r.a2) / (r.l1 - r.l2);
  return r;
}

// One row of a table of fits: the leading columns `lead` (run_blocks.hpp), the pdf's hops, then a,
// l, l_error, chi2_dof_1, a1, l1, l1_error, a2, l2, l2_error, chi2_dof_2, soft_bed_top_D.
inline void write_hop_height_fits(std::ostream& out, const std::string& lead, double hops, const HopHeightFits& f) {
  out << lead << hops << '\t' << f.parameter(f.one, 0) << '\t' << f.parameter(f.one, 1) << '\t' << f.error(f.one, 1) << '\t'
      << HopHeightFits::chi2_per_dof(f.one) << '\t' << f.a1 << '\t' << f.l1 << '\t' << f.l1_error << '\t' << f.a2 << '\t' << f.l2 << '\t'
      << f.l2_error << '\t' << HopHeightFits::chi2_per_dof(f.two) << '\t' << f.soft_bed_top << '\n';
}

}  // namespace saltation::cases
