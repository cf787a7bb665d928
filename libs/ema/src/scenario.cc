// Scenario files (docs/scenario-format.md): one parser per section, in the order the checks
// have always run; fault entries and presets are in fault_presets.cc.
#include "emaphm/ema/scenario.h"

#include <fnmatch.h>

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "emaphm/core/error.h"
#include "emaphm/sim/named_enum.h"
#include "fault_presets.h"

namespace emaphm::ema {

namespace {

void ParseActuator(const yaml::Node& n, EmaConfig* cfg, ControlMode* mode) {
  if (mode) {
    n.CheckKeys({"gearbox", "back_emf", "encoder", "control_mode"});
  } else {
    n.CheckKeys({"gearbox", "back_emf", "encoder"});
  }
  cfg->gearbox = n.Get<bool>("gearbox", cfg->gearbox);
  cfg->encoder = n.Get<bool>("encoder", cfg->encoder);
  if (auto b = n.Optional("back_emf")) {
    cfg->back_emf = sim::ParseNamedEnum<BackEmfShape>(*b, "back-EMF shape");
  }
  if (mode) {
    if (auto m = n.Optional("control_mode")) {
      *mode = sim::ParseNamedEnum<ControlMode>(*m, "control mode");
    }
  }
}

void SetParameter(BedParams* p, const yaml::Node& node, const std::string& name) {
  const auto& table = BedParameterTable();
  const int idx = table.Find(name);
  if (idx < 0) {
    const std::string near = yaml::ClosestMatch(name, table.Names());
    throw node.Error(fmt::format("unknown parameter '{}'{}", name,
                                 near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
  }
  const double v = node.As<double>();
  if (auto e = ParameterValueError(idx, v); !e.empty()) throw node.Error(e);
  table.Set(*p, idx, v);
}

struct SensorKey {
  const char* suffix;
  const char* param;  // parameter prefix under <ema>.sensor.
  double Rates::*rate;
};
const SensorKey kSensorKeys[] = {
    {"sensor.ram_position", "sensor.ram_position", &Rates::ram_position},
    {"sensor.motor_angle", "sensor.motor_angle", &Rates::motor_angle},
    {"sensor.phase_current", "sensor.phase_current", &Rates::phase_current},
    {"sensor.bus_voltage", "sensor.bus_voltage", &Rates::bus},
    {"sensor.bus_current", "sensor.bus_current", &Rates::bus},
    {"sensor.winding_temperature", "sensor.winding_temperature", &Rates::temperature},
    {"sensor.surface_temperature", "sensor.surface_temperature", &Rates::temperature},
};

void ParseSensors(const yaml::Node& sensors, Scenario* s) {
  for (const auto& [key, node] : sensors.Entries()) {
    node.CheckKeys({"noise", "resolution", "rate"});
    std::string param_prefix;
    double Rates::*rate = nullptr;
    if (key == "bed.sensor.load_cell") {
      param_prefix = key;
      rate = &Rates::load_cell;
    } else {
      for (const char* ema : {"test", "load"}) {
        for (const auto& sk : kSensorKeys) {
          if (key == fmt::format("{}.{}", ema, sk.suffix)) {
            param_prefix = fmt::format("{}.{}", ema, sk.param);
            rate = sk.rate;
          }
        }
      }
    }
    if (param_prefix.empty()) {
      std::vector<std::string> names = {"bed.sensor.load_cell"};
      for (const char* ema : {"test", "load"}) {
        for (const auto& sk : kSensorKeys) names.push_back(fmt::format("{}.{}", ema, sk.suffix));
      }
      const std::string near = yaml::ClosestMatch(key, names);
      throw node.Error(fmt::format("unknown sensor '{}'{}", key,
                                   near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
    }
    if (auto n = node.Optional("noise")) SetParameter(&s->params, *n, param_prefix + ".noise");
    if (auto n = node.Optional("resolution")) {
      SetParameter(&s->params, *n, param_prefix + ".resolution");
    }
    if (node.Has("rate")) s->bed.rates.*rate = node.RequirePositive("rate");
  }
}

void CheckGrid(const yaml::Node& where, double period, double step, const std::string& what) {
  if (sim::TicksOf(period, step) < 1) {
    throw where.Error(fmt::format("{} ({:g} s) is not an integer multiple of the step {:g} s", what,
                                  period, step));
  }
}

// configuration, fidelity, duration, seed, controller rates.
void ParseBed(const yaml::Node& root, Scenario* s) {
  if (auto n = root.Optional("configuration")) {
    s->bed.configuration = sim::ParseNamedEnum<BedConfiguration>(*n, "configuration");
  }
  if (auto n = root.Optional("fidelity")) {
    s->bed.fidelity = sim::ParseNamedEnum<Fidelity>(*n, "fidelity");
  }
  if (s->bed.fidelity == Fidelity::kReduced &&
      s->bed.configuration == BedConfiguration::kMotorAlone) {
    throw root.Child("fidelity").Error("the motor-alone test needs full fidelity");
  }
  s->sim.duration = root.RequirePositive("duration");
  if (auto n = root.Optional("seed")) {
    const auto v = n->As<int64_t>();
    if (v < 0) throw n->Error("seed must be >= 0");
    s->run.seed = static_cast<uint64_t>(v);
  }
  if (auto r = root.Optional("rates")) {
    r->CheckKeys({"current_loop", "velocity_loop", "position_loop"});
    auto& rates = s->bed.rates;
    if (r->Has("current_loop")) rates.current_loop = r->RequirePositive("current_loop");
    if (r->Has("velocity_loop")) rates.velocity_loop = r->RequirePositive("velocity_loop");
    if (r->Has("position_loop")) rates.position_loop = r->RequirePositive("position_loop");
  }
}

// The solver and the step grid of the duration and the controllers.
// Defaults: full fidelity RK4 at the current-loop period; reduced fidelity RK3 at 2 ms (the
// velocity loop bounds the step; RK3 is stable on the load-cell mode there, docs/model.md).
void ParseSolver(const yaml::Node& root, Scenario* s) {
  const bool full = s->bed.fidelity == Fidelity::kFull;
  double step = full ? 1.0 / s->bed.rates.current_loop : 2.0e-3;
  s->sim.integrator.kind = full ? sim::IntegratorKind::kRk4 : sim::IntegratorKind::kRk3;
  std::optional<yaml::Node> solver = root.Optional("solver");
  if (solver) {
    solver->CheckKeys({"method", "step", "rtol", "atol"});
    if (auto m = solver->Optional("method")) {
      s->sim.integrator.kind = sim::ParseNamedEnum<sim::IntegratorKind>(*m, "solver method");
    }
    if (solver->Has("step")) step = solver->RequirePositive("step");
    if (solver->Has("rtol")) s->sim.integrator.rtol = solver->RequireInRange("rtol", 1e-14, 0.1);
    if (solver->Has("atol")) s->sim.integrator.atol = solver->RequirePositive("atol");
  }
  s->sim.step = step;
  s->bed.step = step;
  const yaml::Node step_where = solver && solver->Has("step") ? solver->Child("step") : root;
  CheckGrid(root.Child("duration"), s->sim.duration, step, "duration");
  auto& rates = s->bed.rates;
  if (full || s->bed.configuration == BedConfiguration::kMotorAlone) {
    CheckGrid(step_where, 1.0 / rates.current_loop, step, "the current-loop period");
  }
  if (!full) {
    // Reduced fidelity: loops faster than the step run once per step.
    rates.velocity_loop = std::min(rates.velocity_loop, 1.0 / step);
    rates.position_loop = std::min(rates.position_loop, 1.0 / step);
  }
  CheckGrid(step_where, 1.0 / rates.velocity_loop, step, "the velocity-loop period");
  CheckGrid(step_where, 1.0 / rates.position_loop, step, "the position-loop period");
}

// Logging: 1 kHz by default, or once per step when the step is longer (reduced fidelity).
void ParseLogging(const yaml::Node& root, Scenario* s) {
  const double step = s->sim.step;
  double log_rate = std::min(1000.0, 1.0 / step);
  s->channel_patterns = {"*"};
  if (auto l = root.Optional("logging")) {
    l->CheckKeys({"rate", "channels"});
    if (l->Has("rate")) log_rate = l->RequirePositive("rate");
    if (auto ch = l->Optional("channels")) {
      s->channel_patterns.clear();
      for (const auto& item : ch->Items()) s->channel_patterns.push_back(item.As<std::string>());
      if (s->channel_patterns.empty()) throw ch->Error("at least one channel pattern is needed");
    }
  }
  s->sim.log_period = 1.0 / log_rate;
  s->bed.log_period = s->sim.log_period;
  if (sim::TicksOf(s->sim.log_period, step) < 1) {
    throw (root.Has("logging") ? root.Child("logging") : root)
        .Error(fmt::format("the logging period {:g} s is not an integer multiple of the step {:g} s",
                           s->sim.log_period, step));
  }
}

// Every sensor's sample period on the step grid (full fidelity: not faster than the step).
void CheckSensorRates(const yaml::Node& root, const Scenario& s) {
  const double step = s.sim.step;
  const bool full = s.bed.fidelity == Fidelity::kFull;
  const auto& r = s.bed.rates;
  const std::pair<const char*, double> rates[] = {
      {"ram_position", r.ram_position}, {"motor_angle", r.motor_angle},
      {"phase_current", r.phase_current}, {"bus", r.bus},
      {"temperature", r.temperature},   {"load_cell", r.load_cell}};
  for (const auto& [name, rate] : rates) {
    const bool slower = 1.0 / rate >= step * (1.0 - 1e-9);
    if (!slower && !full) continue;
    const yaml::Node where = root.Has("sensors") ? root.Child("sensors") : root;
    if (!slower) {
      throw where.Error(fmt::format("the {} sample rate {:g} Hz exceeds the step rate {:g} Hz",
                                    name, rate, 1.0 / step));
    }
    CheckGrid(where, 1.0 / rate, step, fmt::format("the {} sample period", name));
  }
}

// actuators, parameters, sensors; then the strokes.
void ParseActuatorsAndParameters(const yaml::Node& root, Scenario* s) {
  if (auto a = root.Optional("actuators")) {
    a->CheckKeys({"test", "load"});
    if (auto t = a->Optional("test")) ParseActuator(*t, &s->bed.test, &s->bed.test_mode);
    if (auto l = a->Optional("load")) ParseActuator(*l, &s->bed.load, nullptr);
  }
  if (auto p = root.Optional("parameters")) {
    for (const auto& [key, node] : p->Entries()) SetParameter(&s->params, node, key);
  }
  if (auto sn = root.Optional("sensors")) ParseSensors(*sn, s);
  CheckSensorRates(root, *s);
  if (auto e = StrokeError(s->params); !e.empty()) {
    throw (root.Has("parameters") ? root.Child("parameters") : root).Error(e);
  }
}

// The command (by control mode) and load profiles; a position command stays inside the stroke.
void ParseProfiles(const yaml::Node& root, const std::string& base_dir, Scenario* s) {
  const bool motor_alone = s->bed.configuration == BedConfiguration::kMotorAlone;
  const bool position = s->bed.test_mode == ControlMode::kPosition;
  const sim::Profile hold =
      sim::Profile::Constant(position ? s->params.test.ram.initial_position : 0.0);
  const auto pr = root.Optional("profiles");
  if (!pr) {
    s->bed.command = hold;
    return;
  }
  const char* cmd_key = position                                    ? "position"
                        : s->bed.test_mode == ControlMode::kVelocity ? "velocity"
                                                                     : "current";
  if (motor_alone) {
    pr->CheckKeys({"load"});
  } else {
    pr->CheckKeys({cmd_key, "load"});
    if (auto c = pr->Optional(cmd_key)) {
      s->bed.command = sim::ParseProfile(*c, base_dir);
      if (position) {
        double lo = 0.0, hi = 0.0;
        s->bed.command.Bounds(s->sim.duration, &lo, &hi);
        const auto& r = s->params.test.ram;
        if (lo < r.stroke_min || hi > r.stroke_max) {
          throw c->Error(fmt::format("the position profile spans [{:g}, {:g}] m, outside the "
                                     "stroke [{:g}, {:g}] m",
                                     lo, hi, r.stroke_min, r.stroke_max));
        }
      }
    } else {
      s->bed.command = hold;
    }
  }
  if (auto l = pr->Optional("load")) s->bed.load_profile = sim::ParseProfile(*l, base_dir);
}

void ParseMotorTest(const yaml::Node& root, const std::string& base_dir, Scenario* s) {
  auto m = root.Optional("motor_test");
  if (!m) return;
  if (s->bed.configuration != BedConfiguration::kMotorAlone) {
    throw m->Error("motor_test applies to the motor-alone configuration only");
  }
  m->CheckKeys({"mode", "duty", "locked_rotor", "phase_voltages"});
  if (auto mode = m->Optional("mode")) {
    const auto v = ParseEnumName<MotorTestMode>(mode->As<std::string>());
    if (!v) throw mode->Error(fmt::format("mode must be {}", EnumChoices<MotorTestMode>()));
    s->bed.motor_test_mode = *v;
  }
  if (auto d = m->Optional("duty")) SetParameter(&s->params, *d, "bed.motor_test.duty");
  s->bed.locked_rotor = m->Get<bool>("locked_rotor", false);
  if (auto pv = m->Optional("phase_voltages")) {
    pv->CheckKeys({"a", "b", "c"});
    const char* keys[3] = {"a", "b", "c"};
    for (int k = 0; k < 3; ++k) {
      if (auto n = pv->Optional(keys[k])) s->bed.phase_voltage[k] = sim::ParseProfile(*n, base_dir);
    }
  }
}

// The scenario's faults are its own run's; the bed gets one slot per fault.
void ParseFaults(const yaml::Node& root, Scenario* s) {
  if (auto fl = root.Optional("faults")) {
    for (const auto& item : fl->Items()) {
      s->run.faults.push_back(internal::ParseFault(item, s->bed.configuration, s->params));
    }
  }
  s->bed.faults = sim::FaultSlotsOf(s->run.faults);
}

}  // namespace

std::vector<std::string> SelectChannels(const std::vector<std::string>& all,
                                        const std::vector<std::string>& patterns) {
  std::vector<std::string> out;
  for (const auto& name : all) {
    for (const auto& p : patterns) {
      if (fnmatch(p.c_str(), name.c_str(), 0) == 0) {
        out.push_back(name);
        break;
      }
    }
  }
  for (const auto& p : patterns) {
    const bool any = std::any_of(all.begin(), all.end(), [&](const std::string& n) {
      return fnmatch(p.c_str(), n.c_str(), 0) == 0;
    });
    if (!any) throw InputError(fmt::format("channel pattern '{}' matches no channel", p));
  }
  return out;
}

Scenario ParseScenario(const yaml::Node& root, const std::string& base_dir) {
  root.CheckKeys({"name", "description", "configuration", "fidelity", "duration", "seed", "solver",
                  "logging", "rates", "actuators", "parameters", "sensors", "profiles",
                  "motor_test", "faults"});
  Scenario s;
  s.name = root.Get<std::string>("name", "scenario");
  s.description = root.Get<std::string>("description", "");
  ParseBed(root, &s);
  ParseSolver(root, &s);
  ParseLogging(root, &s);
  ParseActuatorsAndParameters(root, &s);
  ParseProfiles(root, base_dir, &s);
  ParseMotorTest(root, base_dir, &s);
  ParseFaults(root, &s);
  std::string error;
  if (!s.sim.IsValid(&error)) throw root.Error(error);
  return s;
}

namespace {

/// The --set edit `key=value` of a scenario document: dotted keys walk maps (missing keys and
/// null values become maps) and sequences (by index); a bed parameter name, or a key under
/// `parameters.`, is one key of the parameters map; `sensors.<sensor name>.<field>` keeps the
/// dotted sensor name as one key. The value is parsed as YAML.
void ApplyOverride(yaml::Document& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(SourceMark{"--set", 0, 0}, assignment, "expected key=value");
  }
  const std::string key = assignment.substr(0, eq);
  const std::string value_text = assignment.substr(eq + 1);
  auto fail = [&key](const std::string& message) {
    return InputError(SourceMark{"--set", 0, 0}, key, message);
  };
  int32_t value = yaml::Document::kNone;
  try {
    value = doc.Import(yaml::Document::Parse(value_text, doc.file()));
  } catch (const yaml::SyntaxError& e) {
    throw fail(fmt::format("bad value: {}", e.problem()));
  }
  // Entry() refuses only scalars and sequences.
  auto entry = [&](int32_t node, const std::string& k, const std::string& where) {
    const int32_t v = doc.Entry(node, k);
    if (v == yaml::Document::kNone) throw fail(fmt::format("'{}' is not a map", where));
    return v;
  };
  const int32_t root = doc.root();
  if (BedParameterTable().Find(key) >= 0) {
    doc.Assign(entry(entry(root, "parameters", ""), key, "parameters"), value);
    return;
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  auto joined = [&parts](std::size_t from, std::size_t to) {
    std::string out;
    for (std::size_t j = from; j < to; ++j) out += (out.empty() ? "" : ".") + parts[j];
    return out;
  };
  if (parts.size() > 1 && parts[0] == "parameters") {
    doc.Assign(entry(entry(root, "parameters", ""), joined(1, parts.size()), "parameters"), value);
    return;
  }
  if (parts.size() > 1 && parts[0] == "sensors") {
    // sensors.<sensor name>.<field>: the sensor name is everything but the last part.
    const std::string sensor = joined(1, parts.size() - 1);
    const int32_t sensors = entry(root, "sensors", "");
    doc.Assign(entry(entry(sensors, sensor, "sensors"), parts.back(), "sensors." + sensor), value);
    return;
  }
  int32_t cur = root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    int32_t next = yaml::Document::kNone;
    if (doc.kind(cur) == yaml::Document::Kind::kSequence) {
      char* end = nullptr;
      const long idx = std::strtol(part.c_str(), &end, 10);
      if (end == part.c_str() || *end != '\0' || idx < 0 || idx >= doc.size(cur)) {
        throw fail(fmt::format("'{}' is not a valid index into a list of {}", part, doc.size(cur)));
      }
      next = doc.item(cur, static_cast<int32_t>(idx));
    } else {
      if (doc.kind(cur) == yaml::Document::Kind::kScalar) {
        throw fail(fmt::format("'{}' is not a map", key.substr(0, key.find(part) - 1)));
      }
      next = doc.Entry(cur, part);
    }
    if (i + 1 == parts.size()) {
      doc.Assign(next, value);
      return;
    }
    cur = next;
  }
}

Scenario LoadWithOverrides(yaml::Node doc, const std::vector<std::string>& overrides,
                           const std::string& base_dir) {
  if (!doc.IsMap()) throw doc.Error("a scenario must be a YAML map");
  std::vector<std::pair<std::string, std::string>> applied;
  if (!overrides.empty()) {
    yaml::Document edited = doc.document();
    for (const auto& o : overrides) {
      ApplyOverride(edited, o);
      const auto eq = o.find('=');
      applied.emplace_back(o.substr(0, eq), o.substr(eq + 1));
    }
    doc = yaml::Node(std::move(edited));
  }
  Scenario s = ParseScenario(doc, base_dir);
  s.overrides = std::move(applied);
  return s;
}

}  // namespace

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides) {
  const auto doc = yaml::Node::LoadFile(path);
  const std::string base = std::filesystem::path(path).parent_path().string();
  Scenario s = LoadWithOverrides(doc, overrides, base);
  s.file = path;
  return s;
}

Scenario LoadScenarioString(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides) {
  return LoadWithOverrides(yaml::Node::LoadString(text, name), overrides, "");
}

}  // namespace emaphm::ema
