// Prognostic coverage (docs/design-model.md, "Prognostic coverage").
#include <algorithm>
#include <bit>
#include <numeric>

#include "prognostic_sets.h"

namespace emaphm::design {

CoverageOptions CoverageOptions::FromModel(const ModelSettings& s) {
  CoverageOptions o;
  o.required_lead_time_h = s.required_lead_time_h;
  o.critical_ok = s.critical_ok;
  o.critical_warning = s.critical_warning;
  o.other_ok = s.other_ok;
  o.other_warning = s.other_warning;
  return o;
}

bool CoverageOptions::IsValid(const CompiledModel& model, std::string* error) const {
  if (!(required_lead_time_h > 0)) {
    *error = "required_lead_time_h must be > 0";
    return false;
  }
  auto in01 = [](double x) { return x >= 0 && x <= 1; };
  if (!in01(critical_ok) || !in01(critical_warning) || !in01(other_ok) || !in01(other_warning) ||
      critical_warning > critical_ok || other_warning > other_ok) {
    *error = "coverage thresholds must lie in [0, 1] with warning <= ok";
    return false;
  }
  if (!fitted.empty() && static_cast<int32_t>(fitted.size()) != model.num_tests()) {
    *error = "fitted must have one entry per test";
    return false;
  }
  return true;
}

namespace detail {

std::vector<double> PrognosticEffectiveness(const CompiledModel& m, double required_lead_time_h) {
  std::vector<double> e(m.num_tests(), 0.0);
  for (int32_t t = 0; t < m.num_tests(); ++t) {
    if (m.test_prognostic[t]) {
      e[t] = m.test_pd[t] * std::min(1.0, m.test_lead_time_h[t] / required_lead_time_h);
    }
  }
  return e;
}

BitMatrix CoverageSets(const CompiledModel& m, const Signatures& sig,
                       const std::vector<uint64_t>& prog_mask) {
  BitMatrix cov(m.num_modes, m.num_tests());
  const int32_t words = cov.words;
  for (int32_t i = 0; i < m.num_modes; ++i) {
    const uint64_t* src = sig.local.row(i);
    uint64_t* dst = cov.row(i);
    for (int32_t w = 0; w < words; ++w) dst[w] = src[w] & prog_mask[w];
  }
  for (int32_t i : m.mode_topo) {
    uint64_t* dst = cov.row(i);
    for (const int32_t* p = m.mode_parents.begin(i); p != m.mode_parents.end(i); ++p) {
      const uint64_t* src = cov.row(*p);
      for (int32_t w = 0; w < words; ++w) dst[w] |= src[w];
    }
  }
  return cov;
}

std::vector<uint64_t> PrognosticMask(const CompiledModel& m, std::vector<uint64_t> mask) {
  for (int32_t t = 0; t < m.num_tests(); ++t) {
    if (!m.test_prognostic[t]) mask[t >> 6] &= ~(uint64_t{1} << (t & 63));
  }
  return mask;
}

}  // namespace detail

CoverageResult AnalyzeCoverage(const CompiledModel& m, const CriticalityResult& crit,
                               const CoverageOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(m, &error), error);
  EMAPHM_CHECK(static_cast<int32_t>(crit.modes.size()) == m.num_modes,
               "criticality result of another model");
  const Signatures sig = ComputeSignatures(m);
  const std::vector<uint64_t> mask =
      detail::PrognosticMask(m, EffectiveTestMask(m, options.fitted, /*sensors_as_tests=*/false));
  const BitMatrix cov = detail::CoverageSets(m, sig, mask);
  const std::vector<double> e = detail::PrognosticEffectiveness(m, options.required_lead_time_h);
  CoverageResult r;
  r.modes.resize(m.num_modes);
  for (int32_t i = 0; i < m.num_modes; ++i) {
    ModeCoverage& c = r.modes[i];
    const FailureMode& f = m.model.failure_modes[i];
    double miss = 1.0;
    const uint64_t* row = cov.row(i);
    for (int32_t w = 0; w < cov.words; ++w) {
      for (uint64_t x = row[w]; x; x &= x - 1) {
        const int32_t t = w * 64 + std::countr_zero(x);
        c.algorithms.push_back(t);
        miss *= 1.0 - e[t];
      }
    }
    c.coverage = 1.0 - miss;
    c.region = crit.modes[i].region;
    c.area = f.safety_critical ? "sc" : f.flight_critical ? "fc" : "-";
    const bool critical = f.safety_critical || f.flight_critical;
    const double ok = critical ? options.critical_ok : options.other_ok;
    const double warn = critical ? options.critical_warning : options.other_warning;
    if (c.coverage >= ok) {
      c.condition = CoverageCondition::kOk;
    } else if (c.coverage >= warn || c.region == RiskRegion::kLow) {
      c.condition = CoverageCondition::kWarning;  // alarm only in the medium and high regions
    } else {
      c.condition = CoverageCondition::kAlarm;
    }
    const int area = f.safety_critical ? 0 : f.flight_critical ? 1 : 2;
    ++r.counts[area][static_cast<int>(c.condition)];
    r.mean_weighted += m.mode_weight[i] * c.coverage;
  }
  r.levels = crit.levels;
  r.risk = crit.risk;
  r.cells = crit.cells;
  r.by_coverage.resize(m.num_modes);
  std::iota(r.by_coverage.begin(), r.by_coverage.end(), 0);
  std::stable_sort(r.by_coverage.begin(), r.by_coverage.end(), [&r](int32_t a, int32_t b) {
    return r.modes[a].coverage < r.modes[b].coverage;
  });
  return r;
}

}  // namespace emaphm::design
