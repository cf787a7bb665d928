#include "emaphm/fusion/mode_posterior.h"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "emaphm/core/error.h"

namespace emaphm::fusion {

bool PosteriorOptions::IsValid(std::string* error) const {
  if (smoothing > 0.0 && std::isfinite(smoothing)) return true;
  if (error != nullptr) *error = "posterior smoothing must be > 0";
  return false;
}

ModePosterior::ModePosterior(const ConfusionTable& likelihood, std::vector<double> rates,
                             const PosteriorOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  const std::size_t m = likelihood.modes.size(), k = likelihood.outputs.size();
  if (m == 0 || k == 0 || likelihood.counts.size() != m || rates.size() != m) {
    throw InputError(fmt::format(
        "knowledge fusion: {} mode(s), {} output(s), {} count row(s) and {} prior rate(s) do not "
        "match",
        m, k, likelihood.counts.size(), rates.size()));
  }
  double total = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    if (!(rates[i] >= 0.0)) {
      throw InputError(fmt::format("knowledge fusion: mode '{}': prior rate {} is not >= 0",
                                   likelihood.modes[i], rates[i]));
    }
    total += rates[i];
  }
  if (!(total > 0.0)) throw InputError("knowledge fusion: every prior rate is zero");
  outputs_ = int(k);
  prior_.resize(m);
  likelihood_.assign(m, std::vector<double>(k, 0.0));
  for (std::size_t i = 0; i < m; ++i) {
    prior_[i] = rates[i] / total;
    const std::vector<double>& row = likelihood.counts[i];
    if (row.size() != k) {
      throw InputError(fmt::format("knowledge fusion: mode '{}' has {} counts for {} outputs",
                                   likelihood.modes[i], row.size(), k));
    }
    double n = 0.0;
    for (double c : row) {
      if (!(c >= 0.0)) {
        throw InputError(fmt::format("knowledge fusion: mode '{}': count {} is not >= 0",
                                     likelihood.modes[i], c));
      }
      n += c;
    }
    for (std::size_t y = 0; y < k; ++y) {
      likelihood_[i][y] = (row[y] + options.smoothing) / (n + double(k) * options.smoothing);
    }
  }
}

double ModePosterior::Likelihood(int mode, int output) const {
  return likelihood_[std::size_t(mode)][std::size_t(output)];
}

std::vector<double> ModePosterior::Posterior(int output) const {
  EMAPHM_CHECK(output >= 0 && output < outputs_, "output index out of range");
  std::vector<double> p(prior_.size());
  double z = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = prior_[i] * likelihood_[i][std::size_t(output)];
    z += p[i];
  }
  for (double& v : p) v /= z;
  return p;
}

int ModePosterior::MapMode(int output) const {
  const std::vector<double> p = Posterior(output);
  int best = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i] > p[std::size_t(best)]) best = int(i);
  }
  return best;
}

std::vector<int> ModePosterior::MapRule() const {
  std::vector<int> rule(static_cast<std::size_t>(outputs_));
  for (int y = 0; y < outputs_; ++y) rule[std::size_t(y)] = MapMode(y);
  return rule;
}

double PriorWeightedAccuracy(const ConfusionTable& table, const std::vector<double>& prior,
                             const std::vector<int>& rule) {
  EMAPHM_CHECK(prior.size() == table.counts.size(), "one prior per row");
  double weight = 0.0, sum = 0.0;
  for (std::size_t m = 0; m < table.counts.size(); ++m) {
    const std::vector<double>& row = table.counts[m];
    EMAPHM_CHECK(row.size() == rule.size(), "one rule entry per output");
    const double n = std::accumulate(row.begin(), row.end(), 0.0);
    if (!(n > 0.0)) continue;
    double correct = 0.0;
    for (std::size_t y = 0; y < row.size(); ++y) {
      if (rule[y] == int(m)) correct += row[y];
    }
    weight += prior[m];
    sum += prior[m] * correct / n;
  }
  return weight > 0.0 ? sum / weight : std::nan("");
}

}  // namespace emaphm::fusion
