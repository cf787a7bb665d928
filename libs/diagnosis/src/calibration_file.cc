#include "emaphm/diagnosis/calibration_file.h"

#include <fmt/format.h>

#include <filesystem>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/diagnosis/diagnosis_json.h"

namespace emaphm::diagnosis {

Calibration LoadConfigCalibration(const DiagnosisConfig& config, const std::string& override_path) {
  const std::string path = override_path.empty() ? config.calibration_path : override_path;
  if (path.empty()) {
    throw InputError(SourceMark{config.source, 0, 0}, "calibration",
                     "no calibration file: set 'calibration:' in the config or pass "
                     "--calibration (write one with 'emaphm diagnose calibrate')");
  }
  if (override_path.empty() && !std::filesystem::exists(path)) {
    throw InputError(
        config.calibration_mark, "calibration",
        fmt::format(
            "calibration file not found: looked for {} (the 'calibration:' "
            "path is relative to the config file's directory, {}); pass "
            "--calibration FILE, or write one with 'emaphm diagnose "
            "calibrate'",
            std::filesystem::absolute(path).lexically_normal().string(),
            std::filesystem::absolute(config.source).parent_path().lexically_normal().string()));
  }
  return CalibrationFromJson(ReadJsonFile(path), path);
}

}  // namespace emaphm::diagnosis
