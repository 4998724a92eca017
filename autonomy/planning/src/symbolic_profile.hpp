#pragma once
// Propagation of the triple integrator through phases whose durations are
// polynomials in one unknown x (and possibly y = sqrt(q(x))), so that the
// final position becomes a polynomial equation (internal).

#include <algorithm>
#include <cmath>

#include "polynomial.hpp"

namespace autonomy::planning::detail {

//! State whose entries are elements r(x) + y s(x).
struct SymbolicState {
  RootPoly p, v, a;
};

//! Advances s by a phase of duration t and constant jerk.
inline void step(SymbolicState& s, const RootPoly& t, double jerk, const Poly& q) {
  if (t.r.is_zero() && t.s.is_zero()) return;
  const RootPoly t2 = mul(t, t, q);
  const RootPoly t3 = mul(t2, t, q);
  s.p = add(add(s.p, mul(s.v, t, q)), add(scale(0.5, mul(s.a, t2, q)), scale(jerk / 6.0, t3)));
  s.v = add(add(s.v, mul(s.a, t, q)), scale(0.5 * jerk, t2));
  s.a = add(s.a, scale(jerk, t));
}

//! Final position after n phases from (0, v0, a0): with y (ring arithmetic)
//! or, when no duration involves y, with plain polynomials (much cheaper).
inline RootPoly final_position(const RootPoly* t, const double* jerks, int n, double v0, double a0,
                               const Poly& q, bool use_y) {
  if (use_y) {
    SymbolicState st{{Poly(0.0), Poly(0.0)}, {Poly(v0), Poly(0.0)}, {Poly(a0), Poly(0.0)}};
    for (int k = 0; k < n; ++k) step(st, t[k], jerks[k], q);
    return st.p;
  }
  Poly p(0.0), v(v0), a(a0);
  for (int k = 0; k < n; ++k) {
    const Poly& d = t[k].r;
    if (d.is_zero()) continue;
    const Poly d2 = d * d;
    const double j = jerks[k];
    p = p + v * d + 0.5 * (a * d2) + (j / 6.0) * (d2 * d);
    v = v + a * d + (0.5 * j) * d2;
    a = a + j * d;
  }
  return {p, Poly(0.0)};
}

//! The constant k as an element.
inline RootPoly constant(double k) {
  return {Poly(k), Poly(0.0)};
}
//! k0 + k1 x as an element.
inline RootPoly linear(double k0, double k1) {
  return {Poly(k0, k1), Poly(0.0)};
}
//! k0 + k1 x + ky y as an element.
inline RootPoly linear_xy(double k0, double k1, double ky) {
  return {Poly(k0, k1), Poly(ky)};
}

//! The polynomial whose roots x make r(x) + y s(x) = 0 possible with y^2 = q(x).
inline Poly eliminate_root(const RootPoly& e, const Poly& q) {
  return e.r * e.r - q * (e.s * e.s);
}

}  // namespace autonomy::planning::detail

namespace autonomy::planning::detail {

//! y = sign * sqrt(q(x)), the branch of the square root a candidate lies on.
inline double root_branch(const Poly& q, double x, double sign) {
  return sign * std::sqrt(std::max(0.0, q(x)));
}

//! Refines a root x of the position equation e(x, y(x)) = 0 by Newton steps on
//! `residual(x)`, the final position error of the profile integrated phase by
//! phase (squaring and expanding into coefficients cost digits that this
//! recovers); the slope comes from e. Keeps a step only if it helps, and
//! allows several: near a double root Newton only halves the error per step.
template <class Residual>
double polish_root(double x, const RootPoly& e, const Poly& q, bool use_y, double y_sign,
                   Residual&& residual) {
  const Poly dr = e.r.derivative();
  const Poly ds = e.s.derivative();
  const Poly dq = q.derivative();
  double f = residual(x);
  for (int it = 0; it < 12 && f != 0.0; ++it) {
    double slope = dr(x);
    if (use_y) {
      const double y = root_branch(q, x, y_sign);
      slope += y * ds(x);
      if (y != 0.0) slope += dq(x) / (2.0 * y) * e.s(x);
    }
    if (!(std::abs(slope) > 0.0) || !std::isfinite(slope)) break;
    const double x_next = x - f / slope;
    const double f_next = residual(x_next);
    if (!(std::abs(f_next) < std::abs(f))) break;
    x = x_next;
    f = f_next;
  }
  return x;
}

}  // namespace autonomy::planning::detail
