#include "emaphm/ema/run.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include <fmt/format.h>

#include "emaphm/core/error.h"
#include "emaphm/ema/test_bed.h"

#ifndef EMAPHM_VERSION
#define EMAPHM_VERSION "unknown"
#endif

namespace emaphm::ema {

namespace {

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<int>(ch));
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  return fmt::format("{:.17g}", v);
}

// The run summary, accumulated over the logged rows (all outputs).
class SummaryAccumulator final : public sim::LogObserver {
 public:
  SummaryAccumulator(bool test_bed, double log_period)
      : test_bed_(test_bed), dt_(log_period) {}

  void OnStart(const sim::System& system) override {
    cmd_ = system.FindOutput("cmd.position");
    pos_ = system.FindOutput("test.ram.position");
    phase_[0] = system.FindOutput("test.motor.phase_a_current");
    phase_[1] = system.FindOutput("test.motor.phase_b_current");
    phase_[2] = system.FindOutput("test.motor.phase_c_current");
    tw_ = system.FindOutput("test.motor.winding_temperature");
    ts_ = system.FindOutput("test.motor.surface_temperature");
    lim_ = system.FindOutput("test.drive.current_limited");
    lc_ = system.FindOutput("bed.load_cell.force");
    lcmd_ = system.FindOutput("cmd.load");
    elec_ = system.FindOutput("test.energy.electrical");
    copper_ = system.FindOutput("test.energy.copper");
  }

  void OnRow(double /*t*/, std::span<const double> y) override {
    auto at = [&](int i) { return y[static_cast<std::size_t>(i)]; };
    ++rows_;
    if (cmd_ >= 0 && pos_ >= 0) {
      const double e = at(cmd_) - at(pos_);
      track_max_ = std::max(track_max_, std::fabs(e));
      track_sq_ += e * e;
    }
    for (int k = 0; k < 3; ++k) {
      if (phase_[k] < 0) continue;
      const double x = at(phase_[k]);
      current_max_ = std::max(current_max_, std::fabs(x));
      current_sq_ += x * x;
      ++current_count_;
    }
    if (tw_ >= 0) tw_max_ = std::max(tw_max_, at(tw_));
    if (ts_ >= 0) ts_max_ = std::max(ts_max_, at(ts_));
    if (lim_ >= 0 && at(lim_) > 0.5) limited_ += 1.0;
    if (lc_ >= 0 && lcmd_ >= 0) {
      load_err_ = std::max(load_err_, std::fabs(at(lcmd_) - at(lc_)));
      load_peak_ = std::max(load_peak_, std::fabs(at(lc_)));
    }
    if (elec_ >= 0) last_elec_ = at(elec_);
    if (copper_ >= 0) last_copper_ = at(copper_);
    if (pos_ >= 0) last_pos_ = at(pos_);
  }

  void Fill(RunSummary* s) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const bool any = rows_ > 0;
    const auto n = static_cast<double>(rows_);
    s->max_tracking_error = s->rms_tracking_error = nan;
    if (cmd_ >= 0 && pos_ >= 0 && any) {
      s->max_tracking_error = track_max_;
      s->rms_tracking_error = std::sqrt(track_sq_ / n);
    }
    s->peak_phase_current = current_max_;
    s->rms_phase_current =
        current_count_ ? std::sqrt(current_sq_ / static_cast<double>(current_count_)) : nan;
    s->peak_winding_temperature = tw_ >= 0 && any ? tw_max_ : nan;
    s->peak_surface_temperature = ts_ >= 0 && any ? ts_max_ : nan;
    s->time_at_current_limit = lim_ >= 0 ? limited_ * dt_ : nan;
    s->max_load_error = s->peak_load_force = nan;
    if (lc_ >= 0 && lcmd_ >= 0 && test_bed_) {
      s->max_load_error = load_err_;
      s->peak_load_force = load_peak_;
    }
    s->electrical_energy = elec_ >= 0 && any ? last_elec_ : nan;
    s->copper_energy = copper_ >= 0 && any ? last_copper_ : nan;
    s->final_ram_position = pos_ >= 0 && any ? last_pos_ : nan;
  }

 private:
  bool test_bed_;
  double dt_;
  int cmd_ = -1, pos_ = -1, phase_[3] = {-1, -1, -1}, tw_ = -1, ts_ = -1, lim_ = -1, lc_ = -1,
      lcmd_ = -1, elec_ = -1, copper_ = -1;
  int64_t rows_ = 0;
  double track_max_ = 0.0, track_sq_ = 0.0;
  double current_max_ = 0.0, current_sq_ = 0.0;
  int64_t current_count_ = 0;
  double tw_max_ = -std::numeric_limits<double>::infinity();
  double ts_max_ = -std::numeric_limits<double>::infinity();
  double limited_ = 0.0;
  double load_err_ = 0.0, load_peak_ = 0.0;
  double last_elec_ = 0.0, last_copper_ = 0.0, last_pos_ = 0.0;
};

}  // namespace

std::string RunSummary::Report() const {
  std::string s;
  auto line = [&](const char* name, double v, const char* unit) {
    if (std::isfinite(v)) s += fmt::format("  {:<28} {:>14.6g} {}\n", name, v, unit);
  };
  s += fmt::format("simulation: {}\n", sim.BriefReport());
  line("real_time_factor", real_time_factor, "");
  line("max_tracking_error", max_tracking_error, "m");
  line("rms_tracking_error", rms_tracking_error, "m");
  line("peak_phase_current", peak_phase_current, "A");
  line("rms_phase_current", rms_phase_current, "A");
  line("peak_winding_temperature", peak_winding_temperature, "K");
  line("peak_surface_temperature", peak_surface_temperature, "K");
  line("time_at_current_limit", time_at_current_limit, "s");
  line("max_load_error", max_load_error, "N");
  line("peak_load_force", peak_load_force, "N");
  line("electrical_energy", electrical_energy, "J");
  line("copper_energy", copper_energy, "J");
  line("final_ram_position", final_ram_position, "m");
  return s;
}

std::string RunSummary::ToJson() const {
  const char* term = sim.termination == sim::Termination::kFinished    ? "finished"
                     : sim.termination == sim::Termination::kNonFinite ? "non_finite"
                                                                        : "solver_failed";
  std::string s = "{\n";
  auto add = [&](const char* k, const std::string& v) {
    s += fmt::format("  \"{}\": {},\n", k, v);
  };
  add("termination", JsonString(term));
  add("message", JsonString(sim.message));
  add("end_time", JsonNumber(sim.end_time));
  add("steps", fmt::format("{}", sim.steps));
  add("derivative_evaluations", fmt::format("{}", sim.derivative_evaluations));
  add("wall_seconds", JsonNumber(sim.wall_seconds));
  add("real_time_factor", JsonNumber(real_time_factor));
  add("max_tracking_error", JsonNumber(max_tracking_error));
  add("rms_tracking_error", JsonNumber(rms_tracking_error));
  add("peak_phase_current", JsonNumber(peak_phase_current));
  add("rms_phase_current", JsonNumber(rms_phase_current));
  add("peak_winding_temperature", JsonNumber(peak_winding_temperature));
  add("peak_surface_temperature", JsonNumber(peak_surface_temperature));
  add("time_at_current_limit", JsonNumber(time_at_current_limit));
  add("max_load_error", JsonNumber(max_load_error));
  add("peak_load_force", JsonNumber(peak_load_force));
  add("electrical_energy", JsonNumber(electrical_energy));
  add("copper_energy", JsonNumber(copper_energy));
  s += fmt::format("  \"final_ram_position\": {}\n}}\n", JsonNumber(final_ram_position));
  return s;
}

void AddScenarioMetadata(const Scenario& sc, TimeSeries* ts) {
  for (auto& [k, v] : ScenarioMetadata(sc)) ts->metadata()[k] = std::move(v);
}

std::map<std::string, std::string> ScenarioMetadata(const Scenario& sc) {
  std::map<std::string, std::string> m;
  m["emaphm.version"] = EMAPHM_VERSION;
  m["scenario.name"] = sc.name;
  m["scenario.description"] = sc.description;
  m["scenario.file"] = sc.file;
  m["seed"] = fmt::format("{}", sc.bed.seed);
  m["configuration"] = ToString(sc.bed.configuration);
  m["fidelity"] = ToString(sc.bed.fidelity);
  m["test.control_mode"] = ToString(sc.bed.test_mode);
  m["solver.method"] = sc.sim.integrator.kind == sim::IntegratorKind::kRk4   ? "rk4"
                        : sc.sim.integrator.kind == sim::IntegratorKind::kRk3 ? "rk3"
                                                                                : "cvode";
  m["solver.step"] = fmt::format("{:.17g}", sc.sim.step);
  m["logging.period"] = fmt::format("{:.17g}", sc.sim.log_period);
  m["duration"] = fmt::format("{:.17g}", sc.sim.duration);
  m["profile.command"] = sc.bed.command.Describe();
  m["profile.load"] = sc.bed.load_profile.Describe();
  const auto& table = BedParameterTable();
  std::string params = "{";
  for (int i = 0; i < table.size(); ++i) {
    const auto& info = table.info(i);
    params += fmt::format("{}{}: {{\"value\": {}, \"unit\": {}}}", i ? ", " : "",
                          JsonString(info.name), JsonNumber(table.Get(sc.params, i)),
                          JsonString(info.unit));
  }
  m["parameters"] = params + "}";
  std::string faults = "[";
  for (std::size_t i = 0; i < sc.bed.faults.size(); ++i) {
    const auto& f = sc.bed.faults[i];
    faults += fmt::format(
        "{}{{\"target\": {}, \"kind\": {}, \"value\": {}, \"profile\": {}, \"preset\": {}}}",
        i ? ", " : "", JsonString(f.target), JsonString(sim::FaultKindName(f.kind)),
        f.has_value ? JsonNumber(f.value) : "null", JsonString(f.envelope.Describe()),
        JsonString(f.preset));
  }
  m["faults"] = faults + "]";
  std::string overrides = "{";
  for (std::size_t i = 0; i < sc.overrides.size(); ++i) {
    overrides += fmt::format("{}{}: {}", i ? ", " : "", JsonString(sc.overrides[i].first),
                             JsonString(sc.overrides[i].second));
  }
  m["overrides"] = overrides + "}";
  return m;
}

TimeSeries SelectScenarioChannels(TimeSeries ts, const std::vector<std::string>& patterns) {
  std::vector<std::string> names;
  for (const auto& c : ts.channels()) names.push_back(c.name);
  const auto keep = SelectChannels(names, patterns);
  if (keep.size() == names.size()) return ts;  // moved out, no copy
  TimeSeries out;
  out.time() = ts.time();
  out.metadata() = ts.metadata();
  for (const auto& n : keep) {
    const Channel* c = ts.Find(n);
    out.Add(c->name, c->unit, c->description, c->values);
  }
  return out;
}

RunResult RunScenario(const Scenario& scenario, const std::function<void(double)>& progress,
                      const RunOptions& options) {
  TestBed bed(scenario.bed, scenario.params);
  auto context = bed.CreateDefaultContext();
  sim::SimulatorOptions sim_options = scenario.sim;
  sim_options.keep_log = options.keep_series;
  sim::Simulator simulator(bed, *context, sim_options);
  SummaryAccumulator accumulator(scenario.bed.configuration == BedConfiguration::kTestBed,
                                 scenario.sim.log_period);
  simulator.AddObserver(&accumulator);
  if (options.observer) simulator.AddObserver(options.observer);
  RunResult result;
  result.summary.sim = simulator.Run(progress);
  if (options.keep_series) result.series = std::move(simulator.log());
  AddScenarioMetadata(scenario, &result.series);
  RunSummary& s = result.summary;
  s.real_time_factor = s.sim.wall_seconds > 0 ? s.sim.end_time / s.sim.wall_seconds : 0.0;
  accumulator.Fill(&s);
  return result;
}

}  // namespace emaphm::ema
