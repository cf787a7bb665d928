#include "emaphm/workflow/campaign_json.h"

#include "emaphm/diagnosis/diagnosis_json.h"

namespace emaphm::workflow {

nlohmann::json EvaluationSummaryToJson(const EvaluationSummary& s,
                                       const diagnosis::EvaluationOptions& eval) {
  nlohmann::json runs = nlohmann::json::array();
  for (const UnitResult& u : s.units) {
    nlohmann::json applied = nlohmann::json::object();
    for (const auto& [key, value] : u.unit.parameters) applied[key] = value;
    runs.push_back({{"seed", u.unit.seed}, {"dispersion", applied}, {"detections", u.detections}});
    if (!u.unit.duty_cycle.description.empty()) {  // drawn duty cycle: what it was, what it did
      const nlohmann::json pr = diagnosis::EvaluationToJson(u.totals, eval);
      runs.back()["duty_cycle"] = u.unit.duty_cycle.description;
      runs.back()["duty_cycle_sets"] = u.unit.duty_cycle.overrides;  // replay: simulate --set
      runs.back()["false_alarms"] = pr["false_alarms"];
      runs.back()["detection_delay"] = pr["detection_delay"];
      runs.back()["severity"] = pr["severity"];  // which draws the severity errors come from
      runs.back()["runs_isolated"] = pr["runs_isolated"];
    }
  }
  for (const RecordedResult& r : s.recorded) {
    const nlohmann::json pr = diagnosis::EvaluationToJson(r.totals, eval);
    runs.push_back({{"file", r.name},
                    {"severity", pr["severity"]},
                    {"detection_delay", pr["detection_delay"]},
                    {"false_alarms", pr["false_alarms"]}});
  }
  nlohmann::json j = diagnosis::EvaluationToJson(s.totals, eval);
  j["runs_detail"] = runs;
  return j;
}

}  // namespace emaphm::workflow
