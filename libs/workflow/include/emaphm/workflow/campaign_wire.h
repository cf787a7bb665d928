#pragma once
// The byte form of a run's record, for sending it from the process that ran it to the one that
// owns the campaign store (libs/cluster, MPI). The planned run itself is not sent: every process
// plans the same spec (PlanCampaign is deterministic), so the record carries only the run's id.
// Numbers travel as their IEEE-754 bit patterns (little-endian), so a record arrives bit-exact,
// NaN and infinities included.

#include <string>
#include <string_view>
#include <vector>

#include "emaphm/workflow/campaign_run.h"

namespace emaphm::workflow {

/// The record's result fields and its run id as bytes.
[[nodiscard]] std::string EncodeRunRecord(const RunRecord& record);

/// The record encoded by EncodeRunRecord, its `run` taken from `plan` by id. Throws
/// std::runtime_error naming the byte offset for truncated or malformed bytes, an id outside
/// the plan, or an unknown status.
[[nodiscard]] RunRecord DecodeRunRecord(std::string_view bytes, const std::vector<PlannedRun>& plan);

}  // namespace emaphm::workflow
