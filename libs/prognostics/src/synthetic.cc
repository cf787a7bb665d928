#include "emaphm/prognostics/synthetic.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "emaphm/core/error.h"
#include "emaphm/core/numbers.h"

namespace emaphm::prognostics {

namespace dg = emaphm::degradation;

namespace {

// Index of the duty segment for a uniform draw u, by cumulative fraction.
std::size_t DrawSegment(const dg::Usage& usage, double u) {
  double cumulative = 0.0;
  for (std::size_t j = 0; j < usage.segments.size(); ++j) {
    cumulative += usage.segments[j].fraction;
    if (u < cumulative) return j;
  }
  return usage.segments.size() - 1;
}
}  // namespace

bool SyntheticOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(measurement_interval > 0.0) || !std::isfinite(measurement_interval)) {
    return fail("measurement_interval must be > 0 s");
  }
  if (!(measurement_sigma > 0.0) || !std::isfinite(measurement_sigma)) {
    return fail("measurement_sigma must be > 0");
  }
  if (!(max_duration > measurement_interval) || !std::isfinite(max_duration)) {
    return fail("max_duration must be finite and longer than measurement_interval");
  }
  if (max_duration / measurement_interval > 1e8) {
    return fail("more than 1e8 measurements per trajectory (max_duration / measurement_interval)");
  }
  if (error != nullptr) error->clear();
  return true;
}

SyntheticTrajectory GenerateTrajectory(const dg::ProgressionModel& model, const dg::Usage& usage,
                                       const SyntheticOptions& options, double end_of_life_severity,
                                       uint64_t seed) {
  RandomStream unit(seed, "synthetic.unit"), use(seed, "synthetic.usage");
  RandomStream noise(seed, "synthetic.noise");
  SyntheticTrajectory tr;
  const int np = dg::NumRateParameters(model);
  double m[2] = {1.0, 1.0};
  for (int k = 0; k < np; ++k)
    m[k] = tr.multipliers[k] = std::exp(dg::RateScatter(model, k) * unit.Normal());
  const double drift = dg::RateVolatility(model) * std::sqrt(options.measurement_interval);
  dg::ProgressionState state = dg::StateFromSeverity(model, 0.0, 0.0);
  dg::Stress segment_stress = dg::MeanStress(model, usage);
  double mission_end = usage.mission_duration > 0.0 ? 0.0 : kInf;
  tr.end_of_life = kInf;
  for (long k = 1;; ++k) {
    const double t0 = static_cast<double>(k - 1) * options.measurement_interval;
    const double t1 = static_cast<double>(k) * options.measurement_interval;
    dg::Stress mean{0.0, 0.0};
    for (double tau = t0; tau < t1;) {
      if (tau >= mission_end) {
        const auto j = DrawSegment(usage, use.Uniform());
        segment_stress = dg::StressAt(model, usage.segments[j].point);
        mission_end += usage.mission_duration;
      }
      const double piece = std::min(t1, mission_end) - tau;
      const double to_eol =
          dg::TimeToSeverity(model, segment_stress, state, m, end_of_life_severity);
      if (to_eol <= piece) {
        tr.end_of_life = tau + to_eol;
        return tr;
      }
      dg::Advance(model, segment_stress, piece, m, &state);
      mean.thermal_acceleration += segment_stress.thermal_acceleration * piece;
      mean.ram_power += segment_stress.ram_power * piece;
      tau += piece;
    }
    mean.thermal_acceleration /= options.measurement_interval;
    mean.ram_power /= options.measurement_interval;
    if (drift > 0.0) {
      for (int p = 0; p < np; ++p) m[p] *= std::exp(drift * unit.Normal());
    }
    const double severity = dg::Severity(model, state);
    tr.series.time.push_back(t1);
    tr.series.value.push_back(severity + options.measurement_sigma * noise.Normal());
    tr.series.sigma.push_back(options.measurement_sigma);
    tr.series.stress.push_back(mean);
    tr.true_severity.push_back(severity);
    if (t1 >= options.max_duration) return tr;
  }
}

bool EvaluationOptions::IsValid(std::string* error) const {
  if (runs < 1 || runs > 10000000) {
    if (error != nullptr) *error = "runs must be in [1, 1e7]";
    return false;
  }
  if (threads < 1 || threads > 1024) {
    if (error != nullptr) *error = "threads must be in [1, 1024]";
    return false;
  }
  return synthetic.IsValid(error) && tracking.IsValid(error) && metrics.IsValid(error);
}

double Median(std::vector<double> values) {
  std::erase_if(values, [](double v) { return std::isnan(v); });
  if (values.empty()) return kNaN;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + static_cast<long>(mid));
  return std::isinf(lower) || std::isinf(upper) ? (lower == upper ? lower : kNaN)
                                                : 0.5 * (lower + upper);
}

namespace {

RunEvaluation EvaluateOne(const PrognoserModel& base, PrognoserData* data,
                          const dg::Usage& true_usage, const EvaluationOptions& o, uint64_t seed) {
  RunEvaluation r;
  r.seed = seed;
  PrognoserModel model = base;
  model.options.seed = seed;
  SyntheticTrajectory tr = GenerateTrajectory(model.progression, true_usage, o.synthetic,
                                              model.options.end_of_life_severity, seed);
  r.end_of_life = tr.end_of_life;
  if (!std::isfinite(tr.end_of_life)) return r;
  if (!o.synthetic.measured_usage) tr.series.stress.clear();
  TrackingOptions tracking = o.tracking;
  tracking.initial_time = 0.0;
  const TrackingResult t = Track(model, data, tr.series, tracking);
  if (t.predictions.empty() || t.predictions.front().time >= tr.end_of_life) return r;
  r.metrics = EvaluateTrajectory(t.predictions, tr.end_of_life, o.metrics);
  r.evaluated = true;
  return r;
}

}  // namespace

EvaluationSummary AggregateEvaluations(std::vector<RunEvaluation> per_run,
                                       const MetricOptions& metrics) {
  EvaluationSummary s;
  s.runs = static_cast<int>(per_run.size());
  s.lambdas = metrics.lambdas;
  s.coverage_levels = metrics.coverage_levels;
  std::vector<double> ph, cra, conv;
  std::vector<std::vector<double>> ra(s.lambdas.size());
  std::vector<int> pass(s.lambdas.size(), 0);
  std::vector<double> inside(s.coverage_levels.size(), 0.0);
  double predictions = 0.0;
  for (const RunEvaluation& r : per_run) {
    if (!r.evaluated) continue;
    ++s.evaluated;
    const TrajectoryMetrics& m = r.metrics;
    ph.push_back(m.prognostic_horizon_fraction);
    cra.push_back(m.cumulative_relative_accuracy);
    conv.push_back(m.convergence);
    for (std::size_t l = 0; l < s.lambdas.size(); ++l) {
      pass[l] += m.alpha_lambda[l].pass;
      ra[l].push_back(m.alpha_lambda[l].relative_accuracy);
    }
    for (std::size_t c = 0; c < inside.size(); ++c) inside[c] += m.coverage[c] * m.predictions;
    predictions += m.predictions;
  }
  const double n = std::max(1, s.evaluated);
  for (std::size_t l = 0; l < s.lambdas.size(); ++l) {
    s.alpha_lambda_pass_fraction.push_back(s.evaluated > 0 ? pass[l] / n : kNaN);
    s.relative_accuracy_median.push_back(Median(ra[l]));
  }
  for (double v : inside) s.interval_coverage.push_back(predictions > 0 ? v / predictions : kNaN);
  s.prognostic_horizon_fraction_median = Median(ph);
  s.cumulative_relative_accuracy_median = Median(cra);
  s.convergence_median = Median(conv);
  s.per_run = std::move(per_run);
  return s;
}

void ForEachRun(const PrognoserModel& model, int runs, int threads,
                const std::function<void(int run, PrognoserData* data)>& work,
                const std::function<void()>& between_runs) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&] {
    PrognoserData data(model);
    for (int r = next++; r < runs; r = next++) {
      try {
        if (between_runs) between_runs();
        work(r, &data);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = runs;  // hand out no further run
        return;
      }
    }
  };
  const int n = std::max(1, std::min(threads, runs));
  std::vector<std::thread> pool;
  for (int i = 1; i < n; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

EvaluationSummary EvaluateSynthetic(const PrognoserModel& model, const dg::Usage& true_usage,
                                    const EvaluationOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(fmt::format("evaluation: {}", err));
  if (!true_usage.IsValid(&err)) throw InputError(fmt::format("evaluation usage: {}", err));
  std::vector<RunEvaluation> per_run(static_cast<std::size_t>(options.runs));
  ForEachRun(
      model, options.runs, options.threads,
      [&](int r, PrognoserData* data) {
        per_run[static_cast<std::size_t>(r)] =
            EvaluateOne(model, data, true_usage, options, options.first_seed + r);
      },
      options.between_runs);
  return AggregateEvaluations(std::move(per_run), options.metrics);
}

}  // namespace emaphm::prognostics
