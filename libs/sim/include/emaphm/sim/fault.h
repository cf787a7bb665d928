#pragma once
// Fault insertion: a fault is (target, kind, value, envelope). The envelope a(t) in [0, 1] is the
// time profile of the fault's severity; the kind says how it acts on the target:
//
//   signal faults (target = a named signal, applied where the signal is produced):
//     gain    y' = y (1 + a (g - 1))
//     bias    y' = y + a b
//     noise   y' = y + a sigma n_k,  n_k ~ N(0, 1) from the stream "fault.<target>.noise.<i>"
//     stuck   y' = y_hold while a >= 1/2 (y_hold = the value at activation, or `value` if given)
//     drift   y' = y + a r (t - start)         (r in unit/s)
//   parameter faults (target = a named parameter p with nominal p0):
//     gain    p = p0 (1 + a (g - 1))            (several gains multiply)
//     offset  p = p0 + a c                      (after the gains; several offsets add)
//
// Envelopes: step (1 on [start, end)), ramp (0 before start, linear to 1 at full, 1 until end),
// intermittent (1 during the first duty*period of every period inside [start, end)),
// progressive (((t - start) / (full - start))^exponent clamped to [0, 1], until end),
// piecewise (linear through (t_i, a_i) points, held outside).

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "emaphm/core/random.h"
#include "emaphm/core/yaml.h"

namespace emaphm::sim {

struct FaultEnvelope {
  enum class Shape { kStep, kRamp, kIntermittent, kProgressive, kPiecewise };
  Shape shape = Shape::kStep;
  double start = 0.0;
  double end = std::numeric_limits<double>::infinity();
  double full = 0.0;       ///< ramp / progressive: time of full severity
  double period = 1.0;     ///< intermittent
  double duty = 0.5;       ///< intermittent
  double exponent = 1.0;   ///< progressive
  std::vector<double> times, levels;  ///< piecewise
  [[nodiscard]] double At(double t) const;
  [[nodiscard]] std::string Describe() const;
};

enum class FaultKind { kGain, kBias, kNoise, kStuck, kDrift, kOffset };

[[nodiscard]] const char* FaultKindName(FaultKind kind);

struct Fault {
  std::string target;  ///< dotted signal or parameter name
  FaultKind kind = FaultKind::kGain;
  double value = 0.0;  ///< g, b, sigma, stuck value, drift rate or offset
  bool has_value = true;  ///< stuck: false = hold the value at activation
  FaultEnvelope envelope;
  std::string preset;  ///< name of the preset that produced it, if any
  SourceMark mark;     ///< where it was declared

  /// The fault's effect as a number for the truth channel fault.<target>.<kind>: effective gain
  /// (gain), a*b (bias), a*sigma (noise), a (stuck), a*r*(t-start) (drift), a*c (offset).
  [[nodiscard]] double Truth(double t) const;
  [[nodiscard]] bool IsSignalKind() const { return kind != FaultKind::kOffset; }
  [[nodiscard]] bool IsParameterKind() const {
    return kind == FaultKind::kGain || kind == FaultKind::kOffset;
  }
};

/// Parses an envelope map ({shape: step, start: 5, end: 10} ...). Throws InputError.
[[nodiscard]] FaultEnvelope ParseFaultEnvelope(const yaml::Node& node);
/// Parses "gain" | "bias" | "noise" | "stuck" | "drift" | "offset". Throws InputError.
[[nodiscard]] FaultKind ParseFaultKind(const yaml::Node& node);

/// Signal faults grouped by signal slot. Structure (built once); the mutable part lives in a
/// SignalFaultState owned by the context.
class SignalFaults {
 public:
  SignalFaults() = default;
  explicit SignalFaults(int num_slots) : by_slot_(static_cast<std::size_t>(num_slots)) {}
  void Add(int slot, Fault fault);
  [[nodiscard]] bool Any(int slot) const { return !by_slot_[static_cast<std::size_t>(slot)].empty(); }
  [[nodiscard]] const std::vector<Fault>& faults() const { return faults_; }

  struct State {
    std::vector<RandomStream> noise;
    std::vector<double> held;
    std::vector<uint8_t> holding;
  };
  [[nodiscard]] State MakeState(uint64_t seed) const;
  /// y' for slot at time t (applies the slot's faults in declaration order). No allocation.
  [[nodiscard]] double Apply(int slot, double t, double y, State& state) const;

 private:
  std::vector<std::vector<int>> by_slot_;
  std::vector<Fault> faults_;
};

}  // namespace emaphm::sim
