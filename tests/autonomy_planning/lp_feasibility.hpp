#pragma once
// A small dense phase-1 simplex (test-only): is {x >= 0, rows} feasible?
// Independent of the planner; used for a discretised minimum-time search.

#include <algorithm>
#include <cmath>
#include <vector>

namespace autonomy::planning::testing {

//! One linear constraint sum coef[i] x[i] (<= or =) rhs.
struct LinearRow {
  std::vector<double> coef;
  double rhs = 0.0;
  bool equality = false;
};

//! Outcome of the feasibility test.
enum class Lp { kFeasible, kInfeasible, kUnknown };

//! kFeasible if some x >= 0 satisfies every row (the point found is checked
//! against the original rows, 1e-7 after row scaling), kInfeasible if phase 1
//! ends with artificials left, kUnknown if the found point fails the check.
inline Lp lp_feasible(std::vector<LinearRow> rows, std::size_t n) {
  const std::size_t m = rows.size();
  for (auto& r : rows) {  // scale rows to unit max coefficient
    double s = 0.0;
    for (double c : r.coef) s = std::max(s, std::abs(c));
    if (s == 0.0) {
      if (r.equality ? std::abs(r.rhs) > 1e-12 : r.rhs < -1e-12) return Lp::kInfeasible;
      continue;
    }
    for (double& c : r.coef) c /= s;
    r.rhs /= s;
  }
  std::size_t slacks = 0;
  for (const auto& r : rows) slacks += r.equality ? 0 : 1;
  const std::size_t n_art = m;
  const std::size_t cols = n + slacks + n_art;
  std::vector<double> T(m * cols, 0.0), rhs(m);
  std::vector<std::size_t> basis(m);
  std::vector<bool> art_basic(m, false);
  std::size_t slack = n;
  for (std::size_t i = 0; i < m; ++i) {
    double* row = &T[i * cols];
    for (std::size_t k = 0; k < n; ++k) row[k] = rows[i].coef[k];
    rhs[i] = rows[i].rhs;
    std::size_t my_slack = cols;
    if (!rows[i].equality) row[my_slack = slack++] = 1.0;
    if (rhs[i] < 0.0) {
      for (std::size_t k = 0; k < cols; ++k) row[k] = -row[k];
      rhs[i] = -rhs[i];
    }
    if (my_slack < cols && row[my_slack] > 0.0) {
      basis[i] = my_slack;
    } else {
      basis[i] = n + slacks + i;
      row[basis[i]] = 1.0;
      art_basic[i] = true;
    }
  }
  // Reduced costs of the phase-1 objective: minimise the sum of artificials.
  std::vector<double> d(cols, 0.0);
  double z = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    if (!art_basic[i]) continue;
    for (std::size_t k = 0; k < n + slacks; ++k) d[k] -= T[i * cols + k];
    z += rhs[i];
  }
  const double eps = 1e-11;
  for (int iter = 0; iter < 20000; ++iter) {
    const bool bland = iter > 2000;
    std::size_t enter = cols;
    double best = -eps;
    for (std::size_t k = 0; k < cols; ++k) {
      if (d[k] < best) {
        enter = k;
        if (bland) break;
        best = d[k];
      }
    }
    if (enter == cols) break;
    std::size_t leave = m;
    double ratio = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double a = T[i * cols + enter];
      if (a > 1e-12) {
        const double r = rhs[i] / a;
        if (leave == m || r < ratio - 1e-15 || (r <= ratio + 1e-15 && basis[i] < basis[leave])) {
          leave = i;
          ratio = r;
        }
      }
    }
    if (leave == m) break;  // unbounded direction: cannot happen for phase 1
    double* prow = &T[leave * cols];
    const double piv = prow[enter];
    for (std::size_t k = 0; k < cols; ++k) prow[k] /= piv;
    rhs[leave] /= piv;
    for (std::size_t i = 0; i < m; ++i) {
      if (i == leave) continue;
      double* row = &T[i * cols];
      const double f = row[enter];
      if (f == 0.0) continue;
      for (std::size_t k = 0; k < cols; ++k) row[k] -= f * prow[k];
      rhs[i] -= f * rhs[leave];
    }
    const double f = d[enter];
    for (std::size_t k = 0; k < cols; ++k) d[k] -= f * prow[k];
    z += f * rhs[leave];
    basis[leave] = enter;
  }
  (void)z;  // tracked incrementally; recomputed below against rounding
  double left = 0.0;
  std::vector<double> x(cols, 0.0);
  for (std::size_t i = 0; i < m; ++i) {
    x[basis[i]] = rhs[i];
    if (basis[i] >= n + slacks) left += rhs[i];
  }
  if (left > 1e-9) return Lp::kInfeasible;
  for (const auto& r : rows) {
    double lhs = 0.0;
    for (std::size_t k = 0; k < n; ++k) lhs += r.coef[k] * x[k];
    const double excess = r.equality ? std::abs(lhs - r.rhs) : lhs - r.rhs;
    if (excess > 1e-7) return Lp::kUnknown;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (x[k] < -1e-9) return Lp::kUnknown;
  }
  return Lp::kFeasible;
}

}  // namespace autonomy::planning::testing
