#include "emaphm/diagnosis/evaluation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace emaphm::diagnosis {

namespace {

// Truth severity per sample for the three modes (0 when the truth channel is absent).
// `other`: 1 where a fault of any other target is active (a truth channel `fault.<target>.<kind>`
// away from its neutral value: gain 1, everything else 0; docs/faults.md): that time is not
// healthy, so a jam's or a demagnetisation's alarms are not counted as false alarms.
std::array<std::vector<double>, 3> TruthSignals(const TimeSeries& ts,
                                                std::vector<double>* sensor_gain_error,
                                                std::vector<int>* shorted_phase,
                                                std::vector<char>* other) {
  const std::size_t n = ts.size();
  std::array<std::vector<double>, 3> out;
  for (auto& v : out) v.assign(n, 0.0);
  sensor_gain_error->assign(n, 0.0);
  shorted_phase->assign(n, -1);
  other->assign(n, 0);
  // A name repeated by several faults on one target gets a ".<index>" suffix (simulator).
  auto matches = [](const std::string& name, const std::string& base) {
    return name == base ||
           (name.size() > base.size() + 1 && name.compare(0, base.size(), base) == 0 &&
            name[base.size()] == '.' && name.find('.', base.size() + 1) == std::string::npos);
  };
  for (int p = 0; p < 3; ++p) {
    const std::string base = fmt::format("fault.test.motor.phase_{}.turns_fraction", "abc"[p]);
    std::vector<double> turns(n, 1.0), add(n, 0.0);
    for (const Channel& c : ts.channels()) {
      if (matches(c.name, base + ".gain")) {
        for (std::size_t k = 0; k < n; ++k) turns[k] *= c.values[k];
      } else if (matches(c.name, base + ".offset")) {
        for (std::size_t k = 0; k < n; ++k) add[k] += c.values[k];
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      const double s = 1.0 - (turns[k] + add[k]);
      if (s > out[0][k]) (*shorted_phase)[k] = p;
      out[0][k] = std::max(out[0][k], s);
    }
  }
  for (const Channel& c : ts.channels()) {
    if (matches(c.name, "fault.test.bearing.friction.offset")) {
      for (std::size_t k = 0; k < n; ++k) out[1][k] += c.values[k];
    } else if (matches(c.name, "fault.test.sensor.ram_position.bias")) {
      for (std::size_t k = 0; k < n; ++k) out[2][k] += c.values[k];
    } else if (matches(c.name, "fault.test.sensor.ram_position.gain")) {
      for (std::size_t k = 0; k < n; ++k) (*sensor_gain_error)[k] += c.values[k] - 1.0;
    } else if (c.name.rfind("fault.", 0) == 0 &&
               c.name.find(".turns_fraction.") == std::string::npos) {
      const bool gain = c.name.find(".gain") != std::string::npos;
      for (std::size_t k = 0; k < n; ++k) {
        if (c.values[k] != (gain ? 1.0 : 0.0)) (*other)[k] = 1;
      }
    }
  }
  return out;
}

std::size_t IndexAtOrAfter(const std::vector<double>& t, double x) {
  return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), x) - t.begin());
}

}  // namespace

bool EvaluationOptions::IsValid(std::string* error) const {
  for (int m = 0; m < 3; ++m) {
    if (!(full_scale[m] > 0.0) || !(detect_level[m] > 0.0)) {
      if (error != nullptr) *error = "full_scale and detect_level must be > 0";
      return false;
    }
  }
  if (!(mild_fraction > 0.0 && mild_fraction < 1.0)) {
    if (error != nullptr) *error = "mild_fraction must be in (0, 1)";
    return false;
  }
  if (!(detection_horizon > 0.0)) {
    if (error != nullptr) *error = "detection_horizon must be > 0";
    return false;
  }
  return true;
}

void EvaluationTotals::Merge(const EvaluationTotals& o) {
  for (int m = 0; m < 3; ++m) {
    sq_err_mild[m] += o.sq_err_mild[m];
    sq_err_severe[m] += o.sq_err_severe[m];
    sq_err_nominal[m] += o.sq_err_nominal[m];
    n_mild[m] += o.n_mild[m];
    n_severe[m] += o.n_severe[m];
    n_nominal[m] += o.n_nominal[m];
    sq_err_mild_resolved[m] += o.sq_err_mild_resolved[m];
    sq_err_severe_resolved[m] += o.sq_err_severe_resolved[m];
    n_mild_resolved[m] += o.n_mild_resolved[m];
    n_severe_resolved[m] += o.n_severe_resolved[m];
    sq_err_mild_tracked[m] += o.sq_err_mild_tracked[m];
    sq_err_severe_tracked[m] += o.sq_err_severe_tracked[m];
    max_err_mild_tracked[m] = std::max(max_err_mild_tracked[m], o.max_err_mild_tracked[m]);
    max_err_severe_tracked[m] = std::max(max_err_severe_tracked[m], o.max_err_severe_tracked[m]);
    max_err_mild[m] = std::max(max_err_mild[m], o.max_err_mild[m]);
    max_err_severe[m] = std::max(max_err_severe[m], o.max_err_severe[m]);
    delays[m].insert(delays[m].end(), o.delays[m].begin(), o.delays[m].end());
    delays_moderate[m].insert(delays_moderate[m].end(), o.delays_moderate[m].begin(),
                              o.delays_moderate[m].end());
    onsets[m] += o.onsets[m];
    missed[m] += o.missed[m];
    final_relative_error[m].insert(final_relative_error[m].end(), o.final_relative_error[m].begin(),
                                   o.final_relative_error[m].end());
    fault_free_seconds[m] += o.fault_free_seconds[m];
  }
  for (int m = 0; m < kNumModes; ++m) {
    false_alarms[m] += o.false_alarms[m];
    runs_with_mode[m] += o.runs_with_mode[m];
    runs_final_mode[m] += o.runs_final_mode[m];
    first_isolated[m].insert(first_isolated[m].end(), o.first_isolated[m].begin(),
                             o.first_isolated[m].end());
  }
  phase_correct += o.phase_correct;
  phase_wrong += o.phase_wrong;
  phase_unidentified += o.phase_unidentified;
  healthy_seconds += o.healthy_seconds;
  false_alarms_any += o.false_alarms_any;
  for (int a = 0; a < kClasses; ++a) {
    for (int b = 0; b < kPredicted; ++b) confusion[a][b] += o.confusion[a][b];
  }
  runs += o.runs;
  seconds += o.seconds;
}

namespace {

// Truth of a run per sample: severity of the three modes and the sensor gain error.
struct Truth {
  std::array<std::vector<double>, 3> severity;
  std::vector<double> gain_error;
  std::vector<int> shorted_phase;  ///< phase of the largest winding short (-1: none)
  std::vector<char> other;         ///< a fault of another target active (TruthSignals)
  const EvaluationOptions* ev = nullptr;
  // The fault of mode m counts as a fault (at or above its detect level) at sample k.
  [[nodiscard]] bool Active(int m, std::size_t k) const {
    if (m == 2) {
      return std::abs(severity[2][k]) >= ev->detect_level[2] || std::abs(gain_error[k]) > 1e-3;
    }
    return severity[m][k] >= ev->detect_level[m];
  }
  // Any fault of mode m at all at sample k.
  [[nodiscard]] bool Present(int m, std::size_t k) const {
    if (m == 2) return severity[2][k] != 0.0 || gain_error[k] != 0.0;
    return severity[m][k] != 0.0;
  }
};

// The truth over the samples [k0, k1) of one window.
struct WindowTruth {
  std::array<double, 3> mean{}, lo{}, hi{};
  std::array<bool, 3> any_present{}, all_active{};
  bool any_other = false;  ///< a fault of another target (a jam, a demagnetisation, ...)
  [[nodiscard]] bool AnyFault() const {
    return any_present[0] || any_present[1] || any_present[2] || any_other;
  }
};

WindowTruth TruthOver(const Truth& truth, std::size_t k0, std::size_t k1) {
  WindowTruth w;
  for (int m = 0; m < 3; ++m) {
    const std::vector<double>& v = truth.severity[m];
    w.lo[m] = w.hi[m] = v[k0];
    w.all_active[m] = true;
    double s = 0.0;
    for (std::size_t k = k0; k < k1; ++k) {
      s += v[k];
      w.lo[m] = std::min(w.lo[m], v[k]);
      w.hi[m] = std::max(w.hi[m], v[k]);
      w.any_present[m] = w.any_present[m] || truth.Present(m, k);
      w.all_active[m] = w.all_active[m] && truth.Active(m, k);
    }
    w.mean[m] = s / static_cast<double>(k1 - k0);
  }
  for (std::size_t k = k0; k < k1; ++k) w.any_other = w.any_other || truth.other[k] != 0;
  return w;
}

// Severity error of a window whose truth is steady, by level class.
void AddSeverityErrors(const WindowTruth& w, const WindowDiagnosis& d, const EvaluationOptions& ev,
                       EvaluationTotals* tot) {
  for (int m = 0; m < 3; ++m) {
    const bool steady = w.hi[m] - w.lo[m] <= ev.steady_tolerance * ev.full_scale[m];
    const double est = d.severity[m];
    if (!steady || !std::isfinite(est)) continue;
    const double err = est - w.mean[m];
    const double level = std::abs(w.mean[m]);
    const int resolved = d.severity_resolved[m] ? 1 : 0;
    // The tracked severity over the same windows (finite wherever the window's is).
    const double tracked = d.severity_tracked[m];
    const double err_t = std::isfinite(tracked) ? tracked - w.mean[m] : err;
    if (!w.any_present[m]) {
      tot->sq_err_nominal[m] += err * err;
      ++tot->n_nominal[m];
    } else if (level < ev.mild_fraction * ev.full_scale[m]) {
      if (level >= ev.detect_level[m]) {
        tot->sq_err_mild[m] += err * err;
        ++tot->n_mild[m];
        tot->sq_err_mild_resolved[m] += resolved * err * err;
        tot->n_mild_resolved[m] += resolved;
        tot->max_err_mild[m] = std::max(tot->max_err_mild[m], std::abs(err));
        tot->sq_err_mild_tracked[m] += err_t * err_t;
        tot->max_err_mild_tracked[m] = std::max(tot->max_err_mild_tracked[m], std::abs(err_t));
      }
    } else {
      tot->sq_err_severe[m] += err * err;
      ++tot->n_severe[m];
      tot->sq_err_severe_resolved[m] += resolved * err * err;
      tot->n_severe_resolved[m] += resolved;
      tot->max_err_severe[m] = std::max(tot->max_err_severe[m], std::abs(err));
      tot->sq_err_severe_tracked[m] += err_t * err_t;
      tot->max_err_severe_tracked[m] = std::max(tot->max_err_severe_tracked[m], std::abs(err_t));
    }
  }
}

// The severity reported at the run's last window against a steady truth there.
void AddFinalErrors(const WindowTruth& w, const WindowDiagnosis& d, const EvaluationOptions& ev,
                    EvaluationTotals* tot) {
  for (int m = 0; m < 3; ++m) {
    const bool steady = w.hi[m] - w.lo[m] <= ev.steady_tolerance * ev.full_scale[m];
    const double est = std::isfinite(d.severity_tracked[m]) ? d.severity_tracked[m] : d.severity[m];
    if (steady && w.all_active[m] && std::isfinite(est) && w.mean[m] != 0.0) {
      tot->final_relative_error[m].push_back(std::abs(est - w.mean[m]) / std::abs(w.mean[m]));
    }
  }
}

// Confusion matrix over steady windows with no or exactly one (fully active) fault.
void AddConfusion(const WindowTruth& w, const WindowDiagnosis& d, EvaluationTotals* tot) {
  int truth_class = -1;
  int n_active = 0, n_present = 0;
  for (int m = 0; m < 3; ++m) {
    n_active += w.all_active[m] ? 1 : 0;
    n_present += w.any_present[m] ? 1 : 0;
  }
  if (w.any_other) return;  // a fault the confusion has no row for
  if (n_present == 0) {
    truth_class = 0;
  } else if (n_present == 1 && n_active == 1) {
    for (int m = 0; m < 3; ++m) {
      if (w.all_active[m]) truth_class = m + 1;
    }
  }
  if (truth_class < 0) return;
  int nm = 0, which = -1;
  for (int m = 0; m < kNumModes; ++m) {
    if (d.mode_active[m]) {
      ++nm;
      which = m;
    }
  }
  const int pred = nm == 0 ? 0 : nm > 1 ? EvaluationTotals::kPredicted - 1 : which + 1;
  ++tot->confusion[truth_class][pred];
}

// Detection delay per onset (truth of mode m crossing its detect level).
void AddDelays(const DiagnosisResult& r, const Truth& truth, const std::vector<double>& t,
               const EvaluationOptions& ev, int m, EvaluationTotals* tot) {
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (!(truth.Active(m, k) && !truth.Active(m, k - 1))) continue;
    ++tot->onsets[m];
    const double onset = t[k];
    // Does the fault reach moderate level within the horizon?
    bool moderate = false;
    const std::size_t kh = IndexAtOrAfter(t, onset + std::min(ev.detection_horizon, 2.0));
    for (std::size_t j = k; j < std::min(kh, t.size()); ++j) {
      if (std::abs(truth.severity[m][j]) >= ev.mild_fraction * ev.full_scale[m]) moderate = true;
    }
    double delay = -1.0;
    for (const WindowRecord& w : r.windows) {
      if (w.estimate.t_end < onset) continue;
      if (w.estimate.t_end > onset + ev.detection_horizon) break;
      if (w.diagnosis.mode_active[m]) {
        delay = w.estimate.t_end - onset;
        break;
      }
    }
    if (delay < 0.0) {
      ++tot->missed[m];
    } else {
      tot->delays[m].push_back(delay);
      if (moderate) tot->delays_moderate[m].push_back(delay);
    }
  }
}

}  // namespace

EvaluationTotals EvaluateRun(const DiagnosisResult& r, const TimeSeries& ts,
                             const DiagnosisOptions& options, const EvaluationOptions& ev) {
  (void)options;
  EvaluationTotals tot;
  tot.runs = 1;
  if (ts.size() < 2) return tot;
  Truth truth;
  truth.severity = TruthSignals(ts, &truth.gain_error, &truth.shorted_phase, &truth.other);
  truth.ev = &ev;
  const std::vector<double>& t = ts.time();
  tot.seconds = t.back() - t.front();
  const double dt = tot.seconds / static_cast<double>(ts.size() - 1);
  // Fault-free time per mode and overall.
  for (std::size_t k = 0; k < ts.size(); ++k) {
    bool any = false;
    for (int m = 0; m < 3; ++m) {
      if (!truth.Present(m, k)) tot.fault_free_seconds[m] += dt;
      any = any || truth.Present(m, k);
    }
    if (!any && truth.other[k] == 0) tot.healthy_seconds += dt;
  }
  // Per-window severity error, false alarms (rising edge of a mode while no fault of that mode
  // is in the window) and confusion.
  std::array<bool, kNumModes> prev_active{};
  bool prev_any = false;
  for (const WindowRecord& w : r.windows) {
    const std::size_t k0 = IndexAtOrAfter(t, w.estimate.t_start);
    const std::size_t k1 = std::min(IndexAtOrAfter(t, w.estimate.t_end) + 1, ts.size());
    if (k1 <= k0) continue;
    const WindowTruth wt = TruthOver(truth, k0, k1);
    const WindowDiagnosis& d = w.diagnosis;
    AddSeverityErrors(wt, d, ev, &tot);
    if (&w == &r.windows.back()) AddFinalErrors(wt, d, ev, &tot);
    const bool any_fault = wt.AnyFault();
    bool any_alarm = false;
    for (int m = 0; m < kNumModes; ++m) {
      const bool rising = d.mode_active[m] && !prev_active[m];
      const bool fault_of_mode = m < 3 ? wt.any_present[m] : any_fault;
      if (rising && !fault_of_mode) ++tot.false_alarms[m];
      prev_active[m] = d.mode_active[m];
      any_alarm = any_alarm || d.mode_active[m];
    }
    if (any_alarm && !prev_any && !any_fault) ++tot.false_alarms_any;
    prev_any = any_alarm;
    AddConfusion(wt, d, &tot);
    const bool single_short = wt.all_active[0] && !wt.any_present[1] && !wt.any_present[2];
    if (single_short && d.mode_active[kModeWindingShort]) {
      const int truth_phase = truth.shorted_phase[k1 - 1];
      if (d.shorted_phase < 0) {
        ++tot.phase_unidentified;
      } else if (d.shorted_phase == truth_phase) {
        ++tot.phase_correct;
      } else {
        ++tot.phase_wrong;
      }
    }
    for (int m = 0; m < kNumModes; ++m) {
      if (d.mode_active[m] && tot.runs_with_mode[m] == 0) {
        tot.runs_with_mode[m] = 1;
        tot.first_isolated[m].push_back(w.estimate.t_end);
      }
    }
  }
  if (!r.windows.empty()) {
    for (int m = 0; m < kNumModes; ++m) {
      tot.runs_final_mode[m] = r.windows.back().diagnosis.mode_active[m] ? 1 : 0;
    }
  }
  for (int m = 0; m < 3; ++m) AddDelays(r, truth, t, ev, m, &tot);
  return tot;
}

std::vector<ActiveFault> ActiveFaults(const TimeSeries& ts) {
  std::vector<ActiveFault> out;
  for (const Channel& c : ts.channels()) {
    if (c.name.rfind("fault.", 0) != 0) continue;
    const std::string tail = c.name.substr(c.name.rfind('.') + 1);
    const bool indexed = !tail.empty() && tail.find_first_not_of("0123456789") == std::string::npos;
    const std::string base = indexed ? c.name.substr(0, c.name.rfind('.')) : c.name;
    const bool gain = base.size() >= 5 && base.compare(base.size() - 5, 5, ".gain") == 0;
    const double neutral = gain ? 1.0 : 0.0;
    for (std::size_t k = 0; k < c.values.size(); ++k) {
      if (std::abs(c.values[k] - neutral) > 1e-9) {
        out.push_back({c.name, ts.time()[k], c.values[k]});
        break;
      }
    }
  }
  return out;
}

}  // namespace emaphm::diagnosis
