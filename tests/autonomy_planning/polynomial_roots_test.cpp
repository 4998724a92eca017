// Roots of polynomials built from known roots.
#include <gtest/gtest.h>

#include <random>

#include "polynomial.hpp"

namespace autonomy::planning::detail {
namespace {

Poly from_roots(const std::vector<double>& roots, double lead) {
  Poly p(lead);
  for (double r : roots) p = p * Poly(-r, 1.0);
  return p;
}

TEST(PolynomialRoots, FindsKnownRootsOfRandomPolynomials) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = 1 + trial % 8;
    std::vector<double> roots;
    for (int i = 0; i < n; ++i) roots.push_back(u(rng));
    std::sort(roots.begin(), roots.end());
    bool separated = true;
    for (int i = 1; i < n; ++i) separated &= roots[i] - roots[i - 1] > 1e-3;
    if (!separated) continue;
    const Poly p = from_roots(roots, 0.5 + trial % 3);
    double out[kMaxRoots];
    const int found = real_roots(p, -6.0, 6.0, out);
    ASSERT_EQ(found, n) << "trial " << trial;
    for (int i = 0; i < n; ++i) EXPECT_NEAR(out[i], roots[i], 1e-7) << "trial " << trial;
  }
}

TEST(PolynomialRoots, DoubleRootAndInterval) {
  const Poly p = from_roots({1.0, 1.0, 3.0}, 1.0);  // touches zero at 1
  double out[kMaxRoots];
  const int found = real_roots(p, 0.0, 2.0, out);
  ASSERT_EQ(found, 1);
  EXPECT_NEAR(out[0], 1.0, 1e-6);
  EXPECT_EQ(real_roots(p, 1.5, 2.5, out), 0);
}

TEST(PolynomialRoots, RingEliminatesTheSquareRoot) {
  // r + y s = 0 with y = sqrt(q): x - 2 - y = 0, q = x  -> x = 4 (y = 2).
  const Poly q(0.0, 1.0);
  const RootPoly e{Poly(-2.0, 1.0), Poly(-1.0)};
  double out[kMaxRoots];
  const int found = real_roots(e.r * e.r - q * (e.s * e.s), 0.0, 10.0, out);
  ASSERT_GE(found, 1);
  bool has4 = false;
  for (int i = 0; i < found; ++i) has4 |= std::abs(out[i] - 4.0) < 1e-9;
  EXPECT_TRUE(has4);
}

}  // namespace
}  // namespace autonomy::planning::detail
