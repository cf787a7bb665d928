#pragma once
// The transfer test (docs/validation-cranfield.md, "Training on simulated faults"): detectors and
// the isolation classifier trained on real healthy cycles plus the twin's simulated faulty
// cycles, evaluated on the real cycles of other runs, side by side with the same protocol
// trained on the real faulty cycles of the training runs.

#include <cstdint>
#include <string>
#include <vector>

#include "emaphm/twin/faults.h"
#include "emaphm/twin/rig_params.h"
#include "emaphm/validation/rig_validation.h"

namespace emaphm::twin {

struct TransferOptions {
  std::vector<int> train_runs{1, 2, 3, 4};  ///< real runs for training; the others are tested
  int cycles_per_level = 5;  ///< simulated cycles per fault condition, training run and load
  uint64_t seed = 1;
  /// Fault cycles as real healthy cycle + (twin faulty - twin healthy, same seed) in feature
  /// space, so the twin's own healthy misfit does not enter the fault signatures (false: the
  /// simulated faulty cycles' features as they are).
  bool relative_to_healthy = true;
  FaultPhysics physics;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Simulated faulty cycles as validation records: for every fault condition among `conditions`
/// (labels other than "normal"), every run of `runs` and every load, `cycles_per_level` cycles
/// with sensor noise, seeded by (seed, condition, run, cycle) so the set does not depend on order.
/// With `relative_to_healthy`, each record is the c-th real healthy record of that run and load
/// (cyclically) plus the feature difference of the faulty and the healthy twin cycle of the same
/// seed; `healthy` must then hold such records.
[[nodiscard]] std::vector<validation::CycleRecord> SimulateFaultRecords(
    const RigParams& twin, const std::vector<std::string>& conditions, const std::vector<int>& runs,
    const std::vector<double>& loads, const std::vector<validation::CycleRecord>& healthy,
    const TransferOptions& options);

/// Shift of a fault's mean feature from the healthy mean at the same load (training runs),
/// in the recorded and in the simulated cycles: the evidence of what the twin's fault models
/// reproduce and what they miss.
struct SignatureRow {
  std::string condition;
  double load = 0.0;  ///< [N]
  std::string feature;   ///< validation feature name
  double real_shift = 0.0, simulated_shift = 0.0;
  double healthy_std = 0.0;  ///< of the feature over the healthy training cycles at that load
};
/// The signature features compared: steady current, tracking-error spread and retraction
/// overshoot per movement, and the rig model's friction, hold and load currents and its
/// tracking pole coefficient a1 (the isolation classifier uses every feature).
[[nodiscard]] std::vector<std::string> SignatureFeatures();
[[nodiscard]] std::vector<SignatureRow> CompareSignatures(
    const std::vector<validation::CycleRecord>& real, const std::vector<validation::CycleRecord>& simulated,
    const std::vector<int>& train_runs);
[[nodiscard]] std::string FormatSignatures(const std::vector<SignatureRow>& rows);

struct TransferReport {
  validation::ValidationReport simulated;  ///< trained on real healthy + simulated faults
  validation::ValidationReport real;       ///< trained on real healthy + real faults
  int simulated_cycles = 0;
  std::vector<SignatureRow> signatures;    ///< real vs simulated fault shifts (training runs)
};

/// Runs both protocols on the real `records` (all conditions). Throws InputError when the
/// training runs hold no healthy cycle or no run is left for testing.
[[nodiscard]] TransferReport RunTransferTest(const RigParams& twin,
                                             const std::vector<validation::CycleRecord>& records,
                                             const TransferOptions& options,
                                             const validation::ValidationOptions& validation);

}  // namespace emaphm::twin
