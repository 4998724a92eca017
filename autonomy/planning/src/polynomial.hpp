#pragma once
// Small dense polynomials of bounded degree, and their real roots on an
// interval. Used by the profile solvers: each profile family reduces to one
// polynomial equation in one unknown (a peak acceleration, a plateau length or
// a cruise velocity).

#include <array>
#include <cstddef>

namespace autonomy::planning::detail {

//! c[0] + c[1] x + ... + c[deg] x^deg, deg <= kMaxDegree. Coefficients above
//! deg are garbage-free zeros only up to deg; operations read 0..deg.
struct Poly {
  static constexpr int kMaxDegree = 12;
  std::array<double, kMaxDegree + 1> c;
  int deg = 0;

  Poly() { c[0] = 0.0; }
  //! The constant k.
  explicit Poly(double k) { c[0] = k; }
  //! k0 + k1 x.
  Poly(double k0, double k1) {
    c[0] = k0;
    c[1] = k1;
    deg = 1;
  }
  double operator()(double x) const {
    double y = c[deg];
    for (int i = deg - 1; i >= 0; --i) y = y * x + c[i];
    return y;
  }
  Poly derivative() const {
    Poly d;
    d.deg = deg > 0 ? deg - 1 : 0;
    for (int i = 1; i <= deg; ++i) d.c[i - 1] = i * c[i];
    return d;
  }
  //! True for the zero polynomial as built (deg 0, c[0] == 0).
  bool is_zero() const { return deg == 0 && c[0] == 0.0; }
};

inline Poly operator+(const Poly& a, const Poly& b) {
  const Poly& hi = a.deg >= b.deg ? a : b;
  const Poly& lo = a.deg >= b.deg ? b : a;
  Poly r = hi;
  for (int i = 0; i <= lo.deg; ++i) r.c[i] += lo.c[i];
  return r;
}

inline Poly operator*(double k, const Poly& a) {
  Poly r;
  r.deg = a.deg;
  for (int i = 0; i <= a.deg; ++i) r.c[i] = k * a.c[i];
  return r;
}

inline Poly operator-(const Poly& a, const Poly& b) {
  return a + (-1.0) * b;
}

inline Poly operator*(const Poly& a, const Poly& b) {
  if (a.deg == 0) return a.c[0] * b;
  if (b.deg == 0) return b.c[0] * a;
  Poly r;
  r.deg = a.deg + b.deg > Poly::kMaxDegree ? Poly::kMaxDegree : a.deg + b.deg;
  for (int i = 0; i <= r.deg; ++i) r.c[i] = 0.0;
  for (int i = 0; i <= a.deg; ++i) {
    for (int k = 0; k <= b.deg && i + k <= Poly::kMaxDegree; ++k) r.c[i + k] += a.c[i] * b.c[k];
  }
  return r;
}

//! Element r(x) + y s(x) of the ring Q[x][y] / (y^2 - q(x)): lets one square
//! root (a second peak acceleration) ride along in the algebra.
struct RootPoly {
  Poly r;  //!< part without y
  Poly s;  //!< coefficient of y
};

inline RootPoly add(const RootPoly& a, const RootPoly& b) {
  return {a.r + b.r, a.s + b.s};
}

inline RootPoly mul(const RootPoly& a, const RootPoly& b, const Poly& q) {
  const bool a_plain = a.s.is_zero();
  const bool b_plain = b.s.is_zero();
  if (a_plain && b_plain) return {a.r * b.r, Poly(0.0)};
  if (a_plain) return {a.r * b.r, a.r * b.s};
  if (b_plain) return {a.r * b.r, a.s * b.r};
  return {a.r * b.r + q * (a.s * b.s), a.r * b.s + a.s * b.r};
}

inline RootPoly scale(double k, const RootPoly& a) {
  return {k * a.r, k * a.s};
}

//! Capacity the caller gives real_roots.
constexpr int kMaxRoots = 2 * Poly::kMaxDegree + 4;

//! Real roots of p in [lo, hi], ascending, written to out (room for kMaxRoots);
//! double roots (touching zero) are found as well. Returns the count.
int real_roots(const Poly& p, double lo, double hi, double* out);

}  // namespace autonomy::planning::detail
