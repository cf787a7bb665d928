// The rig validation's options, monitors and labels: option checks tolerate a null error
// pointer, monitor descriptions count the configured features, Cranfield labels parse and sort
// by fault type and stage, and the protocol on synthetic cycles detects a shifted feature.
#include "emaphm/validation/rig_validation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/validation/cranfield_labels.h"
#include "emaphm/validation/rig_report.h"
#include "emaphm/validation/validation_json.h"

namespace emaphm::validation {
namespace {

TEST(ValidationOptions, IsValidAcceptsANullErrorPointer) {
  ValidationOptions o;
  EXPECT_TRUE(o.IsValid(nullptr));
  o.false_alarm_fraction = 0.7;
  EXPECT_FALSE(o.IsValid(nullptr));
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("false_alarm_fraction"), std::string::npos);
  o = ValidationOptions{};
  o.mahalanobis_shrinkage = 0.0;
  EXPECT_FALSE(o.IsValid(nullptr));
  o = ValidationOptions{};
  o.features.smoothing_window = 4;
  EXPECT_FALSE(o.IsValid(nullptr));
  o = ValidationOptions{};
  o.pca.explained_variance = 1.5;
  EXPECT_FALSE(o.IsValid(nullptr));
  o = ValidationOptions{};
  o.classifier.shrinkage = 2.0;
  EXPECT_FALSE(o.IsValid(nullptr));
  SegmentationOptions s;
  s.speed_fraction = 1.5;
  EXPECT_FALSE(s.IsValid(nullptr));
}

// Feature counts (features.h): baseline 2 movements x 2 signals x 5 = 20; profile
// 2 x 2 x (bins + 1) + 4 dwell = 40 with 8 bins, 24 with 4; model 20. So all = 80 or 64.
TEST(RigMonitors, DescriptionsCountTheConfiguredFeatures) {
  ValidationOptions o;
  std::vector<MonitorInfo> m = RigMonitors(o);
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[5].description,
            "feature-level fusion: rig-model estimates and 4 data-driven ripple features, "
            "load-conditioned Mahalanobis");
  EXPECT_EQ(m[6].name, "fused_adaptive");
  EXPECT_EQ(m[0].name, "baseline_T2");
  EXPECT_EQ(m[0].description, "published baseline: PCA on 20 features, Hotelling T^2");
  EXPECT_EQ(m[4].name, "conditioned_pca");
  EXPECT_EQ(m[4].description, "load-conditioned PCA on all 80 features, T^2 or Q");
  o.features.profile_bins = 4;
  ASSERT_EQ(CycleFeatureNames(o.features).size(), 64u);
  m = RigMonitors(o);
  EXPECT_EQ(m[1].description, "published baseline: PCA on 20 features, Q (SPE)");
  EXPECT_EQ(m[4].description, "load-conditioned PCA on all 64 features, T^2 or Q");
}

TEST(CranfieldLabels, ParseAndOrder) {
  RigFault f{};
  int stage = -1;
  EXPECT_TRUE(ParseRigCondition("normal", &f, &stage));
  EXPECT_EQ(f, RigFault::kNone);
  EXPECT_EQ(stage, 0);
  EXPECT_TRUE(ParseRigCondition("lackLubrication2", &f, &stage));
  EXPECT_EQ(f, RigFault::kLubrication);
  EXPECT_EQ(stage, 2);
  EXPECT_TRUE(ParseRigCondition("spalling12", &f, &stage));
  EXPECT_EQ(f, RigFault::kSpalling);
  EXPECT_EQ(stage, 12);
  for (const char* bad : {"spalling", "spalling0", "spalling123", "backlash1x", "Normal"}) {
    EXPECT_FALSE(ParseRigCondition(bad, &f, &stage)) << bad;
  }
  std::vector<std::string> labels = {"spalling2", "backlash1", "spalling10", "lackLubrication1"};
  std::sort(labels.begin(), labels.end(), RigConditionLess);
  EXPECT_EQ(labels,
            (std::vector<std::string>{"lackLubrication1", "backlash1", "spalling2", "spalling10"}));
  EXPECT_STREQ(EnumName(RigFault::kBacklash), "backlash");
  EXPECT_EQ(RigConditionChoices(), "normal, lackLubrication<N>, backlash<N> or spalling<N>");
}

// Synthetic cycles for runs 1-4: `per_run` cycles each at alternating +-20 kgf, the first
// `healthy` of them normal, the rest `condition` (spalling at `stage`) with feature `shifted`
// raised by 6 standard normal units; every feature otherwise standard normal.
struct SyntheticLayout {
  const char* stream;
  std::uint64_t seed;
  int per_run;
  int healthy;
  const char* condition;
  int stage;
  std::size_t shifted;
  bool with_source;
};

std::vector<CycleRecord> SyntheticRecords(const SyntheticLayout& l) {
  const std::size_t d = CycleFeatureNames().size();
  RandomStream rs(l.seed, l.stream);
  std::vector<CycleRecord> records;
  for (int run = 1; run <= 4; ++run) {
    for (int k = 0; k < l.per_run; ++k) {
      CycleRecord r;
      const bool healthy = k < l.healthy;
      r.condition = healthy ? "normal" : l.condition;
      r.fault = healthy ? RigFault::kNone : RigFault::kSpalling;
      r.stage = healthy ? 0 : l.stage;
      r.run = run;
      r.cycle = k;
      if (l.with_source) r.source = r.condition + ".csv";
      r.load = 9.80665 * (k % 2 == 0 ? 20.0 : -20.0);
      for (std::size_t j = 0; j < d; ++j) r.features.push_back(rs.Normal());
      if (!healthy) r.features[l.shifted] += 6.0;
      records.push_back(r);
    }
  }
  return records;
}

// Synthetic records: 4 runs x 50 healthy cycles with independent standard-normal features, and
// 4 runs x 10 cycles of "spalling4" whose first baseline feature is shifted by 6 sigma. At a
// 10 % target the baseline monitors (PCA on the 20 baseline features) must flag nearly all fault
// cycles, the rig-model monitor (which does not see that feature) few. The fused T^2-or-Q
// monitor's held-out false-alarm fraction on 200 healthy cycles has a binomial sd of 2.1 % around
// the target, plus the KDE quantile's error on 150 statistics per fold. (T^2 and Q alone are
// biased in opposite directions here: with 150 cycles of 20 independent features the sample
// eigenvalues spread, so the retained components over- and the residual ones under-state the
// variance on new cycles.)
TEST(RunRigValidation, DetectsAShiftedFeatureOnSyntheticRecords) {
  const std::vector<CycleRecord> records =
      SyntheticRecords({"records", 3, 60, 50, "spalling4", 4, 0, false});
  const ValidationReport rep = RunRigValidation(records, {});
  EXPECT_EQ(rep.mode, "leave-one-run-out");
  EXPECT_EQ(rep.folds, 4);
  const MonitorResult& t2 = rep.monitors[0];
  const MonitorResult& t2q = rep.monitors[2];
  ASSERT_EQ(t2q.name, "baseline_T2_Q");
  EXPECT_EQ(t2.healthy_cycles, 200);
  EXPECT_NEAR(t2q.false_alarm_fraction(), 0.10, 0.05);
  EXPECT_GE(t2q.detection_rate("spalling4"), 0.95);
  EXPECT_GE(t2.detection_rate("spalling4"), 0.9);
  EXPECT_LE(rep.monitors[3].detection_rate("spalling4"), 0.3);
  const nlohmann::json j = ValidationReportToJson(rep);
  EXPECT_EQ(j["detectors"]["baseline_T2"]["healthy_cycles"], 200);
  EXPECT_EQ(j["detectors"]["baseline_T2"]["isolation_confusion"]["classes"][2], "spalling");
  EXPECT_NE(FormatValidationReport(rep).find("detected spalling4"), std::string::npos);
  // The stage-transfer rows are explained under the table (issue 18).
  EXPECT_NE(FormatValidationReport(rep).find("stage low->high BA: balanced accuracy"),
            std::string::npos);
  const std::string csv = FormatFeatureTable(records, {}, FeatureOptions{});
  EXPECT_EQ(csv.substr(0, csv.find(',', 4)), "set,source");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 240);
}

// The feature-level fusion sees the data-driven ripple features that the rig model does not:
// a 6-sigma rise of the extension current ripple is found by fused (and fused_adaptive, whose
// reference never learns a cycle that alarms) and hardly by rig_model. Same synthetic layout
// as above, with 8 fault cycles per run.
TEST(RunRigValidation, FusedSeesTheRippleFeature) {
  const std::vector<std::string> names = CycleFeatureNames();
  const std::size_t ripple = std::size_t(
      std::find(names.begin(), names.end(), "profile.extension.current.ripple") - names.begin());
  ASSERT_LT(ripple, names.size());
  const std::vector<CycleRecord> records =
      SyntheticRecords({"fusion_records", 5, 48, 40, "spalling8", 8, ripple, true});
  const ValidationReport rep = RunRigValidation(records, {});
  ASSERT_EQ(rep.monitors[5].name, "fused");
  EXPECT_GE(rep.monitors[5].detection_rate("spalling8"), 0.9);
  EXPECT_GE(rep.monitors[6].detection_rate("spalling8"), 0.9);
  EXPECT_LE(rep.monitors[3].detection_rate("spalling8"), 0.3);
}

TEST(ParseRunList, RangesAndListsAndErrors) {
  EXPECT_EQ(ParseRunList("1-4", "--train-runs"), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(ParseRunList("7,1,3-4,3", "--x"), (std::vector<int>{1, 3, 4, 7}));
  EXPECT_EQ(ParseRunList("5", "--x"), (std::vector<int>{5}));
  for (const char* bad : {"", "1-", "a", "4-2", "1,,2", "1-3-5", "-2"}) {
    try {
      (void)ParseRunList(bad, "--test-runs");
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("option --test-runs"), std::string::npos) << e.what();
    }
  }
  std::vector<CycleRecord> r(3);
  r[0].run = 1;
  r[1].run = 5;
  r[2].run = 2;
  const std::vector<CycleRecord> s = SelectRuns(r, {2, 5});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].run, 5);
  EXPECT_EQ(s[1].run, 2);
}

}  // namespace
}  // namespace emaphm::validation
