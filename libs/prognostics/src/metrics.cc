#include "emaphm/prognostics/metrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "emaphm/core/error.h"
#include "emaphm/core/numbers.h"

namespace emaphm::prognostics {

namespace {
constexpr int kLast = kQuantileCount - 1;

// P(X <= x) and P(X < x) of the piecewise-linear CDF through the quantiles (equal at every x
// but the atoms, where quantiles repeat).
double CdfRight(const std::array<double, kQuantileCount>& q, double x) {
  if (x >= q[kLast]) return 1.0;
  if (x < q[0]) return 0.0;
  const int j = static_cast<int>(std::upper_bound(q.begin(), q.end(), x) - q.begin()) - 1;
  return (j + (x - q[j]) / (q[j + 1] - q[j])) / kLast;
}
double CdfLeft(const std::array<double, kQuantileCount>& q, double x) {
  if (x <= q[0]) return 0.0;
  if (x > q[kLast]) return 1.0;
  const int j = static_cast<int>(std::lower_bound(q.begin(), q.end(), x) - q.begin());
  return (j - 1 + (x - q[j - 1]) / (q[j] - q[j - 1])) / kLast;
}

std::vector<double> Ranks(std::span<const double> v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double average = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = average;
    i = j + 1;
  }
  return rank;
}
}  // namespace

double RulPrediction::Quantile(double q) const {
  const double pos = std::clamp(q, 0.0, 1.0) * kLast;
  const int j = std::min(static_cast<int>(pos), kLast - 1);
  const double f = pos - j;
  if (f == 0.0) return quantiles[j];
  if (std::isinf(quantiles[j + 1])) return quantiles[j + 1];
  return quantiles[j] + f * (quantiles[j + 1] - quantiles[j]);
}

double RulPrediction::ProbabilityWithin(double lo, double hi) const {
  if (!(hi >= lo)) return 0.0;
  return std::max(0.0, CdfRight(quantiles, hi) - CdfLeft(quantiles, lo));
}

void QuantilesOfSorted(std::span<const double> sorted, std::array<double, kQuantileCount>* out) {
  EMAPHM_CHECK(!sorted.empty(), "quantiles of an empty sample set");
  const double last = static_cast<double>(sorted.size() - 1);
  for (int k = 0; k < kQuantileCount; ++k) {
    const double pos = last * k / kLast;
    const auto j = static_cast<std::size_t>(pos);
    const double f = pos - static_cast<double>(j);
    if (f == 0.0 || j + 1 >= sorted.size()) {
      (*out)[k] = sorted[j];
    } else if (std::isinf(sorted[j + 1])) {
      (*out)[k] = sorted[j + 1];
    } else {
      (*out)[k] = sorted[j] + f * (sorted[j + 1] - sorted[j]);
    }
  }
}

bool MetricOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(alpha > 0.0 && alpha < 1.0)) return fail("alpha must be in (0, 1)");
  if (!(beta > 0.0 && beta <= 1.0)) return fail("beta must be in (0, 1]");
  if (!(horizon_alpha > 0.0 && horizon_alpha < 1.0)) return fail("horizon_alpha must be in (0, 1)");
  if (!std::isfinite(life_start)) return fail("life_start must be finite");
  for (double l : lambdas) {
    if (!(l >= 0.0 && l <= 1.0)) return fail(fmt::format("lambda {} is outside [0, 1]", l));
  }
  for (double c : coverage_levels) {
    if (!(c > 0.0 && c < 1.0)) return fail(fmt::format("coverage level {} is outside (0, 1)", c));
  }
  if (error != nullptr) error->clear();
  return true;
}

double RelativeAccuracy(double true_rul, double predicted_rul) {
  return 1.0 - std::abs(true_rul - predicted_rul) / true_rul;
}

double Convergence(std::span<const double> times, std::span<const double> metric,
                   double first_prediction_time) {
  EMAPHM_CHECK(times.size() == metric.size(), "convergence: size mismatch");
  if (times.size() < 2) return kNaN;
  double area = 0.0, mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i + 1 < times.size(); ++i) {
    const double dt = times[i + 1] - times[i];
    area += dt * metric[i];
    mx += (times[i + 1] * times[i + 1] - times[i] * times[i]) * metric[i];
    my += dt * metric[i] * metric[i];
  }
  if (area == 0.0) return 0.0;
  const double xc = mx / (2.0 * area);
  const double yc = my / (2.0 * area);
  return std::hypot(xc - first_prediction_time, yc);
}

double SpearmanRho(std::span<const double> x, std::span<const double> y) {
  EMAPHM_CHECK(x.size() == y.size(), "spearman: size mismatch");
  if (x.size() < 2) return kNaN;
  const std::vector<double> rx = Ranks(x), ry = Ranks(y);
  const double n = static_cast<double>(x.size());
  const double mean = (n + 1.0) / 2.0;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx == 0.0 || syy == 0.0) return kNaN;
  return sxy / std::sqrt(sxx * syy);
}

TrajectoryMetrics EvaluateTrajectory(std::span<const RulPrediction> predictions, double end_of_life,
                                     const MetricOptions& options) {
  std::string err;
  EMAPHM_CHECK(options.IsValid(&err), err);
  std::vector<const RulPrediction*> used;
  for (const auto& p : predictions) {
    if (p.time < end_of_life) used.push_back(&p);
  }
  if (used.empty()) {
    throw InputError(fmt::format("no prediction before the true end of life {} s", end_of_life));
  }
  TrajectoryMetrics m;
  m.end_of_life = end_of_life;
  m.first_prediction = used.front()->time;
  m.predictions = static_cast<int>(used.size());
  const double tp = m.first_prediction;
  const double span = end_of_life - tp;

  const double a_ph = options.horizon_alpha * (end_of_life - options.life_start);
  for (const RulPrediction* p : used) {
    const double r = end_of_life - p->time;
    if (p->ProbabilityWithin(r - a_ph, r + a_ph) >= options.beta) {
      m.prognostic_horizon = r;
      break;
    }
  }
  m.prognostic_horizon_fraction = m.prognostic_horizon / (end_of_life - options.life_start);

  for (double lambda : options.lambdas) {
    AlphaLambdaPoint pt;
    pt.lambda = lambda;
    pt.time = tp + lambda * span;
    pt.relative_accuracy = kNaN;
    for (const RulPrediction* p : used) {
      if (p->time < pt.time) continue;
      const double r = end_of_life - p->time;
      pt.evaluated = true;
      pt.prediction_time = p->time;
      pt.probability = p->ProbabilityWithin((1.0 - options.alpha) * r, (1.0 + options.alpha) * r);
      pt.pass = pt.probability >= options.beta;
      pt.relative_accuracy = RelativeAccuracy(r, p->Median());
      break;
    }
    m.alpha_lambda.push_back(pt);
  }

  double wsum = 0.0, wra = 0.0, usum = 0.0, ura = 0.0;
  std::vector<double> times, error;
  for (const RulPrediction* p : used) {
    const double r = end_of_life - p->time;
    const double ra = RelativeAccuracy(r, p->Median());
    const double w = (p->time - tp) / span;
    wsum += w;
    wra += w * ra;
    usum += 1.0;
    ura += ra;
    times.push_back(p->time);
    error.push_back(std::abs(r - p->Median()));
  }
  const bool linear = options.cra_weighting == CraWeighting::kLinear && wsum > 0.0;
  m.cumulative_relative_accuracy = linear ? wra / wsum : ura / usum;
  m.convergence_s = Convergence(times, error, tp);
  m.convergence = m.convergence_s / span;

  for (double level : options.coverage_levels) {
    int inside = 0;
    for (const RulPrediction* p : used) {
      const double r = end_of_life - p->time;
      inside += p->Quantile(0.5 - 0.5 * level) <= r && r <= p->Quantile(0.5 + 0.5 * level);
    }
    m.coverage.push_back(static_cast<double>(inside) / static_cast<double>(used.size()));
  }
  return m;
}

double WarningLeadTime(std::span<const RulPrediction> predictions, double end_of_life,
                       double required_lead, double quantile) {
  for (const RulPrediction& p : predictions) {
    if (p.time >= end_of_life) break;
    if (p.Quantile(quantile) <= required_lead) return end_of_life - p.time;
  }
  return 0.0;
}

}  // namespace emaphm::prognostics
