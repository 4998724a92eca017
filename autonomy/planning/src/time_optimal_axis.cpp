// Time-optimal third-order profile for one axis between two states inside the
// limits (Beul & Behnke 2017; paper Sec. 5.2). The optimum has one of two
// shapes:
//  - cruise: a minimum-time velocity change to (v_lim, 0), a cruise at the
//    velocity limit, a minimum-time velocity change to the target; closed form.
//  - bang-bang: jerk s, 0, -s, 0, s with the zero-jerk phases only at an
//    acceleration limit. With peak accelerations A (after phase 1) and B
//    (after phase 3) the final acceleration fixes the ramp lengths and the
//    final velocity gives A^2 - B^2 = K (or a plateau length), leaving one
//    unknown. With a plateau the final position error is a polynomial of
//    degree <= 4 in B, A or the plateau length, recovered from its values
//    (polynomial_fit.hpp). Without plateaus, x = A and y = B = sqrt(A^2 - K)
//    are carried symbolically (symbolic_profile.hpp) and the equation
//    r(x) + y s(x) = 0 is squared into degree 6 (sampling cannot resolve its
//    roots for tiny moves, where they sit at accelerations near zero). Real
//    roots are the candidates, polished by Newton steps on the integrated
//    error. Four sub-cases (which plateaus exist) times two signs s.
// Every root gives a candidate; check_profile keeps the valid ones and the
// shortest wins.
#include <algorithm>
#include <cmath>
#include <limits>

#include "polynomial.hpp"
#include "polynomial_fit.hpp"
#include "profile_math.hpp"
#include "solvers.hpp"
#include "symbolic_profile.hpp"

namespace autonomy::planning::detail {
namespace {

struct Best {
  MainProfile profile;
  double duration = std::numeric_limits<double>::infinity();
  bool found = false;

  void offer(MainProfile& m, const AxisState& start, const AxisState& target,
             const AxisLimits& lim) {
    if (!check_profile(m, start, target, lim)) return;
    const double d = m.duration();
    if (d < duration) {
      duration = d;
      profile = m;
      found = true;
    }
  }
};

void cruise_candidates(const AxisState& s0, const AxisState& sf, const AxisLimits& lim,
                       Best& best) {
  for (double vc : {lim.v_max, lim.v_min}) {
    const VelocityChange up = velocity_change(s0.v, s0.a, vc, 0.0, lim);
    const VelocityChange down = velocity_change(vc, 0.0, sf.v, sf.a, lim);
    const double dp = sf.p - s0.p - velocity_change_distance(up, s0.v, s0.a) -
                      velocity_change_distance(down, vc, 0.0);
    const double t_cruise = dp / vc;
    if (t_cruise < 0.0) continue;
    MainProfile m;
    m.t = {up.t1, up.t2, up.t3, t_cruise, down.t1, down.t2, down.t3};
    m.j = {up.jerk, 0.0, -up.jerk, 0.0, down.jerk, 0.0, -down.jerk};
    best.offer(m, s0, sf, lim);
  }
}

// One family of the bang-bang shape: jerks J, 0, -J, 0, J whose five
// durations are functions of one unknown x; `scale(x)` multiplies the final
// position error to make it a polynomial of degree <= 6 in x.
template <class Durations, class Scale>
void solve_family(Durations&& durations, Scale&& scale, double J, double sample_lo,
                  double sample_hi, double x_lo, double x_hi, const AxisState& s0,
                  const AxisState& sf, const AxisLimits& lim, Best& best) {
  auto make = [&](double x) {
    double d[5];
    durations(x, d);
    MainProfile m;
    m.t = {d[0], d[1], d[2], 0.0, 0.0, d[3], d[4]};
    m.j = {J, 0.0, -J, 0.0, -J, 0.0, J};
    return m;
  };
  auto residual = [&](double x) {
    const MainProfile m = make(x);
    AxisState s = s0;
    for (int p = 0; p < 3; ++p) s = integrate(s, m.t[p], m.j[p]);
    for (int p = 5; p < 7; ++p) s = integrate(s, m.t[p], m.j[p]);
    return s.p - sf.p;
  };
  const FittedPoly fp =
      fit_polynomial([&](double x) { return scale(x) * residual(x); }, sample_lo, sample_hi);
  const Poly dp = fp.p.derivative();
  double roots[kMaxRoots];
  const int n = fitted_roots(fp, x_lo, x_hi, roots);
  for (int i = 0; i < n; ++i) {
    auto slope = [&](double x) { return dp((x - fp.mid) / fp.half) / fp.half / scale(x); };
    MainProfile m = make(polish(roots[i], residual, slope));
    best.offer(m, s0, sf, lim);
  }
}

// The no-plateau family with both peaks free: durations are elements in x = A
// and y = B with y^2 = q(x); the position equation r + y s = 0 is squared.
struct BangBangSymbolic {
  RootPoly t[5];
  Poly q;
};

void solve_symbolic_family(const BangBangSymbolic& f, double J, double x_lo, double x_hi,
                           const AxisState& s0, const AxisState& sf, const AxisLimits& lim,
                           Best& best) {
  SymbolicState st{constant(0.0), constant(s0.v), constant(s0.a)};
  const double jerks[5] = {J, 0.0, -J, 0.0, J};
  for (int k = 0; k < 5; ++k) step(st, f.t[k], jerks[k], f.q);
  RootPoly e = st.p;
  e.r = e.r - Poly(sf.p - s0.p);
  double roots[kMaxRoots];
  const int n = real_roots(eliminate_root(e, f.q), x_lo, x_hi, roots);
  for (int i = 0; i < n; ++i) {
    const double x = roots[i];
    double ys[2] = {0.0, 0.0};
    int ny = 1;
    const double sx = e.s(x);
    if (std::abs(sx) > 1e-9 * (1.0 + std::abs(e.r(x)))) {
      ys[0] = -e.r(x) / sx;
    } else {
      ys[0] = std::sqrt(std::max(0.0, f.q(x)));
      ys[1] = -ys[0];
      ny = 2;
    }
    for (int k = 0; k < ny; ++k) {
      const double sign = ys[k] >= 0.0 ? 1.0 : -1.0;
      auto make = [&](double xx, double yy) {
        MainProfile m;
        double d[5];
        for (int p = 0; p < 5; ++p) d[p] = f.t[p].r(xx) + yy * f.t[p].s(xx);
        m.t = {d[0], d[1], d[2], 0.0, 0.0, d[3], d[4]};
        m.j = {J, 0.0, -J, 0.0, -J, 0.0, J};
        return m;
      };
      auto residual = [&](double xx) {
        const MainProfile m = make(xx, root_branch(f.q, xx, sign));
        AxisState s = s0;
        for (int p = 0; p < 7; ++p) s = integrate(s, m.t[p], m.j[p]);
        return s.p - sf.p;
      };
      const double xp = polish_root(x, e, f.q, true, sign, residual);
      MainProfile m = make(xp, root_branch(f.q, xp, sign));
      best.offer(m, s0, sf, lim);
    }
  }
}

void bang_bang_candidates(const AxisState& s0, const AxisState& sf, const AxisLimits& lim,
                          double sign, Best& best) {
  const double J = sign * lim.j_max;
  const double iJ = 1.0 / J;
  const double a0 = s0.a;
  const double af = sf.a;
  const double dv = sf.v - s0.v;
  const double a_hi = sign > 0 ? lim.a_max : lim.a_min;  // limit of the first peak A
  const double a_lo = sign > 0 ? lim.a_min : lim.a_max;  // limit of the second peak B
  auto one = [](double) { return 1.0; };
  // Without plateaus, dv = (2A^2 - 2B^2 - a0^2 + af^2) / (2J), so A^2 - B^2 = K.
  const double K = (2.0 * J * dv + a0 * a0 - af * af) / 2.0;
  {  // no plateau: x = A, y = B = +-sqrt(A^2 - K); squaring leaves degree 6
    BangBangSymbolic f;
    f.q = Poly(-K, 0.0) + Poly(0.0, 1.0) * Poly(0.0, 1.0);
    f.t[0] = linear(-a0 * iJ, iJ);
    f.t[1] = constant(0.0);
    f.t[2] = linear_xy(0.0, iJ, -iJ);
    f.t[3] = constant(0.0);
    f.t[4] = linear_xy(af * iJ, 0.0, -iJ);
    solve_symbolic_family(f, J, std::min(a0, a_hi), std::max(a0, a_hi), s0, sf, lim, best);
  }
  {  // plateau at A = a_hi: x = B, t2 from the velocity
    const double A = a_hi;
    auto durations = [&](double B, double d[5]) {
      d[0] = (A - a0) * iJ;
      d[1] = (dv - (2.0 * A * A - 2.0 * B * B - a0 * a0 + af * af) / (2.0 * J)) / A;
      d[2] = (A - B) * iJ;
      d[3] = 0.0;
      d[4] = (af - B) * iJ;
    };
    const double lo = std::min(a_lo, af), hi = std::max(a_lo, af);
    solve_family(durations, one, J, lo, hi, lo, hi, s0, sf, lim, best);
  }
  {  // plateau at B = a_lo: x = A, t4 from the velocity
    const double B = a_lo;
    auto durations = [&](double A, double d[5]) {
      d[0] = (A - a0) * iJ;
      d[1] = 0.0;
      d[2] = (A - B) * iJ;
      d[3] = (dv - (2.0 * A * A - 2.0 * B * B - a0 * a0 + af * af) / (2.0 * J)) / B;
      d[4] = (af - B) * iJ;
    };
    const double lo = std::min(a0, a_hi), hi = std::max(a0, a_hi);
    solve_family(durations, one, J, lo, hi, lo, hi, s0, sf, lim, best);
  }
  {  // both plateaus: x = t2, t4 linear in x, the error quadratic
    const double A = a_hi, B = a_lo;
    const double rest = dv - (2.0 * A * A - 2.0 * B * B - a0 * a0 + af * af) / (2.0 * J);
    auto durations = [&](double t2, double d[5]) {
      d[0] = (A - a0) * iJ;
      d[1] = t2;
      d[2] = (A - B) * iJ;
      d[3] = (rest - A * t2) / B;
      d[4] = (af - B) * iJ;
    };
    solve_family(durations, one, J, 0.0, 2.0, 0.0, 1e7, s0, sf, lim, best);
  }
}

}  // namespace

bool solve_time_optimal_main(const AxisState& s0, const AxisState& sf, const AxisLimits& lim,
                             MainProfile& out) {
  Best best;
  cruise_candidates(s0, sf, lim, best);
  bang_bang_candidates(s0, sf, lim, 1.0, best);
  bang_bang_candidates(s0, sf, lim, -1.0, best);
  if (best.found) out = best.profile;
  return best.found;
}

}  // namespace autonomy::planning::detail
