#include "emaphm/twin/rig_params.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "emaphm/core/yaml.h"

namespace emaphm::twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct NumberField {
  const char* key;
  double* value;
  double lo, hi;  // valid closed range
};

void ReadNumbers(const yaml::Node& section, std::initializer_list<NumberField> fields,
                 std::initializer_list<std::string_view> extra_keys = {}) {
  std::vector<std::string_view> keys(extra_keys);
  for (const auto& f : fields) keys.emplace_back(f.key);
  section.CheckKeys(keys);
  for (const auto& f : fields) {
    if (const auto n = section.Optional(f.key)) {
      const double v = n->As<double>();
      if (!std::isfinite(v) || v < f.lo || v > f.hi) {
        throw n->Error(fmt::format("value {:g} is outside [{:g}, {:g}]", v, f.lo, f.hi));
      }
      *f.value = v;
    }
  }
}

int ReadInt(const yaml::Node& section, const char* key, int current, int lo, int hi) {
  const auto n = section.Optional(key);
  if (!n) return current;
  const int v = n->As<int>();
  if (v < lo || v > hi) throw n->Error(fmt::format("value {} is outside [{}, {}]", v, lo, hi));
  return v;
}

void ReadSpalls(const yaml::Node& list, ScrewParams* s) {
  for (const auto& item : list.Items()) {
    Spall sp;
    ReadNumbers(item, {{"position", &sp.position, 0.0, 1.0},
                       {"drag_torque", &sp.drag_torque, 0.0, 10.0},
                       {"drag_per_newton", &sp.drag_per_newton, 0.0, 1.0},
                       {"ripple", &sp.ripple, 0.0, 10.0},
                       {"preload_relief", &sp.preload_relief, 0.0, 10.0}});
    s->spalls.push_back(sp);
  }
}

void ReadSections(const yaml::Node& root, RigParams* p) {
  root.CheckKeys({"motor", "drive", "screw", "load_train", "friction", "controller", "profile",
                  "sensors",
                  "electrical", "step"});
  auto section = [&](const char* key) { return root.Optional(key); };
  if (const auto n = section("motor")) {
    auto& m = p->motor;
    ReadNumbers(*n, {{"resistance", &m.resistance, 1e-4, 100.0},
                     {"inductance", &m.inductance, 1e-6, 1.0},
                     {"torque_constant", &m.torque_constant, 1e-4, 100.0},
                     {"detent_torque", &m.detent_torque, 0.0, 10.0},
                     {"rotor_inertia", &m.rotor_inertia, 1e-8, 1.0},
                     {"rated_current", &m.rated_current, 1e-3, 100.0}},
                {"rotor_teeth"});
    m.rotor_teeth = ReadInt(*n, "rotor_teeth", m.rotor_teeth, 1, 1000);
  }
  if (const auto n = section("drive")) {
    auto& d = p->drive;
    ReadNumbers(*n, {{"bus_voltage", &d.bus_voltage, 1.0, 1000.0},
                     {"current_bandwidth", &d.current_bandwidth, 1.0, 1e6},
                     {"run_current", &d.run_current, 1e-3, 100.0},
                     {"quiescent_power", &d.quiescent_power, 0.0, 1000.0},
                     {"efficiency", &d.efficiency, 0.01, 1.0},
                     {"supply_current_limit", &d.supply_current_limit, 0.0, 100.0}});
  }
  if (const auto n = section("screw")) {
    auto& s = p->screw;
    ReadNumbers(*n, {{"lead", &s.lead, 1e-4, 0.1},
                     {"inertia", &s.inertia, 0.0, 1.0},
                     {"stiffness", &s.stiffness, 1e3, 1e12},
                     {"backlash", &s.backlash, 0.0, 0.01},
                     {"nut_length", &s.nut_length, 1e-3, 1.0},
                     {"ball_diameter", &s.ball_diameter, 1e-4, 0.05},
                     {"pitch_diameter", &s.pitch_diameter, 1e-3, 0.5}},
                {"balls", "spalls"});
    s.balls = ReadInt(*n, "balls", s.balls, 1, 10000);
    if (const auto sp = n->Optional("spalls")) ReadSpalls(*sp, &s);
  }
  if (const auto n = section("load_train")) {
    auto& l = p->load_train;
    ReadNumbers(*n, {{"nut_mass", &l.nut_mass, 1e-3, 1e3},
                     {"restitution", &l.restitution, 1e-3, 1.0},
                     {"cell_stiffness", &l.cell_stiffness, 0.0, 1e12},
                     {"bandwidth", &l.bandwidth, 1e-2, 1e6}});
  }
  if (const auto n = section("friction")) {
    auto& f = p->friction;
    ReadNumbers(*n, {{"coulomb_extend", &f.coulomb_extend, 0.0, 1e4},
                     {"coulomb_retract", &f.coulomb_retract, 0.0, 1e4},
                     {"load_coefficient", &f.load_coefficient, 0.0, 1.0},
                     {"seal_drag", &f.seal_drag, 0.0, 1e4},
                     {"stroke_slope", &f.stroke_slope, -1e4, 1e4},
                     {"stroke_curvature", &f.stroke_curvature, -1e4, 1e4},
                     {"viscous", &f.viscous, 0.0, 1e6},
                     {"smoothing_speed", &f.smoothing_speed, 1e-6, 1.0},
                     {"rotor_damping", &f.rotor_damping, 0.0, 10.0}});
  }
  if (const auto n = section("controller")) {
    auto& c = p->controller;
    ReadNumbers(*n, {{"kp", &c.kp, 0.0, 1e4},
                     {"ki", &c.ki, 0.0, 1e6},
                     {"period", &c.period, 1e-5, 1.0},
                     {"max_speed", &c.max_speed, 1e-4, 10.0},
                     {"max_acceleration", &c.max_acceleration, 1e-3, 1e3}});
  }
  if (const auto n = section("profile")) {
    auto& pr = p->profile;
    ReadNumbers(*n, {{"low", &pr.low, 0.0, 1.0},
                     {"high", &pr.high, 0.0, 1.0},
                     {"move_time", &pr.move_time, 0.1, 100.0},
                     {"dwell", &pr.dwell, 0.0, 100.0},
                     {"lead_in", &pr.lead_in, 0.0, 100.0},
                     {"settle", &pr.settle, 0.0, 100.0}});
    if (!(pr.high > pr.low)) {
      throw (n->Has("high") ? n->Child("high") : *n).Error("high must exceed low (a trapezoid)");
    }
  }
  if (const auto n = section("sensors")) {
    auto& s = p->sensors;
    ReadNumbers(*n, {{"sample_period", &s.sample_period, 1e-4, 10.0},
                     {"position_noise", &s.position_noise, 0.0, 0.1},
                     {"position_tau", &s.position_tau, 0.0, 10.0},
                     {"current_noise", &s.current_noise, 0.0, 10.0},
                     {"current_tau", &s.current_tau, 0.0, 10.0},
                     {"current_offset", &s.current_offset, -10.0, 10.0}},
                {"samples"});
    s.samples = ReadInt(*n, "samples", s.samples, 2, 10000000);
  }
  if (const auto n = section("electrical")) p->electrical = n->AsEnum<Electrical>();
  if (const auto n = section("step")) {
    p->step = n->As<double>();
    if (!(p->step >= 1e-7 && p->step <= 1e-2)) throw n->Error("step must be in [1e-07, 0.01] s");
  }
}

RigParams Read(const yaml::Node& root) {
  RigParams p;
  ReadSections(root, &p);
  std::string error;
  if (!p.IsValid(&error)) throw root.Error(error);
  return p;
}

}  // namespace

bool RigParams::IsValid(std::string* error) const {
  if (!motor.IsValid(error) || !drive.IsValid(error)) return false;
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  const double stroke = profile.high - profile.low;
  if (!(stroke > 0.0)) return fail("profile: high must exceed low (a trapezoid)");
  const double speed = stroke / profile.move_time;
  if (speed > controller.max_speed) {
    return fail(fmt::format("profile speed {:g} m/s exceeds controller.max_speed {:g} m/s",
                            speed, controller.max_speed));
  }
  if (electrical == Electrical::kFull &&
      step * (drive.current_bandwidth + motor.resistance / motor.inductance) > 1.0) {
    return fail(fmt::format("step {:g} s is too long for the current loop (kFull needs step "
                            "(omega_c + R/L) <= 1)", step));
  }
  if (controller.period < step) return fail("controller.period must be >= step");
  if (sensors.sample_period < step) return fail("sensors.sample_period must be >= step");
  for (const auto& s : screw.spalls) {
    if (s.position < profile.low - screw.nut_length || s.position > profile.high + screw.nut_length) {
      return fail(fmt::format("spall at {:g} m lies outside the stroke the nut covers", s.position));
    }
  }
  return true;
}

std::string FormatRigParams(const RigParams& p, const std::string& header) {
  std::string out;
  for (std::size_t a = 0; a < header.size();) {
    const std::size_t b = std::min(header.find('\n', a), header.size());
    out += "# " + header.substr(a, b - a) + "\n";
    a = b + 1;
  }
  auto section = [&](const char* name, std::initializer_list<std::pair<const char*, double>> kv) {
    out += fmt::format("{}:\n", name);
    for (const auto& [k, v] : kv) out += fmt::format("  {}: {}\n", k, v);
  };
  const auto& m = p.motor;
  section("motor", {{"rotor_teeth", m.rotor_teeth}, {"rated_current", m.rated_current},
                    {"torque_constant", m.torque_constant}, {"resistance", m.resistance},
                    {"inductance", m.inductance}, {"detent_torque", m.detent_torque},
                    {"rotor_inertia", m.rotor_inertia}});
  const auto& d = p.drive;
  section("drive", {{"bus_voltage", d.bus_voltage}, {"current_bandwidth", d.current_bandwidth},
                    {"run_current", d.run_current}, {"quiescent_power", d.quiescent_power},
                    {"efficiency", d.efficiency}, {"supply_current_limit", d.supply_current_limit}});
  const auto& s = p.screw;
  section("screw", {{"lead", s.lead}, {"pitch_diameter", s.pitch_diameter},
                    {"ball_diameter", s.ball_diameter}, {"balls", s.balls},
                    {"nut_length", s.nut_length}, {"inertia", s.inertia},
                    {"stiffness", s.stiffness}, {"backlash", s.backlash}});
  if (!s.spalls.empty()) {
    out += "  spalls:\n";
    for (const auto& sp : s.spalls) {
      out += fmt::format("    - {{position: {}, drag_torque: {}, drag_per_newton: {}, ripple: {}, "
                         "preload_relief: {}}}\n",
                         sp.position, sp.drag_torque, sp.drag_per_newton, sp.ripple, sp.preload_relief);
    }
  }
  const auto& l = p.load_train;
  section("load_train", {{"nut_mass", l.nut_mass}, {"restitution", l.restitution},
                         {"cell_stiffness", l.cell_stiffness}, {"bandwidth", l.bandwidth}});
  const auto& f = p.friction;
  section("friction", {{"coulomb_extend", f.coulomb_extend}, {"coulomb_retract", f.coulomb_retract},
                       {"load_coefficient", f.load_coefficient}, {"seal_drag", f.seal_drag},
                       {"stroke_slope", f.stroke_slope}, {"stroke_curvature", f.stroke_curvature},
                       {"viscous", f.viscous}, {"smoothing_speed", f.smoothing_speed},
                       {"rotor_damping", f.rotor_damping}});
  const auto& c = p.controller;
  section("controller", {{"kp", c.kp}, {"ki", c.ki}, {"period", c.period},
                         {"max_speed", c.max_speed}, {"max_acceleration", c.max_acceleration}});
  const auto& pr = p.profile;
  section("profile", {{"low", pr.low}, {"high", pr.high}, {"move_time", pr.move_time},
                      {"dwell", pr.dwell}, {"lead_in", pr.lead_in}, {"settle", pr.settle}});
  const auto& se = p.sensors;
  section("sensors", {{"sample_period", se.sample_period}, {"samples", se.samples},
                      {"position_noise", se.position_noise}, {"position_tau", se.position_tau},
                      {"current_noise", se.current_noise}, {"current_tau", se.current_tau},
                      {"current_offset", se.current_offset}});
  out += fmt::format("electrical: {}\nstep: {}\n", EnumName(p.electrical), p.step);
  return out;
}

RigParams LoadRigParams(const std::string& path) { return Read(yaml::Node::LoadFile(path)); }

RigParams ParseRigParams(const std::string& yaml_text, const std::string& name) {
  return Read(yaml::Node::LoadString(yaml_text, name));
}

}  // namespace emaphm::twin
