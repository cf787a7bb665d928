// Reliability of failure modes and fault paths, worked by hand (exponential and Weibull).
#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/design/analyses.h"
#include "test_util.h"

namespace emaphm::design {
namespace {

using testing::FromYaml;
using testing::ModeIndex;

// x (exponential, lambda 100/1e6 h)  causes  y (Weibull k 2, eta 1e4 h, alpha 0.5)
//   causes z (exponential 50/1e6 h, alpha 0.4); x also causes v (exponential 20/1e6 h).
// w (exponential 10/1e6 h) stands alone on another block.
constexpr const char* kPaths = R"(
blocks: [{id: a_block}, {id: z_block}]
failure_modes:
  - {id: x, block: z_block, severity: 3, rate: 100, causes: [y, v], symptoms: [s]}
  - {id: y, block: z_block, severity: 3, weibull: {shape: 2, scale_h: 10000}, mode_ratio: 0.5,
     causes: [z], symptoms: [s]}
  - {id: z, block: z_block, severity: 2, rate: 50, mode_ratio: 0.4, symptoms: [s]}
  - {id: v, block: z_block, severity: 3, rate: 20, symptoms: [s]}
  - {id: w, block: a_block, severity: 4, rate: 10, symptoms: [s]}
sensors:
  - {id: t1, observes: [s], rate: 30}
  - {id: t2, observes: [s], rate: 20}
symptoms: [{id: s}]
)";

TEST(Reliability, ModesExponentialAndWeibull) {
  const CompiledModel m = FromYaml(kPaths);
  ReliabilityOptions o;
  o.times_h = {0.0, 1000.0, 5000.0};
  const ReliabilityResult r = AnalyzeReliability(m, o);
  const int32_t x = ModeIndex(m, "x"), y = ModeIndex(m, "y"), z = ModeIndex(m, "z");
  // R_x(t) = exp(-100e-6 t): 1000 h -> e^-0.1, 5000 h -> e^-0.5.
  EXPECT_DOUBLE_EQ(r.mode(x, 0), 1.0);
  EXPECT_NEAR(r.mode(x, 1), std::exp(-0.1), 1e-15);
  EXPECT_NEAR(r.mode(x, 2), std::exp(-0.5), 1e-15);
  // R_y(t) = exp(-alpha (t/eta)^k) = exp(-0.5 (t/1e4)^2): 1000 h -> e^-0.005, 5000 h -> e^-0.125.
  EXPECT_NEAR(r.mode(y, 1), std::exp(-0.005), 1e-15);
  EXPECT_NEAR(r.mode(y, 2), std::exp(-0.125), 1e-15);
  // R_z(t) = exp(-0.4 * 50e-6 t): 1000 h -> e^-0.02.
  EXPECT_NEAR(r.mode(z, 1), std::exp(-0.02), 1e-15);
  // System (series of all five modes) at 1000 h: H = 0.1 + 0.005 + 0.02 + 0.02 + 0.01 = 0.155.
  EXPECT_NEAR(r.system[1], std::exp(-0.155), 1e-14);
  // PHM sensors: (30 + 20) per 1e6 h -> at 5000 h exp(-0.25).
  EXPECT_NEAR(r.sensors[2], std::exp(-0.25), 1e-14);
}

TEST(Reliability, FaultPathsInSeriesGroupedByRootBlock) {
  const CompiledModel m = FromYaml(kPaths);
  ReliabilityOptions o;
  o.times_h = {0.0, 1000.0, 5000.0};
  const ReliabilityResult r = AnalyzeReliability(m, o);
  // Maximal chains: w (root on a_block), x>v and x>y>z (root on z_block). a_block sorts first.
  ASSERT_EQ(r.total_paths, 3u);
  ASSERT_EQ(r.paths.size(), 3u);
  EXPECT_FALSE(r.paths_truncated);
  EXPECT_EQ(m.model.blocks[r.paths[0].root_block].id, "a_block");
  ASSERT_EQ(r.paths[0].modes.size(), 1u);
  EXPECT_EQ(m.node_id(r.paths[0].modes[0]), "w");
  // Children are visited in id order (v < y): x>v then x>y>z.
  ASSERT_EQ(r.paths[1].modes.size(), 2u);
  EXPECT_EQ(m.node_id(r.paths[1].modes[1]), "v");
  ASSERT_EQ(r.paths[2].modes.size(), 3u);
  EXPECT_EQ(m.node_id(r.paths[2].modes[2]), "z");
  // R_path = product of the modes on the path:
  //   x>y>z at 1000 h: exp(-(0.1 + 0.005 + 0.02)) = exp(-0.125) = 0.882497
  //            5000 h: exp(-(0.5 + 0.125 + 0.1)) = exp(-0.725) = 0.484325
  //   x>v   at 5000 h: exp(-(0.5 + 0.1))
  EXPECT_NEAR(r.paths[2].reliability[1], std::exp(-0.125), 1e-14);
  EXPECT_NEAR(r.paths[2].reliability[2], std::exp(-0.725), 1e-14);
  EXPECT_NEAR(r.paths[2].reliability[2], 0.484325, 1e-6);
  EXPECT_NEAR(r.paths[1].reliability[2], std::exp(-0.6), 1e-14);
  // A path is never more reliable than any of its modes.
  for (const FaultPath& p : r.paths) {
    for (int32_t i : p.modes) {
      for (std::size_t k = 0; k < o.times_h.size(); ++k) EXPECT_LE(p.reliability[k], r.mode(i, k));
    }
  }
}

TEST(Reliability, PathEnumerationIsCappedButCounted) {
  const CompiledModel m = FromYaml(kPaths);
  ReliabilityOptions o;
  o.times_h = {0.0, 100.0};
  o.max_paths = 1;
  const ReliabilityResult r = AnalyzeReliability(m, o);
  EXPECT_EQ(r.total_paths, 3u);
  EXPECT_EQ(r.paths.size(), 1u);
  EXPECT_TRUE(r.paths_truncated);
}

TEST(Reliability, DiamondCountsEveryChain) {
  // a -> b -> d, a -> c -> d: two maximal chains a>b>d and a>c>d.
  const CompiledModel m = FromYaml(R"(
blocks: [{id: k}]
failure_modes:
  - {id: a, block: k, severity: 3, rate: 1, causes: [b, c], symptoms: [s]}
  - {id: b, block: k, severity: 3, rate: 1, causes: [d], symptoms: [s]}
  - {id: c, block: k, severity: 3, rate: 1, causes: [d], symptoms: [s]}
  - {id: d, block: k, severity: 3, rate: 1, symptoms: [s]}
symptoms: [{id: s}]
)");
  const ReliabilityResult r =
      AnalyzeReliability(m, ReliabilityOptions::FromModel(m.model.settings));
  EXPECT_EQ(r.total_paths, 2u);
  ASSERT_EQ(r.paths.size(), 2u);
  // Default grid: 0 .. 50,000 h in 10 steps; each chain holds three modes of 1e-6 /h.
  EXPECT_EQ(r.times_h.size(), 11u);
  EXPECT_NEAR(r.paths[0].reliability.back(), std::exp(-3e-6 * 50000.0), 1e-14);
}

TEST(Reliability, OptionsValidation) {
  std::string error;
  ReliabilityOptions o;
  EXPECT_FALSE(o.IsValid(&error));
  o.times_h = {0, 10, 10};
  EXPECT_FALSE(o.IsValid(&error));
  o.times_h = {0, 10, 20};
  EXPECT_TRUE(o.IsValid(&error));
}

}  // namespace
}  // namespace emaphm::design
