#include "engine/learn/fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "engine/core/rng.h"

namespace rulelab::learn {
namespace {

constexpr double kPMin = 1e-10;

// The obviously correct reference: EM for mixture weights, run far past convergence. Each
// iteration cannot lower the likelihood; its fixed points on the simplex are the maxima.
FitResult ReferenceEm(int k, const std::vector<ExplanationPattern>& patterns, double p_min) {
  std::vector<double> p(static_cast<size_t>(k) + 1, 1.0 / (k + 1));
  double total = 0;
  for (const auto& g : patterns) total += g.weight;
  for (int it = 0; it < 200000; ++it) {
    std::vector<double> next(p.size(), 0.0);
    for (const auto& g : patterns) {
      double s = p_min * p[static_cast<size_t>(k)];
      for (int o : g.outcomes) s += p[static_cast<size_t>(o)];
      for (int o : g.outcomes) next[static_cast<size_t>(o)] += g.weight * p[static_cast<size_t>(o)] / s;
      next[static_cast<size_t>(k)] += g.weight * p_min * p[static_cast<size_t>(k)] / s;
    }
    for (auto& x : next) x /= total;
    p = next;
  }
  FitResult r;
  r.probabilities.assign(p.begin(), p.end() - 1);
  r.noise = p.back();
  r.log_likelihood = LogLikelihood(patterns, r.probabilities, r.noise, p_min);
  return r;
}

void ExpectOnSimplex(const FitResult& r, double min_noise = 0) {
  double sum = r.noise;
  for (double p : r.probabilities) {
    EXPECT_GE(p, 0.0);
    sum += p;
  }
  EXPECT_GE(r.noise, min_noise);
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(FitProbabilities, DisjointOutcomesAreRelativeFrequencies) {
  // libPRADA fits a 12 : 2 split as 0.71 / 0.29; the maximum is 12/14 and 2/14.
  const std::vector<ExplanationPattern> patterns = {{{0}, 12.0}, {{}, 2.0}};
  const FitResult r = FitProbabilities(1, patterns, kPMin);
  ExpectOnSimplex(r);
  EXPECT_EQ(r.iterations, 0);  // closed form
  const double q = 2.0 / (14.0 * (1 - kPMin));
  EXPECT_NEAR(r.noise, q, 1e-15);
  EXPECT_NEAR(r.probabilities[0], 12.0 / 14.0 - kPMin * q, 1e-15);
  EXPECT_NEAR(r.log_likelihood, 12 * std::log(12.0 / 14.0) + 2 * std::log(kPMin * 2.0 / 14.0), 1e-9);
}

TEST(FitProbabilities, EverythingExplainedGivesZeroNoise) {
  const FitResult r = FitProbabilities(2, {{{0}, 3.0}, {{1}, 1.0}}, kPMin);
  ExpectOnSimplex(r);
  EXPECT_EQ(r.noise, 0.0);
  EXPECT_DOUBLE_EQ(r.probabilities[0], 0.75);
  EXPECT_DOUBLE_EQ(r.probabilities[1], 0.25);
}

TEST(FitProbabilities, NoiseFloorIsRespectedAndOptimal) {
  const double floor = 1e-6;
  const std::vector<ExplanationPattern> patterns = {{{0}, 3.0}, {{1}, 1.0}};
  const FitResult r = FitProbabilities(2, patterns, kPMin, floor);
  ExpectOnSimplex(r, floor);
  EXPECT_DOUBLE_EQ(r.noise, floor);
  // Any other split of the remaining mass is worse.
  for (double shift : {-1e-4, 1e-4}) {
    std::vector<double> p = r.probabilities;
    p[0] += shift;
    p[1] -= shift;
    EXPECT_LT(LogLikelihood(patterns, p, r.noise, kPMin), r.log_likelihood);
  }
}

TEST(FitProbabilities, OverlappingOutcomesMatchTheReference) {
  // Outcome 0 and 1 both explain the first group (a no-op literal), 1 and 2 the second.
  const std::vector<ExplanationPattern> patterns = {
      {{0, 1}, 5.0}, {{1, 2}, 3.0}, {{0}, 2.0}, {{2}, 1.0}, {{}, 1.0}};
  const FitResult r = FitProbabilities(3, patterns, kPMin);
  ExpectOnSimplex(r);
  EXPECT_GT(r.iterations, 0);
  const FitResult ref = ReferenceEm(3, patterns, kPMin);
  EXPECT_GE(r.log_likelihood, ref.log_likelihood - 1e-9);
  EXPECT_NEAR(r.log_likelihood, ref.log_likelihood, 1e-6);
}

TEST(FitProbabilities, RandomProblemsReachTheMaximum) {
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int k = 1 + static_cast<int>(rng.Below(5));
    std::vector<ExplanationPattern> patterns;
    const int groups = 1 + static_cast<int>(rng.Below(6));
    for (int g = 0; g < groups; ++g) {
      ExplanationPattern p;
      for (int o = 0; o < k; ++o) {
        if (rng.Bernoulli(0.4)) p.outcomes.push_back(o);
      }
      p.weight = 1 + static_cast<double>(rng.Below(10));
      patterns.push_back(p);
    }
    const FitResult r = FitProbabilities(k, patterns, kPMin);
    ExpectOnSimplex(r);
    const FitResult ref = ReferenceEm(k, patterns, kPMin);
    EXPECT_GE(r.log_likelihood, ref.log_likelihood - 1e-7) << "trial " << trial;
    // Random perturbations on the simplex never do better.
    for (int j = 0; j < 20; ++j) {
      std::vector<double> p = r.probabilities;
      double noise = r.noise;
      const size_t a = rng.Below(static_cast<uint64_t>(k) + 1), b = rng.Below(static_cast<uint64_t>(k) + 1);
      double& pa = a == static_cast<size_t>(k) ? noise : p[a];
      double& pb = b == static_cast<size_t>(k) ? noise : p[b];
      const double eps = std::min(pb, 1e-3 * rng.Uniform());
      pa += eps;
      pb -= eps;
      EXPECT_LE(LogLikelihood(patterns, p, noise, kPMin), r.log_likelihood + 1e-9);
    }
  }
}

TEST(FitProbabilities, OnlyNoise) {
  const FitResult r = FitProbabilities(0, {{{}, 4.0}}, kPMin);
  EXPECT_EQ(r.noise, 1.0);
  EXPECT_NEAR(r.log_likelihood, 4 * std::log(kPMin), 1e-9);
}

}  // namespace
}  // namespace rulelab::learn
