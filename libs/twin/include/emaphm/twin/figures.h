#pragma once
// Figures of the twin against the rig: recorded and simulated traces overlaid, as standalone SVG
// (two panels, position error and drive current over the cycle time).

#include <string>
#include <vector>

#include "emaphm/validation/cycle.h"

namespace emaphm::twin {

struct OverlayTraces {
  std::string title;
  std::string condition;  ///< health condition label ("normal", "backlash2", ...)
  std::vector<const validation::RigCycle*> recorded;  ///< thin grey lines
  const validation::RigCycle* simulated = nullptr;    ///< the twin (drawn on top)
};

/// SVG text of one overlay figure. Every cycle must have the same time base.
[[nodiscard]] std::string OverlaySvg(const OverlayTraces& traces);

}  // namespace emaphm::twin
