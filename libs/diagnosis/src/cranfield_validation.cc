#include "emaphm/diagnosis/cranfield_validation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>

#include <fmt/format.h>

#include "emaphm/core/error.h"
#include "emaphm/core/units.h"
#include "emaphm/diagnosis/rig_detectors.h"
#include "emaphm/diagnosis/threshold.h"

namespace emaphm::diagnosis {
namespace {

struct MonitorSpec {
  std::string name;
  std::string description;
  std::vector<std::pair<int, int>> components;  // (detector, statistic)
  std::vector<int> isolation_columns;
  bool isolation_conditioned = true;
};

struct Matrices {
  Eigen::MatrixXd x;
  std::vector<double> load;
  std::vector<int> run;
};

Matrices Assemble(const std::vector<const CycleRecord*>& rows) {
  Matrices m;
  const Eigen::Index d = rows.empty() ? 0 : Eigen::Index(rows[0]->features.size());
  m.x.resize(Eigen::Index(rows.size()), d);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EMAPHM_CHECK(Eigen::Index(rows[i]->features.size()) == d, "feature count differs");
    for (Eigen::Index j = 0; j < d; ++j) m.x(Eigen::Index(i), j) = rows[i]->features[std::size_t(j)];
    m.load.push_back(rows[i]->load);
    m.run.push_back(rows[i]->run);
  }
  return m;
}

class Protocol {
 public:
  Protocol(const ValidationOptions& options, std::map<RigFault, int> max_stage)
      : options_(options), max_stage_(std::move(max_stage)) {
    const std::vector<FeatureGroup> groups = CycleFeatureGroups(options.features);
    std::vector<int> baseline, model, all;
    for (std::size_t j = 0; j < groups.size(); ++j) {
      all.push_back(int(j));
      if (groups[j] == FeatureGroup::kBaseline) baseline.push_back(int(j));
      if (groups[j] == FeatureGroup::kModel) model.push_back(int(j));
    }
    prototypes_.push_back(std::make_unique<PcaRigDetector>(baseline, false, options.pca));
    prototypes_.push_back(
        std::make_unique<MahalanobisRigDetector>(model, options.mahalanobis_shrinkage));
    prototypes_.push_back(std::make_unique<PcaRigDetector>(all, true, options.pca));
    specs_ = {
        {"baseline_T2", "published baseline: PCA on 20 features, Hotelling T^2", {{0, 0}}, baseline, false},
        {"baseline_Q", "published baseline: PCA on 20 features, Q (SPE)", {{0, 1}}, baseline, false},
        {"baseline_T2_Q", "published baseline, alarm on T^2 or Q", {{0, 0}, {0, 1}}, baseline, false},
        {"rig_model", "reduced-order rig model parameters, load-conditioned Mahalanobis", {{1, 0}}, all, true},
        {"conditioned_pca", "load-conditioned PCA on all 80 features, T^2 or Q", {{2, 0}, {2, 1}}, all, true},
        {"fused", "rig_model and conditioned_pca fused (max of normalized statistics)",
         {{1, 0}, {2, 0}, {2, 1}}, all, true},
    };
  }

  [[nodiscard]] const std::vector<MonitorSpec>& specs() const { return specs_; }

  void Train(const std::vector<const CycleRecord*>& train) {
    std::vector<const CycleRecord*> healthy, faulty;
    for (const CycleRecord* r : train) (r->fault == RigFault::kNone ? healthy : faulty).push_back(r);
    const std::set<int> runs = [&] {
      std::set<int> s;
      for (const CycleRecord* r : healthy) s.insert(r->run);
      return s;
    }();
    if (runs.size() < 2) {
      throw InputError(fmt::format(
          "training data need healthy ('normal') cycles from at least 2 runs to set thresholds "
          "on held-out runs; found {} run(s)", runs.size()));
    }
    const Matrices h = Assemble(healthy);
    fitted_.clear();
    std::vector<Eigen::MatrixXd> held_out;
    for (const auto& p : prototypes_) {
      held_out.push_back(LeaveOneGroupOutStatistics(*p, h.x, h.load, h.run));
      fitted_.push_back(p->Clone());
      fitted_.back()->Fit(h.x, h.load);
    }
    thresholds_.assign(specs_.size(), {});
    conditioning_.clear();
    classifiers_.assign(specs_.size(), {});
    const Matrices f = Assemble(faulty);
    const std::vector<Eigen::MatrixXd> fault_stats = EvaluateDetectors(f);
    for (std::size_t m = 0; m < specs_.size(); ++m) {
      const MonitorSpec& spec = specs_[m];
      std::vector<double>& tau = thresholds_[m];
      for (const auto& [d, s] : spec.components) {
        const Eigen::VectorXd col = held_out[std::size_t(d)].col(s);
        tau.push_back(ThresholdForFalseAlarmRate(std::vector<double>(col.begin(), col.end()),
                                                 options_.false_alarm_rate));
      }
      std::vector<double> fused;
      for (Eigen::Index i = 0; i < h.x.rows(); ++i) fused.push_back(Fused(m, held_out, i, false));
      tau.push_back(ThresholdForFalseAlarmRate(fused, options_.false_alarm_rate));

      LoadConditioning cond(spec.isolation_conditioned);
      const Eigen::MatrixXd hx = SelectColumns(h.x, spec.isolation_columns);
      cond.Fit(hx, h.load);
      conditioning_.push_back(cond);
      if (faulty.empty()) continue;
      const Eigen::MatrixXd r = cond.Residuals(SelectColumns(f.x, spec.isolation_columns), f.load);
      std::vector<bool> detected(faulty.size());
      for (std::size_t i = 0; i < faulty.size(); ++i) {
        detected[i] = Fused(m, fault_stats, Eigen::Index(i), true) > tau.back();
      }
      for (int part = 0; part < 3; ++part) {  // all, low severity, high severity
        std::vector<int> rows, labels;
        std::map<int, int> detected_per_class;
        std::vector<int> candidates;
        for (std::size_t i = 0; i < faulty.size(); ++i) {
          if (part == 1 && !IsLow(*faulty[i])) continue;
          if (part == 2 && IsLow(*faulty[i])) continue;
          candidates.push_back(int(i));
          if (detected[i]) detected_per_class[int(faulty[i]->fault)]++;
        }
        for (int i : candidates) {
          const int c = int(faulty[std::size_t(i)]->fault);
          // Train on detected cycles; a class with none detected falls back to all its cycles.
          if (detected[std::size_t(i)] || detected_per_class[c] == 0) {
            rows.push_back(i);
            labels.push_back(c);
          }
        }
        if (rows.empty()) continue;
        classifiers_[m][part].Fit(r(rows, Eigen::all), labels, options_.classifier);
      }
    }
  }

  void Evaluate(const std::vector<const CycleRecord*>& test, std::vector<MonitorResult>* results) const {
    if (test.empty()) return;
    const Matrices t = Assemble(test);
    const std::vector<Eigen::MatrixXd> stats = EvaluateDetectors(t);
    for (std::size_t m = 0; m < specs_.size(); ++m) {
      MonitorResult& res = (*results)[m];
      res.thresholds = thresholds_[m];
      const Eigen::MatrixXd r =
          conditioning_[m].Residuals(SelectColumns(t.x, specs_[m].isolation_columns), t.load);
      for (std::size_t i = 0; i < test.size(); ++i) {
        const CycleRecord& rec = *test[i];
        const bool alarm = Fused(m, stats, Eigen::Index(i), true) > thresholds_[m].back();
        const long load_kgf = std::lround(rec.load / units::kStandardGravity);
        res.cycles[rec.condition]++;
        res.cycles_by_load[rec.condition][load_kgf]++;
        if (alarm) {
          res.detected[rec.condition]++;
          res.detected_by_load[rec.condition][load_kgf]++;
        }
        if (rec.fault == RigFault::kNone) {
          res.healthy_cycles++;
          if (alarm) res.false_alarms++;
          continue;
        }
        if (!alarm) continue;
        const int truth = int(rec.fault);
        const Eigen::VectorXd ri = r.row(Eigen::Index(i)).transpose();
        if (classifiers_[m][0].fitted()) res.confusion[truth][classifiers_[m][0].Predict(ri)]++;
        if (!IsLow(rec) && classifiers_[m][1].fitted()) {
          res.transfer_low_to_high[truth][classifiers_[m][1].Predict(ri)]++;
        }
        if (IsLow(rec) && classifiers_[m][2].fitted()) {
          res.transfer_high_to_low[truth][classifiers_[m][2].Predict(ri)]++;
        }
      }
    }
  }

 private:
  [[nodiscard]] bool IsLow(const CycleRecord& r) const {
    const auto it = max_stage_.find(r.fault);
    const int max_stage = it == max_stage_.end() ? 1 : it->second;
    return r.stage <= (max_stage + 1) / 2;
  }

  [[nodiscard]] std::vector<Eigen::MatrixXd> EvaluateDetectors(const Matrices& m) const {
    std::vector<Eigen::MatrixXd> out;
    for (const auto& d : fitted_) {
      out.push_back(m.x.rows() > 0 ? d->Evaluate(m.x, m.load)
                                   : Eigen::MatrixXd(0, Eigen::Index(d->statistic_names().size())));
    }
    return out;
  }

  // f = max_j s_j / tau_j for row i; `final_thresholds` = false while tau is being built (the
  // component thresholds are then already complete, the fused one not yet appended).
  [[nodiscard]] double Fused(std::size_t m, const std::vector<Eigen::MatrixXd>& stats, Eigen::Index i,
                             bool /*final_thresholds*/) const {
    const MonitorSpec& spec = specs_[m];
    double f = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < spec.components.size(); ++c) {
      const auto [d, s] = spec.components[c];
      f = std::max(f, stats[std::size_t(d)](i, s) / thresholds_[m][c]);
    }
    return f;
  }

  ValidationOptions options_;
  std::map<RigFault, int> max_stage_;
  std::vector<std::unique_ptr<RigDetector>> prototypes_;
  std::vector<std::unique_ptr<RigDetector>> fitted_;
  std::vector<MonitorSpec> specs_;
  std::vector<std::vector<double>> thresholds_;
  std::vector<LoadConditioning> conditioning_;
  std::vector<std::array<DirectionClassifier, 3>> classifiers_;
};

double Ratio(int a, int b) { return b > 0 ? double(a) / double(b) : std::nan(""); }

nlohmann::json JsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json ConfusionJson(const int m[kRigFaultClasses][kRigFaultClasses]) {
  nlohmann::json j;
  j["classes"] = {"lubrication", "backlash", "spalling"};
  nlohmann::json rows = nlohmann::json::array();
  for (int a = 0; a < kRigFaultClasses; ++a) {
    rows.push_back(nlohmann::json::array({m[a][0], m[a][1], m[a][2]}));
  }
  j["matrix"] = rows;
  j["accuracy"] = JsonNumber(MonitorResult::Accuracy(m));
  j["balanced_accuracy"] = JsonNumber(MonitorResult::BalancedAccuracy(m));
  return j;
}

}  // namespace

const char* RigFaultName(RigFault f) {
  switch (f) {
    case RigFault::kNone: return "none";
    case RigFault::kLubrication: return "lubrication";
    case RigFault::kBacklash: return "backlash";
    case RigFault::kSpalling: return "spalling";
  }
  return "?";
}

bool ParseRigCondition(const std::string& label, RigFault* fault, int* stage) {
  if (label == "normal") {
    *fault = RigFault::kNone;
    *stage = 0;
    return true;
  }
  static const std::pair<const char*, RigFault> kPrefixes[] = {
      {"lackLubrication", RigFault::kLubrication},
      {"backlash", RigFault::kBacklash},
      {"spalling", RigFault::kSpalling}};
  for (const auto& [prefix, f] : kPrefixes) {
    const std::string p(prefix);
    if (label.size() > p.size() && label.compare(0, p.size(), p) == 0) {
      const std::string digits = label.substr(p.size());
      if (digits.size() > 2 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return false;
      *fault = f;
      *stage = std::stoi(digits);
      return *stage >= 1;
    }
  }
  return false;
}

CycleRecord MakeCycleRecord(const RigCycle& cycle, const SegmentationOptions& segmentation,
                            const FeatureOptions& features) {
  CycleRecord r;
  r.condition = cycle.condition;
  if (!ParseRigCondition(cycle.condition, &r.fault, &r.stage)) {
    throw InputError(SourceMark{cycle.source, cycle.first_line, 0}, "condition",
                     fmt::format("unknown condition '{}' (expected normal, lackLubrication<N>, "
                                 "backlash<N> or spalling<N>)", cycle.condition));
  }
  r.run = cycle.run;
  r.cycle = cycle.cycle;
  r.load = cycle.load;
  r.source = cycle.source;
  const CycleSegments seg = SegmentCycle(cycle, segmentation);
  r.features = ComputeCycleFeatures(cycle, seg, features);
  for (std::size_t j = 0; j < r.features.size(); ++j) {
    if (!std::isfinite(r.features[j])) {
      throw InputError(SourceMark{cycle.source, cycle.first_line, 0}, "cycle " + std::to_string(cycle.cycle),
                       fmt::format("feature '{}' is not finite (NaN in the data?)",
                                   CycleFeatureNames(features)[j]));
    }
  }
  return r;
}

bool ValidationOptions::IsValid(std::string* error) const {
  if (!(false_alarm_rate > 0.0 && false_alarm_rate < 0.5)) {
    *error = "false_alarm_rate must be in (0, 0.5)";
    return false;
  }
  if (!(mahalanobis_shrinkage > 0.0 && mahalanobis_shrinkage <= 1.0)) {
    *error = "mahalanobis_shrinkage must be in (0, 1]";
    return false;
  }
  return pca.IsValid(error) && classifier.IsValid(error) && features.IsValid(error);
}

double MonitorResult::false_alarm_rate() const { return Ratio(false_alarms, healthy_cycles); }

double MonitorResult::detection_rate(const std::string& condition) const {
  const auto c = cycles.find(condition);
  if (c == cycles.end()) return std::nan("");
  const auto d = detected.find(condition);
  return Ratio(d == detected.end() ? 0 : d->second, c->second);
}

double MonitorResult::Accuracy(const int m[kRigFaultClasses][kRigFaultClasses]) {
  int ok = 0, all = 0;
  for (int a = 0; a < kRigFaultClasses; ++a) {
    for (int b = 0; b < kRigFaultClasses; ++b) {
      all += m[a][b];
      if (a == b) ok += m[a][b];
    }
  }
  return Ratio(ok, all);
}

double MonitorResult::BalancedAccuracy(const int m[kRigFaultClasses][kRigFaultClasses]) {
  double sum = 0.0;
  int classes = 0;
  for (int a = 0; a < kRigFaultClasses; ++a) {
    int row = 0;
    for (int b = 0; b < kRigFaultClasses; ++b) row += m[a][b];
    if (row == 0) continue;
    sum += double(m[a][a]) / double(row);
    ++classes;
  }
  return classes > 0 ? sum / classes : std::nan("");
}

ValidationReport RunRigValidation(const std::vector<CycleRecord>& train,
                                  const std::vector<CycleRecord>& test,
                                  const ValidationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("validation options: " + why);
  if (train.empty()) throw InputError("no training cycles");
  std::map<RigFault, int> max_stage;
  std::set<int> train_runs, test_runs;
  for (const auto* set : {&train, &test}) {
    for (const CycleRecord& r : *set) {
      if (r.fault != RigFault::kNone) max_stage[r.fault] = std::max(max_stage[r.fault], r.stage);
      (set == &train ? train_runs : test_runs).insert(r.run);
    }
  }
  ValidationReport report;
  report.train_runs.assign(train_runs.begin(), train_runs.end());
  report.test_runs.assign(test_runs.begin(), test_runs.end());
  report.train_cycles = int(train.size());
  report.test_cycles = int(test.size());
  report.false_alarm_target = options.false_alarm_rate;
  Protocol protocol(options, max_stage);
  for (const MonitorSpec& s : protocol.specs()) {
    MonitorResult r;
    r.name = s.name;
    r.description = s.description;
    report.monitors.push_back(r);
  }
  const auto pointers = [](const std::vector<CycleRecord>& v, auto keep) {
    std::vector<const CycleRecord*> out;
    for (const CycleRecord& r : v) {
      if (keep(r)) out.push_back(&r);
    }
    return out;
  };
  if (!test.empty()) {
    report.mode = "train-test";
    report.folds = 1;
    protocol.Train(pointers(train, [](const CycleRecord&) { return true; }));
    protocol.Evaluate(pointers(test, [](const CycleRecord&) { return true; }), &report.monitors);
    return report;
  }
  report.mode = "leave-one-run-out";
  if (train_runs.size() < 3) {
    throw InputError(fmt::format("leave-one-run-out evaluation needs at least 3 runs in the training "
                                 "data (2 to train and set thresholds, 1 to test); found {}",
                                 train_runs.size()));
  }
  for (int run : train_runs) {
    protocol.Train(pointers(train, [run](const CycleRecord& r) { return r.run != run; }));
    protocol.Evaluate(pointers(train, [run](const CycleRecord& r) { return r.run == run; }),
                      &report.monitors);
    ++report.folds;
  }
  report.test_runs = report.train_runs;
  report.test_cycles = report.train_cycles;
  return report;
}

nlohmann::json ValidationReportToJson(const ValidationReport& report) {
  nlohmann::json j;
  j["schema"] = "emaphm.validation.rig/1";
  j["protocol"] = {{"mode", report.mode},
                   {"train_runs", report.train_runs},
                   {"test_runs", report.test_runs},
                   {"folds", report.folds},
                   {"train_cycles", report.train_cycles},
                   {"test_cycles", report.test_cycles},
                   {"false_alarm_target", report.false_alarm_target}};
  nlohmann::json detectors = nlohmann::json::object();
  for (const MonitorResult& m : report.monitors) {
    nlohmann::json d;
    d["description"] = m.description;
    d["false_alarm_rate"] = JsonNumber(m.false_alarm_rate());
    d["healthy_cycles"] = m.healthy_cycles;
    d["false_alarms"] = m.false_alarms;
    nlohmann::json rate = nlohmann::json::object(), counts = nlohmann::json::object(),
                   by_load = nlohmann::json::object();
    for (const auto& [cond, n] : m.cycles) {
      if (cond == "normal") continue;
      rate[cond] = JsonNumber(m.detection_rate(cond));
      const auto d_it = m.detected.find(cond);
      counts[cond] = {{"cycles", n}, {"detected", d_it == m.detected.end() ? 0 : d_it->second}};
      nlohmann::json loads = nlohmann::json::object();
      for (const auto& [load, nl] : m.cycles_by_load.at(cond)) {
        int dl = 0;
        if (const auto it = m.detected_by_load.find(cond); it != m.detected_by_load.end()) {
          if (const auto jt = it->second.find(load); jt != it->second.end()) dl = jt->second;
        }
        loads[std::to_string(load)] = JsonNumber(Ratio(dl, nl));
      }
      by_load[cond] = loads;
    }
    d["detection_rate"] = rate;
    d["detection_counts"] = counts;
    d["detection_rate_by_load_kgf"] = by_load;
    d["isolation_accuracy"] = JsonNumber(MonitorResult::Accuracy(m.confusion));
    d["isolation_confusion"] = ConfusionJson(m.confusion);
    d["stage_transfer"] = {{"low_to_high", ConfusionJson(m.transfer_low_to_high)},
                           {"high_to_low", ConfusionJson(m.transfer_high_to_low)}};
    d["thresholds_last_fold"] = m.thresholds;
    detectors[m.name] = d;
  }
  j["detectors"] = detectors;
  return j;
}

std::string FormatValidationReport(const ValidationReport& report) {
  std::string out = fmt::format(
      "Rig validation ({}; train runs {}; test runs {}; {} fold(s); threshold target FAR {:.0f} %)\n",
      report.mode, fmt::join(report.train_runs, ","), fmt::join(report.test_runs, ","), report.folds,
      100.0 * report.false_alarm_target);
  if (report.monitors.empty()) return out;
  const auto pct = [](double v) { return std::isfinite(v) ? fmt::format("{:.1f}", 100.0 * v) : std::string("-"); };
  out += fmt::format("{:<22}", "percent");
  for (const MonitorResult& m : report.monitors) out += fmt::format(" {:>15}", m.name);
  out += "\n";
  const auto row = [&](const std::string& label, auto value) {
    out += fmt::format("{:<22}", label);
    for (const MonitorResult& m : report.monitors) out += fmt::format(" {:>15}", value(m));
    out += "\n";
  };
  row("false alarms (normal)", [&](const MonitorResult& m) { return pct(m.false_alarm_rate()); });
  std::vector<std::string> conditions;
  for (const auto& [c, n] : report.monitors[0].cycles) {
    if (c != "normal") conditions.push_back(c);
  }
  std::sort(conditions.begin(), conditions.end(), [](const std::string& a, const std::string& b) {
    RigFault fa{}, fb{};
    int sa = 0, sb = 0;
    const bool pa = ParseRigCondition(a, &fa, &sa), pb = ParseRigCondition(b, &fb, &sb);
    if (pa && pb && (fa != fb || sa != sb)) return std::pair(int(fa), sa) < std::pair(int(fb), sb);
    return a < b;
  });
  for (const std::string& c : conditions) {
    row("detected " + c, [&](const MonitorResult& m) { return pct(m.detection_rate(c)); });
  }
  row("isolation (detected)", [&](const MonitorResult& m) { return pct(MonitorResult::Accuracy(m.confusion)); });
  row("isol. balanced acc.", [&](const MonitorResult& m) { return pct(MonitorResult::BalancedAccuracy(m.confusion)); });
  row("stage low->high BA", [&](const MonitorResult& m) {
    return pct(MonitorResult::BalancedAccuracy(m.transfer_low_to_high));
  });
  row("stage high->low BA", [&](const MonitorResult& m) {
    return pct(MonitorResult::BalancedAccuracy(m.transfer_high_to_low));
  });
  out += "\nIsolation confusion matrices (rows true, columns predicted: lub, backlash, spalling; "
         "detected fault cycles):\n";
  for (const MonitorResult& m : report.monitors) {
    out += fmt::format("  {:<16}", m.name);
    for (int a = 0; a < kRigFaultClasses; ++a) {
      out += fmt::format(" [{:>4} {:>4} {:>4}]", m.confusion[a][0], m.confusion[a][1], m.confusion[a][2]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace emaphm::diagnosis
