// The test bed's structure (signals, states, events, fault routing) and its runs (setup
// validation, contexts, derived constants, parameter faults).
#include "emaphm/ema/test_bed.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "emaphm/core/error.h"
#include "test_bed_internal.h"

namespace emaphm::ema {

using internal::kEmaPrefix;
using internal::kEmaSignalSpecs;

std::vector<SignalInfo> TestBed::Signals(BedConfiguration configuration) {
  std::vector<SignalInfo> out;
  const int n = configuration == BedConfiguration::kTestBed ? 2 : 1;
  for (int e = 0; e < n; ++e) {
    for (int s = 0; s < kNumEmaSignals; ++s) {
      if (configuration == BedConfiguration::kMotorAlone &&
          (s == kSigRamPosition || s == kSigCurrentCommand || s == kSigSpeedCommand ||
           s == kSigHallSector)) {
        continue;
      }
      out.push_back({fmt::format("{}.{}", kEmaPrefix[e], kEmaSignalSpecs[s].suffix),
                     kEmaSignalSpecs[s].unit, kEmaSignalSpecs[s].description});
    }
  }
  if (configuration != BedConfiguration::kMotorAlone) {
    out.push_back({"cmd.position", "m", "position command to the test EMA"});
  }
  out.push_back({"cmd.load", configuration == BedConfiguration::kMotorAlone ? "N*m" : "N",
                 configuration == BedConfiguration::kMotorAlone ? "load torque on the motor"
                                                               : "load force command"});
  if (configuration == BedConfiguration::kTestBed) {
    out.push_back({"bed.sensor.load_cell", "N", "load cell (compression positive)"});
  }
  return out;
}

int TestBed::FindSignal(const std::string& name) {
  for (int e = 0; e < 2; ++e) {
    for (int s = 0; s < kNumEmaSignals; ++s) {
      if (name == fmt::format("{}.{}", kEmaPrefix[e], kEmaSignalSpecs[s].suffix)) {
        return e * kNumEmaSignals + s;
      }
    }
  }
  if (name == "cmd.position") return kSigCmdPosition;
  if (name == "cmd.load") return kSigCmdLoad;
  if (name == "bed.sensor.load_cell") return kSigLoadCell;
  return -1;
}

TestBed::TestBed(BedConfig config, BedParams params)
    : config_(std::move(config)), params_(params), signal_faults_(kNumSignals) {
  RouteFaults();
  DeclareStatesAndEvents();
  for (int e = 0; e < 2; ++e) {
    for (int s = 0; s < internal::kStreamsPerEma; ++s) {
      sensor_stream_names_.push_back(
          fmt::format("{}.{}", kEmaPrefix[e], kEmaSignalSpecs[s].suffix));
    }
  }
  sensor_stream_names_.push_back("bed.sensor.load_cell");
  DeclareOutputs();
}

void TestBed::RouteFaults() {
  const auto& table = BedParameterTable();
  for (std::size_t i = 0; i < config_.faults.size(); ++i) {
    const auto& f = config_.faults[i];
    const int slot = static_cast<int>(i);
    const int signal = FindSignal(f.target);
    if (signal >= 0) {
      EMAPHM_CHECK(sim::IsSignalKind(f.kind),
                   fmt::format("fault kind not valid on signal '{}'", f.target));
      signal_faults_.Add(signal, slot, f.target);
      continue;
    }
    const int param = table.Find(f.target);
    EMAPHM_CHECK(param >= 0, fmt::format("unknown fault target '{}'", f.target));
    EMAPHM_CHECK(sim::IsParameterKind(f.kind),
                 fmt::format("fault kind not valid on parameter '{}'", f.target));
    auto it = std::find_if(parameter_faults_.begin(), parameter_faults_.end(),
                           [&](const ParameterFault& pf) { return pf.parameter == param; });
    if (it == parameter_faults_.end()) {
      parameter_faults_.push_back({param, {}});
      it = parameter_faults_.end() - 1;
    }
    it->slots.push_back(slot);
  }
  for (const auto& pf : parameter_faults_) {
    if (table.info(pf.parameter).name.find("sensor") != std::string::npos) {
      sensor_parameter_faulted_ = true;
    }
  }
}

void TestBed::DeclareStatesAndEvents() {
  const char* names[kEmaStates] = {
      "motor.phase_a_current", "motor.phase_b_current", "motor.phase_c_current", "motor.angle",
      "motor.speed", "ram.position", "ram.velocity", "motor.winding_temperature",
      "motor.surface_temperature", "energy.electrical", "energy.copper", "energy.friction",
      "energy.output", "supply.bus_voltage", "energy.source", "energy.supply_loss",
      "energy.chopper"};
  for (int e = 0; e < num_emas(); ++e) {
    for (int k = 0; k < kEmaStates; ++k) {
      DeclareContinuousState(fmt::format("{}.{}", kEmaPrefix[e], names[k]));
    }
  }
  // Events, in application order.
  const bool full = config_.fidelity == Fidelity::kFull;
  const auto& r = config_.rates;
  if (!parameter_faults_.empty()) {
    AddEvent("faults.parameters", full ? r.current_loop : r.velocity_loop,
             EventType::kParameterFaults, 0);
  }
  const bool motor_alone = config_.configuration == BedConfiguration::kMotorAlone;
  for (int e = 0; e < num_emas(); ++e) {
    const std::string p = kEmaPrefix[e];
    AddEvent(p + ".sensor.motor_angle", r.motor_angle, EventType::kSampleAngle, e);
    AddEvent(p + ".sensor.phase_current", r.phase_current, EventType::kSampleCurrents, e);
    AddEvent(p + ".sensor.bus", r.bus, EventType::kSampleBus, e);
    if (!motor_alone) AddEvent(p + ".sensor.ram_position", r.ram_position,
                               EventType::kSampleRamPosition, e);
    AddEvent(p + ".sensor.temperature", r.temperature, EventType::kSampleTemperatures, e);
  }
  if (config_.configuration == BedConfiguration::kTestBed) {
    AddEvent("bed.sensor.load_cell", r.load_cell, EventType::kSampleLoadCell, 0);
  }
  if (motor_alone) {
    AddEvent("motor_test.commutation", r.current_loop, EventType::kCommutation, 0);
    return;
  }
  AddEvent("bed.master", r.position_loop, EventType::kMaster, 0);
  for (int e = 0; e < num_emas(); ++e) {
    AddEvent(std::string(kEmaPrefix[e]) + ".drive.velocity_loop", r.velocity_loop,
             EventType::kVelocityLoop, e);
  }
  if (full) {
    for (int e = 0; e < num_emas(); ++e) {
      AddEvent(std::string(kEmaPrefix[e]) + ".drive.current_loop", r.current_loop,
               EventType::kCurrentLoop, e);
    }
  }
}

void TestBed::AddEvent(const std::string& name, double rate, EventType type, int ema) {
  EMAPHM_CHECK(rate > 0.0, fmt::format("rate of '{}' must be positive", name));
  // A sampler faster than the integration step samples once per step. In reduced fidelity the
  // samplers no controller reads (phase currents, bus, temperatures, the load EMA's LVDT) run
  // at most at the logging rate: their only consumer is the log.
  double period = 1.0 / rate;
  if (config_.fidelity == Fidelity::kReduced &&
      (type == EventType::kSampleCurrents || type == EventType::kSampleBus ||
       type == EventType::kSampleTemperatures ||
       (type == EventType::kSampleRamPosition && ema == 1))) {
    period = std::max(period, config_.log_period);
  }
  const double step = config_.step;
  const double ticks = std::max(1.0, std::round(period / step));
  period = ticks * step;
  DeclarePeriodicEvent(name, period, 0.0);
  event_entries_.push_back({type, ema});
  if (type == EventType::kCurrentLoop) period_current_ = period;
  if (type == EventType::kVelocityLoop) period_velocity_ = period;
  if (type == EventType::kMaster) period_master_ = period;
  if (type == EventType::kSampleAngle) period_angle_ = period;
}

// ---- Runs ---------------------------------------------------------------------------------

BedParams TestBed::RunParameters(const RunSetup& setup) const {
  BedParams p = params_;
  ApplyParameterSettings(setup.parameters, &p);
  return p;
}

bool TestBed::ValidateRunSetup(const RunSetup& setup, std::string* error) const {
  auto fail = [&](std::string message) {
    if (error) *error = std::move(message);
    return false;
  };
  std::vector<sim::Fault> by_slot;
  std::string why;
  if (!sim::ArrangeFaults(config_.faults, setup.faults, &by_slot, &why)) return fail(why);
  const auto& table = BedParameterTable();
  for (const auto& s : setup.parameters) {
    const int i = table.Find(s.name);
    if (i < 0) return fail(fmt::format("unknown parameter '{}'", s.name));
    if (auto e = ParameterValueError(i, s.value); !e.empty()) return fail(e);
  }
  const BedParams p = RunParameters(setup);
  if (auto e = StrokeError(p); !e.empty()) return fail(e);
  for (const auto& f : setup.faults) {
    if (auto e = ParameterFaultError(f, p); !e.empty()) return fail(e);
  }
  return true;
}

std::unique_ptr<sim::Context> TestBed::DoCreateContext() const { return CreateContext({}); }

std::unique_ptr<BedContext> TestBed::CreateContext(const RunSetup& setup) const {
  std::string error;
  EMAPHM_CHECK(ValidateRunSetup(setup, &error), "TestBed::CreateContext: " + error);
  return DoCreateRunContext(setup);
}

std::unique_ptr<BedContext> TestBed::DoCreateRunContext(const RunSetup& setup) const {
  auto c = std::make_unique<BedContext>();
  c->params = RunParameters(setup);
  c->seed = setup.seed;
  (void)sim::ArrangeFaults(config_.faults, setup.faults, &c->faults, nullptr);
  const BedParams& p = c->params;
  c->continuous_state().assign(static_cast<std::size_t>(num_continuous_states()), 0.0);
  auto& x = c->continuous_state();
  for (int e = 0; e < num_emas(); ++e) {
    const EmaParams& pe = internal::EmaOf(p, e);
    double* xe = x.data() + e * kEmaStates;
    xe[kX] = pe.ram.initial_position;
    xe[kTw] = p.ambient_temperature;
    xe[kTs] = p.ambient_temperature;
    c->ema[e].ram_position = pe.ram.initial_position;
    c->ema[e].winding_temperature = p.ambient_temperature;
    c->ema[e].surface_temperature = p.ambient_temperature;
    // The DC link at its no-load steady state: V = V_s G / (G + G_bleed).
    const double g = pe.supply.connected / pe.supply.resistance;
    xe[kVbus] = config_.configuration == BedConfiguration::kMotorAlone
                    ? pe.drive.bus_voltage
                    : pe.drive.bus_voltage * g / (g + 1.0 / pe.supply.bleed_resistance);
    c->ema[e].bus_voltage = xe[kVbus];
  }
  c->sensor_noise.reserve(sensor_stream_names_.size());
  for (const auto& n : sensor_stream_names_) c->sensor_noise.emplace_back(setup.seed, n);
  c->fault_state = signal_faults_.MakeState(setup.seed);
  c->nominal_ke[0] = p.test.motor.ke;
  c->nominal_ke[1] = p.load.motor.ke;
  c->load_cell_zero = p.test.ram.initial_position + p.load.ram.initial_position;
  for (const auto& pf : parameter_faults_) {
    c->parameter_nominal.push_back(BedParameterTable().Get(p, pf.parameter));
  }
  c->master.position_cmd = config_.command.Value(0.0);
  c->master.load_cmd = config_.load_profile.Value(0.0);
  UpdateDerived(*c);
  ApplyParameterFaults(*c);
  return c;
}

namespace {

// The sensor parameters behind a noise stream index.
const SensorParams& SensorOf(const BedParams& p, int stream) {
  using namespace internal;
  if (stream == kStreamLoadCell) return p.load_cell.sensor;
  const SensorSet& s = stream < kStreamsPerEma ? p.test.sensor : p.load.sensor;
  switch (stream % kStreamsPerEma) {
    case kStreamRamPosition:
      return s.ram_position;
    case kStreamMotorAngle:
      return s.motor_angle;
    case kStreamPhaseA:
    case kStreamPhaseB:
    case kStreamPhaseC:
      return s.phase_current;
    case kStreamBusVoltage:
      return s.bus_voltage;
    case kStreamBusCurrent:
      return s.bus_current;
    case kStreamWinding:
      return s.winding_temperature;
    default:
      return s.surface_temperature;
  }
}

}  // namespace

void TestBed::UpdateDerived(BedContext& c) const {
  UpdateEmaDerived(c);
  c.sensors.resize(static_cast<std::size_t>(internal::kStreamLoadCell + 1));
  for (int st = 0; st <= internal::kStreamLoadCell; ++st) {
    c.sensors[static_cast<std::size_t>(st)] = MakeSensorCoefficients(SensorOf(c.params, st));
  }
}

void TestBed::UpdateEmaDerived(BedContext& c) const {
  for (int e = 0; e < 2; ++e) {
    const EmaParams& p = internal::EmaOf(c.params, e);
    const EmaConfig& cfg = internal::EmaOf(config_, e);
    EmaDerived& d = c.derived[e];
    d.tr = MakeTransmission(p.gearbox, p.screw, cfg.gearbox);
    d.kt = TorqueConstant(cfg.back_emf, p.motor.ke);
    d.tau_capacity = d.kt * p.drive.current_limit;
    d.pole_pairs = p.motor.pole_pairs;
    ComputePhaseConstants(p.motor, p.motor.reference_temperature, &d.phase);
    // Reduced fidelity's DC-equivalent path: sector averages of sum_k R_k g_k^2 and
    // sum_k ke_k g_k^2 (six-step: each phase conducts 2/3 of the time; sine: mean of g^2 = 1/2).
    const double share = cfg.back_emf == BackEmfShape::kSinusoidal ? 0.5 : 2.0 / 3.0;
    d.r_path = share * (d.phase.r[0] + d.phase.r[1] + d.phase.r[2]);
    d.ke_path = share * (d.phase.ke[0] + d.phase.ke[1] + d.phase.ke[2]);
    d.bearing = MakeBearingCoefficients(p.bearing, d.tau_capacity);
    d.thermal = MakeThermalCoefficients(p.thermal);
    d.inv_inertia = 1.0 / p.motor.inertia;
    d.inv_mass = 1.0 / p.ram.mass;
    d.ram_mass_r2 = p.ram.mass * d.tr.r * d.tr.r;
    d.inv_smoothing_velocity = 1.0 / p.ram.smoothing_velocity;
    d.inv_r_source = p.supply.connected / p.supply.resistance;
    d.inv_r_bleed = 1.0 / p.supply.bleed_resistance;
    d.inv_r_chopper = 1.0 / p.supply.chopper_resistance;
    d.inv_capacitance = 1.0 / p.supply.capacitance;
    if (config_.fidelity == Fidelity::kReduced) {
      for (int source = 0; source < 2; ++source) {
        for (int chopper = 0; chopper < 2; ++chopper) {
          const double g_t = (source ? d.inv_r_source : 0.0) + d.inv_r_bleed +
                             (chopper ? d.inv_r_chopper : 0.0);
          d.link_decay[source][chopper] = std::exp(-period_velocity_ * g_t * d.inv_capacitance);
        }
      }
    }
  }
}

void TestBed::ApplyParameterFaults(BedContext& c) const {
  if (parameter_faults_.empty()) return;
  const auto& table = BedParameterTable();
  const double t = c.time();
  const PhaseConstants old[2] = {c.derived[0].phase, c.derived[1].phase};
  for (std::size_t k = 0; k < parameter_faults_.size(); ++k) {
    const ParameterFault& pf = parameter_faults_[k];
    double v = c.parameter_nominal[k];
    double add = 0.0;
    for (int slot : pf.slots) {
      const auto& f = c.faults[static_cast<std::size_t>(slot)];
      const double a = f.envelope.At(t);
      if (f.kind == sim::FaultKind::kGain) {
        v *= 1.0 + a * (f.value - 1.0);
      } else {
        add += a * f.value;
      }
    }
    table.Set(c.params, pf.parameter, v + add);
  }
  // Runs at the current-loop rate: recompute the sensor coefficients only if a sensor
  // parameter is faulted.
  if (sensor_parameter_faulted_) {
    UpdateDerived(c);
  } else {
    UpdateEmaDerived(c);
  }
  ConserveFlux(c, old);
}

// v_k - v_n = R_k i_k + d(L_k i_k)/dt + e_k across a step change of L_k: with the star point's
// impulse common to the phases and sum_k i_k = 0, each flux changes by the same c,
//   L_k+ i_k+ = L_k- i_k- + c,   c = -sum_k (L_k- i_k- / L_k+) / sum_k (1 / L_k+).
// (Six-step with one phase open: the conducting pair's flux (L_j + L_k) i is kept.) The magnetic
// energy's jump is the work of the inductance change, -int sum_k i_k^2 / 2 dL_k, which the
// audit books as energy.inductance.
void TestBed::ConserveFlux(BedContext& c, const PhaseConstants old[2]) const {
  const bool motor_alone = config_.configuration == BedConfiguration::kMotorAlone;
  if (config_.fidelity == Fidelity::kReduced && !motor_alone) return;
  for (int e = 0; e < num_emas(); ++e) {
    const PhaseConstants& a = old[e];
    const PhaseConstants& b = c.derived[e].phase;
    if (a.l[0] == b.l[0] && a.l[1] == b.l[1] && a.l[2] == b.l[2]) continue;
    double* i = c.continuous_state().data() + e * kEmaStates + kIa;
    double before = 0.0, after = 0.0;
    for (int k = 0; k < 3; ++k) before += 0.5 * a.l[k] * i[k] * i[k];
    const int sector = c.ema[e].sector;
    if (motor_alone && config_.motor_test_mode == MotorTestMode::kDuty && sector >= 0) {
      const int j = kSixStepHigh[sector], k = kSixStepLow[sector];
      const double carried = (a.l[j] + a.l[k]) * i[j] / (b.l[j] + b.l[k]);
      i[j] = carried;
      i[k] = -carried;
    } else {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) sum += a.l[k] * i[k] * b.inv_l[k];
      const double common = -sum * b.inv_sum_inv_l;
      for (int k = 0; k < 3; ++k) i[k] = (a.l[k] * i[k] + common) * b.inv_l[k];
    }
    for (int k = 0; k < 3; ++k) after += 0.5 * b.l[k] * i[k] * i[k];
    c.ema[e].energy_inductance += before - after;
  }
}

double TestBed::LoadCellForce(const BedContext& context, const double* x) const {
  return internal::LoadCellForceOf(context, x);
}

}  // namespace emaphm::ema
