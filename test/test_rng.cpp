// ape::Rng: repeatable streams and the ziggurat normal's distribution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "active_pose_estimation/core/rng.h"

namespace {

double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Rng, NormalIsTheStandardNormalDensityIncludingItsTails) {
  ape::Rng rng(2026);
  const int n = 1000000;
  std::vector<double> x(n);
  double sum = 0.0, sum2 = 0.0;
  int beyond_r = 0, beyond_4 = 0, negative = 0;
  for (double& v : x) {
    v = rng.normal();
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
    sum2 += v * v;
    beyond_r += std::fabs(v) > 3.442619855899;  // drawn by the tail method
    beyond_4 += std::fabs(v) > 4.0;
    negative += v < 0;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(negative, n / 2, 5.0 * std::sqrt(n / 4.0));
  // Expected counts 2 n (1 - Phi(t)): 576 beyond r, 63 beyond 4; 5 sigma (Poisson) bounds.
  const double want_r = 2.0 * n * (1.0 - normalCdf(3.442619855899));
  const double want_4 = 2.0 * n * (1.0 - normalCdf(4.0));
  EXPECT_NEAR(beyond_r, want_r, 5.0 * std::sqrt(want_r));
  EXPECT_NEAR(beyond_4, want_4, 5.0 * std::sqrt(want_4));
  // Kolmogorov-Smirnov: the largest gap between the empirical and the normal CDF. At
  // n = 1e6, sqrt(n) D exceeds 1.95 with probability 0.001.
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double F = normalCdf(x[i]);
    d = std::max({d, F - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - F});
  }
  EXPECT_LT(std::sqrt(n) * d, 1.95);
}

TEST(Rng, TheSameSeedGivesTheSameStreamAndReseedStartsItOver) {
  ape::Rng a(5), b(5), c(6);
  std::vector<double> first;
  for (int i = 0; i < 1000; ++i) {
    const double v = a.normal();
    first.push_back(v);
    EXPECT_EQ(v, b.normal());
  }
  int same = 0;
  for (int i = 0; i < 1000; ++i) same += (c.normal() == first[i]);
  EXPECT_LT(same, 5);
  a.reseed(5);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(a.normal(), first[i]);
}

}  // namespace
