#pragma once
// Polynomials known only by their values: a function that is a polynomial of
// degree <= 6 in x (a position residual as a function of one profile
// parameter) is recovered exactly, up to rounding, from its values at seven
// Chebyshev nodes. Cheaper than propagating polynomial coefficients through
// the phases symbolically, and as exact (internal).

#include <cmath>

#include "polynomial.hpp"

namespace autonomy::planning::detail {

//! p(t) with x = mid + half t.
struct FittedPoly {
  Poly p;             //!< in the scaled variable t
  double mid = 0.0;   //!< centre of the sampled interval
  double half = 1.0;  //!< half-width of the sampled interval
};

constexpr int kFitNodes = 7;

//! Interpolates f (degree <= 6) at Chebyshev nodes of [lo, hi].
template <class F>
FittedPoly fit_polynomial(F&& f, double lo, double hi) {
  FittedPoly fp;
  fp.mid = 0.5 * (lo + hi);
  fp.half = 0.5 * (hi - lo);
  if (!(fp.half > 0.0)) fp.half = 1.0;
  // cos((2k + 1) pi / 14), k = 0..6
  static constexpr double kNodes[kFitNodes] = {
      0.9749279121818236,  0.7818314824680298,  0.4338837391175582, 0.0,
      -0.4338837391175581, -0.7818314824680299, -0.9749279121818236};
  double c[kFitNodes];
  for (int k = 0; k < kFitNodes; ++k) c[k] = f(fp.mid + fp.half * kNodes[k]);
  for (int level = 1; level < kFitNodes; ++level) {  // Newton divided differences
    for (int k = kFitNodes - 1; k >= level; --k) {
      c[k] = (c[k] - c[k - 1]) / (kNodes[k] - kNodes[k - level]);
    }
  }
  Poly p(c[kFitNodes - 1]);
  for (int k = kFitNodes - 2; k >= 0; --k) p = p * Poly(-kNodes[k], 1.0) + Poly(c[k]);
  fp.p = p;
  return fp;
}

//! Real roots x in [lo, hi] of a fitted polynomial; returns the count.
inline int fitted_roots(const FittedPoly& fp, double lo, double hi, double* out) {
  const int n = real_roots(fp.p, (lo - fp.mid) / fp.half, (hi - fp.mid) / fp.half, out);
  for (int i = 0; i < n; ++i) out[i] = fp.mid + fp.half * out[i];
  return n;
}

//! Newton steps on `residual` from a root estimate x; `slope(x)` approximates
//! its derivative. Keeps a step only if it helps.
template <class Residual, class Slope>
double polish(double x, Residual&& residual, Slope&& slope) {
  double f = residual(x);
  for (int it = 0; it < 3 && f != 0.0; ++it) {
    const double d = slope(x);
    if (!(std::abs(d) > 0.0) || !std::isfinite(d)) break;
    const double x_next = x - f / d;
    const double f_next = residual(x_next);
    if (!(std::abs(f_next) < std::abs(f))) break;
    x = x_next;
    f = f_next;
  }
  return x;
}

}  // namespace autonomy::planning::detail
