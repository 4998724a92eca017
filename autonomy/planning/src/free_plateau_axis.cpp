// Profiles of a prescribed duration T that hold an acceleration plateau below
// the limit. The lowered-cruise family (synchronized_axis.cpp) needs a point
// of zero acceleration between two minimum-time velocity changes; a
// time-optimal profile whose two acceleration peaks A and B have the same
// sign (jerk s, 0, -s, 0, s; e.g. from a = -4.8 to a target velocity far
// below) has none, so the durations just above its minimum were missing
// (kSyncInfeasible, although a profile exists). Stretching such a profile
// holds a free acceleration for a while: jerk J, 0, -J, 0, J with
//  (a) a hold at the free first peak A and one at B, the limit or the final
//      acceleration, or
//  (b) a hold at the free A and no hold at B,
// and the time reverses of both (the hold at the second peak). With
// u = A - B the durations are polynomial in u for (b) and polynomial over u
// for (a), so the final position is one polynomial equation of degree <= 6 in
// u, solved like the other families.
#include <algorithm>
#include <cmath>

#include "polynomial.hpp"
#include "profile_math.hpp"
#include "solvers.hpp"
#include "symbolic_profile.hpp"

namespace autonomy::planning::detail {
namespace {

// The five phases as numerators N_k(u) of durations N_k(u) / u^scaled.
struct FivePhases {
  Poly n[5];
  bool over_u = false;  // durations are n / u (variant a), else n
};

// Final position times u^3 (over_u) or plain, from (0, v0, a0): the state
// (p, v, a) is carried scaled by (u^3, u^2, u), so each phase stays polynomial.
Poly final_position_numerator(const FivePhases& f, double J, double v0, double a0) {
  const double jerks[5] = {J, 0.0, -J, 0.0, J};
  const Poly u = f.over_u ? Poly(0.0, 1.0) : Poly(1.0);
  Poly p(0.0), v = v0 * (u * u), a = a0 * u;
  for (int k = 0; k < 5; ++k) {
    const Poly& n = f.n[k];
    const Poly n2 = n * n;
    p = p + v * n + 0.5 * (a * n2) + (jerks[k] / 6.0) * (n2 * n);
    v = v + a * n + (0.5 * jerks[k]) * n2;
    a = a + jerks[k] * n;
  }
  return p;
}

MainProfile make_profile(const FivePhases& f, double J, double u) {
  MainProfile m;
  double t[5];
  for (int k = 0; k < 5; ++k) t[k] = f.over_u ? f.n[k](u) / u : f.n[k](u);
  m.t = {t[0], t[1], t[2], 0.0, 0.0, t[3], t[4]};
  m.j = {J, 0.0, -J, 0.0, -J, 0.0, J};
  return m;
}

double position_error(const MainProfile& m, const AxisState& s0, const AxisState& sf) {
  AxisState s = s0;
  for (int k = 0; k < 7; ++k) s = integrate(s, m.t[k], m.j[k]);
  return s.p - sf.p;
}

// Roots of the family's position equation, polished on the integrated error;
// calls offer(profile) for each.
template <class Offer>
void solve_five(const FivePhases& f, double J, double u_lo, double u_hi, const AxisState& s0,
                const AxisState& sf, Offer&& offer) {
  Poly eq = final_position_numerator(f, J, s0.v, s0.a);
  const double dp = sf.p - s0.p;
  eq = eq - (f.over_u ? dp * (Poly(0.0, 1.0) * Poly(0.0, 1.0) * Poly(0.0, 1.0)) : Poly(dp));
  double roots[kMaxRoots];
  const int n = real_roots(eq, std::min(u_lo, u_hi), std::max(u_lo, u_hi), roots);
  for (int i = 0; i < n; ++i) {
    double u = roots[i];
    if (f.over_u && u == 0.0) continue;
    if (!plausible(make_profile(f, J, u))) continue;
    // Two secant-Newton steps on the integrated error recover the digits
    // lost in the expanded coefficients.
    double e = position_error(make_profile(f, J, u), s0, sf);
    for (int it = 0; it < 2 && e != 0.0; ++it) {
      const double h = 1e-7 * std::max(std::abs(u), 1e-3);
      const double slope = (position_error(make_profile(f, J, u + h), s0, sf) - e) / h;
      if (!(std::abs(slope) > 0.0)) break;
      const double u_next = u - e / slope;
      const double e_next = position_error(make_profile(f, J, u_next), s0, sf);
      if (!(std::abs(e_next) < std::abs(e))) break;
      u = u_next;
      e = e_next;
    }
    MainProfile m = make_profile(f, J, u);
    offer(m);
  }
}

// Variant (a): hold at the free A, and one at B, the acceleration limit or
// the final acceleration (then the last ramp vanishes). Durations over u.
template <class Offer>
void hold_free_and_fixed(const AxisState& s0, const AxisState& sf, const AxisLimits& lim, double T,
                         double sign, double B, Offer&& offer) {
  const double J = sign * lim.j_max, a0 = s0.a, af = sf.a, dv = sf.v - s0.v;
  const Poly u(0.0, 1.0);
  const Poly A = Poly(B) + u;
  // Ramps: t1 = (A - a0) / J, t3 = u / J, t5 = (af - B) / J; the holds h (at A)
  // and g (at B) share S = T - ramps and make up W = dv - ramp velocity gains.
  const Poly S = Poly(T - (af - B) / J) - (1.0 / J) * (A - Poly(a0)) - (1.0 / J) * u;
  const Poly W = Poly(dv + (a0 * a0 + 2.0 * B * B - af * af) / (2.0 * J)) - (1.0 / J) * (A * A);
  FivePhases f;
  f.over_u = true;
  f.n[0] = (1.0 / J) * (u * (A - Poly(a0)));
  f.n[1] = W - B * S;  // h u
  f.n[2] = (1.0 / J) * (u * u);
  f.n[3] = A * S - W;  // g u
  f.n[4] = ((af - B) / J) * u;
  const double reach = sign > 0 ? lim.a_max - B : lim.a_min - B;
  solve_five(f, J, 1e-12 * reach, reach, s0, sf, offer);
}

// Variant (b): hold at the free A, none at B; the velocity equation then gives
// A = (2u^2 - c0) / c1, polynomial in u.
template <class Offer>
void hold_free_only(const AxisState& s0, const AxisState& sf, const AxisLimits& lim, double T,
                    double sign, Offer&& offer) {
  const double J = sign * lim.j_max, a0 = s0.a, af = sf.a, dv = sf.v - s0.v;
  const double c0 = af * af - a0 * a0 - 2.0 * J * dv;
  const double c1 = 2.0 * (J * T - af + a0);
  if (std::abs(c1) < 1e-12 * (1.0 + std::abs(J * T))) return;
  const Poly u(0.0, 1.0);
  const Poly A = (2.0 / c1) * (u * u) - Poly(c0 / c1);
  FivePhases f;
  f.n[0] = (1.0 / J) * (A - Poly(a0));
  f.n[1] = Poly(T - (af - a0) / J) - (2.0 / J) * u;
  f.n[2] = (1.0 / J) * u;
  f.n[3] = Poly(0.0);
  f.n[4] = (1.0 / J) * (Poly(af) - A + u);
  const double reach = sign > 0 ? lim.a_max - lim.a_min : lim.a_min - lim.a_max;
  solve_five(f, J, 0.0, reach, s0, sf, offer);
}

AxisState reversed(const AxisState& s) {
  return {s.p, -s.v, s.a};
}

// The same profile run backwards (the start and target swapped, velocities
// negated): phases in reverse order with negated jerks.
MainProfile reverse(const MainProfile& m) {
  MainProfile r;
  for (int k = 0; k < 7; ++k) {
    r.t[k] = m.t[6 - k];
    r.j[k] = -m.j[6 - k];
  }
  return r;
}

}  // namespace

bool solve_free_plateau_main(const AxisState& s0, const AxisState& sf, const AxisLimits& lim,
                             double duration, MainProfile& out) {
  const double t_tol = 1e-9 * std::max(1.0, duration);
  bool found = false;
  auto accept = [&](MainProfile& m) {
    if (found || !check_profile(m, s0, sf, lim)) return;
    if (std::abs(m.duration() - duration) > t_tol) return;
    out = m;
    found = true;
  };
  auto accept_reversed = [&](MainProfile& m) {
    MainProfile r = reverse(m);
    accept(r);
  };
  const AxisState r0 = reversed(sf), rf = reversed(s0);
  for (double sign : {1.0, -1.0}) {
    const double limit = sign > 0 ? lim.a_min : lim.a_max;  // of the second peak
    for (double B : {limit, sf.a}) {
      if (!found) hold_free_and_fixed(s0, sf, lim, duration, sign, B, accept);
    }
    for (double B : {limit, rf.a}) {
      if (!found) hold_free_and_fixed(r0, rf, lim, duration, sign, B, accept_reversed);
    }
    if (!found) hold_free_only(s0, sf, lim, duration, sign, accept);
    if (!found) hold_free_only(r0, rf, lim, duration, sign, accept_reversed);
  }
  return found;
}

}  // namespace autonomy::planning::detail
