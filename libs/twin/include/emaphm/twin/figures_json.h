#pragma once
// The twin's overlays as data: `emaphm twin figures --json` (schema emaphm.twin.overlay/1,
// docs/formats.md), read by `emaphm report` for its "Rig twin" section.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "emaphm/twin/figures.h"

namespace emaphm::twin {

/// Where the overlays came from, recorded in the file.
struct OverlaySource {
  std::string rig;    ///< rig configuration YAML, as given
  std::string data;   ///< directory of the recorded CSV files, as given
  double load = 0.0;  ///< external load of every cycle [N]
};

/// One object per condition: the shared sample times [s] and, for the twin and every recorded
/// cycle (run, cycle, file and line of its first sample), the position error e = x_set - x [m]
/// and the drive current i [A], each rounded to 6 significant digits. Every cycle must have the
/// twin's number of samples.
[[nodiscard]] nlohmann::json OverlayJson(const std::vector<OverlayTraces>& conditions,
                                         const OverlaySource& source);

}  // namespace emaphm::twin
