#include "emaphm/twin/transfer.h"

#include <gtest/gtest.h>

#include "emaphm/core/error.h"
#include "emaphm/twin/rig_sim.h"

namespace emaphm::twin {
namespace {

// "Recorded" cycles made by the twin itself (other seeds): the transfer test must then detect and
// isolate the simulated faults it was trained on, and both protocols must see the same cycles.
TEST(Transfer, IsolatesFaultsOfTheTwinTrainedOnTheTwin) {
  RigParams rig = LoadRigParams(EMAPHM_SOURCE_DIR "/examples/twin/cranfield-rig-tuned.yaml");
  rig.step = 2.0e-4;
  std::vector<validation::CycleRecord> records;
  int id = 0;
  for (const char* condition : {"normal", "lackLubrication2", "backlash2"}) {
    const RigParams p = ApplyRigFault(rig, condition);
    for (int run = 1; run <= 3; ++run) {
      for (double load : {196.1, -392.3}) {
        for (int c = 0; c < 5; ++c) {
          auto s = SimulateRigCycle(p, {.load = load, .seed = static_cast<uint64_t>(1000 + ++id),
                                        .run = run, .cycle = id, .condition = condition});
          records.push_back(validation::MakeCycleRecord(s.cycle));
        }
      }
    }
  }
  TransferOptions options;
  options.train_runs = {1, 2};
  options.cycles_per_level = 5;
  validation::ValidationOptions v;
  v.false_alarm_fraction = 0.1;
  const TransferReport r = RunTransferTest(rig, records, options, v);
  EXPECT_EQ(r.simulated_cycles, 2 * 2 * 2 * 5);
  ASSERT_EQ(r.simulated.test_runs, std::vector<int>{3});
  const auto& m = r.simulated.monitors[3];  // rig_model
  EXPECT_EQ(m.name, "rig_model");
  EXPECT_GE(m.detection_rate("lackLubrication2"), 0.9);
  EXPECT_GE(m.detection_rate("backlash2"), 0.9);
  EXPECT_GE(validation::MonitorResult::Accuracy(m.confusion), 0.8);
  // Detection depends on the healthy training cycles only, which both protocols share.
  EXPECT_EQ(r.real.monitors[3].detected, m.detected);
  ASSERT_FALSE(r.signatures.empty());
  for (const auto& row : r.signatures) {
    if (row.feature == "baseline.extension.current.steady" && row.condition == "lackLubrication2") {
      EXPECT_GT(row.simulated_shift, 0.0);
      EXPECT_NEAR(row.simulated_shift, row.real_shift, 0.5 * std::fabs(row.real_shift) + 0.01);
    }
  }
}

TEST(Transfer, NeedsTrainingAndTestRuns) {
  const RigParams rig;
  std::vector<validation::CycleRecord> none;
  EXPECT_THROW((void)RunTransferTest(rig, none, {}, {}), InputError);
}

}  // namespace
}  // namespace emaphm::twin
