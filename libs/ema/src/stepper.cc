#include "emaphm/ema/stepper.h"

#include <fmt/format.h>

namespace emaphm::ema {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

}  // namespace

bool StepperParams::IsValid(std::string* error) const {
  if (rotor_teeth < 1) return Fail(error, fmt::format("rotor_teeth must be >= 1, got {}", rotor_teeth));
  const std::pair<const char*, double> positive[] = {
      {"resistance", resistance},           {"inductance", inductance},
      {"torque_constant", torque_constant}, {"rotor_inertia", rotor_inertia},
      {"rated_current", rated_current}};
  for (const auto& [name, v] : positive) {
    if (!(v > 0.0) || !std::isfinite(v)) return Fail(error, fmt::format("{} must be > 0, got {}", name, v));
  }
  if (!(detent_torque >= 0.0) || !std::isfinite(detent_torque)) {
    return Fail(error, fmt::format("detent_torque must be >= 0, got {}", detent_torque));
  }
  return true;
}

bool StepperDriveParams::IsValid(std::string* error) const {
  const std::pair<const char*, double> positive[] = {{"bus_voltage", bus_voltage},
                                                     {"current_bandwidth", current_bandwidth},
                                                     {"run_current", run_current}};
  for (const auto& [name, v] : positive) {
    if (!(v > 0.0) || !std::isfinite(v)) return Fail(error, fmt::format("{} must be > 0, got {}", name, v));
  }
  const std::pair<const char*, double> non_negative[] = {{"quiescent_power", quiescent_power},
                                                         {"supply_current_limit", supply_current_limit}};
  for (const auto& [name, v] : non_negative) {
    if (!(v >= 0.0) || !std::isfinite(v)) return Fail(error, fmt::format("{} must be >= 0, got {}", name, v));
  }
  if (!(efficiency > 0.0 && efficiency <= 1.0)) {
    return Fail(error, fmt::format("efficiency must be in (0, 1], got {}", efficiency));
  }
  return true;
}

}  // namespace emaphm::ema
