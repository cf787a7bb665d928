#include "emaphm/prognostics/tracking.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "emaphm/core/error.h"
#include "emaphm/core/yaml.h"

namespace emaphm::prognostics {

namespace dg = emaphm::degradation;

bool TrackingOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(prediction_interval >= 0.0) || !std::isfinite(prediction_interval)) {
    return fail("prediction interval must be >= 0 s");
  }
  if (std::isnan(start_time)) return fail("start_time must be a number");
  if (std::isinf(initial_time)) return fail("initial_time must be finite");
  if (!(start_severity >= 0.0) || !std::isfinite(start_severity)) {
    return fail("start_severity must be >= 0");
  }
  if (error != nullptr) error->clear();
  return true;
}

TrackingResult Track(const PrognoserModel& model, PrognoserData* data,
                     const MeasurementSeries& series, const TrackingOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(fmt::format("prediction: {}", err));
  const std::size_t n = series.time.size();
  EMAPHM_CHECK(series.value.size() == n && series.sigma.size() == n,
               "measurement series: size mismatch");
  EMAPHM_CHECK(series.stress.empty() || series.stress.size() == n,
               "measurement series: stress size mismatch");
  TrackingResult r;
  if (n == 0) return r;
  const double t0 = std::isnan(options.initial_time) ? series.time[0] : options.initial_time;
  if (t0 > series.time[n - 1]) {
    throw InputError(fmt::format("initial time {} s is after the last measurement at {} s", t0,
                                 series.time[n - 1]));
  }
  Initialize(model, data, t0);
  bool started = false;
  double last_prediction = 0.0;
  int before_start = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (series.time[k] < t0) {
      ++before_start;
      continue;
    }
    const dg::Stress& stress = series.stress.empty() ? model.expected_stress : series.stress[k];
    Update(model, data, series.time[k], series.value[k], series.sigma[k], stress);
    const double t = series.time[k];
    if (!started) {
      if (t < options.start_time) continue;
      const FilterEstimate e = Estimate(model, *data);
      if (e.severity_mean < options.start_severity) continue;
      started = true;
    } else if (t - last_prediction < options.prediction_interval) {
      continue;
    }
    last_prediction = t;
    r.predictions.emplace_back();
    Predict(model, data, &r.predictions.back());
    r.estimates.push_back(Estimate(model, *data));
  }
  r.updates = data->updates;
  r.skipped = data->skipped + before_start;
  r.resamplings = data->resamplings;
  return r;
}

MeasurementSeries ExtractMeasurements(const TimeSeries& ts, const MeasurementChannels& channels,
                                      const PrognoserModel& model, const std::string& source) {
  auto get = [&](const std::string& name, const char* role) -> const Channel& {
    const Channel* c = ts.Find(name);
    if (c != nullptr) return *c;
    std::vector<std::string> names;
    for (const auto& ch : ts.channels()) names.push_back(ch.name);
    const std::string near = yaml::ClosestMatch(name, names);
    throw InputError(SourceMark{source, 0, 0}, name,
                     fmt::format("{} channel not found in the data{}", role,
                                 near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
  };
  if (channels.severity.empty()) {
    throw InputError(SourceMark{source, 0, 0}, "data.severity",
                     "no severity channel is configured for this mechanism: set data.severity");
  }
  MeasurementSeries s;
  s.time = ts.time();
  s.value = get(channels.severity, "severity").values;
  s.sigma = get(channels.sigma, "sigma").values;
  for (std::size_t k = 1; k < s.time.size(); ++k) {
    if (!(s.time[k] > s.time[k - 1])) {
      throw InputError(
          SourceMark{source, 0, 0}, "time",
          fmt::format("time must increase (row {}: {} after {})", k + 1, s.time[k], s.time[k - 1]));
    }
  }
  if (s.time.empty()) throw InputError(SourceMark{source, 0, 0}, "time", "no measurements");
  const bool has_t = !channels.winding_temperature.empty();
  const bool has_p = !channels.ram_power.empty();
  if (!has_t && !has_p) return s;
  const std::vector<double>* temp =
      has_t ? &get(channels.winding_temperature, "winding temperature").values : nullptr;
  const std::vector<double>* power = has_p ? &get(channels.ram_power, "ram power").values : nullptr;
  s.stress.resize(s.time.size());
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    dg::Stress st = model.expected_stress;
    if (temp != nullptr) {
      st.thermal_acceleration = dg::ThermalAcceleration(model.progression.insulation, (*temp)[k]);
    }
    if (power != nullptr) st.ram_power = std::abs((*power)[k]);
    if (!std::isfinite(st.thermal_acceleration) || !std::isfinite(st.ram_power)) {
      throw InputError(SourceMark{source, 0, 0},
                       has_t ? channels.winding_temperature : channels.ram_power,
                       fmt::format("non-finite usage value in row {}", k + 1));
    }
    s.stress[k] = st;
  }
  return s;
}

TimeSeries PredictionsToTimeSeries(const TrackingResult& result, const PrognoserModel& model) {
  TimeSeries ts;
  const std::size_t n = result.predictions.size();
  ts.Reserve(n);
  for (const auto& p : result.predictions) ts.time().push_back(p.time);
  auto add = [&](std::string name, std::string unit, std::string desc, auto get) {
    std::vector<double> v;
    v.reserve(n);
    for (std::size_t i = 0; i < n; ++i) v.push_back(get(i));
    ts.Add(std::move(name), std::move(unit), std::move(desc), std::move(v));
  };
  for (int q : {5, 25, 50, 75, 95}) {
    add(q == 50 ? std::string("prog.rul.median") : fmt::format("prog.rul.q{:02d}", q), "s",
        fmt::format("RUL quantile {:.2f}", q / 100.0),
        [&, q](std::size_t i) { return result.predictions[i].quantiles[q]; });
  }
  add("prog.eol.median", "s", "median predicted end-of-life time",
      [&](std::size_t i) { return result.predictions[i].time + result.predictions[i].Median(); });
  const std::string unit = dg::SeverityUnit(model.progression.mechanism);
  add("prog.severity.mean", unit, "filtered severity mean",
      [&](std::size_t i) { return result.estimates[i].severity_mean; });
  add("prog.severity.sd", unit, "filtered severity standard deviation",
      [&](std::size_t i) { return result.estimates[i].severity_sd; });
  for (int k = 0; k < dg::NumRateParameters(model.progression); ++k) {
    add(fmt::format("prog.log_rate.{}", k), "1", "posterior mean of ln m_k",
        [&, k](std::size_t i) { return result.estimates[i].log_rate_mean[k]; });
  }
  return ts;
}

}  // namespace emaphm::prognostics
