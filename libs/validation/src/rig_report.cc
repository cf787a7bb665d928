#include "emaphm/validation/rig_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace emaphm::validation {

std::string FormatValidationReport(const ValidationReport& report) {
  std::string out = fmt::format(
      "Rig validation ({}; train runs {}; test runs {}; {} fold(s); threshold target FAR {:.0f} "
      "%)\n",
      report.mode, fmt::join(report.train_runs, ","), fmt::join(report.test_runs, ","),
      report.folds, 100.0 * report.false_alarm_target);
  if (report.monitors.empty()) return out;
  const auto pct = [](double v) {
    return std::isfinite(v) ? fmt::format("{:.1f}", 100.0 * v) : std::string("-");
  };
  out += fmt::format("{:<22}", "percent");
  for (const MonitorResult& m : report.monitors) out += fmt::format(" {:>15}", m.name);
  out += "\n";
  const auto row = [&](const std::string& label, auto value) {
    out += fmt::format("{:<22}", label);
    for (const MonitorResult& m : report.monitors) out += fmt::format(" {:>15}", value(m));
    out += "\n";
  };
  row("false alarms (normal)",
      [&](const MonitorResult& m) { return pct(m.false_alarm_fraction()); });
  std::vector<std::string> conditions;
  for (const auto& [c, n] : report.monitors[0].cycles) {
    if (c != "normal") conditions.push_back(c);
  }
  std::sort(conditions.begin(), conditions.end(), RigConditionLess);
  for (const std::string& c : conditions) {
    row("detected " + c, [&](const MonitorResult& m) { return pct(m.detection_rate(c)); });
  }
  row("isolation (detected)",
      [&](const MonitorResult& m) { return pct(MonitorResult::Accuracy(m.confusion)); });
  row("isol. balanced acc.",
      [&](const MonitorResult& m) { return pct(MonitorResult::BalancedAccuracy(m.confusion)); });
  row("stage low->high BA", [&](const MonitorResult& m) {
    return pct(MonitorResult::BalancedAccuracy(m.transfer_low_to_high));
  });
  row("stage high->low BA", [&](const MonitorResult& m) {
    return pct(MonitorResult::BalancedAccuracy(m.transfer_high_to_low));
  });
  out +=
      "\nisol. balanced acc.: mean over the fault classes of the share isolated correctly.\n"
      "stage low->high BA: balanced accuracy of an isolation classifier trained on the lower\n"
      "half of each fault's stages and tested on the upper half, which it never saw (high->low:\n"
      "the reverse); how well isolation transfers to fault stages outside its training.\n";
  out +=
      "\nIsolation confusion matrices (rows true, columns predicted: lub, backlash, spalling; "
      "detected fault cycles):\n";
  for (const MonitorResult& m : report.monitors) {
    out += fmt::format("  {:<16}", m.name);
    for (int a = 0; a < kRigFaultClasses; ++a) {
      out += fmt::format(" [{:>4} {:>4} {:>4}]", m.confusion[a][0], m.confusion[a][1],
                         m.confusion[a][2]);
    }
    out += "\n";
  }
  return out;
}

std::string FormatFeatureTable(const std::vector<CycleRecord>& train,
                               const std::vector<CycleRecord>& test,
                               const FeatureOptions& options) {
  std::string csv = "set,source,condition,run,cycle,load_N";
  for (const std::string& n : CycleFeatureNames(options)) csv += "," + n;
  csv += "\n";
  for (const auto* set : {&train, &test}) {
    for (const CycleRecord& r : *set) {
      csv += fmt::format("{},{},{},{},{},{}", set == &train ? "train" : "test", r.source,
                         r.condition, r.run, r.cycle, r.load);
      for (double v : r.features) csv += fmt::format(",{}", v);
      csv += "\n";
    }
  }
  return csv;
}

}  // namespace emaphm::validation
