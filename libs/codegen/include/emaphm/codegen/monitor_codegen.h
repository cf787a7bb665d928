#pragma once
// Code generation of the on-board monitor (docs/codegen.md): diagnosis::OnboardModel ->
// monitor.h / monitor.c, dependency-free C99 with the calibration baked in. The generated
// emaphm_monitor_step() performs, operation by operation, what diagnosis::OnboardMonitor::Step
// does, so that both give bit-identical doubles when compiled with -ffp-contract=off (the
// library's diagnosis target is). Rules of the generated code: one state struct, an init and a
// step function, fixed-size arrays, no heap, recursion, globals or I/O, only <math.h>,
// <stdint.h> and <stddef.h>; the same model gives the same bytes.

#include <string>

#include "emaphm/diagnosis/onboard_monitor.h"

namespace emaphm::codegen {

struct MonitorSources {
  std::string header;  ///< monitor.h
  std::string source;  ///< monitor.c
};

/// `provenance` is one line written into both files' header comment (e.g. the config's name).
[[nodiscard]] MonitorSources GenerateMonitor(const diagnosis::OnboardModel& model,
                                             const std::string& provenance);

/// Loads a diagnosis config and the calibration it names, and builds the monitor model at the
/// nominal `sample_rate` [Hz]. Throws InputError naming the key when it cannot be embedded.
[[nodiscard]] diagnosis::OnboardModel LoadMonitorModel(const std::string& config_path,
                                                       double sample_rate);

/// Writes monitor.h and monitor.c into `dir` (created if absent): both files are written into a
/// temporary directory beside `dir`, which is renamed onto `dir` when `dir` does not exist yet,
/// or whose files are renamed into it. Throws InputError (naming "-o") when `dir` cannot be
/// written; nothing is left behind then.
void WriteMonitorSources(const MonitorSources& sources, const std::string& dir);

/// %.17g of v (round-trips), as a C double literal: "0.5", "2.0", "(-1.0000000000000001e-05)",
/// "NAN", "INFINITY".
[[nodiscard]] std::string CDouble(double v);

}  // namespace emaphm::codegen
