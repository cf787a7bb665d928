// Run-to-failure trajectories: reduced-fidelity mission segments with the thermal state carried
// over, the damage advanced by the laws, full-fidelity health checks through diagnosis
// (run_to_failure.h has the scheme and its equations).
#include "emaphm/workflow/run_to_failure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/core/random.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/ema/blocks.h"
#include "emaphm/ema/scenario.h"
#include "run_to_failure_internal.h"
#include "emaphm/core/numbers.h"

namespace emaphm::workflow {

namespace dg = emaphm::degradation;
namespace dx = emaphm::diagnosis;
namespace pg = emaphm::prognostics;

namespace {

constexpr const char* kCopperEnergy = "test.energy.copper";
constexpr const char* kWindingTemperature = "test.motor.winding_temperature";
constexpr const char* kLoadForce = "bed.load_cell.force";
constexpr const char* kRamVelocity = "test.ram.velocity";

// Linear interpolation of (t, v) at x, t ascending; clamped at the ends.
double Interpolate(const std::vector<double>& t, const std::vector<double>& v, double x) {
  if (x <= t.front()) return v.front();
  if (x >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  const double w = (x - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}

const std::vector<double>& ChannelValues(const TimeSeries& ts, const char* name,
                                         const std::string& scenario) {
  const Channel* c = ts.Find(name);
  if (c == nullptr) {
    throw InputError(
        fmt::format("{}: the mission run does not log '{}' (add it to "
                    "logging.channels; run-to-failure needs {}, {}, {} and {})",
                    scenario, name, kCopperEnergy, kWindingTemperature, kLoadForce, kRamVelocity));
  }
  return c->values;
}

// The diagnosis mode whose severity measures the mechanism's severity.
int SeverityMode(dg::Mechanism m) {
  return m == dg::Mechanism::kInsulation ? dx::kModeWindingShort : dx::kModeBearingWear;
}

}  // namespace

MissionRun SummariseMission(const TimeSeries& ts, double thermal_step, double settle,
                            const std::string& scenario) {
  const std::vector<double>& t = ts.time();
  if (t.size() < 2 || t.back() - t.front() <= settle) {
    throw InputError(fmt::format("{}: the mission run is not longer than duty.settle_time ({} s)",
                                 scenario, settle));
  }
  const auto& energy = ChannelValues(ts, kCopperEnergy, scenario);
  const auto& tw = ChannelValues(ts, kWindingTemperature, scenario);
  const auto& force = ChannelValues(ts, kLoadForce, scenario);
  const auto& velocity = ChannelValues(ts, kRamVelocity, scenario);
  MissionRun m;
  const double start = t.front() + settle;
  m.duration = t.back() - start;
  const int bins = std::max(1, static_cast<int>(std::lround(m.duration / thermal_step)));
  m.step = m.duration / bins;
  m.heat.resize(static_cast<std::size_t>(bins));
  m.winding_temperature.resize(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) {
    const double a = start + b * m.step, z = a + m.step;
    m.heat[b] = (Interpolate(t, energy, z) - Interpolate(t, energy, a)) / m.step;
    m.winding_temperature[b] = Interpolate(t, tw, 0.5 * (a + z));
  }
  double work = 0.0;  // integral of |F v| dt over [start, end], trapezoid
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] <= start) continue;
    const double a = std::max(t[i - 1], start);
    const double pa = std::abs(Interpolate(t, force, a) * Interpolate(t, velocity, a));
    work += 0.5 * (t[i] - a) * (std::abs(force[i] * velocity[i]) + pa);
  }
  m.ram_power = work / m.duration;
  return m;
}

dg::Stress CarryThermal(const MissionRun& m, const ThermalSetting& th, double service_time,
                        const dg::ProgressionModel& model, ThermalState* state) {
  const ema::ThermalCoefficients c = ema::MakeThermalCoefficients(th.params);
  const auto heat_at = [&](std::size_t b, double t_w) {
    return m.heat[b] * (1.0 + th.temperature_coefficient * (t_w - th.reference_temperature)) /
           (1.0 +
            th.temperature_coefficient * (m.winding_temperature[b] - th.reference_temperature));
  };
  const auto af = [&](double t_w) {
    return model.mechanism == dg::Mechanism::kInsulation
               ? dg::ThermalAcceleration(model.insulation, t_w)
               : 1.0;
  };
  const long steps = std::max(1L, std::lround(service_time / m.step));
  const double h = service_time / static_cast<double>(steps);
  const std::size_t bins = m.heat.size();
  double w = state->winding, s = state->surface, af_prev = af(w), af_sum = 0.0;
  for (long k = 0; k < steps; ++k) {
    const std::size_t b = static_cast<std::size_t>(k) % bins;
    // RK4 with the bin's heat evaluated at each stage's winding temperature.
    double k1w, k1s, k2w, k2s, k3w, k3s, k4w, k4s;
    ema::ThermalDerivatives(c, heat_at(b, w), w, s, th.ambient, &k1w, &k1s);
    const double w2 = w + 0.5 * h * k1w, s2 = s + 0.5 * h * k1s;
    ema::ThermalDerivatives(c, heat_at(b, w2), w2, s2, th.ambient, &k2w, &k2s);
    const double w3 = w + 0.5 * h * k2w, s3 = s + 0.5 * h * k2s;
    ema::ThermalDerivatives(c, heat_at(b, w3), w3, s3, th.ambient, &k3w, &k3s);
    const double w4 = w + h * k3w, s4 = s + h * k3s;
    ema::ThermalDerivatives(c, heat_at(b, w4), w4, s4, th.ambient, &k4w, &k4s);
    w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    s += h / 6.0 * (k1s + 2.0 * k2s + 2.0 * k3s + k4s);
    const double af_next = af(w);
    af_sum += 0.5 * h * (af_prev + af_next);
    af_prev = af_next;
    state->peak_winding = std::max(state->peak_winding, w);
  }
  state->winding = w;
  state->surface = s;
  return {af_sum / service_time, m.ram_power};
}

double AdvanceSegment(const dg::ProgressionModel& model, const dg::Stress& stress, double duration,
                      const double* scales, double threshold, dg::ProgressionState* state) {
  const double to_end = dg::TimeToSeverity(model, stress, *state, scales, threshold);
  if (to_end <= duration) {
    dg::Advance(model, stress, to_end, scales, state);
    return to_end;
  }
  dg::Advance(model, stress, duration, scales, state);
  return kInf;
}

RunToFailureBench::Impl::Impl(const RtfScenario& s) {
  for (const RtfMission& m : s.missions) {
    missions.push_back(
        std::make_unique<ema::ScenarioRunner>(ema::LoadScenarioFile(s.duty_scenario, m.overrides)));
    const ema::BedParams& p = missions.back()->scenario().params;
    thermal.push_back({p.test.thermal, p.ambient_temperature, p.test.motor.temperature_coefficient,
                       p.test.motor.reference_temperature});
  }
  check = std::make_unique<ema::ScenarioRunner>(ema::LoadScenarioFile(s.check_scenario));
  diagnosis = dx::LoadDiagnosisConfig(s.diagnosis_config);
  if (diagnosis.calibration_path.empty()) {
    throw InputError(SourceMark{s.diagnosis_config, 0, 0}, "calibration",
                     "run-to-failure health checks need the config's calibration file");
  }
  calibration =
      dx::CalibrationFromJson(ReadJsonFile(diagnosis.calibration_path), diagnosis.calibration_path);
}

RunToFailureBench::Impl::~Impl() = default;

pg::LostMotionEstimate RunToFailureBench::Impl::LostMotion(const TimeSeries& ts) const {
  const auto channel = [&](const char* name) -> const std::vector<double>& {
    const Channel* c = ts.Find(name);
    if (c == nullptr) {
      throw InputError(SourceMark{check->scenario().file, 0, 0}, "logging.channels",
                       fmt::format("the screw-wear health check must log '{}'", name));
    }
    return c->values;
  };
  const ema::EmaParams& p = check->scenario().params.test;
  pg::LostMotionOptions o;
  o.transmission = p.screw.lead / (2.0 * std::numbers::pi * p.gearbox.ratio);
  try {
    return pg::EstimateLostMotion(ts.time(), channel("test.sensor.motor_angle"),
                                  channel("test.sensor.ram_position"),
                                  channel("bed.sensor.load_cell"), o);
  } catch (const InputError& e) {
    throw InputError(SourceMark{check->scenario().file, 0, 0}, "profiles.load", e.what());
  }
}

MissionRun RunToFailureBench::Impl::RunMission(std::size_t j, const ema::ParameterSetting& target,
                                               uint64_t seed, double thermal_step,
                                               double settle) const {
  const ema::ScenarioRunner& runner = *missions[j];
  ema::RunSetup setup = runner.scenario().run;
  setup.seed = seed;
  setup.parameters.push_back(target);
  std::string why;
  if (!runner.ValidateRunSetup(setup, &why)) {
    throw std::runtime_error(fmt::format("mission run: {}", why));
  }
  const ema::RunResult r = runner.Run(setup);
  if (!r.summary.sim.ok()) {
    throw std::runtime_error(fmt::format("{}: mission run (seed {}) failed: {}",
                                         runner.scenario().file, seed, r.summary.sim.message));
  }
  return SummariseMission(r.series, thermal_step, settle, runner.scenario().file);
}

HealthCheck RunToFailureBench::Impl::RunCheck(const ema::ParameterSetting& target, uint64_t seed,
                                              dg::Mechanism mechanism) const {
  ema::RunSetup setup = check->scenario().run;
  setup.seed = seed;
  setup.parameters.push_back(target);
  std::string why;
  if (!check->ValidateRunSetup(setup, &why)) {
    throw std::runtime_error(fmt::format("health check: {}", why));
  }
  const ema::RunResult r = check->Run(setup);
  HealthCheck out;
  if (!r.summary.sim.ok()) {
    throw std::runtime_error(fmt::format("{}: health check (seed {}) failed: {}",
                                         check->scenario().file, seed, r.summary.sim.message));
  }
  const double duration = r.series.time().back() - r.series.time().front();
  out.current_limit_fraction = r.summary.time_at_current_limit / duration;
  out.max_tracking_error = r.summary.max_tracking_error;
  if (mechanism == dg::Mechanism::kScrewWear) {
    const pg::LostMotionEstimate lm = LostMotion(r.series);
    out.severity = lm.backlash;
    out.sigma = lm.sigma;
    return out;
  }
  dx::ExtractOptions eo = diagnosis.options.extract;
  eo.source_name = fmt::format("{} (health check, seed {})", check->scenario().file, seed);
  const dx::SampleData samples = dx::ExtractSamples(r.series, diagnosis.options.signals, eo);
  const dx::DiagnosisResult res = dx::Diagnose(samples, calibration, diagnosis.options);
  const int mode = SeverityMode(mechanism);
  double sum = 0.0, sum2 = 0.0, var = 0.0;
  int n = 0;
  for (const dx::WindowRecord& w : res.windows) {
    const double y = w.diagnosis.severity[mode], sd = w.diagnosis.severity_sigma[mode];
    if (!std::isfinite(y) || !std::isfinite(sd)) continue;
    sum += y;
    sum2 += y * y;
    var += sd * sd;
    ++n;
  }
  if (n == 0) {
    out.severity = out.sigma = kNaN;
    return out;
  }
  const dx::WindowOptions& wo = diagnosis.options.window;
  const double independent = std::max(1.0, ((n - 1) * wo.step + wo.length) / wo.length);
  const double mean = sum / n;
  const double spread = n > 1 ? std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) : 0.0;
  out.severity = mean;
  out.sigma = std::sqrt(std::max(var / n, spread) / independent);
  return out;
}

}  // namespace emaphm::workflow
