#include "emaphm/prognostics/health_indicator.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>

#include "emaphm/core/error.h"
#include "emaphm/prognostics/metrics.h"
#include "emaphm/prognostics/synthetic.h"

namespace emaphm::prognostics {

bool HealthIndicatorOptions::IsValid(std::string* error) const {
  if (!(ridge >= 0.0) || !std::isfinite(ridge)) {
    if (error != nullptr) *error = "ridge must be >= 0";
    return false;
  }
  if (error != nullptr) error->clear();
  return true;
}

double HealthIndicator::Evaluate(std::span<const double> features) const {
  double hi = offset;
  for (std::size_t j = 0; j < used.size(); ++j) {
    hi += weight[j] * (features[used[j]] - mean[j]) * scale[j];
  }
  return hi;
}

HealthIndicator FitHealthIndicator(const std::vector<std::vector<double>>& features,
                                   std::span<const double> stages,
                                   const HealthIndicatorOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(fmt::format("health indicator: {}", err));
  const std::size_t n = features.size();
  if (n < 2 || stages.size() != n) {
    throw InputError(
        fmt::format("health indicator: need at least two rows with a stage each "
                    "(got {} rows, {} stages)",
                    n, stages.size()));
  }
  const std::size_t p = features[0].size();
  for (std::size_t i = 0; i < n; ++i) {
    if (features[i].size() != p) {
      throw InputError(fmt::format("health indicator: row {} has {} features, row 1 has {}", i + 1,
                                   features[i].size(), p));
    }
    for (double v : features[i]) {
      if (!std::isfinite(v)) {
        throw InputError(fmt::format("health indicator: row {} has a non-finite feature", i + 1));
      }
    }
  }
  HealthIndicator h;
  for (std::size_t j = 0; j < p; ++j) {
    double s1 = 0.0, s2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      s1 += features[i][j];
      s2 += features[i][j] * features[i][j];
    }
    const double mean = s1 / n;
    const double sd = std::sqrt(std::max(0.0, s2 / n - mean * mean));
    if (!(sd > 1e-12 * std::max(1.0, std::abs(mean)))) continue;
    h.used.push_back(static_cast<int>(j));
    h.mean.push_back(mean);
    h.scale.push_back(1.0 / sd);
  }
  const auto q = static_cast<Eigen::Index>(h.used.size());
  Eigen::MatrixXd z(static_cast<Eigen::Index>(n), q);
  Eigen::VectorXd s(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) s(static_cast<Eigen::Index>(i)) = stages[i];
  h.offset = s.mean();
  for (std::size_t i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < q; ++j) {
      z(static_cast<Eigen::Index>(i), j) = (features[i][h.used[j]] - h.mean[j]) * h.scale[j];
    }
  }
  Eigen::MatrixXd a = z.transpose() * z;
  a.diagonal().array() += options.ridge * static_cast<double>(n);
  const Eigen::VectorXd w = a.ldlt().solve(z.transpose() * (s.array() - h.offset).matrix());
  h.weight.assign(w.data(), w.data() + w.size());
  return h;
}

HealthIndicator FitHealthIndicatorCrossValidated(const std::vector<std::vector<double>>& features,
                                                 std::span<const double> stages,
                                                 std::span<const int> groups,
                                                 std::span<const double> ridges, double* chosen) {
  EMAPHM_CHECK(groups.size() == features.size(), "health indicator: one group per row");
  EMAPHM_CHECK(!ridges.empty(), "health indicator: no ridge candidates");
  std::vector<int> distinct(groups.begin(), groups.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (distinct.size() < 2) {
    throw InputError("health indicator: cross-validation needs at least two groups");
  }
  double best_score = -2.0, best = ridges[0];
  for (double ridge : ridges) {
    HealthIndicatorOptions o;
    o.ridge = ridge;
    double score = 0.0;
    for (int g : distinct) {
      std::vector<std::vector<double>> train;
      std::vector<double> train_stage, test_stage, test_hi;
      for (std::size_t i = 0; i < features.size(); ++i) {
        if (groups[i] == g) continue;
        train.push_back(features[i]);
        train_stage.push_back(stages[i]);
      }
      const HealthIndicator h = FitHealthIndicator(train, train_stage, o);
      for (std::size_t i = 0; i < features.size(); ++i) {
        if (groups[i] != g) continue;
        test_stage.push_back(stages[i]);
        test_hi.push_back(h.Evaluate(features[i]));
      }
      const double rho = SpearmanRho(test_stage, test_hi);
      score += std::isnan(rho) ? -1.0 : rho;
    }
    if (score > best_score) {
      best_score = score;
      best = ridge;
    }
  }
  if (chosen != nullptr) *chosen = best;
  HealthIndicatorOptions o;
  o.ridge = best;
  return FitHealthIndicator(features, stages, o);
}

MonotonicityReport Monotonicity(std::span<const double> stages, std::span<const double> hi) {
  EMAPHM_CHECK(stages.size() == hi.size(), "monotonicity: size mismatch");
  MonotonicityReport r;
  r.cycles = static_cast<int>(stages.size());
  r.rho_cycles = SpearmanRho(stages, hi);
  std::map<double, std::vector<double>> by_stage;
  for (std::size_t i = 0; i < stages.size(); ++i) by_stage[stages[i]].push_back(hi[i]);
  for (auto& [stage, values] : by_stage) {
    r.stages.push_back(stage);
    r.median.push_back(Median(values));
  }
  r.rho_stage_medians = SpearmanRho(r.stages, r.median);
  return r;
}

}  // namespace emaphm::prognostics
