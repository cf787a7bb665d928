#pragma once
// A fault-insertion campaign specification (YAML, every key checked; docs/campaigns.md) and the
// plan it expands to: the list of runs, each identified by (failure mode, severity level,
// envelope point, replicate) or (healthy, envelope point, replicate), with its seed derived from
// the spec seed and that identity only (never from scheduling order):
//   seed(run) = RandomStream(spec.seed, "campaign.run." + run.name).NextU64()
//
// Envelope points: each named duty cycle, and for each `draws` draws of the `ranges` (uniform in
// [lo, hi], value = RandomStream(spec.seed, "campaign.envelope.<cycle>.<draw>.<key>").Uniform),
// applied as `--set` overrides of the base scenario. Fault of a run at severity s on the mode's
// simulator link (target, kind): value s, envelope step at onset.time (ramp: linear from
// onset.time to onset.time + onset.ramp). Severity levels: `levels` points spread evenly over the
// link's severity_range (min + (max - min) i / (L - 1); one level if min == max or L == 1: the
// midpoint).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "emaphm/design/model.h"
#include "emaphm/sim/fault.h"
#include "emaphm/workflow/campaign.h"
#include "emaphm/workflow/simulator_links.h"

namespace emaphm::workflow {

/// One failure mode to insert, with its severity levels (units of the simulator target).
struct InsertedMode {
  std::string id;  ///< FMECA failure-mode id
  design::SimulatorLink link;
  sim::FaultKind kind = sim::FaultKind::kGain;
  std::vector<double> severities;
};

/// One point of the operating envelope: a duty cycle with overrides of the base scenario.
struct EnvelopePoint {
  std::string name;                    ///< "<cycle>" or "<cycle>.<draw>"
  std::string scenario;                ///< scenario file
  std::vector<std::string> overrides;  ///< "key=value"
};

struct FaultOnset {
  double time = 5.0;  ///< [s]
  double ramp = 0.0;  ///< [s] 0 = step
};

struct CampaignSpec {
  std::string name;
  std::string file;       ///< the spec file
  std::string text;       ///< its contents
  std::string hash;       ///< 16 hex digits: FNV-1a of the spec and every file it names
  std::string model_path, diagnosis_path;
  design::Model model;
  DiagnosisSetup diagnosis;  ///< calibration (from the config's `calibration:`), options
  std::vector<InsertedMode> modes;
  std::vector<EnvelopePoint> envelope;
  std::vector<Dispersion> dispersions;
  std::vector<DiagnosisOutputLink> outputs;
  FaultOnset onset;
  int replicates = 1;      ///< runs per (mode, level, envelope point)
  int healthy_runs = 0;    ///< healthy runs per envelope point
  double duration = 20.0;  ///< [s] simulated per run
  std::string fidelity = "full";
  uint64_t seed = 1;
  double time_limit = 120.0;  ///< [s] wall-clock limit per run (status "timeout")
  std::vector<std::string> hash_inputs;  ///< further files the hash covers (calibration)
};

/// Loads and checks a spec: every key, the model (including its simulator links), the
/// diagnosis config and calibration, each envelope point's scenario with its overrides, the
/// dispersions and the diagnosis-output link. Throws InputError naming file:line:column and key.
[[nodiscard]] CampaignSpec LoadCampaignSpec(const std::string& path);

/// Identity of one planned run.
struct PlannedRun {
  int64_t id = 0;             ///< position in the plan (0-based)
  std::string name;           ///< "<mode>/L<level>/<envelope>/R<replicate>" or "healthy/<env>/R<r>"
  std::string failure_mode;   ///< "" for a healthy run
  int level = -1;             ///< severity level index (-1 healthy)
  double severity = 0.0;      ///< inserted value (units of the target)
  int envelope = 0;           ///< index into spec.envelope
  int replicate = 0;
  uint64_t seed = 0;
  std::vector<std::pair<std::string, double>> parameters;  ///< dispersed values
};

/// The whole plan in a fixed order (envelope point, then modes in spec order, levels,
/// replicates, then the healthy runs). Loads each envelope point's nominal parameters.
[[nodiscard]] std::vector<PlannedRun> PlanCampaign(const CampaignSpec& spec);

/// The fault a planned run inserts (empty for a healthy run).
[[nodiscard]] std::vector<sim::Fault> FaultsOf(const CampaignSpec& spec, const PlannedRun& run);

}  // namespace emaphm::workflow
