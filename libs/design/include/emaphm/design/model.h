#pragma once
// The PHM design model: an FMECA extended for PHM (functional blocks and connections, failure
// modes with rates and severities, symptoms, effects, causal links, sensors, algorithms and
// maintenance tasks), as read from YAML. Every entity keeps the SourceMark of its definition and
// every reference the mark of where it was written, so that Compile() can report a dangling id
// at the exact file:line:column. The format is documented in docs/design-model.md.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/core/error.h"

namespace emaphm::design {

/// A reference to another entity by id, with the position where it was written.
struct Ref {
  std::string id;
  SourceMark mark;
  std::string key;  ///< dotted key path of the reference in its file
};

/// A function or component of the functional model. Blocks form a forest through `parent`.
struct Block {
  std::string id;
  std::string name;
  std::string description;
  std::optional<Ref> parent;
  bool lru = false;  ///< line replaceable unit: the level at which maintenance replaces parts
  SourceMark mark;
  std::string key;
};

enum class ConnectionType { kMechanical, kElectrical, kFluid, kSignal, kThermal };
constexpr auto EnumNames(ConnectionType) {
  using T = ConnectionType;
  return std::array{EnumEntry{T::kMechanical, "mechanical"},
                    EnumEntry{T::kElectrical, "electrical"}, EnumEntry{T::kFluid, "fluid"},
                    EnumEntry{T::kSignal, "signal"}, EnumEntry{T::kThermal, "thermal"}};
}

/// Directed connection between blocks; effects may propagate along it (from -> to).
struct Connection {
  Ref from;
  Ref to;
  ConnectionType type = ConnectionType::kMechanical;
  SourceMark mark;
  std::string key;
};

/// How a scenario realizes a failure mode in the simulator: a fault on a dotted parameter or
/// signal name (e.g. test.motor.phase_a.turns_fraction) of a given kind with a severity range.
struct SimulatorLink {
  std::string target;         ///< dotted parameter or signal name
  std::string kind;           ///< gain | bias | offset | stuck | drift | noise
  double severity_min = 0.0;  ///< severity range realizing this mode (units of the target)
  double severity_max = 0.0;
  SourceMark mark;           ///< of the `simulator:` map
  SourceMark target_mark;    ///< of `target:` (where an unknown target is reported)
  SourceMark severity_mark;  ///< of `severity_range:`
  std::string key;           ///< dotted key path of the `simulator:` map
};

/// Time-to-failure law of a failure mode. Cumulative hazard H(t) (t in hours):
///   exponential: H(t) = alpha * lambda_p * 1e-6 * t       (lambda_p in failures per 1e6 h)
///   Weibull:     H(t) = alpha * (t / scale_h)^shape
struct Lifetime {
  bool weibull = false;
  double rate_per_mh = 0.0;  ///< lambda_p, failures per 10^6 h (exponential)
  double shape = 0.0;        ///< Weibull shape beta_w (dimensionless)
  double scale_h = 0.0;      ///< Weibull scale eta [h]
};

/// A failure mode of a block (MIL-STD-1629A terms).
struct FailureMode {
  std::string id;
  Ref block;
  std::string description;
  int severity = 4;  ///< 1 catastrophic (I) ... 4 minor (IV)
  Lifetime life;
  double mode_ratio = 1.0;          ///< alpha: fraction of the part's failures in this mode
  double effect_probability = 1.0;  ///< beta: probability the severity effect follows
  bool safety_critical = false;
  bool flight_critical = false;
  std::vector<Ref> causes;    ///< failure modes this mode causes (mode -> mode links)
  std::vector<Ref> symptoms;  ///< symptoms or effects this mode produces directly
  std::optional<SimulatorLink> simulator;
  std::string source;  ///< where the rate comes from (free text)
  SourceMark mark;
  std::string key;
};

/// An observable manifestation (symptom) or a consequence (effect). Both propagate via
/// `leads_to`; effects carry the FMECA level.
enum class EffectLevel { kLocal, kNextHigher, kEnd };
constexpr auto EnumNames(EffectLevel) {
  using L = EffectLevel;
  return std::array{EnumEntry{L::kLocal, "local"}, EnumEntry{L::kNextHigher, "next_higher"},
                    EnumEntry{L::kEnd, "end"}};
}

struct Event {
  std::string id;
  std::optional<Ref> block;
  std::string description;
  EffectLevel level = EffectLevel::kLocal;  ///< effects only
  std::vector<Ref> leads_to;                ///< symptoms or effects caused by this one
  SourceMark mark;
  std::string key;
};

struct Sensor {
  std::string id;
  std::string name;
  std::optional<Ref> block;
  std::vector<Ref> observes;  ///< symptoms or effects
  double cost = 0.0;          ///< currency units of the model
  double weight_kg = 0.0;
  double rate_per_mh = 0.0;  ///< the sensor's own failure rate, per 10^6 h
  bool baseline = false;     ///< always fitted (not a trade-study choice)
  SourceMark mark;
  std::string key;
};

enum class AlgorithmType { kBit, kDiagnostic, kPrognostic };
constexpr auto EnumNames(AlgorithmType) {
  using A = AlgorithmType;
  return std::array{EnumEntry{A::kBit, "bit"}, EnumEntry{A::kDiagnostic, "diagnostic"},
                    EnumEntry{A::kPrognostic, "prognostic"}};
}

struct Algorithm {
  std::string id;
  std::string name;
  AlgorithmType type = AlgorithmType::kDiagnostic;
  std::vector<Ref> sensors;  ///< all must be fitted for the algorithm to run
  std::vector<Ref> detects;  ///< symptoms, effects or failure modes; empty = what its sensors see
  double detection_probability = 1.0;
  double false_alarm_probability = 0.0;
  double lead_time_h = 0.0;  ///< prognostic warning time before failure [h]
  double cost = 0.0;
  double weight_kg = 0.0;
  bool baseline = false;
  SourceMark mark;
  std::string key;
};

struct MaintenanceTask {
  std::string id;
  std::string description;
  std::vector<Ref> addresses;  ///< failure modes
  std::vector<Ref> lrus;       ///< blocks
  double duration_h = 0.0;
  double cost = 0.0;
  SourceMark mark;
  std::string key;
};

/// One occurrence level: a mode falls in the first level (most frequent first) whose lower
/// limit it reaches.
struct OccurrenceLevel {
  std::string name;   ///< "A"
  std::string label;  ///< "Frequent"
  double min = 0.0;   ///< lower limit (rate per 10^6 h, or share for MIL-STD-1629A)
};

enum class OccurrenceMethod {
  kRateLimits,  ///< user limits on the mode failure rate alpha * lambda_p [per 10^6 h]
  kMil1629a,    ///< MIL-STD-1629A levels A-E on the mode's share of the failure probability
};
constexpr auto EnumNames(OccurrenceMethod) {
  return std::array{EnumEntry{OccurrenceMethod::kRateLimits, "rate_limits"},
                    EnumEntry{OccurrenceMethod::kMil1629a, "mil1629a"}};
}

enum class RiskRegion { kLow = 0, kMedium = 1, kHigh = 2 };
constexpr auto EnumNames(RiskRegion) {
  using R = RiskRegion;
  return std::array{EnumEntry{R::kLow, "low"}, EnumEntry{R::kMedium, "medium"},
                    EnumEntry{R::kHigh, "high"}};
}

/// Analysis settings that belong to the model (the CLI may override some).
struct ModelSettings {
  double operating_time_h = 1.0;      ///< t in Cm = beta * alpha * lambda_p * t
  double reference_time_h = 10000.0;  ///< T for the Weibull equivalent rate 1e6 * H(T) / T
  OccurrenceMethod occurrence_method = OccurrenceMethod::kRateLimits;
  std::vector<OccurrenceLevel> levels;        ///< empty = defaults of the method
  std::vector<std::vector<RiskRegion>> risk;  ///< [severity-1][level]; empty = default
  double reliability_horizon_h = 50000.0;
  int reliability_steps = 10;
  double required_lead_time_h = 100.0;
  double critical_ok = 0.9, critical_warning = 0.5;  ///< coverage thresholds, sc/fc modes
  double other_ok = 0.5, other_warning = 0.2;        ///< coverage thresholds, other modes
  double budget_cost = 0.0;                          ///< 0 = unlimited
  double budget_weight_kg = 0.0;                     ///< 0 = unlimited
  double weight_detection = 1.0, weight_isolation = 1.0, weight_coverage = 1.0;
  double weight_false_alarm = 0.0;  ///< trade penalty per expected false alarm in t (0 = off)
};

struct Model {
  std::string name;
  std::string description;
  std::vector<std::string> files;  ///< the root file first, then included files
  std::vector<Block> blocks;
  std::vector<Connection> connections;
  std::vector<FailureMode> failure_modes;
  std::vector<Event> symptoms;
  std::vector<Event> effects;
  std::vector<Sensor> sensors;
  std::vector<Algorithm> algorithms;
  std::vector<MaintenanceTask> maintenance;
  ModelSettings settings;
  /// Ids of entities that failed to parse: references to them are not reported again.
  std::vector<std::string> invalid_ids;
};

/// Problems found while loading or compiling. Errors make the model unusable; warnings do not.
struct Problems {
  std::vector<InputError> errors;
  std::vector<InputError> warnings;
  [[nodiscard]] bool ok() const { return errors.empty(); }
};

/// Reads a model file and the files it includes (paths relative to the including file). Parsing
/// continues past a bad entity so that several problems are reported at once.
[[nodiscard]] Model LoadModelFile(const std::string& path, Problems* problems);
/// Same, from YAML text (`name` is the file name used in messages; includes are resolved
/// relative to the current directory).
[[nodiscard]] Model LoadModelString(const std::string& text, const std::string& name,
                                    Problems* problems);

/// Writes a model as YAML in the documented format (used by `design synth`).
[[nodiscard]] std::string ModelToYaml(const Model& model);

}  // namespace emaphm::design
