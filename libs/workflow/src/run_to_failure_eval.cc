// Run-to-failure trajectories and their evaluation (run_to_failure.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/core/random.h"
#include "emaphm/prognostics/report_json.h"
#include "run_to_failure_internal.h"
#include "emaphm/core/numbers.h"

namespace emaphm::workflow {

namespace dg = emaphm::degradation;
namespace pg = emaphm::prognostics;

namespace {

// Index of the mission for a uniform draw u, by cumulative fraction.
std::size_t DrawMission(const std::vector<RtfMission>& missions, double u) {
  double cumulative = 0.0;
  for (std::size_t j = 0; j < missions.size(); ++j) {
    cumulative += missions[j].fraction;
    if (u < cumulative) return j;
  }
  return missions.size() - 1;
}

ema::ParameterSetting Target(const dg::ProgressionModel& m, const dg::ProgressionState& s) {
  return {dg::FaultTarget(m.mechanism), dg::FaultTargetValue(m, s)};
}

// Segments of the usage characterisation (RunToFailureBench::mission_usage).
constexpr int kCharacterisationSegments = 1000;

// Warm-up of the thermal network before the characterisation [s]: six surface time constants
// C_s / (h A) of the nominal network.
double WarmUp(const ema::ThermalParams& p) {
  return 6.0 * p.surface_capacitance / (p.convection * p.area);
}

// The usage segment equivalent to a stress: T with AF(T) = <AF> (insulation) and |F v| = <P>
// as F = <P> at v = 1 m/s.
dg::DutySegment EquivalentSegment(const dg::ProgressionModel& m, const RtfMission& mission,
                                  const dg::Stress& stress, double mean_winding) {
  dg::DutySegment seg;
  seg.name = mission.name;
  seg.fraction = mission.fraction;
  seg.point.winding_temperature = mean_winding;
  if (m.mechanism == dg::Mechanism::kInsulation) {
    const double b = dg::ActivationTemperature(m.insulation);
    seg.point.winding_temperature = 1.0 / (1.0 / m.insulation.reference_temperature -
                                           std::log(stress.thermal_acceleration) / b);
  }
  seg.point.ram_force = stress.ram_power;
  seg.point.ram_speed = 1.0;
  return seg;
}

}  // namespace

// Lags of the thermal-memory autocovariance [segments]: ten segments cover several surface time
// constants of the bundled network (3000 s against 1200 s segments).
constexpr int kMemoryLags = 10;

double ThermalMemoryVarianceRate(const std::vector<RtfMission>& missions,
                                 const std::vector<std::size_t>& drawn,
                                 const std::vector<double>& stress,
                                 const std::vector<double>& mission_mean, double tau) {
  double mu = 0.0;
  for (std::size_t j = 0; j < missions.size(); ++j) mu += missions[j].fraction * mission_mean[j];
  const std::size_t n = drawn.size();
  std::vector<double> d(n), e(n);
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = mission_mean[drawn[k]] - mu;
    e[k] = stress[k] - mission_mean[drawn[k]];
  }
  const auto gamma = [&](const std::vector<double>& a, const std::vector<double>& b, int lag) {
    double sum = 0.0;
    for (std::size_t k = 0; k + lag < n; ++k) sum += a[k] * b[k + lag];
    return sum / static_cast<double>(n);
  };
  double total = gamma(e, e, 0);
  for (int l = 1; l <= kMemoryLags; ++l) {
    total += 2.0 * (gamma(d, e, l) + gamma(e, d, l) + gamma(e, e, l));
  }
  return tau * total;
}

RunToFailureBench::RunToFailureBench(const RtfScenario& scenario,
                                     const pg::PrognosticsConfig& config)
    : scenario_(scenario), progression_(config.progression) {
  threshold_ = std::isnan(scenario.end_of_life.severity) ? config.prognoser.end_of_life_severity
                                                         : scenario.end_of_life.severity;
  if (progression_.mechanism == dg::Mechanism::kInsulation && threshold_ > 1.0) {
    throw InputError(SourceMark{scenario.source, 0, 0}, "end_of_life.severity",
                     "a shorted fraction must be <= 1");
  }
  impl_ = std::make_unique<Impl>(scenario_);
  // Usage characterisation on the healthy unit: each mission simulated once, then a sequence of
  // kCharacterisationSegments segments drawn from the profile with the thermal state carried
  // over (after a warm-up); a mission's stress is its mean over the segments that drew it.
  const dg::ProgressionState healthy = dg::StateFromSeverity(progression_, 0.0, 0.0);
  RandomStream seeds(scenario.seed, "rtf.nominal"), draws(scenario.seed, "rtf.nominal.usage");
  std::vector<MissionRun> nominal;
  for (std::size_t j = 0; j < scenario.missions.size(); ++j) {
    nominal.push_back(impl_->RunMission(j, Target(progression_, healthy), seeds.NextU64(),
                                        scenario.thermal_step, scenario.settle_time));
  }
  const double ambient = impl_->thermal.front().ambient;
  ThermalState state{ambient, ambient, ambient};
  const std::size_t n = scenario.missions.size();
  std::vector<double> af(n, 0.0), winding(n, 0.0);
  std::vector<int> count(n, 0);
  std::vector<std::size_t> drawn;
  std::vector<double> segment_af;
  const int warm_up =
      static_cast<int>(std::ceil(WarmUp(impl_->thermal.front().params) / scenario.segment_time));
  for (int k = 0; k < warm_up + kCharacterisationSegments; ++k) {
    const std::size_t j = DrawMission(scenario.missions, draws.Uniform());
    const double start = state.winding;
    const dg::Stress stress =
        CarryThermal(nominal[j], impl_->thermal[j], scenario.segment_time, progression_, &state);
    if (k < warm_up) continue;
    drawn.push_back(j);
    segment_af.push_back(stress.thermal_acceleration);
    af[j] += stress.thermal_acceleration;
    winding[j] += 0.5 * (start + state.winding);
    ++count[j];
  }
  mission_usage_.mission_duration = scenario.segment_time;
  for (std::size_t j = 0; j < n; ++j) {
    if (count[j] == 0) {
      throw InputError(SourceMark{scenario.source, 0, 0}, "missions",
                       fmt::format("mission '{}' was never drawn in {} characterisation segments",
                                   scenario.missions[j].name, kCharacterisationSegments));
    }
    const dg::Stress mean{af[j] / count[j], nominal[j].ram_power};
    mission_usage_.segments.push_back(
        EquivalentSegment(progression_, scenario.missions[j], mean, winding[j] / count[j]));
  }
  if (progression_.mechanism == dg::Mechanism::kInsulation) {
    for (std::size_t j = 0; j < n; ++j) af[j] /= count[j];
    memory_variance_rate_ = ThermalMemoryVarianceRate(scenario.missions, drawn, segment_af, af,
                                                      scenario.segment_time);
  }
}

RunToFailureBench::~RunToFailureBench() = default;

RtfTrajectory SimulateRunToFailure(const RunToFailureBench& bench, uint64_t seed) {
  const RunToFailureBench::Impl& impl = bench.impl();
  const RtfScenario& sc = bench.scenario();
  const dg::ProgressionModel& model = bench.progression();
  RandomStream unit(seed, "rtf.unit"), use(seed, "rtf.usage");
  RandomStream segment_seeds(seed, "rtf.segment"), check_seeds(seed, "rtf.check");
  RtfTrajectory tr;
  const int np = dg::NumRateParameters(model);
  double m[dg::kMaxRateParameters] = {1.0, 1.0};
  for (int k = 0; k < np; ++k)
    m[k] = tr.multipliers[k] = std::exp(dg::RateScatter(model, k) * unit.Normal());
  const double volatility = dg::RateVolatility(model);
  dg::ProgressionState state = dg::StateFromSeverity(model, 0.0, 0.0);
  const double ambient = impl.thermal.front().ambient;
  ThermalState thermal{ambient, ambient, ambient};
  const long per_check = std::lround(sc.check_interval / sc.segment_time);
  const long segments = static_cast<long>(std::ceil(sc.max_service_time / sc.segment_time));
  // After a check has measured the detection severity, each segment is carried in `detected`
  // parts with a check after each (the mission and its run stay the segment's).
  const long detected =
      std::isfinite(sc.detected_check_interval)
          ? std::lround(sc.segment_time / sc.detected_check_interval)
          : 1;
  long parts = 1;
  dg::Stress since_check{0.0, 0.0};
  double since_time = 0.0;
  for (long k = 0; k < segments; ++k) {
    const double t0 = static_cast<double>(k) * sc.segment_time;
    const std::size_t j = DrawMission(sc.missions, use.Uniform());
    const MissionRun run = impl.RunMission(j, Target(model, state), segment_seeds.NextU64(),
                                           sc.thermal_step, sc.settle_time);
    ++tr.segments;
    const double dt = sc.segment_time / static_cast<double>(parts);
    const long segment_parts = parts;
    for (long p = 0; p < segment_parts; ++p) {
      const dg::Stress stress = CarryThermal(run, impl.thermal[j], dt, model, &thermal);
      tr.peak_winding_temperature = thermal.peak_winding;
      const double crossing =
          AdvanceSegment(model, stress, dt, m, bench.end_of_life_severity(), &state);
      if (std::isfinite(crossing)) {
        tr.end_of_life = t0 + static_cast<double>(p) * dt + crossing;
        tr.cause = EndOfLifeCause::kSeverity;
        return tr;
      }
      since_check.thermal_acceleration += stress.thermal_acceleration * dt;
      since_check.ram_power += stress.ram_power * dt;
      since_time += dt;
      if (volatility > 0.0) {
        for (int q = 0; q < np; ++q) m[q] *= std::exp(volatility * std::sqrt(dt) * unit.Normal());
      }
      if (segment_parts == 1 && (k + 1) % per_check != 0) continue;
      const double t1 = t0 + static_cast<double>(p + 1) * dt;
      const HealthCheck check =
          impl.RunCheck(Target(model, state), check_seeds.NextU64(), model.mechanism);
      ++tr.checks;
      const RtfEndOfLife& eol = sc.end_of_life;
      if (check.current_limit_fraction > eol.current_limit_fraction ||
          check.max_tracking_error > eol.tracking_tolerance) {
        tr.end_of_life = t1;
        tr.cause = check.current_limit_fraction > eol.current_limit_fraction
                       ? EndOfLifeCause::kCurrentLimit
                       : EndOfLifeCause::kTracking;
        return tr;
      }
      tr.series.time.push_back(t1);
      tr.series.value.push_back(check.severity);
      tr.series.sigma.push_back(check.sigma);
      tr.series.stress.push_back({since_check.thermal_acceleration / since_time,
                                  since_check.ram_power / since_time});
      tr.true_severity.push_back(dg::Severity(model, state));
      since_check = {0.0, 0.0};
      since_time = 0.0;
      if (check.severity >= sc.detection_severity) parts = detected;
    }
  }
  return tr;
}

RtfEvaluation EvaluateRunToFailure(const pg::PrognosticsConfig& config, const RtfScenario& scenario,
                                   int runs, uint64_t seed, int threads,
                                   const std::function<void()>& between_runs) {
  if (runs < 1 || runs > 1000000) throw InputError("--runs must be in [1, 1e6]");
  if (threads < 1 || threads > 1024) throw InputError("--threads must be in [1, 1024]");
  const RunToFailureBench bench(scenario, config);
  pg::PrognoserOptions options = config.prognoser;
  options.end_of_life_severity = bench.end_of_life_severity();
  pg::PrognoserModel base = pg::MakePrognoserModel(
      config.progression,
      scenario.expected_usage_from_missions ? bench.mission_usage() : config.usage, options);
  if (scenario.expected_usage_from_missions) {
    base.stress_variance_rate =
        std::max(0.0, base.stress_variance_rate + bench.memory_variance_rate());
  }
  const double lower = 0.5 - 0.5 * config.interval_probability;
  RtfEvaluation out;
  std::vector<pg::RunEvaluation> per_run(static_cast<std::size_t>(runs));
  out.runs.resize(static_cast<std::size_t>(runs));
  pg::ForEachRun(base, runs, threads, [&](int r, pg::PrognoserData* data) {
    const uint64_t run_seed = RandomStream(seed, fmt::format("rtf.run.{}", r)).NextU64();
    RtfTrajectory tr = SimulateRunToFailure(bench, run_seed);
    pg::RunEvaluation& ev = per_run[static_cast<std::size_t>(r)];
    RtfRunResult& rr = out.runs[static_cast<std::size_t>(r)];
    ev.seed = rr.seed = run_seed;
    ev.end_of_life = tr.end_of_life;
    rr.cause = tr.cause;
    if (!std::isfinite(tr.end_of_life)) return;
    const bool warn = std::isfinite(scenario.end_of_life.required_lead);
    if (warn) rr.warning_lead = 0.0;  // failed before the first health check: no warning
    if (tr.series.time.empty()) return;
    if (!scenario.measured_usage) tr.series.stress.clear();
    pg::PrognoserModel model = base;
    model.options.seed = run_seed;
    pg::TrackingOptions tracking = config.tracking;
    tracking.initial_time = 0.0;
    const pg::TrackingResult t = pg::Track(model, data, tr.series, tracking);
    if (warn) {
      rr.warning_lead = pg::WarningLeadTime(t.predictions, tr.end_of_life,
                                            scenario.end_of_life.required_lead, lower);
    }
    if (t.predictions.empty() || t.predictions.front().time >= tr.end_of_life) return;
    ev.metrics = pg::EvaluateTrajectory(t.predictions, tr.end_of_life, config.metrics);
    ev.evaluated = true;
  }, between_runs);
  out.summary = pg::AggregateEvaluations(std::move(per_run), config.metrics);
  if (std::isfinite(scenario.end_of_life.required_lead)) {
    std::vector<double> leads;
    int timely = 0;
    for (const RtfRunResult& r : out.runs) {
      if (std::isnan(r.warning_lead)) continue;
      leads.push_back(r.warning_lead);
      timely += r.warning_lead >= scenario.end_of_life.required_lead;
    }
    if (!leads.empty()) {
      std::sort(leads.begin(), leads.end());
      out.warning_lead_median = pg::Median(leads);
      const double pos = 0.1 * static_cast<double>(leads.size() - 1);
      const std::size_t i = static_cast<std::size_t>(pos);
      const double w = pos - static_cast<double>(i);
      out.warning_lead_p10 =
          i + 1 < leads.size() ? (1.0 - w) * leads[i] + w * leads[i + 1] : leads[i];
      out.timely_warning_probability = static_cast<double>(timely) / leads.size();
    }
  }
  return out;
}

nlohmann::json RunToFailureToJson(const RtfEvaluation& e, const pg::PrognosticsConfig& config,
                                  const RtfScenario& scenario) {
  nlohmann::json j = pg::EvaluationToJson(e.summary, config);
  j["source"] = "simulated run-to-failure trajectories";
  j["scenario"] = scenario.source;
  j["seed"] = scenario.seed;
  nlohmann::json causes = nlohmann::json::object();
  for (const auto& entry : EnumNames(EndOfLifeCause{})) causes[std::string(entry.name)] = 0;
  for (std::size_t r = 0; r < e.runs.size(); ++r) {
    const RtfRunResult& rr = e.runs[r];
    causes[std::string(EnumName(rr.cause))] =
        causes[std::string(EnumName(rr.cause))].get<int>() + 1;
    nlohmann::json& pr = j["per_run"][r];
    pr["end_of_life_cause"] = EnumName(rr.cause);
    if (std::isfinite(scenario.end_of_life.required_lead)) {
      pr["warning_lead_s"] = JsonNumber(rr.warning_lead);
    }
  }
  j["end_of_life_causes"] = causes;
  if (std::isfinite(scenario.end_of_life.required_lead)) {
    j["warning"] = {{"required_lead_s", scenario.end_of_life.required_lead},
                    {"lower_quantile", 0.5 - 0.5 * config.interval_probability},
                    {"lead_median_s", JsonNumber(e.warning_lead_median)},
                    {"lead_p10_s", JsonNumber(e.warning_lead_p10)},
                    {"timely_probability", JsonNumber(e.timely_warning_probability)}};
    if (!scenario.design_algorithm.empty()) j["warning"]["algorithm"] = scenario.design_algorithm;
  }
  return j;
}

}  // namespace emaphm::workflow
