#include "emaphm/design/measured.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/design/analyses.h"

namespace emaphm::design {

namespace {

double Number(const nlohmann::json& j, const std::string& key, const std::string& where,
              const std::string& source) {
  if (!j.contains(key) || !j[key].is_number()) {
    throw InputError(SourceMark{source, 0, 0}, where + "." + key, "missing or not a number");
  }
  return j[key].get<double>();
}

template <typename T>
void ReadDetection(const nlohmann::json& j, const std::string& where, const std::string& source,
                   T* out) {
  out->pd = Number(j, "detection_probability", where, source);
  out->runs = static_cast<int64_t>(Number(j, "runs_scored", where, source));
  const auto& iv = j.value("detection_interval", nlohmann::json());
  if (!iv.is_array() || iv.size() != 2 || !iv[0].is_number() || !iv[1].is_number()) {
    throw InputError(SourceMark{source, 0, 0}, where + ".detection_interval",
                     "expected [lo, hi]");
  }
  out->lo = iv[0].get<double>();
  out->hi = iv[1].get<double>();
}

double ModeDetection(const CompiledModel& m, const DiagnosabilityResult& d, int32_t mode) {
  double miss = 1.0;
  const uint64_t* s = d.signatures.full.row(mode);
  for (int32_t w = 0; w < d.signatures.full.words; ++w) {
    for (uint64_t x = s[w] & d.mask[static_cast<std::size_t>(w)]; x; x &= x - 1) {
      miss *= 1.0 - m.test_pd[static_cast<std::size_t>(w * 64 + std::countr_zero(x))];
    }
  }
  return 1.0 - miss;
}

std::string P(double p) { return std::isfinite(p) ? fmt::format("{:.3f}", p) : "-"; }

}  // namespace

MeasuredFigures LoadMeasuredFigures(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path);
  if (!j.is_object() || j.value("kind", "") != "emaphm.campaign_summary") {
    throw InputError(SourceMark{path, 0, 0}, "kind",
                     "not a campaign summary (expected \"kind\": \"emaphm.campaign_summary\"; "
                     "write one with `emaphm campaign summary RESULTS --json FILE`)");
  }
  MeasuredFigures f;
  f.source = path;
  for (const auto& [id, m] : j.at("failure_modes").items()) {
    if (!m.value("detection_probability", nlohmann::json()).is_number()) continue;  // no runs
    MeasuredMode mm;
    mm.id = id;
    ReadDetection(m, "failure_modes." + id, path, &mm);
    f.modes.push_back(mm);
  }
  if (j.contains("algorithms")) {
    for (const auto& [id, a] : j["algorithms"].items()) {
      if (!a.value("detection_probability", nlohmann::json()).is_number()) continue;
      MeasuredAlgorithm ma;
      ma.id = id;
      ReadDetection(a, "algorithms." + id, path, &ma);
      f.algorithms.push_back(ma);
    }
  }
  const auto& h = j.at("healthy");
  f.healthy_hours = Number(h, "hours", "healthy", path);
  if (f.healthy_hours > 0) {
    f.false_alarm_rate_per_h = Number(h, "false_alarm_rate_per_h", "healthy", path);
    f.false_alarm_upper_95_per_h = Number(h, "false_alarm_rate_upper_95_per_h", "healthy", path);
  }
  return f;
}

CompiledModel ApplyMeasured(CompiledModel m, const MeasuredFigures& f, double operating_time_h) {
  for (const MeasuredMode& mm : f.modes) {
    const auto e = m.Find(mm.id);
    if (!e || e->kind != EntityKind::kFailureMode) {
      throw InputError(SourceMark{f.source, 0, 0}, "failure_modes." + mm.id,
                       "no such failure mode in the design model");
    }
  }
  for (const MeasuredAlgorithm& a : f.algorithms) {
    const auto e = m.Find(a.id);
    if (!e || e->kind != EntityKind::kAlgorithm) {
      throw InputError(SourceMark{f.source, 0, 0}, "algorithms." + a.id,
                       "no such algorithm in the design model");
    }
    const auto t = static_cast<std::size_t>(m.num_sensors + e->index);
    m.test_pd[t] = a.pd;
    if (f.healthy_hours > 0) {
      m.test_pfa[t] = -std::expm1(-f.false_alarm_rate_per_h * operating_time_h);
    }
  }
  return m;
}

MeasuredComparison CompareMeasured(const CompiledModel& declared, const CompiledModel& measured,
                                   const MeasuredFigures& f, bool sensors_as_tests) {
  DiagnosabilityOptions o;
  o.sensors_as_tests = sensors_as_tests;
  o.suggest_splits = false;
  const DiagnosabilityResult d = AnalyzeDiagnosability(declared, o);
  MeasuredComparison c;
  for (const MeasuredMode& mm : f.modes) {
    MeasuredModeRow r;
    r.id = mm.id;
    r.declared = ModeDetection(declared, d, declared.Find(mm.id)->index);
    r.measured = mm.pd;
    r.lo = mm.lo;
    r.hi = mm.hi;
    r.runs = mm.runs;
    r.outside = r.declared < mm.lo || r.declared > mm.hi;
    c.modes.push_back(r);
  }
  for (const MeasuredAlgorithm& a : f.algorithms) {
    const auto t = static_cast<std::size_t>(declared.num_sensors + declared.Find(a.id)->index);
    c.algorithms.push_back(
        {a.id, declared.test_pd[t], measured.test_pd[t], declared.test_pfa[t], measured.test_pfa[t]});
  }
  return c;
}

std::string RenderMeasuredComparison(const MeasuredComparison& c, const MeasuredFigures& f) {
  std::string o = fmt::format("declared against measured detection ({})\n", f.source);
  o += fmt::format("{:<32} {:>9} {:>9} {:>17} {:>5}\n", "failure mode", "declared", "measured",
                   "95% interval", "runs");
  int outside = 0;
  for (const MeasuredModeRow& r : c.modes) {
    outside += r.outside ? 1 : 0;
    o += fmt::format("{:<32} {:>9} {:>9} {:>17} {:>5}{}\n", r.id, P(r.declared), P(r.measured),
                     fmt::format("[{}, {}]", P(r.lo), P(r.hi)), r.runs,
                     r.outside ? "  ! declared outside the measured interval" : "");
  }
  o += fmt::format("{} of {} failure modes declared outside the measured interval\n", outside,
                   c.modes.size());
  o += fmt::format("{:<32} {:>9} {:>9} {:>12} {:>12}\n", "algorithm", "Pd decl", "Pd meas",
                   "Pfa decl", "Pfa meas");
  for (const MeasuredAlgorithmRow& a : c.algorithms) {
    o += fmt::format("{:<32} {:>9} {:>9} {:>12.4g} {:>12.4g}\n", a.id, P(a.declared_pd),
                     P(a.measured_pd), a.declared_pfa, a.measured_pfa);
  }
  o += fmt::format("healthy runs: {:.3g} h, false alarms {:.3g} per h (95% upper bound {:.3g})\n\n",
                   f.healthy_hours, f.false_alarm_rate_per_h, f.false_alarm_upper_95_per_h);
  return o;
}

}  // namespace emaphm::design
