#pragma once
// One uniform view of the three progressions (insulation, bearing wear, ball-screw wear) for
// the two users of the laws: the simulator, which advances the damage from the simulated
// operating point and writes the fault target, and the prognoser, which propagates many
// samples of the damage and of the unit's rate multipliers.
//
// State x: insulation (D consumed life, s shorted fraction); wear (V worn volume [m^3], unused).
// Rate multipliers m: insulation (m_L, m_g); wear (m). The prior of ln m_k is N(0, scatter_k^2)
// and in service ln m_k may follow a random walk of the model's volatility: both come from the
// law's parameters (insulation.h, wear.h), never from the data being predicted.
// Severity (what diagnosis estimates): insulation s [1]; bearing extra friction [1]; screw
// backlash [m].
// Stress time: every rate of a law is proportional to its driving stress (insulation: AF;
// wear: |F v|), so the state depends on the use only through the cumulative driving stress
// Q = integral of the stress over time. Advancing dt at stress s equals advancing s dt at unit
// stress, and TimeToSeverity at Stress{1, 1} is the cumulative stress still needed.

#include <array>
#include <string>

#include "emaphm/core/enum_names.h"
#include "emaphm/degradation/insulation.h"
#include "emaphm/degradation/usage.h"
#include "emaphm/degradation/wear.h"

namespace emaphm::degradation {

enum class Mechanism { kInsulation, kBearingWear, kScrewWear };
constexpr auto EnumNames(Mechanism) {
  return std::array{EnumEntry{Mechanism::kInsulation, "insulation"},
                    EnumEntry{Mechanism::kBearingWear, "bearing_wear"},
                    EnumEntry{Mechanism::kScrewWear, "screw_wear"}};
}

inline constexpr int kMaxStates = 2;
inline constexpr int kMaxRateParameters = 2;

/// What a usage does to the laws per unit time.
struct Stress {
  double thermal_acceleration = 1.0;  ///< [1] time-mean AF(T) (insulation.h)
  double ram_power = 0.0;             ///< [W] time-mean |F v| (wear.h)
};

struct ProgressionState {
  std::array<double, kMaxStates> x{};
};

struct ProgressionModel {
  Mechanism mechanism = Mechanism::kBearingWear;
  InsulationParams insulation;              ///< used when mechanism == kInsulation
  WearParams wear = BearingWearDefaults();  ///< used for bearing and screw wear

  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// The mechanism with its default parameters (BearingWearDefaults / ScrewWearDefaults).
[[nodiscard]] ProgressionModel DefaultProgression(Mechanism mechanism);

/// The simulator parameter the progression drives (`emaphm targets`):
/// test.motor.phase_a.turns_fraction, test.bearing.friction, test.screw.backlash.
[[nodiscard]] const char* FaultTarget(Mechanism mechanism);
/// Unit of the severity: "1", "1", "m".
[[nodiscard]] const char* SeverityUnit(Mechanism mechanism);

/// Number of rate multipliers: 2 (insulation), 1 (wear).
[[nodiscard]] int NumRateParameters(const ProgressionModel& m);
/// Lognormal sigma of multiplier k across units.
[[nodiscard]] double RateScatter(const ProgressionModel& m, int k);
/// Random-walk volatility of ln m_k in service [1/sqrt(s)].
[[nodiscard]] double RateVolatility(const ProgressionModel& m);

/// Stress of one operating point: AF(T_w) and |F v|.
[[nodiscard]] Stress StressAt(const ProgressionModel& m, const OperatingPoint& point);
/// Time-weighted mean stress of a usage mix: sum_j f_j AF(T_j), sum_j f_j |F_j v_j|.
[[nodiscard]] Stress MeanStress(const ProgressionModel& m, const Usage& usage);

/// The driving stress of the mechanism: thermal_acceleration (insulation) or ram_power (wear).
[[nodiscard]] double DrivingStress(const ProgressionModel& m, const Stress& stress);
/// Variance of the driving stress across the usage's segments, weighted by their fractions:
/// sum_j f_j (s_j - mean)^2. Missions of length tau give the cumulative stress a variance
/// growing as tau x this per unit time (the prognoser's future-use uncertainty).
[[nodiscard]] double DrivingStressVariance(const ProgressionModel& m, const Usage& usage);

/// The severity of a state (header comment).
[[nodiscard]] double Severity(const ProgressionModel& m, const ProgressionState& s);
/// The fault target's value: 1 - s for insulation, the severity for wear.
[[nodiscard]] double FaultTargetValue(const ProgressionModel& m, const ProgressionState& s);
/// A state with the given severity (insulation: s, with D = max(consumed_life, D_init) when
/// severity > 0; wear: V = severity / c).
[[nodiscard]] ProgressionState StateFromSeverity(const ProgressionModel& m, double severity,
                                                 double consumed_life = 0.0);

/// Exact advance over dt [s] at constant stress with multipliers `scales` (NumRateParameters
/// values): AdvanceInsulation or AdvanceWear.
void Advance(const ProgressionModel& m, const Stress& stress, double dt, const double* scales,
             ProgressionState* s);

/// Time [s] until the severity reaches `threshold` at constant stress (closed form; 0 if
/// already reached, +inf if never).
[[nodiscard]] double TimeToSeverity(const ProgressionModel& m, const Stress& stress,
                                    const ProgressionState& s, const double* scales,
                                    double threshold);

}  // namespace emaphm::degradation
