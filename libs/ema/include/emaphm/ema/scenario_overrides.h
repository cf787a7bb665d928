#pragma once
// `--set key=value` overrides of a scenario (the CLI's simulate and diagnose evaluate, the Python
// module's simulate): errors name the argument as typed, with a suggestion from the parameter
// table.

#include <functional>
#include <string>
#include <vector>

namespace emaphm::ema {

/// Throws InputError "--set <arg>: ..." for an argument without key=value, or for a key that
/// is meant as a parameter (under parameters., or starting like one: test., load., bed., ...)
/// but is not in the parameter table ("unknown parameter 'test.motor.resistence' (did you mean
/// 'test.motor.resistance'?)").
void CheckSetArguments(const std::vector<std::string>& sets);

/// Runs `load` (which applies `sets` to a scenario); an InputError it throws at a node the
/// --set edit created or replaced (no position, or 1:1 of the value) is re-thrown naming that
/// --set argument instead of the scenario file.
void AttributeSetErrors(const std::vector<std::string>& sets, const std::function<void()>& load);

}  // namespace emaphm::ema
