#include "emaphm/degradation/progression.h"

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"

namespace emaphm::degradation {

bool ProgressionModel::IsValid(std::string* error) const {
  std::string e;
  const bool ok = mechanism == Mechanism::kInsulation ? insulation.IsValid(&e) : wear.IsValid(&e);
  if (error != nullptr) *error = e;
  return ok;
}

ProgressionModel DefaultProgression(Mechanism mechanism) {
  ProgressionModel m;
  m.mechanism = mechanism;
  m.wear = mechanism == Mechanism::kScrewWear ? ScrewWearDefaults() : BearingWearDefaults();
  return m;
}

const char* FaultTarget(Mechanism mechanism) {
  switch (mechanism) {
    case Mechanism::kInsulation:
      return "test.motor.phase_a.turns_fraction";
    case Mechanism::kBearingWear:
      return "test.bearing.friction";
    case Mechanism::kScrewWear:
      return "test.screw.backlash";
  }
  return "?";
}

const char* SeverityUnit(Mechanism mechanism) {
  return mechanism == Mechanism::kScrewWear ? "m" : "1";
}

int NumRateParameters(const ProgressionModel& m) {
  return m.mechanism == Mechanism::kInsulation ? 2 : 1;
}

double RateScatter(const ProgressionModel& m, int k) {
  EMAPHM_CHECK(k >= 0 && k < NumRateParameters(m), "rate parameter index out of range");
  if (m.mechanism != Mechanism::kInsulation) return m.wear.coefficient_scatter;
  return k == 0 ? m.insulation.life_scatter : m.insulation.growth_scatter;
}

double RateVolatility(const ProgressionModel& m) {
  return m.mechanism == Mechanism::kInsulation ? m.insulation.rate_volatility
                                               : m.wear.rate_volatility;
}

Stress StressAt(const ProgressionModel& m, const OperatingPoint& point) {
  Stress s;
  s.thermal_acceleration = ThermalAcceleration(m.insulation, point.winding_temperature);
  s.ram_power = std::abs(point.ram_force * point.ram_speed);
  return s;
}

Stress MeanStress(const ProgressionModel& m, const Usage& usage) {
  Stress mean{0.0, 0.0};
  for (const auto& seg : usage.segments) {
    const Stress s = StressAt(m, seg.point);
    mean.thermal_acceleration += seg.fraction * s.thermal_acceleration;
    mean.ram_power += seg.fraction * s.ram_power;
  }
  return mean;
}

double DrivingStress(const ProgressionModel& m, const Stress& stress) {
  return m.mechanism == Mechanism::kInsulation ? stress.thermal_acceleration : stress.ram_power;
}

double DrivingStressVariance(const ProgressionModel& m, const Usage& usage) {
  const double mean = DrivingStress(m, MeanStress(m, usage));
  double variance = 0.0;
  for (const auto& seg : usage.segments) {
    const double d = DrivingStress(m, StressAt(m, seg.point)) - mean;
    variance += seg.fraction * d * d;
  }
  return variance;
}

double Severity(const ProgressionModel& m, const ProgressionState& s) {
  return m.mechanism == Mechanism::kInsulation ? s.x[1] : WearSeverity(m.wear, s.x[0]);
}

double FaultTargetValue(const ProgressionModel& m, const ProgressionState& s) {
  return m.mechanism == Mechanism::kInsulation ? 1.0 - s.x[1] : Severity(m, s);
}

ProgressionState StateFromSeverity(const ProgressionModel& m, double severity,
                                   double consumed_life) {
  ProgressionState s;
  if (m.mechanism == Mechanism::kInsulation) {
    s.x[1] = std::clamp(severity, 0.0, 1.0);
    s.x[0] = s.x[1] > 0.0 ? std::max(consumed_life, m.insulation.initiation_life) : consumed_life;
  } else {
    s.x[0] = std::max(0.0, severity) / m.wear.severity_per_volume;
  }
  return s;
}

void Advance(const ProgressionModel& m, const Stress& stress, double dt, const double* scales,
             ProgressionState* s) {
  if (m.mechanism == Mechanism::kInsulation) {
    InsulationState x{s->x[0], s->x[1]};
    AdvanceInsulation(m.insulation, stress.thermal_acceleration, dt, scales[0], scales[1], &x);
    s->x[0] = x.consumed_life;
    s->x[1] = x.shorted_fraction;
  } else {
    s->x[0] = AdvanceWear(m.wear, s->x[0], stress.ram_power, scales[0], dt);
  }
}

double TimeToSeverity(const ProgressionModel& m, const Stress& stress, const ProgressionState& s,
                      const double* scales, double threshold) {
  if (m.mechanism == Mechanism::kInsulation) {
    return InsulationTimeToShort(m.insulation, InsulationState{s.x[0], s.x[1]},
                                 stress.thermal_acceleration, scales[0], scales[1], threshold);
  }
  return WearTimeToSeverity(m.wear, s.x[0], stress.ram_power, scales[0], threshold);
}

}  // namespace emaphm::degradation
