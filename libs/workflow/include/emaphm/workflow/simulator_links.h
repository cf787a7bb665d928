#pragma once
// The two checked links of a fault-insertion campaign (docs/campaigns.md):
//  * the design model's `simulator:` links (failure mode -> fault target, kind, severity range),
//    checked against the simulator's own target list (ema::TestBed::Signals, the parameter table
//    ema::BedParameterTable with its valid ranges), taken at run time, never hard-coded;
//  * the diagnosis-output link (diagnosis output winding_short, bearing_wear, ... -> FMECA failure
//    modes and the algorithm that realises it, and the map from the inserted severity to the
//    diagnosis' severity units), checked against the model's ids and the diagnosis' outputs.

#include <string>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/yaml.h"
#include "emaphm/design/model.h"
#include "emaphm/sim/fault.h"

namespace emaphm::workflow {

/// Every target faults can act on (signals and parameters of the test-bed configuration).
[[nodiscard]] std::vector<std::string> SimulatorTargetNames();

/// Checks one link; throws InputError at the target's (or the severity range's) position for an
/// unknown target (with a did-you-mean), a kind the target cannot take (parameters: gain, offset;
/// signals: gain, bias, noise, stuck, drift), or a severity whose faulted value leaves the
/// parameter's valid range (gain g: p0 * g; offset c: p0 + c, p0 the nominal value; a negative
/// noise sigma). Returns the fault kind.
sim::FaultKind CheckSimulatorLink(const design::SimulatorLink& link);

/// CheckSimulatorLink for every failure mode with a link; each problem is added to `problems`.
void CheckSimulatorLinks(const design::Model& model, design::Problems* problems);

/// inserted severity s (units of the simulator target) -> diagnosis severity d = scale * s + offset
/// (e.g. a winding short inserted as turns-fraction gain g is diagnosed as 1 - g: scale -1,
/// offset 1).
struct SeverityMap {
  double scale = 1.0;
  double offset = 0.0;
  [[nodiscard]] double operator()(double s) const { return scale * s + offset; }
};

/// One diagnosis output and what it stands for in the FMECA.
struct DiagnosisOutputLink {
  std::string output;                      ///< diagnosis output name (diagnosis::Mode names)
  int mode = 0;                            ///< diagnosis::Mode index
  std::vector<std::string> failure_modes;  ///< FMECA failure-mode ids it isolates
  std::string algorithm;                   ///< FMECA algorithm id realising it ("" = none)
  SeverityMap severity;
  SourceMark mark;
};

/// Parses `diagnosis_outputs: {OUTPUT: {failure_modes: [...], algorithm: ID, severity: {scale,
/// offset}}}` and checks it against `model` (ids exist and have the right kind) and the
/// diagnosis' outputs. Throws InputError naming file:line:column and the key.
[[nodiscard]] std::vector<DiagnosisOutputLink> ParseDiagnosisOutputLinks(const yaml::Node& node,
                                                                         const design::Model& model);

/// The output link isolating `failure_mode`, or nullptr.
[[nodiscard]] const DiagnosisOutputLink* FindOutputFor(const std::vector<DiagnosisOutputLink>& links,
                                                       const std::string& failure_mode);

}  // namespace emaphm::workflow
