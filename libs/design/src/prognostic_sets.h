#pragma once
// Prognostic test sets shared by the coverage analysis and the trade study (coverage.cc).
#include <cstdint>
#include <vector>

#include "emaphm/design/analyses.h"

namespace emaphm::design::detail {

/// Effectiveness e_p = pd_p * min(1, L_p / L_req) of each prognostic test (0 for others).
[[nodiscard]] std::vector<double> PrognosticEffectiveness(const CompiledModel& m,
                                                          double required_lead_time_h);

/// cov[m] = local prognostic tests of m united with cov of every mode that causes m.
[[nodiscard]] BitMatrix CoverageSets(const CompiledModel& m, const Signatures& sig,
                                     const std::vector<uint64_t>& prog_mask);

/// `mask` without the tests that are not prognostic.
[[nodiscard]] std::vector<uint64_t> PrognosticMask(const CompiledModel& m,
                                                   std::vector<uint64_t> mask);

}  // namespace emaphm::design::detail
