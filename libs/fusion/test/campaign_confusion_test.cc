// A campaign summary's confusion read as likelihoods: the "healthy" row dropped, the linked-output
// rule (an output linked to two modes isolates neither), and the MAP rule's prior-weighted
// accuracy by hand; a file of another kind is an InputError naming the file and key.
#include "emaphm/fusion/campaign_confusion.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "emaphm/core/error.h"

namespace emaphm::fusion {
namespace {

namespace fs = std::filesystem;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() /
                     ("emaphm_fusion_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p.string();
}

// Modes A, B (both linked to output x) and C (linked to y); rates 1, 3, 1 -> P = 0.2, 0.6, 0.2.
// Counts (none, x, y, unknown): A [0 6 0 0], B [1 3 0 2], C [0 0 5 1]. Smoothing 0.5, K = 4,
// so L(y|m) = (n + 0.5) / (n_m + 2) with n_A = n_B = n_C = 6:
//   x:       A 0.2 * 6.5/8 = 0.1625, B 0.6 * 3.5/8 = 0.2625, C 0.2 * 0.5/8 = 0.0125 -> B
//   y:       A 0.0125, B 0.0375, C 0.2 * 5.5/8 = 0.1375                            -> C
//   unknown: A 0.0125, B 0.6 * 2.5/8 = 0.1875, C 0.2 * 1.5/8 = 0.0375              -> B
// Detection and correct isolation over all 6 runs of each mode: linked rule (x -> no mode,
// y -> C, unknown -> no mode): 0.2 * 5/6 = 0.1667; MAP rule (none never counts): B (3 + 2)/6 and
// C 5/6: 0.6 * 5/6 + 0.2 * 5/6 = 0.6667.
TEST(CampaignConfusion, ReadsLinksAndFusesByHand) {
  const std::string path = WriteTemp("summary.json", R"({
    "kind": "emaphm.campaign_summary",
    "failure_modes": {"A": {"output": "x"}, "B": {"output": "x"}, "C": {"output": "y"}},
    "confusion": {"rows": ["A", "B", "C", "healthy"], "columns": ["none", "x", "y", "unknown"],
                  "counts": [[0, 6, 0, 0], [1, 3, 0, 2], [0, 0, 5, 1], [9, 0, 1, 0]]}})");
  const CampaignConfusion c = ReadCampaignConfusion(path);
  ASSERT_EQ(c.table.modes, (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_EQ(c.linked_output, (std::vector<std::string>{"x", "x", "y"}));
  EXPECT_EQ(LinkedOutputRule(c), (std::vector<int>{-1, -1, 2, -1}));
  const CampaignFusion f = FuseCampaign(c, {1.0, 3.0, 1.0});
  EXPECT_EQ(f.map_rule, (std::vector<int>{1, 1, 2, 1}));
  EXPECT_NEAR(f.posterior[1][1], 0.2625 / (0.1625 + 0.2625 + 0.0125), 1e-15);
  EXPECT_NEAR(f.linked_accuracy, 0.2 * 5.0 / 6.0, 1e-15);
  EXPECT_NEAR(f.map_accuracy, 0.8 * 5.0 / 6.0, 1e-15);
  EXPECT_NE(FormatCampaignFusion(f).find("MAP posterior 66.7 %"), std::string::npos);
  EXPECT_EQ(CampaignFusionToJson(f)["outputs"]["x"]["map_mode"], "B");
  fs::remove(path);
}

// Held out: the rules chosen on the table above, scored on a second campaign with an output the
// first never gave (z). Outputs none, x, y, unknown, z (K = 5): L = (n + 0.5) / 8.5, so
//   x: A 0.2 * 6.5 = 1.3, B 0.6 * 3.5 = 2.1, C 0.1 -> B;  y -> C (1.1);  unknown -> B (1.5);
//   z: A 0.1, B 0.3, C 0.1 -> B (the prior, through the smoothing).
// Score counts A [0 4 0 0 2], B [0 2 1 1 0], C [1 0 3 0 0]: linked rule (only y -> C) gives
// 0.2 * 3/4 = 0.15; the MAP rule B (2 + 1 + 0)/4 and C 3/4: 0.6 * 0.75 + 0.2 * 0.75 = 0.6.
TEST(CampaignConfusion, TheRulesAreScoredOnAHeldOutCampaignByHand) {
  CampaignConfusion c;
  c.table.modes = {"A", "B", "C"};
  c.table.outputs = {"none", "x", "y", "unknown"};
  c.table.counts = {{0, 6, 0, 0}, {1, 3, 0, 2}, {0, 0, 5, 1}};
  c.linked_output = {"x", "x", "y"};
  CampaignConfusion h;
  h.table.modes = {"C", "A", "B"};  // another order: aligned by name
  h.table.outputs = {"none", "x", "y", "unknown", "z"};
  h.table.counts = {{1, 0, 3, 0, 0}, {0, 4, 0, 0, 2}, {0, 2, 1, 1, 0}};
  const CampaignFusion f = FuseCampaign(c, {1.0, 3.0, 1.0}, {}, &h);
  EXPECT_EQ(f.outputs, (std::vector<std::string>{"none", "x", "y", "unknown", "z"}));
  EXPECT_EQ(f.map_rule, (std::vector<int>{1, 1, 2, 1, 1}));
  EXPECT_NEAR(f.posterior[4][1], 0.3 / 0.5, 1e-15);
  ASSERT_TRUE(f.scored);
  EXPECT_NEAR(f.score_linked_accuracy, 0.15, 1e-15);
  EXPECT_NEAR(f.score_map_accuracy, 0.6, 1e-15);
  EXPECT_NEAR(f.map_accuracy, 0.8 * 5.0 / 6.0, 1e-15);  // in-sample, as without the score
  EXPECT_NE(FormatCampaignFusion(f).find("(held out): linked outputs 15.0 %, MAP posterior 60.0 %"),
            std::string::npos);
  EXPECT_NEAR(CampaignFusionToJson(f)["held_out"]["map_prior_weighted_accuracy"].get<double>(), 0.6,
              1e-15);
  h.table.modes[0] = "D";  // a mode the likelihood campaign never inserted
  EXPECT_THROW((void)FuseCampaign(c, {1.0, 3.0, 1.0}, {}, &h), InputError);
}

TEST(CampaignConfusion, OtherFilesAreInputErrors) {
  const std::string path = WriteTemp("other.json", R"({"kind": "emaphm.validation.rig/1"})");
  try {
    (void)ReadCampaignConfusion(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": kind"), std::string::npos) << e.what();
  }
  const std::string bad = WriteTemp("bad.json", R"({"kind": "emaphm.campaign_summary",
    "confusion": {"rows": ["A"], "columns": ["none", "x"], "counts": [[1]]}})");
  EXPECT_THROW((void)ReadCampaignConfusion(bad), InputError);
  fs::remove(path);
  fs::remove(bad);
}

}  // namespace
}  // namespace emaphm::fusion
