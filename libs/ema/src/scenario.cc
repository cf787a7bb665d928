#include "emaphm/ema/scenario.h"

#include <fnmatch.h>

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::ema {

namespace {

const std::vector<PresetInfo> kPresets = {
    {"power-loss", "loss of motor power: gain 0 on <ema>.drive.voltage_command",
     "ema: test"},
    {"winding-short", "shorted turns in one phase: gain (1 - severity) on "
                      "<ema>.motor.phase_<phase>.turns_fraction",
     "ema: test, phase: a, severity: 0.2"},
    {"bearing-wear", "extra bearing friction torque = severity x motor torque capacity (offset on "
                     "<ema>.bearing.friction)",
     "ema: test, severity: 0.05"},
    {"position-sensor", "LVDT fault on <ema>.sensor.ram_position: bias [m], noise [m] or drift "
                        "[m/s]",
     "ema: test, mode: bias, value: 1e-3"},
    {"jam", "ball-return seizure: extra Coulomb force at the nut (offset on <ema>.screw.jam_force)",
     "ema: test, force: 20000"},
    {"backlash", "free play in the drivetrain (offset on <ema>.screw.backlash) [m]",
     "ema: test, value: 5e-4"},
    {"demagnetization", "magnet flux loss: gain (1 - severity) on <ema>.motor.flux_fraction",
     "ema: test, severity: 0.2"},
    {"stuck-sensor", "a sensor output stuck at its value at onset (or at `value`)",
     "signal: test.sensor.ram_position"},
};

double ParamValue(const yaml::Node& n) { return n.As<double>(); }

ControlMode ParseMode(const yaml::Node& n) {
  const auto s = n.As<std::string>();
  if (s == "position") return ControlMode::kPosition;
  if (s == "velocity") return ControlMode::kVelocity;
  if (s == "torque") return ControlMode::kTorque;
  throw n.Error(fmt::format("unknown control mode '{}' (expected position, velocity or torque)", s));
}

void ParseActuator(const yaml::Node& n, EmaConfig* cfg, ControlMode* mode) {
  if (mode) {
    n.CheckKeys({"gearbox", "back_emf", "encoder", "control_mode"});
  } else {
    n.CheckKeys({"gearbox", "back_emf", "encoder"});
  }
  cfg->gearbox = n.Get<bool>("gearbox", cfg->gearbox);
  cfg->encoder = n.Get<bool>("encoder", cfg->encoder);
  if (auto b = n.Optional("back_emf")) {
    const auto s = b->As<std::string>();
    if (s == "trapezoidal") {
      cfg->back_emf = BackEmfShape::kTrapezoidal;
    } else if (s == "sinusoidal") {
      cfg->back_emf = BackEmfShape::kSinusoidal;
    } else {
      throw b->Error(fmt::format("unknown back-EMF shape '{}' (expected trapezoidal or sinusoidal)", s));
    }
  }
  if (mode) {
    if (auto m = n.Optional("control_mode")) *mode = ParseMode(*m);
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
  const double v = ParamValue(node);
  const auto& info = table.info(idx);
  if (!info.Accepts(v)) {
    throw node.Error(fmt::format("value {:g} {} of '{}' is outside its valid range {}", v,
                                 info.unit, name, info.RangeText()));
  }
  if (name.ends_with("pole_pairs") && v != std::floor(v)) {
    throw node.Error("pole_pairs must be an integer");
  }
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

sim::Fault ParseFault(const yaml::Node& item, const Scenario& s, std::vector<sim::Fault>* extra) {
  item.ExpectMap();
  sim::Fault f;
  f.mark = item.mark();
  auto envelope = [&]() {
    return item.Has("profile") ? sim::ParseFaultEnvelope(item.Child("profile"))
                               : sim::FaultEnvelope{};
  };
  auto ema_name = [&]() {
    const std::string e = item.Get<std::string>("ema", "test");
    if (e != "test" && e != "load") throw item.Child("ema").Error("ema must be 'test' or 'load'");
    if (e == "load" && s.bed.configuration != BedConfiguration::kTestBed) {
      throw item.Child("ema").Error("this configuration has no load EMA");
    }
    return e;
  };
  if (item.Has("preset")) {
    const auto pnode = item.Child("preset");
    const auto preset = pnode.As<std::string>();
    f.preset = preset;
    if (preset == "power-loss") {
      item.CheckKeys({"preset", "ema", "profile"});
      f.target = ema_name() + ".drive.voltage_command";
      f.kind = sim::FaultKind::kGain;
      f.value = 0.0;
    } else if (preset == "winding-short") {
      item.CheckKeys({"preset", "ema", "phase", "severity", "profile"});
      const auto phase = item.Get<std::string>("phase", "a");
      if (phase != "a" && phase != "b" && phase != "c") {
        throw item.Child("phase").Error("phase must be a, b or c");
      }
      f.target = fmt::format("{}.motor.phase_{}.turns_fraction", ema_name(), phase);
      f.kind = sim::FaultKind::kGain;
      f.value = 1.0 - (item.Has("severity") ? item.RequireInRange("severity", 0.0, 0.99) : 0.2);
    } else if (preset == "bearing-wear") {
      item.CheckKeys({"preset", "ema", "severity", "profile"});
      f.target = ema_name() + ".bearing.friction";
      f.kind = sim::FaultKind::kOffset;
      f.value = item.Has("severity") ? item.RequireInRange("severity", 0.0, 1.0) : 0.05;
    } else if (preset == "position-sensor") {
      item.CheckKeys({"preset", "ema", "mode", "value", "profile"});
      f.target = ema_name() + ".sensor.ram_position";
      const auto mode_node = item.Optional("mode");
      const auto mode = mode_node ? mode_node->As<std::string>() : std::string("bias");
      if (mode == "bias") {
        f.kind = sim::FaultKind::kBias;
      } else if (mode == "noise") {
        f.kind = sim::FaultKind::kNoise;
      } else if (mode == "drift") {
        f.kind = sim::FaultKind::kDrift;
      } else {
        throw mode_node->Error("mode must be bias, noise or drift");
      }
      f.value = item.Get<double>("value", 1e-3);
      if (f.kind == sim::FaultKind::kNoise && f.value < 0.0) {
        throw item.Child("value").Error("noise standard deviation must be >= 0");
      }
    } else if (preset == "jam") {
      item.CheckKeys({"preset", "ema", "force", "profile"});
      f.target = ema_name() + ".screw.jam_force";
      f.kind = sim::FaultKind::kOffset;
      f.value = item.Has("force") ? item.RequirePositive("force") : 2.0e4;
    } else if (preset == "backlash") {
      item.CheckKeys({"preset", "ema", "value", "profile"});
      f.target = ema_name() + ".screw.backlash";
      f.kind = sim::FaultKind::kOffset;
      f.value = item.Has("value") ? item.RequireInRange("value", 0.0, 0.01) : 5e-4;
    } else if (preset == "demagnetization") {
      item.CheckKeys({"preset", "ema", "severity", "profile"});
      f.target = ema_name() + ".motor.flux_fraction";
      f.kind = sim::FaultKind::kGain;
      f.value = 1.0 - (item.Has("severity") ? item.RequireInRange("severity", 0.0, 0.99) : 0.2);
    } else if (preset == "stuck-sensor") {
      item.CheckKeys({"preset", "signal", "value", "profile"});
      f.target = item.Get<std::string>("signal", "test.sensor.ram_position");
      f.kind = sim::FaultKind::kStuck;
      f.has_value = item.Has("value");
      f.value = f.has_value ? item.Require<double>("value") : 0.0;
    } else {
      std::vector<std::string> names;
      for (const auto& p : kPresets) names.push_back(p.name);
      const std::string near = yaml::ClosestMatch(preset, names);
      throw pnode.Error(fmt::format("unknown fault preset '{}'{}", preset,
                                    near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
    }
    f.envelope = envelope();
  } else {
    item.CheckKeys({"target", "kind", "value", "profile"});
    f.target = item.Require<std::string>("target");
    f.kind = sim::ParseFaultKind(item.Child("kind"));
    f.has_value = item.Has("value");
    if (f.kind != sim::FaultKind::kStuck) f.value = item.Require<double>("value");
    else if (f.has_value) f.value = item.Require<double>("value");
    f.envelope = envelope();
  }
  (void)extra;
  // Validate the target against this configuration.
  const auto signals = TestBed::Signals(s.bed.configuration);
  const bool is_signal = std::any_of(signals.begin(), signals.end(),
                                     [&](const SignalInfo& si) { return si.name == f.target; });
  const auto& table = BedParameterTable();
  const int param = table.Find(f.target);
  const yaml::Node where = item.Has("target") ? item.Child("target") : item;
  if (!is_signal && param < 0) {
    std::vector<std::string> names = table.Names();
    for (const auto& si : signals) names.push_back(si.name);
    const std::string near = yaml::ClosestMatch(f.target, names);
    throw where.Error(fmt::format("unknown fault target '{}'{} (see `emaphm targets`)", f.target,
                                  near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
  }
  if (is_signal && !f.IsSignalKind()) {
    throw where.Error(fmt::format("'{}' is a signal: use gain, bias, noise, stuck or drift",
                                  f.target));
  }
  if (param >= 0) {
    if (!f.IsParameterKind()) {
      throw where.Error(fmt::format("'{}' is a parameter: use gain or offset", f.target));
    }
    const auto& info = table.info(param);
    const double nominal = table.Get(s.params, param);
    const double full = f.kind == sim::FaultKind::kGain ? nominal * f.value : nominal + f.value;
    if (!info.Accepts(full)) {
      throw (item.Has("value") ? item.Child("value") : item)
          .Error(fmt::format("the fault drives '{}' to {:g} {}, outside its valid range {}",
                             f.target, full, info.unit, info.RangeText()));
    }
  }
  return f;
}

void CheckGrid(const yaml::Node& where, double period, double step, const std::string& what) {
  if (sim::TicksOf(period, step) < 1) {
    throw where.Error(fmt::format("{} ({:g} s) is not an integer multiple of the step {:g} s", what,
                                  period, step));
  }
}

}  // namespace

const std::vector<PresetInfo>& FaultPresets() { return kPresets; }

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
  if (auto n = root.Optional("configuration")) {
    const auto c = n->As<std::string>();
    if (c == "test-bed") {
      s.bed.configuration = BedConfiguration::kTestBed;
    } else if (c == "single-actuator") {
      s.bed.configuration = BedConfiguration::kSingleActuator;
    } else if (c == "motor-alone") {
      s.bed.configuration = BedConfiguration::kMotorAlone;
    } else {
      throw n->Error(fmt::format(
          "unknown configuration '{}' (expected test-bed, single-actuator or motor-alone)", c));
    }
  }
  if (auto n = root.Optional("fidelity")) {
    const auto f = n->As<std::string>();
    if (f == "full") {
      s.bed.fidelity = Fidelity::kFull;
    } else if (f == "reduced") {
      s.bed.fidelity = Fidelity::kReduced;
    } else {
      throw n->Error(fmt::format("unknown fidelity '{}' (expected full or reduced)", f));
    }
  }
  if (s.bed.fidelity == Fidelity::kReduced && s.bed.configuration == BedConfiguration::kMotorAlone) {
    throw root.Child("fidelity").Error("the motor-alone test needs full fidelity");
  }
  s.sim.duration = root.RequirePositive("duration");
  if (auto n = root.Optional("seed")) {
    const auto v = n->As<int64_t>();
    if (v < 0) throw n->Error("seed must be >= 0");
    s.bed.seed = static_cast<uint64_t>(v);
  }
  if (auto r = root.Optional("rates")) {
    r->CheckKeys({"current_loop", "velocity_loop", "position_loop"});
    if (r->Has("current_loop")) s.bed.rates.current_loop = r->RequirePositive("current_loop");
    if (r->Has("velocity_loop")) s.bed.rates.velocity_loop = r->RequirePositive("velocity_loop");
    if (r->Has("position_loop")) s.bed.rates.position_loop = r->RequirePositive("position_loop");
  }
  // Solver.
  // Defaults: full fidelity RK4 at the current-loop period; reduced fidelity RK3 at 2 ms (the
  // velocity loop bounds the step; RK3 is stable on the load-cell mode there, docs/model.md).
  double step = s.bed.fidelity == Fidelity::kFull ? 1.0 / s.bed.rates.current_loop : 2.0e-3;
  s.sim.integrator.kind =
      s.bed.fidelity == Fidelity::kFull ? sim::IntegratorKind::kRk4 : sim::IntegratorKind::kRk3;
  std::optional<yaml::Node> solver = root.Optional("solver");
  if (solver) {
    solver->CheckKeys({"method", "step", "rtol", "atol"});
    if (auto m = solver->Optional("method")) {
      const auto method = m->As<std::string>();
      if (method == "rk4") {
        s.sim.integrator.kind = sim::IntegratorKind::kRk4;
      } else if (method == "rk3") {
        s.sim.integrator.kind = sim::IntegratorKind::kRk3;
      } else if (method == "cvode") {
        s.sim.integrator.kind = sim::IntegratorKind::kCvode;
      } else {
        throw m->Error(fmt::format("unknown solver method '{}' (expected rk4, rk3 or cvode)", method));
      }
    }
    if (solver->Has("step")) step = solver->RequirePositive("step");
    if (solver->Has("rtol")) s.sim.integrator.rtol = solver->RequireInRange("rtol", 1e-14, 0.1);
    if (solver->Has("atol")) s.sim.integrator.atol = solver->RequirePositive("atol");
  }
  s.sim.step = step;
  s.bed.step = step;
  const yaml::Node step_where = solver && solver->Has("step") ? solver->Child("step") : root;
  CheckGrid(root.Child("duration"), s.sim.duration, step, "duration");
  const bool full = s.bed.fidelity == Fidelity::kFull;
  if (full || s.bed.configuration == BedConfiguration::kMotorAlone) {
    CheckGrid(step_where, 1.0 / s.bed.rates.current_loop, step, "the current-loop period");
  }
  if (!full) {
    // Reduced fidelity: loops faster than the step run once per step.
    s.bed.rates.velocity_loop = std::min(s.bed.rates.velocity_loop, 1.0 / step);
    s.bed.rates.position_loop = std::min(s.bed.rates.position_loop, 1.0 / step);
  }
  CheckGrid(step_where, 1.0 / s.bed.rates.velocity_loop, step, "the velocity-loop period");
  CheckGrid(step_where, 1.0 / s.bed.rates.position_loop, step, "the position-loop period");
  // Logging: 1 kHz by default, or once per step when the step is longer (reduced fidelity).
  double log_rate = std::min(1000.0, 1.0 / step);
  s.channel_patterns = {"*"};
  if (auto l = root.Optional("logging")) {
    l->CheckKeys({"rate", "channels"});
    if (l->Has("rate")) log_rate = l->RequirePositive("rate");
    if (auto ch = l->Optional("channels")) {
      s.channel_patterns.clear();
      for (const auto& item : ch->Items()) s.channel_patterns.push_back(item.As<std::string>());
      if (s.channel_patterns.empty()) throw ch->Error("at least one channel pattern is needed");
    }
  }
  s.sim.log_period = 1.0 / log_rate;
  s.bed.log_period = s.sim.log_period;
  if (sim::TicksOf(s.sim.log_period, step) < 1) {
    throw (root.Has("logging") ? root.Child("logging") : root)
        .Error(fmt::format("the logging period {:g} s is not an integer multiple of the step {:g} s",
                           s.sim.log_period, step));
  }
  // Actuators.
  if (auto a = root.Optional("actuators")) {
    a->CheckKeys({"test", "load"});
    if (auto t = a->Optional("test")) ParseActuator(*t, &s.bed.test, &s.bed.test_mode);
    if (auto l = a->Optional("load")) ParseActuator(*l, &s.bed.load, nullptr);
  }
  // Parameters and sensors.
  if (auto p = root.Optional("parameters")) {
    for (const auto& [key, node] : p->Entries()) SetParameter(&s.params, node, key);
  }
  if (auto sn = root.Optional("sensors")) ParseSensors(*sn, &s);
  for (const auto& [name, rate] :
       std::vector<std::pair<std::string, double>>{{"ram_position", s.bed.rates.ram_position},
                                                   {"motor_angle", s.bed.rates.motor_angle},
                                                   {"phase_current", s.bed.rates.phase_current},
                                                   {"bus", s.bed.rates.bus},
                                                   {"temperature", s.bed.rates.temperature},
                                                   {"load_cell", s.bed.rates.load_cell}}) {
    if (1.0 / rate >= step * (1.0 - 1e-9) || full) {
      const yaml::Node where = root.Has("sensors") ? root.Child("sensors") : root;
      if (1.0 / rate >= step * (1.0 - 1e-9)) {
        CheckGrid(where, 1.0 / rate, step, fmt::format("the {} sample period", name));
      } else {
        throw where.Error(fmt::format("the {} sample rate {:g} Hz exceeds the step rate {:g} Hz",
                                      name, rate, 1.0 / step));
      }
    }
  }
  // Physical consistency of the parameters.
  for (const char* ema : {"test", "load"}) {
    const EmaParams& e = std::string(ema) == "test" ? s.params.test : s.params.load;
    const auto where = root.Has("parameters") ? root.Child("parameters") : root;
    if (!(e.ram.stroke_max > e.ram.stroke_min)) {
      throw where.Error(fmt::format("{}.ram.stroke_max must exceed {}.ram.stroke_min", ema, ema));
    }
    if (e.ram.initial_position < e.ram.stroke_min || e.ram.initial_position > e.ram.stroke_max) {
      throw where.Error(fmt::format(
          "{}.ram.initial_position {:g} m is outside the stroke [{:g}, {:g}] m (end stops must "
          "bound the initial position)",
          ema, e.ram.initial_position, e.ram.stroke_min, e.ram.stroke_max));
    }
  }
  // Profiles.
  const bool motor_alone = s.bed.configuration == BedConfiguration::kMotorAlone;
  if (auto pr = root.Optional("profiles")) {
    const char* cmd_key = s.bed.test_mode == ControlMode::kPosition   ? "position"
                          : s.bed.test_mode == ControlMode::kVelocity ? "velocity"
                                                                      : "current";
    if (motor_alone) {
      pr->CheckKeys({"load"});
    } else {
      pr->CheckKeys({cmd_key, "load"});
    }
    if (!motor_alone) {
      if (auto c = pr->Optional(cmd_key)) {
        s.bed.command = sim::ParseProfile(*c, base_dir);
        if (s.bed.test_mode == ControlMode::kPosition) {
          double lo = 0.0, hi = 0.0;
          s.bed.command.Bounds(s.sim.duration, &lo, &hi);
          const auto& r = s.params.test.ram;
          if (lo < r.stroke_min || hi > r.stroke_max) {
            throw c->Error(fmt::format("the position profile spans [{:g}, {:g}] m, outside the "
                                       "stroke [{:g}, {:g}] m",
                                       lo, hi, r.stroke_min, r.stroke_max));
          }
        }
      } else if (s.bed.test_mode == ControlMode::kPosition) {
        s.bed.command = sim::Profile::Constant(s.params.test.ram.initial_position);
      } else {
        s.bed.command = sim::Profile::Constant(0.0);
      }
    }
    if (auto l = pr->Optional("load")) s.bed.load_profile = sim::ParseProfile(*l, base_dir);
  } else if (s.bed.test_mode == ControlMode::kPosition) {
    s.bed.command = sim::Profile::Constant(s.params.test.ram.initial_position);
  } else {
    s.bed.command = sim::Profile::Constant(0.0);
  }
  // Motor-alone options.
  if (auto m = root.Optional("motor_test")) {
    if (!motor_alone) throw m->Error("motor_test applies to the motor-alone configuration only");
    m->CheckKeys({"mode", "duty", "locked_rotor", "phase_voltages"});
    if (auto mode = m->Optional("mode")) {
      const auto v = mode->As<std::string>();
      if (v == "duty") {
        s.bed.motor_test_mode = MotorTestMode::kDuty;
      } else if (v == "phase-voltages") {
        s.bed.motor_test_mode = MotorTestMode::kPhaseVoltages;
      } else {
        throw mode->Error("mode must be duty or phase-voltages");
      }
    }
    if (auto d = m->Optional("duty")) SetParameter(&s.params, *d, "bed.motor_test.duty");
    s.bed.locked_rotor = m->Get<bool>("locked_rotor", false);
    if (auto pv = m->Optional("phase_voltages")) {
      pv->CheckKeys({"a", "b", "c"});
      const char* keys[3] = {"a", "b", "c"};
      for (int k = 0; k < 3; ++k) {
        if (auto n = pv->Optional(keys[k])) s.bed.phase_voltage[k] = sim::ParseProfile(*n, base_dir);
      }
    }
  }
  // Faults.
  if (auto fl = root.Optional("faults")) {
    for (const auto& item : fl->Items()) {
      std::vector<sim::Fault> extra;
      s.bed.faults.push_back(ParseFault(item, s, &extra));
    }
  }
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
