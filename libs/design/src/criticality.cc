// Criticality (MIL-STD-1629A task 102; docs/design-model.md, "Criticality").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

std::vector<OccurrenceLevel> DefaultLevels(OccurrenceMethod method) {
  if (method == OccurrenceMethod::kMil1629a) {
    return {{"A", "Frequent", 0.20},
            {"B", "Reasonably probable", 0.10},
            {"C", "Occasional", 0.01},
            {"D", "Remote", 0.001},
            {"E", "Extremely unlikely", 0.0}};
  }
  return {{"A", "Frequent", 100.0},
          {"B", "Reasonably probable", 10.0},
          {"C", "Occasional", 1.0},
          {"D", "Remote", 0.1},
          {"E", "Extremely unlikely", 0.0}};
}

std::vector<std::vector<RiskRegion>> DefaultRiskMatrix(std::size_t levels) {
  using R = RiskRegion;
  // Rows: severity I..IV; columns: levels A (frequent) .. E (extremely unlikely).
  static const R kFive[4][5] = {{R::kHigh, R::kHigh, R::kHigh, R::kHigh, R::kMedium},
                                {R::kHigh, R::kHigh, R::kHigh, R::kMedium, R::kLow},
                                {R::kHigh, R::kMedium, R::kMedium, R::kLow, R::kLow},
                                {R::kMedium, R::kLow, R::kLow, R::kLow, R::kLow}};
  std::vector<std::vector<RiskRegion>> out(4, std::vector<RiskRegion>(levels, R::kLow));
  for (std::size_t s = 0; s < 4; ++s) {
    for (std::size_t l = 0; l < levels; ++l) {
      // Map level l of `levels` onto the 5-column template by relative position.
      const std::size_t col = levels <= 1 ? 0 : (l * 4 + (levels - 1) / 2) / (levels - 1);
      out[s][l] = kFive[s][std::min<std::size_t>(col, 4)];
    }
  }
  return out;
}

CriticalityOptions CriticalityOptions::FromModel(const ModelSettings& s) {
  CriticalityOptions o;
  o.operating_time_h = s.operating_time_h;
  o.method = s.occurrence_method;
  o.levels = s.levels;
  o.risk = s.risk;
  return o;
}

bool CriticalityOptions::IsValid(std::string* error) const {
  if (!(operating_time_h > 0) || !std::isfinite(operating_time_h)) {
    *error = "operating_time_h must be > 0";
    return false;
  }
  const std::size_t nl = levels.empty() ? 5 : levels.size();
  for (std::size_t i = 1; i < levels.size(); ++i) {
    if (!(levels[i].min < levels[i - 1].min)) {
      *error = "occurrence levels must have decreasing limits";
      return false;
    }
  }
  if (!levels.empty() && levels.back().min != 0.0) {
    *error = "the last occurrence level must have min 0";
    return false;
  }
  if (!risk.empty()) {
    if (risk.size() != 4) {
      *error = "the risk matrix needs 4 severity rows";
      return false;
    }
    for (const auto& row : risk) {
      if (row.size() != nl) {
        *error = fmt::format("each risk-matrix row needs {} columns (one per level)", nl);
        return false;
      }
    }
  }
  return true;
}

double ModeHazard(const CompiledModel& model, int32_t mode, double t_h) {
  const FailureMode& f = model.model.failure_modes[mode];
  if (t_h <= 0) return 0.0;
  if (f.life.weibull) return f.mode_ratio * std::pow(t_h / f.life.scale_h, f.life.shape);
  return f.mode_ratio * f.life.rate_per_mh * 1e-6 * t_h;
}

CriticalityResult AnalyzeCriticality(const CompiledModel& model,
                                     const CriticalityOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(&error), error);
  CriticalityResult r;
  r.operating_time_h = options.operating_time_h;
  r.method = options.method;
  r.levels = options.levels.empty() ? DefaultLevels(options.method) : options.levels;
  r.risk = options.risk.empty() ? DefaultRiskMatrix(r.levels.size()) : options.risk;
  const int32_t nm = model.num_modes;
  const std::size_t nl = r.levels.size();
  r.modes.resize(nm);
  r.cells.assign(4, std::vector<std::vector<int32_t>>(nl));
  r.item.assign(model.num_blocks(), {0.0, 0.0, 0.0, 0.0});
  double log_survive_all = 0.0;
  for (int32_t i = 0; i < nm; ++i) {
    ModeCriticality& c = r.modes[i];
    const FailureMode& f = model.model.failure_modes[i];
    c.mode_rate = model.mode_rate[i];
    c.hazard = ModeHazard(model, i, options.operating_time_h);
    c.probability = -std::expm1(-c.hazard);
    c.cm = f.effect_probability * 1e6 * c.hazard;
    log_survive_all += -c.hazard;
  }
  const double p_total = -std::expm1(log_survive_all);
  for (int32_t i = 0; i < nm; ++i) {
    ModeCriticality& c = r.modes[i];
    const FailureMode& f = model.model.failure_modes[i];
    c.share = p_total > 0 ? c.probability / p_total : 0.0;
    const double x = options.method == OccurrenceMethod::kMil1629a ? c.share : c.mode_rate;
    c.level = static_cast<int>(nl) - 1;
    for (std::size_t l = 0; l < nl; ++l) {
      if (x >= r.levels[l].min) {
        c.level = static_cast<int>(l);
        break;
      }
    }
    c.region = r.risk[f.severity - 1][c.level];
    r.cells[f.severity - 1][c.level].push_back(i);
    if (model.mode_block[i] >= 0) r.item[model.mode_block[i]][f.severity - 1] += c.cm;
    if (c.region == RiskRegion::kHigh) r.high_risk.push_back(i);
    if (c.region == RiskRegion::kMedium) r.medium_risk.push_back(i);
  }
  auto by_cm = [&r](int32_t a, int32_t b) {
    if (r.modes[a].cm != r.modes[b].cm) return r.modes[a].cm > r.modes[b].cm;
    return a < b;
  };
  std::sort(r.high_risk.begin(), r.high_risk.end(), by_cm);
  std::sort(r.medium_risk.begin(), r.medium_risk.end(), by_cm);
  return r;
}

}  // namespace emaphm::design
