#pragma once
// Small dense polynomials of bounded degree, and their real roots on an
// interval. Used by the profile solvers: each profile family reduces to one
// polynomial equation in one unknown (a peak acceleration, a plateau length or
// a cruise velocity).

#include <array>
#include <cstddef>

namespace autonomy::planning::detail {

//! c[0] + c[1] x + ... + c[deg] x^deg, deg <= kMaxDegree.
struct Poly {
  static constexpr int kMaxDegree = 12;
  std::array<double, kMaxDegree + 1> c{};
  int deg = 0;

  Poly() = default;
  //! The constant k.
  explicit Poly(double k) { c[0] = k; }
  //! k0 + k1 x.
  Poly(double k0, double k1) {
    c[0] = k0;
    c[1] = k1;
    deg = 1;
  }
  double operator()(double x) const;
  Poly derivative() const;
};

Poly operator+(const Poly& a, const Poly& b);
Poly operator-(const Poly& a, const Poly& b);
Poly operator*(const Poly& a, const Poly& b);
Poly operator*(double k, const Poly& a);

//! Element r(x) + y s(x) of the ring Q[x][y] / (y^2 - q(x)): lets one square
//! root (a second peak acceleration) ride along in the algebra.
struct RootPoly {
  Poly r;  //!< part without y
  Poly s;  //!< coefficient of y
};

RootPoly add(const RootPoly& a, const RootPoly& b);
RootPoly mul(const RootPoly& a, const RootPoly& b, const Poly& q);
RootPoly scale(double k, const RootPoly& a);

//! Capacity the caller gives real_roots.
constexpr int kMaxRoots = 2 * Poly::kMaxDegree + 4;

//! Real roots of p in [lo, hi], ascending, written to out (room for kMaxRoots);
//! double roots (touching zero) are found as well. Returns the count.
int real_roots(const Poly& p, double lo, double hi, double* out);

}  // namespace autonomy::planning::detail
