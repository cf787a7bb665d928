// Diagnosability (signatures, ambiguity groups, isolation fractions, split suggestions) and
// reachability on hand-worked models, plus property tests on synthetic models.
#include <gtest/gtest.h>

#include <algorithm>

#include "emaphm/core/random.h"
#include "emaphm/design/analyses.h"
#include "emaphm/design/synth.h"
#include "test_util.h"

namespace emaphm::design {
namespace {

using testing::FromYaml;
using testing::ModeIndex;
using testing::TestIndex;

// Five modes, four observed symptoms, three sensors and one algorithm:
//   m1 -> s1, s5     m2 -> s1        m3 -> s2        m4 -> s2, s3       m5 -> s4
//   t1 sees s1, t2 sees s2, t3 sees s3, nothing sees s4 or s5; a1 uses t1 (no detects: it sees
//   what t1 sees).
// Signatures: m1 {t1,a1}, m2 {t1,a1}, m3 {t2}, m4 {t2,t3}, m5 {}.
// Known answer: ambiguity groups {m1,m2}, {m3}, {m4}; m5 undetected.
// m1 and m2 sit in different LRUs (L1, L2); m3, m4 in L3.
// Rates 1, 2, 3, 4, 10 per 1e6 h (total 20).
constexpr const char* kAmbiguity = R"(
blocks:
  - {id: L1, lru: true}
  - {id: L2, lru: true}
  - {id: L3, lru: true}
  - {id: L3.part, parent: L3}
failure_modes:
  - {id: m1, block: L1, severity: 3, rate: 1, symptoms: [s1, s5]}
  - {id: m2, block: L2, severity: 3, rate: 2, symptoms: [s1]}
  - {id: m3, block: L3.part, severity: 3, rate: 3, symptoms: [s2]}
  - {id: m4, block: L3, severity: 3, rate: 4, symptoms: [s2, s3]}
  - {id: m5, block: L3, severity: 3, rate: 10, symptoms: [s4]}
symptoms: [{id: s1}, {id: s2}, {id: s3}, {id: s4}, {id: s5}]
sensors:
  - {id: t1, observes: [s1]}
  - {id: t2, observes: [s2]}
  - {id: t3, observes: [s3]}
algorithms:
  - {id: a1, type: diagnostic, sensors: [t1]}
)";

TEST(Diagnosability, KnownAmbiguityGroups) {
  const CompiledModel m = FromYaml(kAmbiguity);
  const DiagnosabilityResult d = AnalyzeDiagnosability(m, DiagnosabilityOptions{});
  EXPECT_EQ(d.tests_used, 4);
  const int32_t m1 = ModeIndex(m, "m1"), m2 = ModeIndex(m, "m2"), m3 = ModeIndex(m, "m3"),
                m4 = ModeIndex(m, "m4"), m5 = ModeIndex(m, "m5");
  ASSERT_EQ(d.groups.size(), 3u);
  EXPECT_EQ(d.mode_group[m1], d.mode_group[m2]);
  EXPECT_NE(d.mode_group[m3], d.mode_group[m4]);
  EXPECT_EQ(d.mode_group[m5], -1);
  ASSERT_EQ(d.undetected.size(), 1u);
  EXPECT_EQ(d.undetected[0], m5);
  const AmbiguityGroup& g12 = d.groups[d.mode_group[m1]];
  EXPECT_EQ(g12.modes, (std::vector<int32_t>{m1, m2}));
  EXPECT_EQ(g12.tests, (std::vector<int32_t>{TestIndex(m, "t1"), TestIndex(m, "a1")}));
  EXPECT_EQ(g12.lru_count, 2);
  EXPECT_EQ(d.groups[d.mode_group[m4]].tests,
            (std::vector<int32_t>{TestIndex(m, "t2"), TestIndex(m, "t3")}));
  // Fractions: detection 4/5; isolation to 1 mode {m3, m4} = 2/5; to <= 2 modes 4/5;
  // to 1 LRU {m3, m4} = 2/5, to <= 2 LRUs 4/5.
  EXPECT_DOUBLE_EQ(d.detection, 0.8);
  EXPECT_DOUBLE_EQ(d.isolation_mode[0], 0.4);
  EXPECT_DOUBLE_EQ(d.isolation_mode[1], 0.8);
  EXPECT_DOUBLE_EQ(d.isolation_mode[2], 0.8);
  EXPECT_DOUBLE_EQ(d.isolation_lru[0], 0.4);
  EXPECT_DOUBLE_EQ(d.isolation_lru[1], 0.8);
  // Rate-weighted: detection (1+2+3+4)/20 = 0.5; isolation to 1 mode (3+4)/20 = 0.35.
  EXPECT_NEAR(d.detection_weighted, 0.5, 1e-15);
  EXPECT_NEAR(d.isolation_mode_weighted[0], 0.35, 1e-15);
  EXPECT_NEAR(d.isolation_mode_weighted[1], 0.5, 1e-15);
  // Expected detection with pd = 1 everywhere equals the deterministic one.
  EXPECT_NEAR(d.detection_expected_weighted, 0.5, 1e-15);
  // Split of {m1, m2}: only m1 reaches s5, so a sensor on s5 separates 1 from 1 (a symptom is
  // preferred to a direct test on the failure mode m1, which would split it as well).
  EXPECT_EQ(g12.split_node, m.symptom_node(4));
  EXPECT_EQ(g12.split_count, 1);
}

TEST(Diagnosability, AddingTheSuggestedTestSplitsTheGroup) {
  std::string text = kAmbiguity;
  text += "  - {id: a2, type: bit, detects: [s5]}\n";
  const CompiledModel m = FromYaml(text);
  const DiagnosabilityResult d = AnalyzeDiagnosability(m, DiagnosabilityOptions{});
  EXPECT_NE(d.mode_group[ModeIndex(m, "m1")], d.mode_group[ModeIndex(m, "m2")]);
  EXPECT_DOUBLE_EQ(d.isolation_mode[0], 0.8);
}

TEST(Diagnosability, SignaturesFollowPropagationAndModeCauses) {
  // a causes b; b -> s1 -> e1 -> e2 (observed by t); e2 <-> e3 form a cycle (allowed among
  // symptoms/effects). a's own events: s0 only, seen by nothing.
  const CompiledModel m = FromYaml(R"(
blocks: [{id: k}]
failure_modes:
  - {id: a, block: k, severity: 3, rate: 1, causes: [b], symptoms: [s0]}
  - {id: b, block: k, severity: 3, rate: 1, symptoms: [s1]}
symptoms: [{id: s0}, {id: s1, leads_to: [e1]}]
effects:
  - {id: e1, leads_to: [e2]}
  - {id: e2, leads_to: [e3]}
  - {id: e3, leads_to: [e2]}
sensors: [{id: t, observes: [e3]}]
)");
  const Signatures s = ComputeSignatures(m);
  const int32_t a = ModeIndex(m, "a"), b = ModeIndex(m, "b");
  EXPECT_TRUE(s.local.test(b, 0));   // b -> s1 -> e1 -> e2 -> e3 (t)
  EXPECT_FALSE(s.local.test(a, 0));  // a's own events do not reach t
  EXPECT_TRUE(s.full.test(a, 0));    // ... but a causes b
}

TEST(Diagnosability, AlgorithmNeedsAllItsSensors) {
  const CompiledModel m = FromYaml(kAmbiguity);
  DiagnosabilityOptions o;
  o.fitted.assign(m.num_tests(), 1);
  o.fitted[TestIndex(m, "t1")] = 0;  // a1 cannot run without t1
  const DiagnosabilityResult d = AnalyzeDiagnosability(m, o);
  EXPECT_EQ(d.tests_used, 2);
  EXPECT_EQ(d.mode_group[ModeIndex(m, "m1")], -1);
  o.sensors_as_tests = false;  // only algorithms are tests; a1 is out too
  o.fitted.clear();
  const DiagnosabilityResult d2 = AnalyzeDiagnosability(m, o);
  EXPECT_EQ(d2.tests_used, 1);
  EXPECT_DOUBLE_EQ(d2.detection, 0.4);  // m1, m2 through a1
}

TEST(Reachability, UpstreamAndDownstreamOfAMode) {
  const CompiledModel m = FromYaml(R"(
blocks: [{id: k, lru: true}, {id: j, lru: true}]
connections: [{from: k, to: j, type: mechanical}]
failure_modes:
  - {id: lube_loss, block: k, severity: 3, rate: 1, causes: [wear], symptoms: [s_lube]}
  - {id: wear, block: k, severity: 2, rate: 1, causes: [jam], symptoms: [s_friction]}
  - {id: jam, block: k, severity: 1, rate: 1, symptoms: [e_jam]}
  - {id: other, block: j, severity: 3, rate: 1, symptoms: [s_other]}
symptoms:
  - {id: s_lube, block: k}
  - {id: s_friction, block: k, leads_to: [e_slow]}
  - {id: s_other, block: j}
effects:
  - {id: e_slow, block: j, level: next_higher}
  - {id: e_jam, block: k, level: end}
sensors:
  - {id: t_oil, observes: [s_lube]}
  - {id: t_current, observes: [s_friction]}
  - {id: t_other, observes: [s_other]}
algorithms:
  - {id: p_friction, type: prognostic, sensors: [t_current], detects: [s_friction], lead_time_h: 50}
  - {id: bit_jam, type: bit, detects: [jam]}
maintenance:
  - {id: relube, addresses: [lube_loss]}
  - {id: replace_k, lrus: [k]}
)");
  const ReachabilityResult r = AnalyzeReachability(m, {"wear"});
  EXPECT_EQ(r.target_kind, EntityKind::kFailureMode);
  auto ids = [&](const auto& list, const std::vector<int32_t>& idx) {
    std::vector<std::string> out;
    for (int32_t i : idx) out.push_back(list[i].id);
    return out;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(ids(m.model.failure_modes, r.upstream.modes), V{"lube_loss"});
  // The cause's own symptom and its sensor are upstream diagnostic opportunities.
  EXPECT_EQ(ids(m.model.symptoms, r.upstream.symptoms), V{"s_lube"});
  EXPECT_EQ(ids(m.model.sensors, r.upstream.sensors), V{"t_oil"});
  EXPECT_EQ(ids(m.model.maintenance, r.upstream.tasks), (V{"relube", "replace_k"}));
  EXPECT_EQ(ids(m.model.failure_modes, r.downstream.modes), V{"jam"});
  EXPECT_EQ(ids(m.model.symptoms, r.downstream.symptoms), V{"s_friction"});
  EXPECT_EQ(ids(m.model.effects, r.downstream.effects), (V{"e_jam", "e_slow"}));
  EXPECT_EQ(ids(m.model.sensors, r.downstream.sensors), V{"t_current"});
  EXPECT_EQ(ids(m.model.algorithms, r.downstream.algorithms), (V{"bit_jam", "p_friction"}));
  // Upstream of a symptom: the modes that cause it.
  const ReachabilityResult s = AnalyzeReachability(m, {"s_friction"});
  EXPECT_EQ(ids(m.model.failure_modes, s.upstream.modes), (V{"lube_loss", "wear"}));
  EXPECT_EQ(ids(m.model.effects, s.downstream.effects), V{"e_slow"});
  // A block: its modes and events are the target; 'other' on j is not linked to k's modes.
  const ReachabilityResult b = AnalyzeReachability(m, {"k"});
  EXPECT_EQ(ids(m.model.failure_modes, b.at_target.modes), (V{"jam", "lube_loss", "wear"}));
  EXPECT_EQ(ids(m.model.effects, b.downstream.effects), V{"e_slow"});
  EXPECT_THROW((void)AnalyzeReachability(m, {"nope"}), InputError);
  EXPECT_THROW((void)AnalyzeReachability(m, {"t_oil"}), InputError);
}

// --- properties on synthetic models ----------------------------------------------------------

CompiledModel Synth(int32_t modes, uint64_t seed) {
  SynthOptions o;
  o.failure_modes = modes;
  o.blocks = std::max(2, modes / 5);
  o.sensors = std::max(1, modes / 30);
  o.algorithms = std::max(1, modes / 50);
  o.causal_links = 5 * modes;
  o.seed = seed;
  return CompileOrThrow(SynthesizeModel(o));
}

TEST(DiagnosabilityProperties, FractionsLieInUnitIntervalAndAreOrdered) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const CompiledModel m = Synth(400, seed);
    const DiagnosabilityResult d = AnalyzeDiagnosability(m, DiagnosabilityOptions{});
    for (double x : {d.detection, d.detection_weighted, d.detection_expected_weighted}) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0 + 1e-12);
    }
    for (int k = 0; k < 3; ++k) {
      for (double x : {d.isolation_mode[k], d.isolation_mode_weighted[k], d.isolation_lru[k],
                       d.isolation_lru_weighted[k]}) {
        EXPECT_GE(x, 0.0);
        EXPECT_LE(x, 1.0 + 1e-12);
      }
      // isolation <= detection; to <= k+1 is monotone in k; LRU level >= mode level.
      EXPECT_LE(d.isolation_mode[k], d.detection + 1e-12);
      EXPECT_LE(d.isolation_lru[k], d.detection + 1e-12);
      EXPECT_GE(d.isolation_lru[k] + 1e-12, d.isolation_mode[k]);
      if (k > 0) {
        EXPECT_GE(d.isolation_mode[k] + 1e-12, d.isolation_mode[k - 1]);
      }
    }
    EXPECT_LE(d.detection_expected_weighted, d.detection_weighted + 1e-12);
    // Every suggested split really separates the group.
    for (const AmbiguityGroup& g : d.groups) {
      if (g.split_node >= 0) {
        EXPECT_GT(g.split_count, 0);
        EXPECT_LT(g.split_count, static_cast<int32_t>(g.modes.size()));
      }
    }
  }
}

TEST(DiagnosabilityProperties, AddingASensorNeverReducesDetectionOrIsolation) {
  const CompiledModel m = Synth(500, 7);
  RandomStream rng(7, "design.test.fitted");
  for (int trial = 0; trial < 20; ++trial) {
    DiagnosabilityOptions o;
    o.suggest_splits = false;
    o.fitted.assign(m.num_tests(), 0);
    for (auto& f : o.fitted) f = rng.Uniform() < 0.5 ? 1 : 0;
    const DiagnosabilityResult before = AnalyzeDiagnosability(m, o);
    // Fit one more sensor.
    int32_t s = static_cast<int32_t>(rng.Uniform() * m.num_sensors);
    while (o.fitted[s]) s = (s + 1) % m.num_sensors;
    o.fitted[s] = 1;
    const DiagnosabilityResult after = AnalyzeDiagnosability(m, o);
    EXPECT_GE(after.detection, before.detection);
    EXPECT_GE(after.detection_weighted + 1e-12, before.detection_weighted);
    EXPECT_GE(after.detection_expected_weighted + 1e-12, before.detection_expected_weighted);
    // More tests refine the partition, so no group grows: isolation to <= k never drops.
    for (int k = 0; k < 3; ++k) EXPECT_GE(after.isolation_mode[k], before.isolation_mode[k]);
  }
}

}  // namespace
}  // namespace emaphm::design
