// The test bed's outputs: their declaration (commands, sensors, drive states, truth, energy
// audit, fault truth) and their evaluation from a context.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "emaphm/ema/test_bed.h"
#include "test_bed_internal.h"

namespace emaphm::ema {

using namespace internal;

void TestBed::DeclareOutputs() {
  const bool motor_alone = config_.configuration == BedConfiguration::kMotorAlone;
  if (!motor_alone) {
    switch (config_.test_mode) {
      case ControlMode::kPosition:
        DeclareOutput("cmd.position", "m", "position command to the test EMA");
        break;
      case ControlMode::kVelocity:
        DeclareOutput("cmd.velocity", "m/s", "ram velocity command to the test EMA");
        break;
      case ControlMode::kTorque:
        DeclareOutput("cmd.current", "A", "current command to the test EMA");
        break;
    }
    DeclareOutput("cmd.load", "N", "load force command (compression positive)");
  } else {
    DeclareOutput("cmd.load", "N*m", "load torque on the motor");
  }
  if (config_.configuration == BedConfiguration::kTestBed) {
    DeclareOutput("bed.sensor.load_cell", "N", "load cell reading (compression positive)");
  }
  DeclareOutput("bed.load_cell.force", motor_alone ? "N*m" : "N",
                motor_alone ? "load torque (truth)" : "force on the test ram (truth, compression positive)");
  for (int e = 0; e < num_emas(); ++e) {
    const std::string p = kEmaPrefix[e];
    for (int s = 0; s <= kSigSurfaceTemperature; ++s) {
      if (s == kSigRamPosition && motor_alone) continue;
      if (s == kSigMotorAngle && !EmaOf(config_, e).encoder) continue;
      DeclareOutput(p + "." + kEmaSignalSpecs[s].suffix, kEmaSignalSpecs[s].unit,
                    kEmaSignalSpecs[s].description);
    }
    if (!motor_alone && !EmaOf(config_, e).encoder) {
      DeclareOutput(p + "." + kEmaSignalSpecs[kSigHallSector].suffix,
                    kEmaSignalSpecs[kSigHallSector].unit,
                    kEmaSignalSpecs[kSigHallSector].description);
    }
    if (!motor_alone) {
      DeclareOutput(p + ".drive.current_command", "A",
                    "DC-equivalent current demand after limiting");
      DeclareOutput(p + ".drive.current_limited", "1",
                    "1 while the current limit or the bus voltage saturates");
      DeclareOutput(p + ".drive.speed_command", "rad/s", "motor speed command");
    }
    DeclareOutput(p + ".motor.speed", "rad/s", "motor speed (truth)");
    DeclareOutput(p + ".motor.angle", "rad", "motor angle (truth)");
    DeclareOutput(p + ".motor.torque", "N*m", "electromagnetic torque (truth)");
    DeclareOutput(p + ".motor.phase_a_current", "A", "phase A current (truth)");
    DeclareOutput(p + ".motor.phase_b_current", "A", "phase B current (truth)");
    DeclareOutput(p + ".motor.phase_c_current", "A", "phase C current (truth)");
    DeclareOutput(p + ".motor.winding_temperature", "K", "winding temperature (truth)");
    DeclareOutput(p + ".motor.surface_temperature", "K", "surface temperature (truth)");
    if (!motor_alone) {
      DeclareOutput(p + ".ram.position", "m", "ram position (truth)");
      DeclareOutput(p + ".ram.velocity", "m/s", "ram velocity (truth)");
    }
    DeclareOutput(p + ".energy.electrical", "J", "electrical energy into the motor terminals");
    DeclareOutput(p + ".energy.copper", "J", "copper losses");
    DeclareOutput(p + ".energy.friction", "J",
                  "friction and transmission losses (bearing, screw, gearbox, damping, stops)");
    DeclareOutput(p + ".energy.output", "J", "work done by the ram on its load");
    DeclareOutput(p + ".energy.stored", "J", "kinetic + magnetic + elastic energy");
    DeclareOutput(p + ".energy.inductance", "J",
                  "work of the winding inductance changes, -int sum_k i_k^2 / 2 dL_k");
    DeclareOutput(p + ".supply.bus_voltage", "V", "DC-link voltage (truth)");
    DeclareOutput(p + ".energy.source", "J", "energy delivered by the supply's source");
    DeclareOutput(p + ".energy.supply_loss", "J",
                  "losses in the source resistance and the bleed resistor");
    DeclareOutput(p + ".energy.chopper", "J", "energy dissipated in the brake chopper");
    DeclareOutput(p + ".energy.capacitor", "J", "energy in the DC-link capacitance, C V^2 / 2");
    if (!motor_alone) {
      DeclareOutput(p + ".drive.enabled", "1",
                    "1 while the inverter is enabled (no undervoltage lockout, no trip)");
      DeclareOutput(p + ".drive.phase_clamped", "1",
                    "1 while a phase current is at the per-phase clamp");
      DeclareOutput(p + ".drive.tripped", "1", "1 while the over-current trip holds the inverter off");
      DeclareOutput(p + ".supply.chopper_on", "1", "1 while the brake chopper conducts");
    }
  }
  DeclareFaultOutputs();
}

// One truth output per fault slot, in slot order: fault.<target>.<kind> (".<slot>" appended
// when a name repeats).
void TestBed::DeclareFaultOutputs() {
  const auto& table = BedParameterTable();
  std::vector<std::string> used;
  for (std::size_t i = 0; i < config_.faults.size(); ++i) {
    const auto& f = config_.faults[i];
    std::string name = fmt::format("fault.{}.{}", f.target, EnumName(f.kind));
    if (std::find(used.begin(), used.end(), name) != used.end()) name += fmt::format(".{}", i);
    used.push_back(name);
    std::string unit = "1";
    if (f.kind != sim::FaultKind::kGain && f.kind != sim::FaultKind::kStuck) {
      if (FindSignal(f.target) >= 0) {
        for (const auto& s : Signals(BedConfiguration::kTestBed)) {
          if (s.name == f.target) unit = s.unit;
        }
      } else {
        unit = table.info(table.Find(f.target)).unit;
      }
    }
    std::string description = fmt::format("fault truth: {} {}", f.target, EnumName(f.kind));
    if (!f.envelope.empty()) description += fmt::format(" ({})", f.envelope);
    DeclareOutput(name, unit, std::move(description));
  }
}

double TestBed::StoredEnergy(const BedContext& c, int e) const {
  const EmaParams& p = EmaOf(c.params, e);
  const EmaDerived& d = c.derived[e];
  const double* xe = c.continuous_state().data() + e * kEmaStates;
  double energy = 0.5 * p.motor.inertia * xe[kOmega] * xe[kOmega];
  if (config_.configuration == BedConfiguration::kMotorAlone) {
    for (int k = 0; k < 3; ++k) energy += 0.5 * d.phase.l[k] * xe[kIa + k] * xe[kIa + k];
    return energy;
  }
  energy += 0.5 * p.ram.mass * xe[kV] * xe[kV] + EndStopEnergy(p.ram, xe[kX]);
  if (config_.fidelity == Fidelity::kFull) {
    for (int k = 0; k < 3; ++k) energy += 0.5 * d.phase.l[k] * xe[kIa + k] * xe[kIa + k];
    const double delta = d.tr.r * xe[kTheta] - (xe[kX] - p.ram.initial_position);
    energy += DrivetrainEnergy(p.screw, delta);
  }
  return energy;
}

void TestBed::DoCalcOutputs(const sim::Context& context, double* y) const {
  const auto& c = static_cast<const BedContext&>(context);
  const double* x = c.continuous_state().data();
  const bool motor_alone = config_.configuration == BedConfiguration::kMotorAlone;
  int o = 0;
  if (!motor_alone) y[o++] = c.master.position_cmd;
  y[o++] = c.master.load_cmd;
  if (config_.configuration == BedConfiguration::kTestBed) y[o++] = c.master.load_cell;
  y[o++] = config_.configuration == BedConfiguration::kTestBed ? LoadCellForceOf(c, x)
                                                               : c.master.load_cmd;
  for (int e = 0; e < num_emas(); ++e) {
    const EmaDiscrete& d = c.ema[e];
    const double* xe = x + e * kEmaStates;
    const EmaConfig& cfg = EmaOf(config_, e);
    if (!motor_alone) y[o++] = d.ram_position;
    if (cfg.encoder) y[o++] = d.motor_angle;
    y[o++] = d.phase_current[0];
    y[o++] = d.phase_current[1];
    y[o++] = d.phase_current[2];
    y[o++] = d.bus_voltage;
    y[o++] = d.bus_current;
    y[o++] = d.winding_temperature;
    y[o++] = d.surface_temperature;
    if (!motor_alone && !cfg.encoder) y[o++] = d.hall_sector;
    if (!motor_alone) {
      y[o++] = d.i_cmd;
      bool voltage_limited = d.voltage_saturated;
      if (config_.fidelity == Fidelity::kReduced) {
        const double actual = std::fabs(ReducedDcCurrent(config_, c, e, x));
        voltage_limited = std::fabs(d.i_cmd) - actual > 1e-9 * (1.0 + std::fabs(d.i_cmd));
      }
      y[o++] = (d.speed_saturated || voltage_limited) ? 1.0 : 0.0;
      y[o++] = d.omega_cmd;
    }
    double i[3] = {xe[kIa], xe[kIb], xe[kIc]};
    if (config_.fidelity == Fidelity::kReduced && !motor_alone) ReducedCurrents(config_, c, e, x, i);
    double f[3];
    const EmaDerived& dv = c.derived[e];
    BackEmfShapes(cfg.back_emf, dv.pole_pairs * xe[kTheta], f);
    double torque = 0.0;
    for (int k = 0; k < 3; ++k) torque += dv.phase.ke[k] * f[k] * i[k];
    y[o++] = xe[kOmega];
    y[o++] = xe[kTheta];
    y[o++] = torque;
    y[o++] = i[0];
    y[o++] = i[1];
    y[o++] = i[2];
    y[o++] = xe[kTw];
    y[o++] = xe[kTs];
    if (!motor_alone) {
      y[o++] = xe[kX];
      y[o++] = xe[kV];
    }
    y[o++] = xe[kEElec];
    y[o++] = xe[kECopper];
    y[o++] = xe[kEFriction];
    y[o++] = xe[kEOutput];
    y[o++] = StoredEnergy(c, e);
    y[o++] = d.energy_inductance;
    y[o++] = xe[kVbus];
    y[o++] = xe[kESource];
    y[o++] = xe[kESupplyLoss];
    y[o++] = xe[kEChopper];
    y[o++] = 0.5 * EmaOf(c.params, e).supply.capacitance * xe[kVbus] * xe[kVbus];
    if (!motor_alone) {
      y[o++] = d.enabled ? 1.0 : 0.0;
      // At the clamp: a phase current at the limit (full), the command clipped to it (reduced).
      const double limit = EmaOf(c.params, e).drive.phase_current_limit;
      const bool clamped =
          config_.fidelity == Fidelity::kReduced
              ? std::fabs(d.i_cmd) > limit
              : std::max({std::fabs(xe[kIa]), std::fabs(xe[kIb]), std::fabs(xe[kIc])}) >=
                    limit - 1e-3;
      y[o++] = clamped ? 1.0 : 0.0;
      y[o++] = d.protection.tripped ? 1.0 : 0.0;
      y[o++] = d.chopper_on ? 1.0 : 0.0;
    }
  }
  for (const auto& f : c.faults) y[o++] = f.Truth(c.time());
}

}  // namespace emaphm::ema
