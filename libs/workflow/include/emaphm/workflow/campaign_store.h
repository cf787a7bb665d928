#pragma once
// The SQLite store of a fault-insertion campaign (WAL journal; one transaction per completed
// run). Tables (docs/campaigns.md):
//   campaign(key, value)   spec_text, spec_hash, spec_file, name, version, planned_runs,
//                          outputs (the diagnosis-output link, JSON)
//   runs(id, name, failure_mode, level, severity, envelope, envelope_index, replicate, seed,
//        parameters (JSON), status, message, wall_s, simulate_s, diagnose_s, onset_s,
//        expected_output, truth_severity, simulated_s, detected, detection_delay_s,
//        isolated_output, isolated_correct, isolation_delay_s, estimated_severity,
//        estimated_sigma, false_alarms, fault_free_s)
//   detections(run_id, seq, output, first_exceed_s, confirmed_s, cleared_s, confidence,
//        severity, severity_sigma)
// Reads are ORDER BY id (and seq), so the result tables do not depend on completion order.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "emaphm/workflow/campaign_run.h"

struct sqlite3;

namespace emaphm::workflow {

class CampaignStore {
 public:
  /// A new store at `path` (an existing file is replaced) for `spec`.
  static CampaignStore Create(const std::string& path, const CampaignSpec& spec, int64_t planned);
  /// An existing store, to resume: throws InputError if it is not a campaign store or its spec
  /// hash differs from `spec`'s.
  static CampaignStore OpenForResume(const std::string& path, const CampaignSpec& spec);
  /// An existing store, read-only (summaries). Throws InputError if it is not a campaign store.
  static CampaignStore OpenReadOnly(const std::string& path);

  CampaignStore(CampaignStore&&) noexcept;
  CampaignStore& operator=(CampaignStore&&) noexcept;
  ~CampaignStore();

  /// Ids of the runs already stored, ascending.
  [[nodiscard]] std::vector<int64_t> CompletedRuns() const;
  /// Stores one run and its detections in one transaction.
  void Write(const RunRecord& record);
  /// Every stored run with its detections, by id.
  [[nodiscard]] std::vector<RunRecord> ReadRuns() const;
  /// The diagnosis-output link the campaign was run with.
  [[nodiscard]] std::vector<DiagnosisOutputLink> Outputs() const;
  /// A value of the campaign table ("" if absent).
  [[nodiscard]] std::string Meta(const std::string& key) const;

 private:
  explicit CampaignStore(sqlite3* db, std::string path);
  sqlite3* db_ = nullptr;
  std::string path_;
};

/// The result tables as text without the timing columns (wall_s, simulate_s, diagnose_s), one
/// line per run and per detection, numbers with 17 significant digits: two campaigns of one spec
/// give the same text whatever their thread counts, ranks or interruptions.
[[nodiscard]] std::string ResultTablesText(const std::vector<RunRecord>& runs);

}  // namespace emaphm::workflow
