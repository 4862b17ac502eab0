#include "engine/learn/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace rulelab::learn {

namespace {

// The variables are p_0..p_{k-1} and p_noise = x[k]. Pattern g's likelihood is
// s_g = Σ_{o∈g} x_o + c·x_k.
struct Objective {
  int k;
  const std::vector<ExplanationPattern>& patterns;
  double c;

  double Value(const Eigen::VectorXd& x) const {
    double f = 0;
    for (const auto& g : patterns) {
      double s = c * x[k];
      for (int o : g.outcomes) s += x[o];
      if (s <= 0) return -INFINITY;
      f += g.weight * std::log(s);
    }
    return f;
  }

  void Derivatives(const Eigen::VectorXd& x, Eigen::VectorXd& grad, Eigen::MatrixXd& hess) const {
    const int n = k + 1;
    grad.setZero(n);
    hess.setZero(n, n);
    // Each pattern touches only its own outcomes and the noise: accumulate those entries.
    for (const auto& g : patterns) {
      double s = c * x[k];
      for (int o : g.outcomes) s += x[o];
      const double w1 = g.weight / s, w2 = g.weight / (s * s);
      for (int o : g.outcomes) {
        grad[o] += w1;
        for (int q : g.outcomes) hess(o, q) -= w2;
        hess(o, k) -= w2 * c;
        hess(k, o) -= w2 * c;
      }
      grad[k] += w1 * c;
      hess(k, k) -= w2 * c * c;
    }
  }
};

// Closed form when every pattern holds at most one outcome. With W_o the weight explained by
// outcome o, W_0 the weight only noise explains, W' = W − W_0, k' the outcomes with W_o > 0
// and c = p_min, the stationarity conditions W_o / (p_o + c q) = λ (explaining outcomes) and
// W_0 / q + c k' λ = λ (noise) give λ = W, q = W_0 / (W (1 − c k')), p_o = W_o / W − c q.
// When that q is below the noise floor f, the bound is active: q = f, λ = W' / (1 − f + c k' f),
// p_o = W_o / λ − c f, optimal iff the noise gradient c k' λ + W_0 / f does not exceed λ.
// Outcomes explaining nothing get 0. Returns false when the conditions fail (Newton decides).
bool ClosedForm(int k, const std::vector<ExplanationPattern>& patterns, double c, double floor, double tolerance,
                FitResult& r) {
  double total = 0, unexplained = 0;
  std::vector<double> w(static_cast<size_t>(k), 0.0);
  for (const auto& g : patterns) {
    if (g.outcomes.size() > 1) return false;
    total += g.weight;
    (g.outcomes.empty() ? unexplained : w[static_cast<size_t>(g.outcomes[0])]) += g.weight;
  }
  if (total <= 0) return false;
  const auto explaining = static_cast<double>(std::count_if(w.begin(), w.end(), [](double x) { return x > 0; }));
  double q = unexplained > 0 ? unexplained / (total * (1 - c * explaining)) : 0.0;
  double lambda = total;
  if (q < floor) {
    q = floor;
    const double explained = total - unexplained;
    if (explained <= 0) return false;
    lambda = explained / (1 - floor + c * explaining * floor);
    if (c * explaining * lambda + unexplained / floor > lambda * (1 + tolerance)) return false;
  }
  r.probabilities.assign(static_cast<size_t>(k), 0.0);
  for (int o = 0; o < k; ++o) {
    const double wo = w[static_cast<size_t>(o)];
    if (wo <= 0) continue;
    const double p = wo / lambda - c * q;
    if (p < 0) return false;
    r.probabilities[static_cast<size_t>(o)] = p;
  }
  r.noise = q;
  r.iterations = 0;
  return true;
}

}  // namespace

double LogLikelihood(const std::vector<ExplanationPattern>& patterns, const std::vector<double>& p, double noise,
                     double p_min) {
  double f = 0;
  for (const auto& g : patterns) {
    double s = p_min * noise;
    for (int o : g.outcomes) s += p[static_cast<size_t>(o)];
    f += g.weight * std::log(s);
  }
  return f;
}

FitResult FitProbabilities(int k, const std::vector<ExplanationPattern>& patterns, double p_min, double min_noise,
                           double tolerance) {
  FitResult r;
  if (k == 0 || patterns.empty()) {
    r.probabilities.assign(static_cast<size_t>(k), 0.0);
    r.noise = 1.0;
    if (k > 0 && patterns.empty()) {
      // Nothing to explain: any distribution is optimal; keep it uniform over the outcomes.
      for (auto& p : r.probabilities) p = (1.0 - min_noise) / k;
      r.noise = min_noise;
    }
    r.log_likelihood = LogLikelihood(patterns, r.probabilities, r.noise, p_min);
    return r;
  }
  if (ClosedForm(k, patterns, p_min, min_noise, tolerance, r)) {
    r.log_likelihood = LogLikelihood(patterns, r.probabilities, r.noise, p_min);
    return r;
  }

  // Active-set projected Newton on the simplex.
  const int n = k + 1;
  const Objective obj{k, patterns, p_min};
  double total = 0;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  // Start: each pattern's weight split evenly over its outcomes (noise for the unexplained),
  // mixed with a little of the uniform distribution so that every coordinate is interior.
  for (const auto& g : patterns) {
    total += g.weight;
    if (g.outcomes.empty()) {
      x[k] += g.weight;
    } else {
      for (int o : g.outcomes) x[o] += g.weight / static_cast<double>(g.outcomes.size());
    }
  }
  x /= total;
  x = 0.99 * x + Eigen::VectorXd::Constant(n, 0.01 / n);
  // Lower bounds: 0 for the outcomes, min_noise for the noise.
  Eigen::VectorXd lower = Eigen::VectorXd::Zero(n);
  lower[k] = min_noise;
  if (x[k] < 2 * min_noise) {
    x[k] = 2 * min_noise;
    x /= x.sum();
  }

  Eigen::VectorXd grad(n);
  Eigen::MatrixXd hess(n, n);
  double f = obj.Value(x);
  for (int it = 1; it <= 500; ++it) {
    r.iterations = it;
    obj.Derivatives(x, grad, hess);
    const double lambda = x.dot(grad);  // = total weight at any x, by homogeneity
    // KKT check, scaled: no coordinate may gain (excess ≤ tol·W), and complementary slackness
    // x_i·|excess_i| ≤ tol·W (a coordinate on its way to 0 is as good as 0).
    bool optimal = true;
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      const double excess = grad[i] - lambda;
      const double slack = x[i] - lower[i];
      if (excess > tolerance * total || slack * std::fabs(excess) > tolerance * total) optimal = false;
      if (slack > 0 || excess > tolerance * total) free.push_back(i);
    }
    if (optimal) break;
    // Newton step on the free coordinates F with Σ d = 0: with A = −H_FF (positive
    // semidefinite), d = A⁻¹(g − ν1) and ν = 1ᵀA⁻¹g / 1ᵀA⁻¹1. A tiny ridge keeps A definite
    // when two outcomes explain exactly the same experiences.
    const int m = static_cast<int>(free.size());
    Eigen::MatrixXd a(m, m);
    Eigen::VectorXd gf(m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) a(i, j) = -hess(free[static_cast<size_t>(i)], free[static_cast<size_t>(j)]);
      gf[i] = grad[free[static_cast<size_t>(i)]];
    }
    a.diagonal().array() += 1e-12 * a.diagonal().cwiseAbs().maxCoeff() + 1e-300;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
    const Eigen::VectorXd ag = ldlt.solve(gf);
    const Eigen::VectorXd a1 = ldlt.solve(Eigen::VectorXd::Ones(m));
    const double nu = ag.sum() / a1.sum();
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < m; ++i) d[free[static_cast<size_t>(i)]] = ag[i] - nu * a1[i];
    double slope = grad.dot(d);
    if (!(slope > 0) || !d.allFinite()) {
      // Not an ascent direction (a singular Hessian): fall back to the projected gradient.
      d.setZero();
      for (int i : free) d[i] = grad[i] - lambda;
      double mean = 0;
      for (int i : free) mean += d[i];
      mean /= m;
      for (int i : free) d[i] -= mean;
      slope = grad.dot(d);
      if (!(slope > 0)) break;
    }
    // Largest step that keeps x ≥ lower; a coordinate that reaches its bound is fixed there.
    double t_max = INFINITY;
    int blocking = -1;
    for (int i = 0; i < n; ++i) {
      if (d[i] < 0 && -(x[i] - lower[i]) / d[i] < t_max) {
        t_max = -(x[i] - lower[i]) / d[i];
        blocking = i;
      }
    }
    double t = std::min(1.0, t_max);
    Eigen::VectorXd next;
    double fn = -INFINITY;
    for (int ls = 0; ls < 60; ++ls) {
      next = x + t * d;
      if (t == t_max && blocking >= 0) next[blocking] = lower[blocking];
      for (int i = 0; i < n; ++i) next[i] = std::max(lower[i], next[i]);
      // Σ d = 0 keeps the sum at 1 up to rounding; renormalise the outcomes only, so the noise
      // bound stays exact.
      const double outcomes = next.head(k).sum();
      if (outcomes > 0) next.head(k) *= (1 - next[k]) / outcomes;
      fn = obj.Value(next);
      if (fn >= f + 1e-4 * t * slope || fn >= f) break;
      t *= 0.5;
    }
    if (!(fn >= f)) break;  // no progress possible in floating point
    const bool tiny = fn - f <= 1e-15 * std::max(1.0, std::fabs(f));
    x = next;
    f = fn;
    if (tiny && t < 1e-8) break;
  }
  r.probabilities.resize(static_cast<size_t>(k));
  for (int o = 0; o < k; ++o) r.probabilities[static_cast<size_t>(o)] = x[o];
  r.noise = x[k];
  r.log_likelihood = LogLikelihood(patterns, r.probabilities, r.noise, p_min);
  return r;
}

}  // namespace rulelab::learn
