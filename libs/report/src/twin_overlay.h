#pragma once
// The overlays of `emaphm twin figures --json` (schema emaphm.twin.overlay/1) inside the rig
// twin section (section_twin.cc).

#include "section.h"

namespace emaphm::report {

inline constexpr const char* kOverlaySchema = "emaphm.twin.overlay/";

/// Adds to `s` one table row and one figure per condition of the overlay file `in`: recorded
/// cycles as their min-max band and mean, the twin on top, position error [mm] and drive
/// current [A] against the cycle time. Throws InputError naming the file and the key (e.g.
/// `conditions[1].recorded[0].current_A`) for a malformed file or another schema version.
void AddOverlays(const Input& in, const ReportOptions& options, Section* s);

}  // namespace emaphm::report
