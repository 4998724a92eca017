// Real roots of a polynomial on an interval by recursive isolation: the roots
// of p' split [lo, hi] into pieces on which p is monotone, and each piece with
// a sign change holds exactly one root, found by Newton steps safeguarded by
// bisection (so it always converges, to full double precision).
#include <algorithm>
#include <cmath>

#include "polynomial.hpp"

namespace autonomy::planning::detail {

namespace {

// Drops leading coefficients that cannot matter on |x| <= range.
Poly trimmed(const Poly& p, double range) {
  Poly t = p;
  double biggest = 0.0;
  double power = 1.0;
  std::array<double, Poly::kMaxDegree + 1> size{};
  for (int i = 0; i <= t.deg; ++i) {
    size[i] = std::abs(t.c[i]) * power;
    biggest = std::max(biggest, size[i]);
    power *= range;
  }
  while (t.deg > 0 && size[t.deg] <= 1e-15 * biggest) t.c[t.deg--] = 0.0;
  return t;
}

// Magnitude of the terms at x, the yardstick for "p(x) is zero".
double term_scale(const Poly& p, double x) {
  double s = 0.0;
  double power = 1.0;
  for (int i = 0; i <= p.deg; ++i) {
    s += std::abs(p.c[i]) * power;
    power *= std::abs(x);
  }
  return s;
}

// The one root in [lo, hi] where p(lo) and p(hi) differ in sign.
double bracketed_root(const Poly& p, const Poly& dp, double lo, double hi, double plo, double phi,
                      double rel_tol) {
  // Start at the secant point: usually much closer than the midpoint.
  double x = lo - plo * (hi - lo) / (phi - plo);
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int it = 0; it < 80; ++it) {
    const double px = p(x);
    if (px == 0.0) return x;
    if ((px < 0.0) == (plo < 0.0)) {
      lo = x;
    } else {
      hi = x;
    }
    const double d = dp(x);
    double next = d != 0.0 ? x - px / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double tol = rel_tol * std::max(1.0, std::abs(x));
    if (std::abs(next - x) <= tol || hi - lo <= tol) return next;
    x = next;
  }
  return x;
}

// Roots of c0 + c1 x + c2 x^2 in [lo, hi] in closed form (the cancellation-free
// pair q / c2, c0 / q); a touching double root counts once.
int quadratic_roots(const Poly& p, double lo, double hi, double* out) {
  const double a = p.c[2], b = p.c[1], c = p.c[0];
  const double disc = b * b - 4.0 * a * c;
  if (disc < -1e-14 * (b * b + std::abs(4.0 * a * c))) return 0;
  const double q = -0.5 * (b + std::copysign(std::sqrt(std::max(0.0, disc)), b));
  double r[2] = {q / a, q != 0.0 ? c / q : q / a};
  if (r[0] > r[1]) std::swap(r[0], r[1]);
  int n = 0;
  for (int i = 0; i < 2; ++i) {
    if (!(r[i] >= lo && r[i] <= hi)) continue;
    if (n > 0 && std::abs(out[n - 1] - r[i]) <= 1e-12 * std::max(1.0, std::abs(r[i]))) continue;
    out[n++] = r[i];
  }
  return n;
}

}  // namespace

namespace {

int roots_within(const Poly& p_in, double lo, double hi, double* out, double rel_tol) {
  if (!(lo <= hi)) return 0;
  const Poly p = trimmed(p_in, std::max({1.0, std::abs(lo), std::abs(hi)}));
  if (p.deg == 0) return 0;
  if (p.deg == 1) {
    const double x = -p.c[0] / p.c[1];
    if (x >= lo && x <= hi) {
      out[0] = x;
      return 1;
    }
    return 0;
  }
  if (p.deg == 2) return quadratic_roots(p, lo, hi, out);
  const Poly dp = p.derivative();
  std::array<double, kMaxRoots + 2> knots{};
  int n = 0;
  knots[n++] = lo;
  // The critical points only split the interval: a coarser tolerance will do.
  n += std::min(roots_within(dp, lo, hi, knots.data() + n, 1e-12), kMaxRoots - 1);
  knots[n++] = hi;
  int count = 0;
  auto is_zero = [&](double x) { return std::abs(p(x)) <= 1e-13 * term_scale(p, x); };
  auto emit = [&](double x) {
    if (count > 0 && std::abs(out[count - 1] - x) <= 1e-12 * std::max(1.0, std::abs(x))) return;
    if (count >= kMaxRoots) return;
    out[count++] = x;
  };
  for (int i = 0; i < n; ++i) {
    if (is_zero(knots[i])) emit(knots[i]);
    if (i + 1 == n) break;
    const double a = knots[i];
    const double b = knots[i + 1];
    const double pa = p(a);
    const double pb = p(b);
    if (b > a && (pa < 0.0) != (pb < 0.0) && pa != 0.0 && pb != 0.0 && !is_zero(a) && !is_zero(b)) {
      emit(bracketed_root(p, dp, a, b, pa, pb, rel_tol));
    }
  }
  return count;
}

}  // namespace

int real_roots(const Poly& p, double lo, double hi, double* out) {
  return roots_within(p, lo, hi, out, 1e-15);
}

}  // namespace autonomy::planning::detail
