#include "section.h"

namespace emaphm::report {

const std::vector<const SectionType*>& SectionTypes() {
  // Report order. A new section type (campaign, prognostics) adds one line here.
  static const std::vector<const SectionType*> kTypes = {
      &kDesignSection,    &kSimulationSection, &kSimulationSummarySection,
      &kDiagnosisSection, &kEvaluationSection, &kCampaignSection,
      &kPrognosticsSection, &kPrognosticsEvaluationSection, &kRigValidationSection, &kTwinSection};
  return kTypes;
}

}  // namespace emaphm::report
