#include "emaphm/twin/tuning.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "emaphm/core/error.h"
#include "emaphm/twin/rig_sim.h"

namespace emaphm::twin {
namespace {

RigParams Example() { return LoadRigParams(EMAPHM_SOURCE_DIR "/examples/twin/cranfield-rig.yaml"); }

std::vector<validation::RigCycle> Synthetic(const RigParams& truth) {
  std::vector<validation::RigCycle> cycles;
  int id = 0;
  for (double load : {-392.3, 196.1}) {
    for (int c = 0; c < 4; ++c) {
      auto s = SimulateRigCycle(truth, {.load = load, .seed = static_cast<uint64_t>(10 + id), .run = 1, .cycle = ++id});
      cycles.push_back(std::move(s.cycle));
    }
  }
  return cycles;
}

// Cycles simulated with known parameters; tuning from a perturbed start recovers them.
TEST(Tuning, RecoversKnownParametersFromSimulatedCycles) {
  RigParams truth = Example();
  truth.step = 2.0e-4;
  truth.sensors.position_noise *= 0.1;  // the recovery, not the noise, is under test
  truth.sensors.current_noise *= 0.1;
  const auto cycles = Synthetic(truth);
  RigParams start = truth;
  start.controller.kp = 4.5;
  start.friction.coulomb_extend = 400.0;
  start.drive.efficiency = 0.78;
  TuningOptions options;
  options.runs = {1};
  options.parameters = {"controller.kp", "friction.coulomb_extend", "drive.efficiency"};
  options.max_iterations = 12;
  const TuningSummary s = TuneRig(start, cycles, options);
  ASSERT_TRUE(s.usable) << s.report;
  EXPECT_LT(s.final_cost, 0.5 * s.initial_cost);
  EXPECT_NEAR(s.params.controller.kp, truth.controller.kp, 0.03 * truth.controller.kp);
  EXPECT_NEAR(s.params.friction.coulomb_extend, truth.friction.coulomb_extend, 10.0);
  EXPECT_NEAR(s.params.drive.efficiency, truth.drive.efficiency, 0.005);
  ASSERT_EQ(s.parameters.size(), 3u);
  EXPECT_EQ(s.parameters[0].name, "controller.kp");
  EXPECT_EQ(s.parameters[0].initial, 4.5);
  // The tuned twin's RMS errors on the same cycles are within the 2 x the scatter, and
  // the start's are not.
  for (const auto& m : CheckTwin(s.params, cycles, {1}, {1})) {
    EXPECT_LT(m.current.ratio(), 2.0) << m.movement << " " << m.load;
    EXPECT_LT(m.position_error.ratio(), 2.0) << m.movement << " " << m.load;
  }
  double worst_start = 0.0;
  for (const auto& m : CheckTwin(start, cycles, {1}, {1})) worst_start = std::max(worst_start, m.current.ratio());
  EXPECT_GT(worst_start, 2.0);
}

TEST(Tuning, HealthyTracesAreMeansPerLoadLevel) {
  RigParams p = Example();
  p.step = 2.0e-4;
  auto cycles = Synthetic(p);
  cycles[0].condition = "backlash1";  // not healthy: left out
  const auto levels = HealthyTraces(cycles, {});
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_NEAR(levels[0].load, -392.3, 1e-9);
  EXPECT_EQ(levels[0].cycles, 3);
  EXPECT_EQ(levels[1].cycles, 4);
  double mean = 0.0;
  for (int c = 1; c < 4; ++c) mean += cycles[c].current[100] / 3.0;
  EXPECT_NEAR(levels[0].current[100], mean, 1e-12);
  // The scatter is the sensor noise plus the loop's response to the noise it feeds back.
  EXPECT_GT(levels[1].sigma_current, p.sensors.current_noise);
  EXPECT_LT(levels[1].sigma_current, 1.5 * p.sensors.current_noise);
}

TEST(Tuning, DataThatDoNotFitTheRigAreInputErrors) {
  RigParams p = Example();
  p.step = 2.0e-4;
  auto cycles = Synthetic(p);
  cycles[2].source = "normal.csv";
  cycles[2].first_line = 100;
  cycles[2].set_point[50] += 0.002;  // not the trapezoid
  try {
    CheckCyclesFitRig(p, cycles);
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("normal.csv:150"), std::string::npos) << what;
    EXPECT_NE(what.find("'set_point'"), std::string::npos) << what;
    EXPECT_NE(what.find("trapezoidal"), std::string::npos) << what;
  }
  cycles[2].set_point.pop_back();
  cycles[2].time.pop_back();
  cycles[2].position.pop_back();
  cycles[2].current.pop_back();
  EXPECT_THROW(CheckCyclesFitRig(p, cycles), InputError);
  TuningOptions bad;
  bad.parameters = {"friction.colomb"};
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("friction.colomb"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::twin
