// Fault entries of a scenario: the preset table ({name, description, keys, builder}) and the
// checks every fault passes (target in the configuration, kind valid on it, parameter faults in
// range). docs/faults.md lists the presets.
#include "fault_presets.h"

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "emaphm/ema/scenario.h"
#include "emaphm/ema/test_bed.h"

namespace emaphm::ema {

namespace {

// What a preset's builder reads: the entry, and its actuator (validated on first use).
struct PresetEntry {
  const yaml::Node& item;
  BedConfiguration configuration;

  [[nodiscard]] std::string Ema() const {
    const std::string e = item.Get<std::string>("ema", "test");
    if (e != "test" && e != "load") throw item.Child("ema").Error("ema must be 'test' or 'load'");
    if (e == "load" && configuration != BedConfiguration::kTestBed) {
      throw item.Child("ema").Error("this configuration has no load EMA");
    }
    return e;
  }
  [[nodiscard]] double Severity(double max, double fallback) const {
    return item.Has("severity") ? item.RequireInRange("severity", 0.0, max) : fallback;
  }
};

struct Preset {
  PresetInfo info;
  std::vector<std::string> keys;  // every key the entry may have
  void (*build)(const PresetEntry& in, sim::Fault* f);
};

void PowerLoss(const PresetEntry& in, sim::Fault* f) {
  f->target = in.Ema() + ".supply.connected";
  f->kind = sim::FaultKind::kGain;
  f->value = 0.0;
}

void DriveOutputDisabled(const PresetEntry& in, sim::Fault* f) {
  f->target = in.Ema() + ".drive.voltage_command";
  f->kind = sim::FaultKind::kGain;
  f->value = 0.0;
}

void WindingShort(const PresetEntry& in, sim::Fault* f) {
  const auto phase = in.item.Get<std::string>("phase", "a");
  if (phase != "a" && phase != "b" && phase != "c") {
    throw in.item.Child("phase").Error("phase must be a, b or c");
  }
  f->target = fmt::format("{}.motor.phase_{}.turns_fraction", in.Ema(), phase);
  f->kind = sim::FaultKind::kGain;
  f->value = 1.0 - in.Severity(0.99, 0.2);
}

void BearingWear(const PresetEntry& in, sim::Fault* f) {
  f->target = in.Ema() + ".bearing.friction";
  f->kind = sim::FaultKind::kOffset;
  f->value = in.Severity(1.0, 0.05);
}

void PositionSensor(const PresetEntry& in, sim::Fault* f) {
  f->target = in.Ema() + ".sensor.ram_position";
  const auto mode_node = in.item.Optional("mode");
  const auto mode = mode_node ? mode_node->As<std::string>() : std::string("bias");
  const auto kind = ParseEnumName<sim::FaultKind>(mode);
  if (!kind || (*kind != sim::FaultKind::kBias && *kind != sim::FaultKind::kNoise &&
                *kind != sim::FaultKind::kDrift)) {
    throw mode_node->Error("mode must be bias, noise or drift");
  }
  f->kind = *kind;
  f->value = in.item.Get<double>("value", 1e-3);
  if (f->kind == sim::FaultKind::kNoise && f->value < 0.0) {
    throw in.item.Child("value").Error("noise standard deviation must be >= 0");
  }
}

void Jam(const PresetEntry& in, sim::Fault* f) {
  f->target = in.Ema() + ".screw.jam_force";
  f->kind = sim::FaultKind::kOffset;
  f->value = in.item.Has("force") ? in.item.RequirePositive("force") : 2.0e4;
}

void Backlash(const PresetEntry& in, sim::Fault* f) {
  f->target = in.Ema() + ".screw.backlash";
  f->kind = sim::FaultKind::kOffset;
  f->value = in.item.Has("value") ? in.item.RequireInRange("value", 0.0, 0.01) : 5e-4;
}

void Demagnetization(const PresetEntry& in, sim::Fault* f) {
  f->target = in.Ema() + ".motor.flux_fraction";
  f->kind = sim::FaultKind::kGain;
  f->value = 1.0 - in.Severity(0.99, 0.2);
}

void HallSensor(const PresetEntry& in, sim::Fault* f) {
  const auto mode_node = in.item.Optional("mode");
  const auto mode = mode_node ? mode_node->As<std::string>() : std::string("stuck");
  if (mode == "stuck") {
    f->target = in.Ema() + ".sensor.hall_sector";
    f->kind = sim::FaultKind::kStuck;
    f->has_value = in.item.Has("value");
    f->value = f->has_value ? in.item.RequireInRange("value", 0.0, 5.0) : 0.0;
  } else if (mode == "wrong-edge") {
    f->target = in.Ema() + ".sensor.hall_offset";
    f->kind = sim::FaultKind::kOffset;
    f->value = in.item.Has("value") ? in.item.RequireInRange("value", -3.14, 3.14) : 0.5;
  } else {
    throw mode_node->Error("mode must be stuck or wrong-edge");
  }
}

void StuckSensor(const PresetEntry& in, sim::Fault* f) {
  f->target = in.item.Get<std::string>("signal", "test.sensor.ram_position");
  f->kind = sim::FaultKind::kStuck;
  f->has_value = in.item.Has("value");
  f->value = f->has_value ? in.item.Require<double>("value") : 0.0;
}

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets = {
      {{"power-loss",
        "loss of the drive's DC supply: gain 0 on <ema>.supply.connected (the bus decays "
        "through the drive and its capacitor)",
        "ema: test"},
       {"preset", "ema", "profile"},
       PowerLoss},
      {{"drive-output-disabled",
        "inverter output disabled (terminals tied): gain 0 on <ema>.drive.voltage_command",
        "ema: test"},
       {"preset", "ema", "profile"},
       DriveOutputDisabled},
      {{"winding-short",
        "shorted turns in one phase: gain (1 - severity) on "
        "<ema>.motor.phase_<phase>.turns_fraction",
        "ema: test, phase: a, severity: 0.2"},
       {"preset", "ema", "phase", "severity", "profile"},
       WindingShort},
      {{"bearing-wear",
        "extra bearing friction torque = severity x motor torque capacity (offset on "
        "<ema>.bearing.friction)",
        "ema: test, severity: 0.05"},
       {"preset", "ema", "severity", "profile"},
       BearingWear},
      {{"position-sensor",
        "LVDT fault on <ema>.sensor.ram_position: bias [m], noise [m] or drift [m/s]",
        "ema: test, mode: bias, value: 1e-3"},
       {"preset", "ema", "mode", "value", "profile"},
       PositionSensor},
      {{"jam", "ball-return seizure: extra Coulomb force at the nut (offset on <ema>.screw.jam_force)",
        "ema: test, force: 20000"},
       {"preset", "ema", "force", "profile"},
       Jam},
      {{"backlash", "free play in the drivetrain (offset on <ema>.screw.backlash) [m]",
        "ema: test, value: 5e-4"},
       {"preset", "ema", "value", "profile"},
       Backlash},
      {{"demagnetization", "magnet flux loss: gain (1 - severity) on <ema>.motor.flux_fraction",
        "ema: test, severity: 0.2"},
       {"preset", "ema", "severity", "profile"},
       Demagnetization},
      {{"hall-sensor",
        "Hall sensor fault (encoder: false): the sector stuck (stuck on <ema>.sensor.hall_sector) "
        "or the edges displaced by `value` rad electrical (wrong-edge: offset on "
        "<ema>.sensor.hall_offset)",
        "ema: test, mode: stuck"},
       {"preset", "ema", "mode", "value", "profile"},
       HallSensor},
      {{"stuck-sensor", "a sensor output stuck at its value at onset (or at `value`)",
        "signal: test.sensor.ram_position"},
       {"preset", "signal", "value", "profile"},
       StuckSensor},
  };
  return presets;
}

std::string DidYouMean(const std::string& word, const std::vector<std::string>& names) {
  const std::string near = yaml::ClosestMatch(word, names);
  return near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near);
}

void ParsePreset(const yaml::Node& item, BedConfiguration configuration, sim::Fault* f) {
  const auto pnode = item.Child("preset");
  f->preset = pnode.As<std::string>();
  const auto& presets = Presets();
  const auto it = std::find_if(presets.begin(), presets.end(),
                               [&](const Preset& p) { return p.info.name == f->preset; });
  if (it == presets.end()) {
    std::vector<std::string> names;
    for (const auto& p : presets) names.push_back(p.info.name);
    throw pnode.Error(
        fmt::format("unknown fault preset '{}'{}", f->preset, DidYouMean(f->preset, names)));
  }
  item.CheckKeys(it->keys);
  it->build(PresetEntry{item, configuration}, f);
}

void ParseGeneralFault(const yaml::Node& item, sim::Fault* f) {
  item.CheckKeys({"target", "kind", "value", "profile"});
  f->target = item.Require<std::string>("target");
  f->kind = sim::ParseFaultKind(item.Child("kind"));
  f->has_value = item.Has("value");
  if (f->kind != sim::FaultKind::kStuck || f->has_value) f->value = item.Require<double>("value");
}

// The target exists in this configuration, the kind is valid on it, and a parameter fault
// keeps its parameter in range at full severity.
void CheckFault(const yaml::Node& item, BedConfiguration configuration, const BedParams& params,
                const sim::Fault& f) {
  const auto signals = TestBed::Signals(configuration);
  const bool is_signal = std::any_of(signals.begin(), signals.end(),
                                     [&](const SignalInfo& si) { return si.name == f.target; });
  const auto& table = BedParameterTable();
  const int param = table.Find(f.target);
  const yaml::Node where = item.Has("target") ? item.Child("target") : item;
  if (!is_signal && param < 0) {
    std::vector<std::string> names = table.Names();
    for (const auto& si : signals) names.push_back(si.name);
    throw where.Error(fmt::format("unknown fault target '{}'{} (see `emaphm targets`)", f.target,
                                  DidYouMean(f.target, names)));
  }
  if (is_signal && !f.IsSignalKind()) {
    throw where.Error(fmt::format("'{}' is a signal: use gain, bias, noise, stuck or drift",
                                  f.target));
  }
  if (param >= 0) {
    if (!f.IsParameterKind()) {
      throw where.Error(fmt::format("'{}' is a parameter: use gain or offset", f.target));
    }
    if (auto e = ParameterFaultError(f, params); !e.empty()) {
      throw (item.Has("value") ? item.Child("value") : item).Error(e);
    }
  }
}

}  // namespace

const std::vector<PresetInfo>& FaultPresets() {
  static const std::vector<PresetInfo> infos = [] {
    std::vector<PresetInfo> out;
    for (const auto& p : Presets()) out.push_back(p.info);
    return out;
  }();
  return infos;
}

namespace internal {

sim::Fault ParseFault(const yaml::Node& item, BedConfiguration configuration,
                      const BedParams& params) {
  item.ExpectMap();
  sim::Fault f;
  f.mark = item.mark();
  if (item.Has("preset")) {
    ParsePreset(item, configuration, &f);
  } else {
    ParseGeneralFault(item, &f);
  }
  if (item.Has("profile")) f.envelope = sim::ParseFaultEnvelope(item.Child("profile"));
  CheckFault(item, configuration, params, f);
  return f;
}

}  // namespace internal

}  // namespace emaphm::ema
