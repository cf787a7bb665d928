// Model loading: bad input is reported with file:line:column and key, several problems at once;
// includes; the YAML writer round-trips.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "emaphm/design/analyses.h"
#include "emaphm/design/report_json.h"
#include "emaphm/design/synth.h"
#include "test_util.h"

namespace emaphm::design {
namespace {

using ::testing::AllOf;
using ::testing::Contains;
using testing::ErrorsOf;
using testing::FromYaml;
using ::testing::HasSubstr;

// Line numbers below are 1-based lines of these literals (the first line follows R"().
constexpr const char* kHead =
    "blocks:\n"         // 1
    "  - {id: b}\n"     // 2
    "symptoms:\n"       // 3
    "  - {id: s}\n"     // 4
    "failure_modes:\n"  // 5
    "  - id: m\n"       // 6
    "    block: b\n";   // 7

TEST(ModelErrors, UnknownKeyWithSuggestion) {
  const auto errors = ErrorsOf(std::string(kHead) +
                               "    severty: 2\n"  // 8, key at column 5
                               "    rate: 1\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "bad.yaml:8:5: 'failure_modes[0].severty': unknown key (did you mean 'severity'?)");
}

TEST(ModelErrors, RateMustBePositive) {
  const auto errors = ErrorsOf(std::string(kHead) +
                               "    severity: 2\n"  // 8
                               "    rate: 0\n"      // 9, value at column 11
                               "    symptoms: [s]\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "bad.yaml:9:11: 'failure_modes[0].rate': must be > 0, got 0");
}

TEST(ModelErrors, MissingRate) {
  const auto errors = ErrorsOf(std::string(kHead) + "    severity: 2\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], AllOf(HasSubstr("bad.yaml:6:5:"), HasSubstr("missing failure rate")));
}

TEST(ModelErrors, WrongType) {
  const auto errors = ErrorsOf(std::string(kHead) +
                               "    severity: high\n"  // 8, value at column 15
                               "    rate: 1\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "bad.yaml:8:15: 'failure_modes[0].severity': expected an integer, got 'high'");
}

TEST(ModelErrors, DanglingReferenceNamesThePositionAndSuggests) {
  const auto errors = ErrorsOf(std::string(kHead) +
                               "    severity: 2\n"
                               "    rate: 1\n"
                               "    symptoms: [s, sx]\n");  // 10; 'sx' at column 19
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "bad.yaml:10:19: 'failure_modes[0].symptoms[1]': unknown symptom or effect 'sx' "
            "(did you mean 's'?)");
}

TEST(ModelErrors, WrongKindOfReference) {
  const auto errors = ErrorsOf(std::string(kHead) +
                               "    severity: 2\n"
                               "    rate: 1\n"
                               "    symptoms: [b]\n");  // 10; 'b' at column 16
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0],
            "bad.yaml:10:16: 'failure_modes[0].symptoms[0]': 'b' is a block, "
            "expected a symptom or effect");
}

TEST(ModelErrors, DuplicateIdsAcrossKinds) {
  const auto errors = ErrorsOf(
      "blocks:\n"
      "  - {id: x}\n"  // 2
      "symptoms:\n"
      "  - {id: x}\n");  // 4
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], AllOf(HasSubstr("bad.yaml:4:5:"), HasSubstr("'symptoms[0].id'"),
                               HasSubstr("duplicate id 'x' (already defined as block at "
                                         "bad.yaml:2:5)")));
}

TEST(ModelErrors, CycleInModeCauses) {
  const auto errors = ErrorsOf(
      "blocks: [{id: b}]\n"
      "symptoms: [{id: s}]\n"
      "failure_modes:\n"
      "  - {id: a, block: b, severity: 3, rate: 1, symptoms: [s], causes: [c]}\n"    // 4
      "  - {id: c, block: b, severity: 3, rate: 1, symptoms: [s], causes: [a]}\n");  // 5
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], HasSubstr("cycle in failure-mode causes: "));
  EXPECT_THAT(errors[0], AnyOf(HasSubstr("a -> c -> a"), HasSubstr("c -> a -> c")));
  EXPECT_THAT(errors[0], AnyOf(HasSubstr("bad.yaml:4:69:"), HasSubstr("bad.yaml:5:69:")));
}

TEST(ModelErrors, CycleInBlockHierarchy) {
  const auto errors = ErrorsOf(
      "blocks:\n"
      "  - {id: p, parent: q}\n"
      "  - {id: q, parent: p}\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], HasSubstr("cycle in the block hierarchy"));
  EXPECT_THAT(errors[0], HasSubstr("bad.yaml:2:"));
}

TEST(ModelErrors, PropagationNeedsAConnection) {
  const auto errors = ErrorsOf(
      "blocks: [{id: u}, {id: v}]\n"
      "symptoms:\n"
      "  - {id: s1, block: u, leads_to: [s2]}\n"  // 3; 's2' at column 35
      "  - {id: s2, block: v}\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], HasSubstr("bad.yaml:3:35: 'symptoms[0].leads_to[0]': 's1' on block 'u' "
                                   "leads to 's2' on block 'v', but no connection joins them"));
  // With the connection (or one between their descendants) it is fine.
  EXPECT_TRUE(ErrorsOf("blocks: [{id: u}, {id: v}, {id: v.x, parent: v}]\n"
                       "connections: [{from: u, to: v.x}]\n"
                       "symptoms:\n"
                       "  - {id: s1, block: u, leads_to: [s2]}\n"
                       "  - {id: s2, block: v}\n")
                  .empty());
}

TEST(ModelErrors, SeveralProblemsAreCollected) {
  const auto errors = ErrorsOf(
      "blocks: [{id: b}]\n"
      "symptoms: [{id: s}]\n"
      "failure_modes:\n"
      "  - {id: m1, block: b, severity: 5, rate: 1}\n"        // 4: severity out of range
      "  - {id: m2, block: nowhere, severity: 2, rate: 1}\n"  // 5: unknown block
      "  - {id: m3, block: b, severity: 2, rate: -3}\n"       // 6: rate <= 0
      "sensors:\n"
      "  - {id: t, observes: [s], cost: 10, colour: red}\n");  // 8: unknown key
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_THAT(errors, Contains(HasSubstr("bad.yaml:4:")));
  EXPECT_THAT(errors, Contains(HasSubstr("bad.yaml:5:")));
  EXPECT_THAT(errors, Contains(HasSubstr("bad.yaml:6:")));
  EXPECT_THAT(errors, Contains(AllOf(HasSubstr("bad.yaml:8:"), HasSubstr("unknown key"))));
}

TEST(ModelErrors, BadDefinitionIsNotReportedAgainAsDanglingReference) {
  const auto errors = ErrorsOf(
      "blocks: [{id: b}]\n"
      "symptoms: [{id: s}]\n"
      "failure_modes:\n"
      "  - {id: m1, block: b, severity: 2, rate: 0, symptoms: [s]}\n"
      "  - {id: m2, block: b, severity: 2, rate: 1, symptoms: [s], causes: [m1]}\n");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0], HasSubstr("bad.yaml:4:"));
}

TEST(ModelErrors, ThrowingLoadReportsTheFirstProblem) {
  const std::string dir = ::testing::TempDir() + "/design_model_test";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/bad.yaml";
  std::ofstream(path) << "blocks: [{id: b, lru: maybe}]\n";
  try {
    (void)LoadAndCompile(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(path + ":1:23: 'blocks[0].lru': expected true "
                                                        "or false, got 'maybe'"));
  }
}

TEST(ModelIncludes, EntitiesFromIncludedFilesAndErrorsNameThatFile) {
  const std::string dir = ::testing::TempDir() + "/design_include_test";
  std::filesystem::create_directories(dir + "/sub");
  std::ofstream(dir + "/root.yaml")
      << "include: [sub/phm.yaml]\n"
         "blocks: [{id: b}]\n"
         "symptoms: [{id: s}]\n"
         "failure_modes:\n"
         "  - {id: m, block: b, severity: 2, rate: 1, symptoms: [s]}\n";
  std::ofstream(dir + "/sub/phm.yaml") << "sensors:\n"
                                          "  - {id: t, observes: [s]}\n";
  const CompiledModel m = LoadAndCompile(dir + "/root.yaml");
  EXPECT_EQ(m.num_sensors, 1);
  ASSERT_EQ(m.model.files.size(), 2u);
  // A dangling id in the included file is reported there.
  std::ofstream(dir + "/sub/phm.yaml") << "sensors:\n"
                                          "  - {id: t, observes: [nothing]}\n";
  try {
    (void)LoadAndCompile(dir + "/root.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("sub/phm.yaml:2:24: 'sensors[0].observes[0]'"));
  }
  // An include cycle is an error, not a hang.
  std::ofstream(dir + "/sub/phm.yaml") << "include: [../root.yaml]\n";
  try {
    (void)LoadAndCompile(dir + "/root.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("include cycle"));
  }
}

TEST(ModelYaml, WriterRoundTripsASyntheticModel) {
  SynthOptions so;
  so.failure_modes = 300;
  so.blocks = 60;
  so.sensors = 9;
  so.algorithms = 6;
  so.causal_links = 1500;
  so.seed = 5;
  const Model model = SynthesizeModel(so);
  const std::string text = ModelToYaml(model);
  const CompiledModel a = CompileOrThrow(model);
  const CompiledModel b = FromYaml(text, "<synth>");
  DesignReport ra, rb;
  ra.criticality = AnalyzeCriticality(a, CriticalityOptions{});
  rb.criticality = AnalyzeCriticality(b, CriticalityOptions{});
  ra.diagnosability = AnalyzeDiagnosability(a, DiagnosabilityOptions{});
  rb.diagnosability = AnalyzeDiagnosability(b, DiagnosabilityOptions{});
  EXPECT_EQ(ToJson(a, ra).dump(), ToJson(b, rb).dump());
  // Deterministic in the seed; another seed gives another model.
  EXPECT_EQ(text, ModelToYaml(SynthesizeModel(so)));
  so.seed = 6;
  EXPECT_NE(text, ModelToYaml(SynthesizeModel(so)));
  EXPECT_EQ(a.causal_out.cols.size(), 1500u);
}

}  // namespace
}  // namespace emaphm::design
