#pragma once
// The calibration a diagnosis config names (`calibration:`, relative to the config's directory),
// or the one given in its place (`--calibration FILE`, the Python module's `calibration=`).

#include <string>

#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"

namespace emaphm::diagnosis {

/// Reads the calibration JSON of `config`, or `override_path` when that is not empty. Throws
/// InputError at the config's `calibration` key when there is none or the named file is missing
/// (the message gives the absolute path looked for and how to write one).
[[nodiscard]] Calibration LoadConfigCalibration(const DiagnosisConfig& config,
                                                const std::string& override_path);

}  // namespace emaphm::diagnosis
