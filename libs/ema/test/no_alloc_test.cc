// Proof that the stepping loop allocates no memory: a counting global operator new in this test
// executable counts every allocation made while the simulator runs the test bed (two EMAs,
// faults, noisy sensors) in full and in reduced fidelity, and while derivatives are evaluated.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "counting_new.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/ema/test_bed.h"
#include "emaphm/sim/integrators.h"
#include "emaphm/sim/simulator.h"

namespace emaphm::ema {
namespace {

// Allocations made while `simulator` runs and while the bed's derivative is evaluated 1000
// times at the final state.
long AllocationsWhileStepping(sim::Simulator& simulator, const TestBed& bed, BedContext& context,
                              std::vector<double>& xdot, sim::SimulationSummary* summary) {
  const long before = test::g_allocations.load();
  *summary = simulator.Run();
  for (int i = 0; i < 1000; ++i) {
    bed.CalcDerivatives(context, 0.0, context.continuous_state(), xdot);
  }
  return test::g_allocations.load() - before;
}

TEST(NoAllocation, SimulatorStepLoopAndDerivatives) {
  const Scenario s = LoadScenarioFile(
      std::string(EMAPHM_SOURCE_DIR) + "/examples/scenarios/winding-short.yaml",
      {"duration=0.5", "faults.0.profile.points=[[0, 1], [1, 1]]"});
  TestBed bed(s.bed, s.params);
  auto context = bed.CreateContext(s.run);
  sim::Simulator simulator(bed, *context, s.sim);
  std::vector<double> xdot(context->continuous_state().size());
  const long before = test::g_allocations.load();
  sim::SimulationSummary summary;
  const long during = AllocationsWhileStepping(simulator, bed, *context, xdot, &summary);
  ASSERT_TRUE(summary.ok()) << summary.message;
  EXPECT_EQ(summary.steps, 5000);
  EXPECT_EQ(during, 0);
  // The counter works: allocating is seen.
  std::vector<double> probe(10);
  EXPECT_GT(test::g_allocations.load() - before, during);
  EXPECT_EQ(probe.size(), 10u);
}

// Reduced fidelity (the default for long runs: RK3 at 2 ms, its own derivative, samplers at the
// logging rate), with a parameter fault, a sensor-parameter fault (the sensor coefficients are
// recomputed) and a noise fault; run on a bed that already served another run.
TEST(NoAllocation, ReducedFidelityStepLoopOnASharedBed) {
  const Scenario s = LoadScenarioString(R"(
configuration: test-bed
fidelity: reduced
duration: 4
logging: {rate: 100}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: rectangular, low: 1000, high: 6000, period: 2}
faults:
  - {preset: winding-short, severity: 0.3, profile: {shape: ramp, start: 1, full: 3}}
  - {target: test.sensor.ram_position.noise, kind: gain, value: 3, profile: {shape: step, start: 2}}
  - {target: bed.sensor.load_cell, kind: noise, value: 10, profile: {shape: step, start: 1}}
)",
                                        "reduced.yaml");
  ASSERT_EQ(s.bed.fidelity, Fidelity::kReduced);
  ASSERT_EQ(s.sim.integrator.kind, sim::IntegratorKind::kRk3);
  TestBed bed(s.bed, s.params);
  {
    auto first = bed.CreateContext(s.run);
    sim::Simulator warmup(bed, *first, s.sim);
    ASSERT_TRUE(warmup.Run().ok());
  }
  RunSetup setup = s.run;
  setup.seed = 9;
  auto context = bed.CreateContext(setup);
  sim::Simulator simulator(bed, *context, s.sim);
  std::vector<double> xdot(context->continuous_state().size());
  sim::SimulationSummary summary;
  const long during = AllocationsWhileStepping(simulator, bed, *context, xdot, &summary);
  ASSERT_TRUE(summary.ok()) << summary.message;
  EXPECT_EQ(summary.steps, 2000);
  EXPECT_EQ(during, 0);
}

}  // namespace
}  // namespace emaphm::ema
