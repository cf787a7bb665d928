#include "emaphm/diagnosis/diagnosis_json.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/core/statistics.h"

namespace emaphm::diagnosis {

nlohmann::json SummaryToJson(const DiagnosisResult& r, const Calibration& cal) {
  nlohmann::json j;
  j["samples"] = r.samples;
  j["nan_samples_skipped"] = r.nan_skipped;
  j["duration_s"] = r.duration;
  j["sample_rate_hz"] = r.sample_rate;
  j["windows"] = r.windows.size();
  int lim = 0, low = 0, plow = 0, nc = 0, insuf = 0;
  for (const auto& w : r.windows) {
    lim += (w.estimate.flags & kFlagCurrentLimited) ? 1 : 0;
    low += (w.estimate.flags & kFlagLowExcitation) ? 1 : 0;
    plow += (w.estimate.flags & kFlagPositionLowExcitation) ? 1 : 0;
    nc += (w.estimate.flags & kFlagNotConverged) ? 1 : 0;
    insuf += (w.estimate.flags & kFlagInsufficientData) ? 1 : 0;
  }
  j["flagged_windows"] = {{"current_limited", lim},
                          {"low_excitation", low},
                          {"position_low_excitation", plow},
                          {"not_converged", nc},
                          {"insufficient_data", insuf}};
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : r.events) {
    events.push_back(
        {{"mode", ModeName(e.mode)},
         {"first_exceed_time_s", e.first_exceed_time},
         {"confirmed_time_s", e.confirmed_time},
         {"cleared_time_s", e.cleared_time < 0 ? nlohmann::json() : JsonNumber(e.cleared_time)},
         {"max_severity", JsonNumber(e.max_severity)},
         {"last_severity", JsonNumber(e.last_severity)},
         {"last_severity_sigma", JsonNumber(e.last_severity_sigma)},
         {"max_confidence", JsonNumber(e.max_confidence)}});
    if (e.mode == kModeWindingShort) {  // the shorted phase (null: not identifiable)
      events.back()["phase"] =
          e.shorted_phase >= 0 ? nlohmann::json(PhaseName(e.shorted_phase)) : nlohmann::json();
    }
  }
  j["detections"] = events;
  nlohmann::json fin;
  if (!r.windows.empty()) {
    const auto& w = r.windows.back();
    nlohmann::json modes = nlohmann::json::array();
    for (int m = 0; m < kNumModes; ++m) {
      if (w.diagnosis.mode_active[m]) modes.push_back(ModeName(m));
      fin["severity"][ModeName(m)] = {{"value", JsonNumber(w.diagnosis.severity[m])},
                                      {"sigma", JsonNumber(w.diagnosis.severity_sigma[m])},
                                      {"tracked", JsonNumber(w.diagnosis.severity_tracked[m])},
                                      {"tracked_sigma",
                                       JsonNumber(w.diagnosis.severity_tracked_sigma[m])},
                                      {"confidence", JsonNumber(w.diagnosis.confidence[m])}};
    }
    fin["time_s"] = w.estimate.t_end;
    fin["isolated_modes"] = modes;
    if (w.diagnosis.mode_active[kModeWindingShort]) {
      fin["shorted_phase"] = w.diagnosis.shorted_phase >= 0
                                 ? nlohmann::json(PhaseName(w.diagnosis.shorted_phase))
                                 : nlohmann::json();
    }
  }
  j["final"] = fin;
  nlohmann::json th;
  for (int i = 0; i < kNumIndicators; ++i) {
    th[IndicatorName(i)] = {{"threshold", cal.thresholds.h[i]},
                            {"healthy_mean", cal.thresholds.mean[i]},
                            {"healthy_stddev", cal.thresholds.stddev[i]},
                            {"unit", IndicatorUnit(i)}};
  }
  j["thresholds"] = th;
  j["severity_units"] = {{"winding_short", "1 - turns fraction of the shorted phase"},
                         {"bearing_wear", "extra friction torque / torque capacity"},
                         {"position_sensor", "bias [m]"},
                         {"demagnetization", "fraction of the magnet flux lost (1 - kappa)"},
                         {"backlash", "total drivetrain free play [m]"},
                         {"jam", "extra friction torque / torque capacity"}};
  return j;
}

nlohmann::json CalibrationToJson(const Calibration& c) {
  const ReducedModelParams& m = c.model;
  nlohmann::json j;
  j["format"] = "emaphm-diagnosis-calibration";
  j["format_version"] = 1;
  j["model"] = {{"lead", m.lead},
                {"gear_ratio", m.gear_ratio},
                {"current_limit", m.current_limit},
                {"temp_coefficient", m.temp_coefficient},
                {"temp_ref", m.temp_ref},
                {"friction_smoothing_speed", m.friction_smoothing_speed},
                {"torque_constant", m.torque_constant},
                {"resistance_ref", m.resistance_ref},
                {"bus_power_offset", m.bus_power_offset},
                {"coulomb", m.coulomb},
                {"viscous", m.viscous},
                {"inertia", m.inertia},
                {"efficiency_drive", m.efficiency_drive},
                {"efficiency_back", m.efficiency_back},
                {"efficiency_drive_tracked_ref", m.efficiency_drive_tracked_ref},
                {"position_scale", m.position_scale},
                {"position_offset", m.position_offset},
                {"compliance", m.compliance}};
  j["residual_scales"] = {
      {"torque", c.scales.torque}, {"power", c.scales.power}, {"position", c.scales.position}};
  j["fit"] = {{"bins", c.fit.bins},
              {"r2_torque", c.fit.r2_torque},
              {"r2_power", c.fit.r2_power},
              {"r2_position", c.fit.r2_position},
              {"rms_torque", c.fit.rms_torque},
              {"rms_power", c.fit.rms_power},
              {"rms_position", c.fit.rms_position}};
  j["healthy_windows"] = c.healthy_windows;
  j["healthy_seconds"] = c.healthy_seconds;
  for (int i = 0; i < kNumIndicators; ++i) {
    const auto& h = c.healthy[i];
    j["indicators"][IndicatorName(i)] = {{"windows", h.windows},
                                         {"mean", h.mean},
                                         {"stddev", h.stddev},
                                         {"max_abs_deviation", h.max_abs_deviation},
                                         {"threshold", c.thresholds.h[i]},
                                         {"unit", IndicatorUnit(i)}};
    if (c.thresholds.z_window[i] > 0.0) {  // the per-window significance test (issue 13)
      j["indicators"][IndicatorName(i)]["max_abs_z"] = h.max_abs_z;
      j["indicators"][IndicatorName(i)]["z_threshold"] = c.thresholds.z_window[i];
    }
  }
  j["threshold_z"] = c.thresholds.z;
  j["threshold_window_probability"] = c.thresholds.window_probability;
  if (c.asymmetry.h > 0.0) {  // phase-current asymmetry (phase_asymmetry.h), isolation only
    j["phase_asymmetry"] = {{"windows", c.asymmetry.windows},
                            {"healthy_statistic", c.asymmetry.healthy_statistic},
                            {"healthy_sigma", c.asymmetry.healthy_sigma},
                            {"threshold", c.asymmetry.h},
                            {"z", c.asymmetry.z},
                            {"unit", "1"}};
  }
  return j;
}

Calibration CalibrationFromJson(const nlohmann::json& j, const std::string& source) {
  auto get = [&](const nlohmann::json& obj, const std::string& path, const char* key) {
    if (!obj.is_object() || !obj.contains(key) || !obj.at(key).is_number()) {
      throw InputError(SourceMark{source, 0, 0}, path + key,
                       "missing or non-numeric entry in the calibration file");
    }
    return obj.at(key).get<double>();
  };
  if (!j.is_object() || j.value("format", std::string()) != "emaphm-diagnosis-calibration") {
    throw InputError(SourceMark{source, 0, 0}, "format",
                     "not an emaphm diagnosis calibration file (expected format "
                     "'emaphm-diagnosis-calibration'; write one with 'emaphm diagnose calibrate')");
  }
  Calibration c;
  const auto& mj = j.contains("model") ? j.at("model") : nlohmann::json();
  ReducedModelParams& m = c.model;
  m.lead = get(mj, "model.", "lead");
  m.gear_ratio = get(mj, "model.", "gear_ratio");
  m.current_limit = get(mj, "model.", "current_limit");
  m.temp_coefficient = get(mj, "model.", "temp_coefficient");
  m.temp_ref = get(mj, "model.", "temp_ref");
  m.friction_smoothing_speed = get(mj, "model.", "friction_smoothing_speed");
  m.torque_constant = get(mj, "model.", "torque_constant");
  m.resistance_ref = get(mj, "model.", "resistance_ref");
  m.bus_power_offset = get(mj, "model.", "bus_power_offset");
  m.coulomb = get(mj, "model.", "coulomb");
  m.viscous = get(mj, "model.", "viscous");
  m.inertia = get(mj, "model.", "inertia");
  m.efficiency_drive = get(mj, "model.", "efficiency_drive");
  m.efficiency_back = get(mj, "model.", "efficiency_back");
  // Optional (calibrations before the efficiency tracker have none: 0 = tracked values as-is).
  if (mj.is_object() && mj.contains("efficiency_drive_tracked_ref")) {
    m.efficiency_drive_tracked_ref = get(mj, "model.", "efficiency_drive_tracked_ref");
  }
  m.position_scale = get(mj, "model.", "position_scale");
  m.position_offset = get(mj, "model.", "position_offset");
  // Optional (calibrations before issue 13 have none: a rigid drivetrain).
  if (mj.is_object() && mj.contains("compliance")) m.compliance = get(mj, "model.", "compliance");
  std::string err;
  if (!m.IsValid(&err)) throw InputError(SourceMark{source, 0, 0}, "model", err);
  const auto& sj = j.contains("residual_scales") ? j.at("residual_scales") : nlohmann::json();
  c.scales.torque = get(sj, "residual_scales.", "torque");
  c.scales.power = get(sj, "residual_scales.", "power");
  c.scales.position = get(sj, "residual_scales.", "position");
  if (!(c.scales.torque > 0 && c.scales.power > 0 && c.scales.position > 0)) {
    throw InputError(SourceMark{source, 0, 0}, "residual_scales", "scales must be > 0");
  }
  const auto& fj = j.contains("fit") ? j.at("fit") : nlohmann::json();
  c.fit.bins = static_cast<int>(get(fj, "fit.", "bins"));
  c.fit.r2_torque = get(fj, "fit.", "r2_torque");
  c.fit.r2_power = get(fj, "fit.", "r2_power");
  c.fit.r2_position = get(fj, "fit.", "r2_position");
  c.fit.rms_torque = get(fj, "fit.", "rms_torque");
  c.fit.rms_power = get(fj, "fit.", "rms_power");
  c.fit.rms_position = get(fj, "fit.", "rms_position");
  c.healthy_windows = static_cast<int>(get(j, "", "healthy_windows"));
  c.healthy_seconds = get(j, "", "healthy_seconds");
  c.thresholds.z = get(j, "", "threshold_z");
  c.thresholds.window_probability = get(j, "", "threshold_window_probability");
  const auto& ij = j.contains("indicators") ? j.at("indicators") : nlohmann::json();
  for (int i = 0; i < kNumIndicators; ++i) {
    const std::string name = IndicatorName(i);
    if (!ij.is_object() || !ij.contains(name)) {
      throw InputError(SourceMark{source, 0, 0}, "indicators." + name, "missing indicator");
    }
    const auto& e = ij.at(name);
    const std::string path = "indicators." + name + ".";
    c.healthy[i].windows = static_cast<int>(get(e, path, "windows"));
    c.healthy[i].mean = get(e, path, "mean");
    c.healthy[i].stddev = get(e, path, "stddev");
    c.healthy[i].max_abs_deviation = get(e, path, "max_abs_deviation");
    c.thresholds.h[i] = get(e, path, "threshold");
    c.thresholds.mean[i] = i == kIndResidual ? 0.0 : c.healthy[i].mean;
    c.thresholds.stddev[i] = c.healthy[i].stddev;
    if (e.contains("z_threshold")) {  // absent in calibrations made before issue 13: no test
      c.healthy[i].max_abs_z = get(e, path, "max_abs_z");
      c.thresholds.z_window[i] = get(e, path, "z_threshold");
    }
  }
  if (j.contains("phase_asymmetry")) {  // absent before issue 13's phase isolation: unused
    const auto& a = j.at("phase_asymmetry");
    c.asymmetry.windows = static_cast<int>(get(a, "phase_asymmetry.", "windows"));
    c.asymmetry.healthy_statistic = get(a, "phase_asymmetry.", "healthy_statistic");
    c.asymmetry.healthy_sigma = get(a, "phase_asymmetry.", "healthy_sigma");
    c.asymmetry.h = get(a, "phase_asymmetry.", "threshold");
    c.asymmetry.z = get(a, "phase_asymmetry.", "z");
  }
  return c;
}

namespace {

// Severity error per mode (absolute and % of full scale).
nlohmann::json SeverityJson(const EvaluationTotals& t, const EvaluationOptions& ev, int m) {
  auto rmse = [](double ss, int n) {
    return n > 0 ? nlohmann::json(std::sqrt(ss / n)) : nlohmann::json();
  };
  auto pct = [](double ss, int n, double fs) {
    return n > 0 ? nlohmann::json(100.0 * std::sqrt(ss / n) / fs) : nlohmann::json();
  };
  nlohmann::json s;
  s["full_scale"] = ev.full_scale[m];
  s["rmse_moderate_severe"] = rmse(t.sq_err_severe[m], t.n_severe[m]);
  s["rmse_moderate_severe_pct_fs"] = pct(t.sq_err_severe[m], t.n_severe[m], ev.full_scale[m]);
  s["max_abs_error_moderate_severe"] = t.max_err_severe[m];
  s["windows_moderate_severe"] = t.n_severe[m];
  s["rmse_mild"] = rmse(t.sq_err_mild[m], t.n_mild[m]);
  s["rmse_mild_pct_fs"] = pct(t.sq_err_mild[m], t.n_mild[m], ev.full_scale[m]);
  s["max_abs_error_mild"] = t.max_err_mild[m];
  s["windows_mild"] = t.n_mild[m];
  // Over the windows that resolve the severity (their sigma resolves the detection threshold).
  s["rmse_moderate_severe_resolved_pct_fs"] =
      pct(t.sq_err_severe_resolved[m], t.n_severe_resolved[m], ev.full_scale[m]);
  s["windows_moderate_severe_resolved"] = t.n_severe_resolved[m];
  s["rmse_mild_resolved_pct_fs"] =
      pct(t.sq_err_mild_resolved[m], t.n_mild_resolved[m], ev.full_scale[m]);
  s["windows_mild_resolved"] = t.n_mild_resolved[m];
  // The tracked severity over the same windows as the first four figures.
  s["rmse_moderate_severe_tracked_pct_fs"] =
      pct(t.sq_err_severe_tracked[m], t.n_severe[m], ev.full_scale[m]);
  s["max_abs_error_moderate_severe_tracked"] = t.max_err_severe_tracked[m];
  s["rmse_mild_tracked_pct_fs"] = pct(t.sq_err_mild_tracked[m], t.n_mild[m], ev.full_scale[m]);
  s["max_abs_error_mild_tracked"] = t.max_err_mild_tracked[m];
  s["rmse_nominal"] = rmse(t.sq_err_nominal[m], t.n_nominal[m]);
  s["rmse_nominal_pct_fs"] = pct(t.sq_err_nominal[m], t.n_nominal[m], ev.full_scale[m]);
  s["windows_nominal"] = t.n_nominal[m];
  return s;
}

// Detection delays of mode m: onsets, missed, and the delay statistics.
nlohmann::json DelayJson(const EvaluationTotals& t, int m) {
  auto stats = [](const std::vector<double>& v) {
    nlohmann::json o;
    o["count"] = v.size();
    if (!v.empty()) {
      double sum = 0.0;
      for (double x : v) sum += x;
      o["mean_s"] = sum / static_cast<double>(v.size());
      o["median_s"] = Quantile(v, 0.5);
      o["p90_s"] = Quantile(v, 0.9);
      o["max_s"] = *std::max_element(v.begin(), v.end());
    }
    return o;
  };
  nlohmann::json d;
  d["onsets"] = t.onsets[m];
  d["missed"] = t.missed[m];
  d["missed_rate"] = t.onsets[m] > 0
                         ? nlohmann::json(static_cast<double>(t.missed[m]) / t.onsets[m])
                         : nlohmann::json();
  d["all"] = stats(t.delays[m]);
  d["moderate"] = stats(t.delays_moderate[m]);
  return d;
}

// Names of the confusion matrix's true classes (healthy, then the three modes) and predicted
// labels (healthy, the four modes, "multiple").
const char* TruthClassName(int c) { return c == 0 ? "healthy" : ModeName(c - 1); }
const char* PredictedClassName(int c) {
  if (c == 0) return "healthy";
  return c == EvaluationTotals::kPredicted - 1 ? "multiple" : ModeName(c - 1);
}

}  // namespace

nlohmann::json EvaluationToJson(const EvaluationTotals& t, const EvaluationOptions& ev) {
  nlohmann::json j;
  j["runs"] = t.runs;
  j["simulated_hours"] = t.seconds / 3600.0;
  j["healthy_hours"] = t.healthy_seconds / 3600.0;
  for (int m = 0; m < 3; ++m) {
    j["severity"][ModeName(m)] = SeverityJson(t, ev, m);
    j["detection_delay"][ModeName(m)] = DelayJson(t, m);
    const std::vector<double>& fe = t.final_relative_error[m];
    nlohmann::json f = {{"runs", fe.size()}};
    if (!fe.empty()) {
      f["median_relative_error"] = Quantile(fe, 0.5);
      f["max_relative_error"] = *std::max_element(fe.begin(), fe.end());
      f["runs_within_5pct"] = std::count_if(fe.begin(), fe.end(), [](double e) { return e <= 0.05; });
    }
    j["final_severity"][ModeName(m)] = f;
    j["false_alarms"][ModeName(m)] = {
        {"count", t.false_alarms[m]},
        {"fault_free_hours", t.fault_free_seconds[m] / 3600.0},
        {"per_hour", t.fault_free_seconds[m] > 0
                         ? nlohmann::json(t.false_alarms[m] / (t.fault_free_seconds[m] / 3600.0))
                         : nlohmann::json()}};
  }
  j["false_alarms"]["unknown"] = {{"count", t.false_alarms[kModeUnknown]}};
  j["false_alarms"]["demagnetization"] = {{"count", t.false_alarms[kModeDemagnetization]}};
  j["false_alarms"]["backlash"] = {{"count", t.false_alarms[kModeBacklash]}};
  j["false_alarms"]["jam"] = {{"count", t.false_alarms[kModeJam]}};
  for (int m = 0; m < kNumModes; ++m) {  // per run: any isolation of the mode, and at the end
    nlohmann::json r = {{"runs", t.runs_with_mode[m]}, {"runs_at_end", t.runs_final_mode[m]}};
    std::vector<double> first = t.first_isolated[m];
    if (!first.empty()) {
      std::sort(first.begin(), first.end());
      r["first_isolated_median_s"] = first[first.size() / 2];
    }
    j["runs_isolated"][ModeName(m)] = r;
  }
  const int named = t.phase_correct + t.phase_wrong;
  j["shorted_phase"] = {
      {"correct_windows", t.phase_correct},
      {"wrong_windows", t.phase_wrong},
      {"not_identifiable_windows", t.phase_unidentified},
      {"accuracy_of_named", named > 0 ? nlohmann::json(static_cast<double>(t.phase_correct) / named)
                                      : nlohmann::json()}};
  const double healthy_h = t.healthy_seconds / 3600.0;
  j["false_alarms"]["any_mode_in_healthy_time"] = {
      {"count", t.false_alarms_any},
      {"healthy_hours", healthy_h},
      {"per_hour",
       healthy_h > 0 ? nlohmann::json(t.false_alarms_any / healthy_h) : nlohmann::json()},
      {"per_hour_upper_95", healthy_h > 0
                                ? nlohmann::json(PoissonUpperBound(t.false_alarms_any, 0.95) / healthy_h)
                                : nlohmann::json()}};
  nlohmann::json cm;
  int correct = 0, detected = 0, single = 0;
  for (int a = 0; a < EvaluationTotals::kClasses; ++a) {
    for (int b = 0; b < EvaluationTotals::kPredicted; ++b) {
      cm[TruthClassName(a)][PredictedClassName(b)] = t.confusion[a][b];
      if (a > 0) {
        single += t.confusion[a][b];
        if (b > 0) detected += t.confusion[a][b];
        if (b == a) correct += t.confusion[a][b];
      }
    }
  }
  j["confusion_matrix"] = cm;
  j["isolation"] = {
      {"single_fault_windows", single},
      {"detected_windows", detected},
      {"correct_windows", correct},
      {"accuracy_of_detected",
       detected > 0 ? nlohmann::json(static_cast<double>(correct) / detected) : nlohmann::json()},
      {"accuracy_of_all",
       single > 0 ? nlohmann::json(static_cast<double>(correct) / single) : nlohmann::json()}};
  return j;
}

}  // namespace emaphm::diagnosis
