#include "emaphm/ema/run.h"

#include <cmath>
#include <limits>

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

const std::vector<double>* Values(const TimeSeries& ts, const char* name) {
  const Channel* c = ts.Find(name);
  return c ? &c->values : nullptr;
}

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
  auto& m = ts->metadata();
  m["emaphm.version"] = EMAPHM_VERSION;
  m["scenario.name"] = sc.name;
  m["scenario.description"] = sc.description;
  m["scenario.file"] = sc.file;
  m["seed"] = fmt::format("{}", sc.bed.seed);
  m["configuration"] = ToString(sc.bed.configuration);
  m["fidelity"] = ToString(sc.bed.fidelity);
  m["test.control_mode"] = ToString(sc.bed.test_mode);
  m["solver.method"] = sc.sim.integrator.kind == sim::IntegratorKind::kRk4 ? "rk4" : "cvode";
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

RunResult RunScenario(const Scenario& scenario, const std::function<void(double)>& progress) {
  TestBed bed(scenario.bed, scenario.params);
  auto context = bed.CreateDefaultContext();
  sim::Simulator simulator(bed, *context, scenario.sim);
  RunResult result;
  result.summary.sim = simulator.Run(progress);
  result.series = std::move(simulator.log());
  AddScenarioMetadata(scenario, &result.series);
  RunSummary& s = result.summary;
  s.real_time_factor = s.sim.wall_seconds > 0 ? s.sim.end_time / s.sim.wall_seconds : 0.0;
  const TimeSeries& ts = result.series;
  const std::size_t n = ts.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double dt = scenario.sim.log_period;
  const auto* cmd = Values(ts, "cmd.position");
  const auto* pos = Values(ts, "test.ram.position");
  s.max_tracking_error = s.rms_tracking_error = nan;
  if (cmd && pos && n > 0) {
    double mx = 0.0, sq = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double e = (*cmd)[i] - (*pos)[i];
      mx = std::max(mx, std::fabs(e));
      sq += e * e;
    }
    s.max_tracking_error = mx;
    s.rms_tracking_error = std::sqrt(sq / static_cast<double>(n));
  }
  {
    double mx = 0.0, sq = 0.0;
    std::size_t count = 0;
    for (const char* name : {"test.motor.phase_a_current", "test.motor.phase_b_current",
                             "test.motor.phase_c_current"}) {
      if (const auto* v = Values(ts, name)) {
        for (double x : *v) {
          mx = std::max(mx, std::fabs(x));
          sq += x * x;
          ++count;
        }
      }
    }
    s.peak_phase_current = mx;
    s.rms_phase_current = count ? std::sqrt(sq / static_cast<double>(count)) : nan;
  }
  auto peak = [&](const char* name) {
    const auto* v = Values(ts, name);
    if (!v || v->empty()) return nan;
    return *std::max_element(v->begin(), v->end());
  };
  s.peak_winding_temperature = peak("test.motor.winding_temperature");
  s.peak_surface_temperature = peak("test.motor.surface_temperature");
  s.time_at_current_limit = nan;
  if (const auto* lim = Values(ts, "test.drive.current_limited")) {
    double count = 0.0;
    for (double v : *lim) count += v > 0.5 ? 1.0 : 0.0;
    s.time_at_current_limit = count * dt;
  }
  s.max_load_error = s.peak_load_force = nan;
  const auto* lc = Values(ts, "bed.load_cell.force");
  const auto* lcmd = Values(ts, "cmd.load");
  if (lc && lcmd && scenario.bed.configuration == BedConfiguration::kTestBed) {
    double mx = 0.0, pk = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      mx = std::max(mx, std::fabs((*lcmd)[i] - (*lc)[i]));
      pk = std::max(pk, std::fabs((*lc)[i]));
    }
    s.max_load_error = mx;
    s.peak_load_force = pk;
  }
  auto last = [&](const char* name) {
    const auto* v = Values(ts, name);
    return v && !v->empty() ? v->back() : nan;
  };
  s.electrical_energy = last("test.energy.electrical");
  s.copper_energy = last("test.energy.copper");
  s.final_ram_position = last("test.ram.position");
  return result;
}

}  // namespace emaphm::ema
