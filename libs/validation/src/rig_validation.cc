#include "emaphm/validation/rig_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "emaphm/core/error.h"
#include "protocol.h"
#include "ratio.h"

namespace emaphm::validation {

CycleRecord MakeCycleRecord(const RigCycle& cycle, const SegmentationOptions& segmentation,
                            const FeatureOptions& features) {
  CycleRecord r;
  r.condition = cycle.condition;
  if (!ParseRigCondition(cycle.condition, &r.fault, &r.stage)) {
    throw InputError(SourceMark{cycle.source, cycle.first_line, 0}, "condition",
                     fmt::format("unknown condition '{}' (expected {})", cycle.condition,
                                 RigConditionChoices()));
  }
  r.run = cycle.run;
  r.cycle = cycle.cycle;
  r.load = cycle.load;
  r.source = cycle.source;
  const CycleSegments seg = SegmentCycle(cycle, segmentation);
  r.features = ComputeCycleFeatures(cycle, seg, features);
  for (std::size_t j = 0; j < r.features.size(); ++j) {
    if (!std::isfinite(r.features[j])) {
      throw InputError(SourceMark{cycle.source, cycle.first_line, 0},
                       "cycle " + std::to_string(cycle.cycle),
                       fmt::format("feature '{}' is not finite (NaN in the data?)",
                                   CycleFeatureNames(features)[j]));
    }
  }
  return r;
}

bool ValidationOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(false_alarm_fraction > 0.0 && false_alarm_fraction < 0.5)) {
    return fail("false_alarm_fraction must be in (0, 0.5)");
  }
  if (!(mahalanobis_shrinkage > 0.0 && mahalanobis_shrinkage <= 1.0)) {
    return fail("mahalanobis_shrinkage must be in (0, 1]");
  }
  if (!(fusion_shrinkage > 0.0 && fusion_shrinkage <= 1.0)) {
    return fail("fusion_shrinkage must be in (0, 1]");
  }
  return pca.IsValid(error) && classifier.IsValid(error) && adaptation.IsValid(error) &&
         features.IsValid(error);
}

double MonitorResult::false_alarm_fraction() const { return Ratio(false_alarms, healthy_cycles); }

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

std::vector<int> ParseRunList(const std::string& text, const std::string& option) {
  const auto bad = [&](const std::string& why) {
    return InputError(fmt::format("option {}: {} in '{}' (expected runs such as 1-4 or 1,3,5-7)",
                                  option, why, text));
  };
  const auto number = [&](const std::string& s) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (s.empty() || used != s.size() || v < 0) throw bad("'" + s + "' is not a run number");
    return v;
  };
  std::set<int> runs;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = text.substr(begin, end - begin);
    const std::size_t dash = item.find('-', 1);
    const int lo = number(dash == std::string::npos ? item : item.substr(0, dash));
    const int hi = dash == std::string::npos ? lo : number(item.substr(dash + 1));
    if (hi < lo) throw bad("empty range '" + item + "'");
    for (int r = lo; r <= hi; ++r) runs.insert(r);
    begin = end + 1;
  }
  return {runs.begin(), runs.end()};
}

std::vector<CycleRecord> SelectRuns(const std::vector<CycleRecord>& records,
                                    const std::vector<int>& runs) {
  std::vector<CycleRecord> out;
  for (const CycleRecord& r : records) {
    if (std::find(runs.begin(), runs.end(), r.run) != runs.end()) out.push_back(r);
  }
  return out;
}

std::vector<MonitorInfo> RigMonitors(const ValidationOptions& options) {
  std::vector<MonitorInfo> out;
  for (const MonitorSpec& s : MonitorSpecs(options, nullptr)) out.push_back(s.info);
  return out;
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
  report.false_alarm_target = options.false_alarm_fraction;
  Protocol protocol(options, max_stage);
  for (const MonitorSpec& s : protocol.specs()) {
    MonitorResult r;
    r.name = s.info.name;
    r.description = s.info.description;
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
    throw InputError(
        fmt::format("leave-one-run-out evaluation needs at least 3 runs in the training "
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

}  // namespace emaphm::validation
