#include "emaphm/validation/validation_json.h"

#include <cmath>
#include <string>

#include "emaphm/core/json.h"
#include "ratio.h"

namespace emaphm::validation {
namespace {

nlohmann::json ConfusionJson(const int m[kRigFaultClasses][kRigFaultClasses]) {
  nlohmann::json j;
  nlohmann::json classes = nlohmann::json::array();
  for (int a = 0; a < kRigFaultClasses; ++a) classes.push_back(EnumName(RigFault(a)));
  j["classes"] = classes;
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
    d["false_alarm_rate"] = JsonNumber(m.false_alarm_fraction());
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

}  // namespace emaphm::validation
