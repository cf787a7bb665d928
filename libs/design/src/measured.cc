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
    throw InputError(SourceMark{source, 0, 0}, where.empty() ? key : where + "." + key,
                     "missing or not a number");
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


void ReadCampaignSummary(const nlohmann::json& j, const std::string& path, MeasuredFigures* f) {
  for (const auto& [id, m] : j.at("failure_modes").items()) {
    if (!m.value("detection_probability", nlohmann::json()).is_number()) continue;  // no runs
    MeasuredMode mm;
    mm.id = id;
    ReadDetection(m, "failure_modes." + id, path, &mm);
    f->modes.push_back(mm);
  }
  if (j.contains("algorithms")) {
    for (const auto& [id, a] : j["algorithms"].items()) {
      if (!a.value("detection_probability", nlohmann::json()).is_number()) continue;
      MeasuredAlgorithm ma;
      ma.id = id;
      ReadDetection(a, "algorithms." + id, path, &ma);
      f->algorithms.push_back(ma);
    }
  }
  const auto& h = j.at("healthy");
  f->healthy_hours = Number(h, "hours", "healthy", path);
  if (f->healthy_hours > 0) {
    f->false_alarm_rate_per_h = Number(h, "false_alarm_rate_per_h", "healthy", path);
    f->false_alarm_upper_95_per_h = Number(h, "false_alarm_rate_upper_95_per_h", "healthy", path);
  }
}

void ReadPrognosticsEvaluation(const nlohmann::json& j, const std::string& path,
                               MeasuredFigures* f) {
  if (!j.contains("warning") || !j["warning"].is_object()) {
    throw InputError(SourceMark{path, 0, 0}, "warning",
                     "no warning figures: measured lead times come from `prognose evaluate "
                     "--scenario RTF.yaml` with end_of_life.required_lead set in the scenario");
  }
  const nlohmann::json& w = j["warning"];
  if (!w.value("algorithm", nlohmann::json()).is_string()) {
    throw InputError(SourceMark{path, 0, 0}, "warning.algorithm",
                     "the run-to-failure scenario names no design algorithm (add "
                     "`design_algorithm: ID` to it, the prognostic algorithm it evaluates)");
  }
  MeasuredPrognostic p;
  p.id = w["algorithm"].get<std::string>();
  p.source = path;
  p.runs = static_cast<int64_t>(Number(j, "runs", "", path));
  p.timely_probability = Number(w, "timely_probability", "warning", path);
  p.lead_median_s = Number(w, "lead_median_s", "warning", path);
  p.required_lead_s = Number(w, "required_lead_s", "warning", path);
  if (!(p.required_lead_s > 0) || !(p.timely_probability >= 0 && p.timely_probability <= 1)) {
    throw InputError(SourceMark{path, 0, 0}, "warning",
                     "required_lead_s must be > 0 and timely_probability in [0, 1]");
  }
  for (const MeasuredPrognostic& q : f->prognostics) {
    if (q.id == p.id) {
      throw InputError(SourceMark{path, 0, 0}, "warning.algorithm",
                       fmt::format("'{}' is measured twice (also by {})", p.id, q.source));
    }
  }
  f->prognostics.push_back(p);
}

}  // namespace

MeasuredFigures LoadMeasuredFigures(const std::vector<std::string>& paths) {
  MeasuredFigures f;
  for (const std::string& path : paths) {
    const nlohmann::json j = ReadJsonFile(path);
    f.source += (f.source.empty() ? "" : ", ") + path;
    if (j.is_object() && j.value("kind", "") == "emaphm.campaign_summary") {
      if (f.has_campaign) {
        throw InputError(SourceMark{path, 0, 0}, "kind", "a second campaign summary (give one)");
      }
      f.has_campaign = true;
      ReadCampaignSummary(j, path, &f);
    } else if (j.is_object() && j.value("schema", "") == "emaphm.prognostics.evaluation/1") {
      ReadPrognosticsEvaluation(j, path, &f);
    } else {
      throw InputError(SourceMark{path, 0, 0}, "kind",
                       "neither a campaign summary (\"kind\": \"emaphm.campaign_summary\", from "
                       "`emaphm campaign summary RESULTS --json FILE`) nor a prognostics "
                       "evaluation (\"schema\": \"emaphm.prognostics.evaluation/1\", from "
                       "`emaphm prognose evaluate ... --json FILE`)");
    }
  }
  return f;
}

MeasuredFigures LoadMeasuredFigures(const std::string& path) {
  return LoadMeasuredFigures(std::vector<std::string>{path});
}

CompiledModel ApplyMeasured(CompiledModel m, const MeasuredFigures& f, double operating_time_h,
                            double required_lead_time_h) {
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
  for (const MeasuredPrognostic& p : f.prognostics) {
    const auto e = m.Find(p.id);
    const auto t = e ? static_cast<std::size_t>(m.num_sensors + e->index) : 0;
    if (!e || e->kind != EntityKind::kAlgorithm || !m.test_prognostic[t]) {
      throw InputError(SourceMark{p.source, 0, 0}, "warning.algorithm",
                       fmt::format("'{}' is not a prognostic algorithm of the design model", p.id));
    }
    m.test_pd[t] = p.timely_probability;
    m.test_lead_time_h[t] = std::isfinite(p.lead_median_s)
                                ? p.lead_median_s / p.required_lead_s * required_lead_time_h
                                : 0.0;  // no unit was warned
  }
  return m;
}

MeasuredComparison CompareMeasured(const CompiledModel& declared, const CompiledModel& measured,
                                   const MeasuredFigures& f, bool sensors_as_tests,
                                   double required_lead_time_h) {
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
  c.required_lead_time_h = required_lead_time_h;
  const auto effectiveness = [&](const CompiledModel& m, std::size_t t) {
    return m.test_pd[t] * std::min(1.0, m.test_lead_time_h[t] / required_lead_time_h);
  };
  for (const MeasuredPrognostic& p : f.prognostics) {
    const auto t = static_cast<std::size_t>(declared.num_sensors + declared.Find(p.id)->index);
    c.prognostics.push_back({p.id, declared.test_pd[t], measured.test_pd[t],
                             declared.test_lead_time_h[t], measured.test_lead_time_h[t],
                             effectiveness(declared, t), effectiveness(measured, t), p.runs});
  }
  return c;
}

std::string RenderMeasuredComparison(const MeasuredComparison& c, const MeasuredFigures& f) {
  std::string o = fmt::format("declared against measured detection ({})\n", f.source);
  if (f.has_campaign) {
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
    o += fmt::format(
        "healthy runs: {:.3g} h, false alarms {:.3g} per h (95% upper bound {:.3g})\n",
                     f.healthy_hours, f.false_alarm_rate_per_h, f.false_alarm_upper_95_per_h);
  }
  if (!c.prognostics.empty()) {
    o += fmt::format(
        "prognostic algorithms (Pd = probability of a timely warning; lead = median warning lead "
        "in h,\n  scaled to the required {:.4g} h; eff = Pd min(1, lead / required), the coverage "
        "analysis' effectiveness)\n",
        c.required_lead_time_h);
    o += fmt::format("{:<32} {:>9} {:>9} {:>10} {:>10} {:>9} {:>9} {:>5}\n", "algorithm",
                     "Pd decl", "Pd meas", "lead decl", "lead meas", "eff decl", "eff meas",
                     "runs");
    for (const MeasuredPrognosticRow& r : c.prognostics) {
      o += fmt::format("{:<32} {:>9} {:>9} {:>10.4g} {:>10.4g} {:>9} {:>9} {:>5}\n", r.id,
                       P(r.declared_pd), P(r.measured_pd), r.declared_lead_h, r.measured_lead_h,
                       P(r.declared_effectiveness), P(r.measured_effectiveness), r.runs);
    }
  }
  o += "\n";
  return o;
}

}  // namespace emaphm::design
