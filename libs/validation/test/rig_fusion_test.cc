// Knowledge-level fusion on the rig: a monitor's outcomes become the table (none, lub, backlash,
// spalling) per fault type, and the MAP rule with FMECA priors by hand.
#include "emaphm/validation/rig_fusion.h"

#include <gtest/gtest.h>

namespace emaphm::validation {
namespace {

// 10 cycles of each fault type; detected 8 / 10 / 4. Confusion of the detected cycles:
// lub [8 0 0], backlash [0 6 4], spalling [0 2 2]. Rates 6, 3, 1 -> P = 0.6, 0.3, 0.1.
// Smoothing 0.5, K = 4 outputs, n_m = 10: L = (n + 0.5) / 12.
//   "spalling" output: lub 0.6 * 0.5/12 = 0.025, backlash 0.3 * 4.5/12 = 0.1125,
//                      spalling 0.1 * 2.5/12 = 0.02083 -> MAP backlash (the classifier: spalling).
//   "none": lub 0.6 * 2.5/12 = 0.125, backlash 0.3 * 0.5/12 = 0.0125, spalling 0.1 * 6.5/12 =
//           0.05417 -> lubrication.
// Prior-weighted probability of detection and correct isolation (all 10 cycles of each type):
// classifier 0.6 * 0.8 + 0.3 * 0.6 + 0.1 * 0.2 = 0.68; MAP (spalling -> backlash)
// 0.6 * 0.8 + 0.3 * 1.0 + 0 = 0.78.
TEST(RigFusion, OutcomeTableAndMapRuleByHand) {
  MonitorResult m;
  m.name = "rig_model";
  m.cycles = {{"normal", 20}, {"lackLubrication1", 10}, {"backlash2", 10}, {"spalling8", 10}};
  m.detected = {{"normal", 1}, {"lackLubrication1", 8}, {"backlash2", 10}, {"spalling8", 4}};
  const int confusion[3][3] = {{8, 0, 0}, {0, 6, 4}, {0, 2, 2}};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) m.confusion[a][b] = confusion[a][b];
  const fusion::ConfusionTable t = RigOutcomeTable(m);
  EXPECT_EQ(t.outputs, (std::vector<std::string>{"none", "lubrication", "backlash", "spalling"}));
  EXPECT_EQ(t.counts[0], (std::vector<double>{2, 8, 0, 0}));
  EXPECT_EQ(t.counts[2], (std::vector<double>{6, 0, 2, 2}));
  ValidationReport rep;
  rep.monitors = {m};
  const RigKnowledgeReport k = FuseRigKnowledge(rep, rep, {6.0, 3.0, 1.0}, "test");
  ASSERT_EQ(k.monitors.size(), 1u);
  EXPECT_EQ(k.monitors[0].map_rule, (std::vector<int>{0, 0, 1, 1}));
  const double z = 0.025 + 0.1125 + 0.3 * 0.0 + 0.1 * 2.5 / 12.0;
  EXPECT_NEAR(k.monitors[0].posterior[3][1], 0.1125 / z, 1e-12);
  EXPECT_NEAR(k.monitors[0].classifier_accuracy, 0.68, 1e-12);
  EXPECT_NEAR(k.monitors[0].map_accuracy, 0.78, 1e-12);
  EXPECT_STREQ(RigFaultFmecaMode(RigFault::kBacklash), "ballscrew.track_wear");
  EXPECT_NE(FormatRigKnowledge(k).find("likelihoods: test"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::validation
