#include "emaphm/twin/transfer.h"

#include <gtest/gtest.h>

#include "emaphm/core/error.h"
#include "emaphm/twin/rig_sim.h"

namespace emaphm::twin {
namespace {

// "Recorded" cycles made by the twin itself (other seeds): the transfer test must then detect and
// isolate the simulated faults it was trained on, and both protocols must see the same cycles.
// The twin's backlash2 is the lost preload drag alone (the load keeps the play closed): -0.028 A
// of steady current, which the detectors trained on two runs mostly miss; its signature must
// still be that drag, 47.6 N v / (eta_d V).
TEST(Transfer, IsolatesFaultsOfTheTwinTrainedOnTheTwin) {
  RigParams rig = LoadRigParams(EMAPHM_SOURCE_DIR "/examples/twin/cranfield-rig-tuned.yaml");
  rig.step = 2.0e-4;
  std::vector<validation::CycleRecord> records;
  int id = 0;
  for (const char* condition : {"normal", "lackLubrication2", "backlash2"}) {
    const RigParams p = ApplyRigFault(rig, condition);
    for (int run = 1; run <= 3; ++run) {
      for (double load : {392.3, -392.3}) {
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
  EXPECT_LE(m.detection_rate("backlash2"), 0.5);
  EXPECT_GE(validation::MonitorResult::Accuracy(m.confusion), 0.8);
  // Detection depends on the healthy training cycles only, which both protocols share.
  EXPECT_EQ(r.real.monitors[3].detected, m.detected);
  ASSERT_FALSE(r.signatures.empty());
  const double drag = 47.560 * 0.024 / (rig.drive.efficiency * rig.drive.bus_voltage);
  int backlash_rows = 0;
  for (const auto& row : r.signatures) {
    if (row.feature == "baseline.extension.current.steady" && row.condition == "backlash2" &&
        row.load > 0.0) {
      ++backlash_rows;
      EXPECT_NEAR(row.simulated_shift, -drag, 0.004);
      EXPECT_NEAR(row.real_shift, -drag, 0.01);
    }
    if (row.feature == "baseline.extension.current.steady" && row.condition == "lackLubrication2") {
      EXPECT_GT(row.simulated_shift, 0.0);
      EXPECT_NEAR(row.simulated_shift, row.real_shift, 0.5 * std::fabs(row.real_shift) + 0.01);
    }
  }
  EXPECT_EQ(backlash_rows, 1);
}

TEST(Transfer, NeedsTrainingAndTestRuns) {
  const RigParams rig;
  std::vector<validation::CycleRecord> none;
  EXPECT_THROW((void)RunTransferTest(rig, none, {}, {}), InputError);
}

}  // namespace
}  // namespace emaphm::twin
