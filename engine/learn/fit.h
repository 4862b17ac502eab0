// Maximum-likelihood outcome probabilities of one rule (Pasula et al. 2007, §5.1.2).
//
// For fixed outcomes the log-likelihood of the rule's experiences is
//
//   L(p) = Σ_e w_e · log( Σ_{o explains e} p_o  +  p_min · p_noise ),   p on the simplex,
//
// a concave function of p. Experiences explained by the same set of outcomes contribute
// identically, so the problem is stated over explanation patterns with summed weights. It is
// solved exactly: in closed form when every pattern holds at most one outcome and the noise
// term cannot matter, otherwise by an active-set projected Newton method (Eigen), run until
// the KKT conditions hold to `tolerance`. libPRADA instead used Rprop with penalty terms,
// which leaves the probabilities off the maximum (a 12:2 split fitted as 0.71, not 0.857).
#pragma once

#include <cstdint>
#include <vector>

namespace rulelab::learn {

// A set of experiences explained by exactly the outcomes in `outcomes` (indices, ascending),
// with their summed weight. An empty set means: only the noise outcome explains them.
struct ExplanationPattern {
  std::vector<int> outcomes;
  double weight = 0;
};

struct FitResult {
  std::vector<double> probabilities;  // per outcome
  double noise = 0;                   // p_noise
  double log_likelihood = 0;          // L(p) at the returned p
  int iterations = 0;                 // Newton iterations (0: closed form)
};

// REQUIRES: p_min > 0; 0 <= min_noise < 1; pattern outcome indices in [0, num_outcomes).
// The noise probability is kept at or above `min_noise`, so that a learned rule never gives
// an experience it has not seen probability 0 (libPRADA floors it at 1e-5).
// `tolerance` bounds the relative KKT residual: |∂L/∂p_o − λ| ≤ tolerance · W for every
// outcome with p_o > 0, and ∂L/∂p_o ≤ λ (1 + tolerance) for p_o = 0, where W is the total weight.
FitResult FitProbabilities(int num_outcomes, const std::vector<ExplanationPattern>& patterns, double p_min,
                           double min_noise = 0, double tolerance = 1e-10);

// L(p) for given probabilities (the objective above).
double LogLikelihood(const std::vector<ExplanationPattern>& patterns, const std::vector<double>& p, double noise,
                     double p_min);

}  // namespace rulelab::learn
