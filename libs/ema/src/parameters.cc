#include "emaphm/ema/parameters.h"

#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::ema {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void AddSensor(sim::ParameterTable<BedParams>& t, const BedParams& p, const SensorParams& s,
               const std::string& name, const std::string& unit, const std::string& what) {
  t.Add(p, s.noise, name + ".noise", unit, 0.0, kInf, what + " noise standard deviation");
  t.Add(p, s.resolution, name + ".resolution", unit, 0.0, kInf,
        what + " quantization step (0 = none)");
}

void AddEma(sim::ParameterTable<BedParams>& t, const BedParams& p, const EmaParams& e,
            const std::string& n) {
  const auto& m = e.motor;
  t.Add(p, m.resistance, n + ".motor.resistance", "ohm", 0.0, kInf,
        "phase resistance at the reference temperature", true);
  t.Add(p, m.temperature_coefficient, n + ".motor.temperature_coefficient", "1/K", 0.0, 0.01,
        "resistance temperature coefficient (copper 0.00393)");
  t.Add(p, m.reference_temperature, n + ".motor.reference_temperature", "K", 0.0, 1000.0,
        "temperature at which resistance is given", true);
  t.Add(p, m.inductance, n + ".motor.inductance", "H", 0.0, 1.0, "phase inductance", true);
  t.Add(p, m.ke, n + ".motor.ke", "V*s/rad", 0.0, 100.0,
        "per-phase back-EMF constant (peak phase EMF per mechanical rad/s)", true);
  t.Add(p, m.pole_pairs, n + ".motor.pole_pairs", "1", 1.0, 50.0, "pole pairs (integer)");
  t.Add(p, m.inertia, n + ".motor.inertia", "kg*m^2", 0.0, 10.0,
        "rotor inertia incl. gearbox input", true);
  t.Add(p, m.damping, n + ".motor.damping", "N*m*s/rad", 0.0, kInf, "rotor viscous damping");
  t.Add(p, m.flux_fraction, n + ".motor.flux_fraction", "1", 0.0, 1.5,
        "magnet flux / nominal (demagnetization < 1); scales ke of every phase", true);
  t.Add(p, m.phase_a.turns_fraction, n + ".motor.phase_a.turns_fraction", "1", 0.0, 1.0,
        "phase A effective turns / nominal (R ~ n, L ~ n^2, ke ~ n)", true);
  t.Add(p, m.phase_b.turns_fraction, n + ".motor.phase_b.turns_fraction", "1", 0.0, 1.0,
        "phase B effective turns / nominal", true);
  t.Add(p, m.phase_c.turns_fraction, n + ".motor.phase_c.turns_fraction", "1", 0.0, 1.0,
        "phase C effective turns / nominal", true);
  const auto& d = e.drive;
  t.Add(p, d.bus_voltage, n + ".drive.bus_voltage", "V", 0.0, 2000.0,
        "nominal DC bus voltage: the supply's source voltage", true);
  t.Add(p, d.current_limit, n + ".drive.current_limit", "A", 0.0, 1000.0,
        "DC-equivalent current command limit", true);
  t.Add(p, d.phase_current_limit, n + ".drive.phase_current_limit", "A", 0.0, 1000.0,
        "per-phase current clamp (measured |i_k| at it: opposite rail on that phase)", true);
  t.Add(p, d.trip_current, n + ".drive.trip_current", "A", 0.0, 1000.0,
        "over-current trip threshold on any measured phase current (0 = no trip)");
  t.Add(p, d.trip_reset_time, n + ".drive.trip_reset_time", "s", 0.0, kInf,
        "time the inverter stays latched off after a trip");
  t.Add(p, d.undervoltage_trip, n + ".drive.undervoltage_trip", "V", 0.0, 2000.0,
        "undervoltage lockout: bus below this disables the inverter (integrators reset)");
  t.Add(p, d.undervoltage_release, n + ".drive.undervoltage_release", "V", 0.0, 2000.0,
        "undervoltage lockout release: bus above this re-enables the inverter");
  t.Add(p, d.current_kp, n + ".drive.current_kp", "V/A", 0.0, kInf, "current PI gain", true);
  t.Add(p, d.current_ki, n + ".drive.current_ki", "V/(A*s)", 0.0, kInf, "current PI integral gain");
  t.Add(p, d.emf_feedforward, n + ".drive.emf_feedforward", "1", 0.0, 1.0,
        "weight of the current loop's back-EMF feed-forward (nominal ke x measured speed)");
  t.Add(p, d.speed_kp, n + ".drive.speed_kp", "A*s/rad", 0.0, kInf, "velocity PI gain", true);
  t.Add(p, d.speed_ki, n + ".drive.speed_ki", "A/rad", 0.0, kInf, "velocity PI integral gain");
  t.Add(p, d.max_speed, n + ".drive.max_speed", "rad/s", 0.0, kInf, "speed command limit", true);
  const auto& su = e.supply;
  t.Add(p, su.resistance, n + ".supply.resistance", "ohm", 0.0, kInf,
        "DC supply internal resistance (source, feeder, input filter)", true);
  t.Add(p, su.capacitance, n + ".supply.capacitance", "F", 0.0, 1.0, "DC-link capacitance", true);
  t.Add(p, su.bleed_resistance, n + ".supply.bleed_resistance", "ohm", 0.0, kInf,
        "bleed resistor across the DC link", true);
  t.Add(p, su.connected, n + ".supply.connected", "1", 0.0, 1.0,
        "source availability: source conductance / nominal (power loss: gain 0)");
  t.Add(p, su.chopper_threshold, n + ".supply.chopper_threshold", "V", 0.0, 2000.0,
        "brake chopper switches on above this bus voltage (0 = no chopper)");
  t.Add(p, su.chopper_hysteresis, n + ".supply.chopper_hysteresis", "V", 0.0, 2000.0,
        "brake chopper switches off below threshold - hysteresis");
  t.Add(p, su.chopper_resistance, n + ".supply.chopper_resistance", "ohm", 0.0, kInf,
        "brake chopper resistor", true);
  const auto& b = e.bearing;
  t.Add(p, b.coulomb, n + ".bearing.coulomb", "N*m", 0.0, kInf, "bearing Coulomb friction torque");
  t.Add(p, b.viscous, n + ".bearing.viscous", "N*m*s/rad", 0.0, kInf, "bearing viscous friction");
  t.Add(p, b.friction, n + ".bearing.friction", "1", 0.0, 1.0,
        "extra friction torque / motor torque capacity (bearing wear)");
  t.Add(p, b.smoothing_speed, n + ".bearing.smoothing_speed", "rad/s", 0.0, kInf,
        "Coulomb friction smoothing speed", true);
  t.Add(p, e.gearbox.ratio, n + ".gearbox.ratio", "1", 0.0, 1000.0,
        "motor speed / screw speed (1 = direct drive)", true);
  t.Add(p, e.gearbox.efficiency, n + ".gearbox.efficiency", "1", 0.0, 1.0, "gearbox efficiency",
        true);
  const auto& s = e.screw;
  t.Add(p, s.lead, n + ".screw.lead", "m", 0.0, 1.0, "screw lead per revolution", true);
  t.Add(p, s.efficiency_forward, n + ".screw.efficiency_forward", "1", 0.0, 1.0,
        "driving efficiency", true);
  t.Add(p, s.efficiency_backward, n + ".screw.efficiency_backward", "1", 0.0, 1.0,
        "back-driving efficiency", true);
  t.Add(p, s.stiffness, n + ".screw.stiffness", "N/m", 0.0, kInf, "axial drivetrain stiffness",
        true);
  t.Add(p, s.damping, n + ".screw.damping", "N*s/m", 0.0, kInf, "axial drivetrain damping");
  t.Add(p, s.backlash, n + ".screw.backlash", "m", 0.0, 0.01, "total free play at the ram");
  t.Add(p, s.jam_force, n + ".screw.jam_force", "N", 0.0, kInf,
        "extra Coulomb force at the nut (jam)");
  t.Add(p, s.mode_smoothing_power, n + ".screw.mode_smoothing_power", "W", 0.0, kInf,
        "smoothing of the driving/back-driving efficiency switch", true);
  const auto& r = e.ram;
  t.Add(p, r.mass, n + ".ram.mass", "kg", 0.0, 1.0e4, "ram + nut + rod end mass", true);
  t.Add(p, r.stroke_min, n + ".ram.stroke_min", "m", -10.0, 10.0, "retracted end stop");
  t.Add(p, r.stroke_max, n + ".ram.stroke_max", "m", -10.0, 10.0, "extended end stop");
  t.Add(p, r.initial_position, n + ".ram.initial_position", "m", -10.0, 10.0,
        "initial ram position");
  t.Add(p, r.end_stop_stiffness, n + ".ram.end_stop_stiffness", "N/m", 0.0, kInf,
        "end stop contact stiffness", true);
  t.Add(p, r.end_stop_damping, n + ".ram.end_stop_damping", "N*s/m", 0.0, kInf,
        "end stop contact damping");
  t.Add(p, r.smoothing_velocity, n + ".ram.smoothing_velocity", "m/s", 0.0, kInf,
        "jam friction smoothing velocity", true);
  const auto& th = e.thermal;
  t.Add(p, th.winding_capacitance, n + ".thermal.winding_capacitance", "J/K", 0.0, kInf,
        "winding heat capacity", true);
  t.Add(p, th.surface_capacitance, n + ".thermal.surface_capacitance", "J/K", 0.0, kInf,
        "motor body heat capacity", true);
  t.Add(p, th.winding_to_surface, n + ".thermal.winding_to_surface", "K/W", 0.0, kInf,
        "winding-to-surface thermal resistance", true);
  t.Add(p, th.convection, n + ".thermal.convection", "W/(m^2*K)", 0.0, kInf,
        "surface convection film coefficient");
  t.Add(p, th.area, n + ".thermal.area", "m^2", 0.0, kInf, "surface area", true);
  t.Add(p, th.emissivity, n + ".thermal.emissivity", "1", 0.0, 1.0, "surface emissivity");
  t.Add(p, th.insulation_limit, n + ".thermal.insulation_limit", "K", 0.0, 1000.0,
        "winding insulation class limit", true);
  const auto& ss = e.sensor;
  AddSensor(t, p, ss.ram_position, n + ".sensor.ram_position", "m", "LVDT");
  AddSensor(t, p, ss.motor_angle, n + ".sensor.motor_angle", "rad", "motor angle sensor");
  AddSensor(t, p, ss.phase_current, n + ".sensor.phase_current", "A", "phase current sensors");
  AddSensor(t, p, ss.bus_voltage, n + ".sensor.bus_voltage", "V", "bus voltage sensor");
  AddSensor(t, p, ss.bus_current, n + ".sensor.bus_current", "A", "bus current sensor");
  AddSensor(t, p, ss.winding_temperature, n + ".sensor.winding_temperature", "K",
            "winding thermocouple");
  AddSensor(t, p, ss.surface_temperature, n + ".sensor.surface_temperature", "K",
            "surface thermocouple");
  t.Add(p, ss.hall_offset, n + ".sensor.hall_offset", "rad", -3.15, 3.15,
        "electrical angle by which the Hall edges lead their nominal positions (encoder: false)");
}

sim::ParameterTable<BedParams> BuildTable() {
  sim::ParameterTable<BedParams> t;
  static const BedParams p{};
  AddEma(t, p, p.test, "test");
  AddEma(t, p, p.load, "load");
  t.Add(p, p.load_cell.stiffness, "bed.load_cell.stiffness", "N/m", 0.0, kInf,
        "load cell stiffness", true);
  t.Add(p, p.load_cell.damping, "bed.load_cell.damping", "N*s/m", 0.0, kInf, "load cell damping");
  AddSensor(t, p, p.load_cell.sensor, "bed.sensor.load_cell", "N", "load cell");
  t.Add(p, p.master.position_kp, "bed.master.position_kp", "1/s", 0.0, kInf,
        "position loop gain (ram velocity per position error)", true);
  t.Add(p, p.master.max_velocity, "bed.master.max_velocity", "m/s", 0.0, kInf,
        "ram velocity command limit", true);
  t.Add(p, p.master.force_kp, "bed.master.force_kp", "A/N", 0.0, kInf,
        "load force loop proportional gain (current per force error)");
  t.Add(p, p.master.force_ki, "bed.master.force_ki", "A/(N*s)", 0.0, kInf,
        "load force loop integral gain");
  t.Add(p, p.master.force_damping, "bed.master.force_damping", "A*s/rad", 0.0, kInf,
        "load motor damping on the speed error to the feed-forward speed");
  t.Add(p, p.master.force_feedforward, "bed.master.force_feedforward", "1", 0.0, 1.0,
        "weight of the load force and inertia feed-forward");
  t.Add(p, p.master.rejoin_time, "bed.master.rejoin_time", "s", 0.0, kInf,
        "after an outage the position reference rejoins the command, critically damped with "
        "this time constant", true);
  t.Add(p, p.motor_test.duty, "bed.motor_test.duty", "1", -1.0, 1.0,
        "motor-alone test: six-step duty");
  t.Add(p, p.ambient_temperature, "bed.ambient_temperature", "K", 0.0, 1000.0,
        "ambient temperature", true);
  return t;
}

}  // namespace

const sim::ParameterTable<BedParams>& BedParameterTable() {
  static const sim::ParameterTable<BedParams> table = BuildTable();
  return table;
}

std::string ParameterValueError(int index, double value) {
  const auto& info = BedParameterTable().info(index);
  if (!info.Accepts(value)) {
    return fmt::format("value {:g} {} of '{}' is outside its valid range {}", value, info.unit,
                       info.name, info.RangeText());
  }
  if (info.name.ends_with("pole_pairs") && value != std::floor(value)) {
    return "pole_pairs must be an integer";
  }
  return "";
}

std::string StrokeError(const BedParams& p) {
  for (const char* ema : {"test", "load"}) {
    const RamParams& r = std::string(ema) == "test" ? p.test.ram : p.load.ram;
    if (!(r.stroke_max > r.stroke_min)) {
      return fmt::format("{}.ram.stroke_max must exceed {}.ram.stroke_min", ema, ema);
    }
    if (r.initial_position < r.stroke_min || r.initial_position > r.stroke_max) {
      return fmt::format(
          "{}.ram.initial_position {:g} m is outside the stroke [{:g}, {:g}] m (end stops must "
          "bound the initial position)",
          ema, r.initial_position, r.stroke_min, r.stroke_max);
    }
  }
  return "";
}

std::string ParameterFaultError(const sim::Fault& fault, const BedParams& nominal) {
  const auto& table = BedParameterTable();
  const int param = table.Find(fault.target);
  if (param < 0) return "";
  const auto& info = table.info(param);
  const double p0 = table.Get(nominal, param);
  const double full = fault.kind == sim::FaultKind::kGain ? p0 * fault.value : p0 + fault.value;
  if (info.Accepts(full)) return "";
  return fmt::format("the fault drives '{}' to {:g} {}, outside its valid range {}", fault.target,
                     full, info.unit, info.RangeText());
}

void ApplyParameterSettings(std::span<const ParameterSetting> settings, BedParams* p) {
  const auto& table = BedParameterTable();
  for (const auto& s : settings) {
    const int i = table.Find(s.name);
    EMAPHM_CHECK(i >= 0, "ApplyParameterSettings: unknown parameter '" + s.name + "'");
    table.Set(*p, i, s.value);
  }
}

}  // namespace emaphm::ema
