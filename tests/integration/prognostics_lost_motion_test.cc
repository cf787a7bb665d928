// The lost-motion indicator (prognostics/lost_motion.h) on the screw-wear health check simulated
// in full fidelity (examples/prognostics/rtf/health-check-screw.yaml): the backlash set on the
// test bed's screw dead zone (test.screw.backlash) is read back from the motor angle, the ram
// position and the load cell. Also the check without a reversing load (the bundled bearing and
// winding check, 2 / 7 kN): the play is not observable there, an InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "emaphm/core/error.h"
#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/prognostics/lost_motion.h"

namespace emaphm {
namespace {

const std::string kChecks = std::string(EMAPHM_SOURCE_DIR) + "/examples/prognostics/rtf/";

prognostics::LostMotionEstimate Check(const std::string& file, double backlash, uint64_t seed) {
  const ema::ScenarioRunner runner(ema::LoadScenarioFile(kChecks + file));
  ema::RunSetup setup = runner.scenario().run;
  setup.seed = seed;
  setup.parameters.push_back({"test.screw.backlash", backlash});
  const ema::RunResult r = runner.Run(setup);
  EXPECT_TRUE(r.summary.sim.ok()) << r.summary.sim.message;
  const ema::EmaParams& p = runner.scenario().params.test;
  prognostics::LostMotionOptions o;
  o.transmission = p.screw.lead / (2.0 * std::numbers::pi * p.gearbox.ratio);
  return prognostics::EstimateLostMotion(r.series.time(),
                                         r.series.Get("test.sensor.motor_angle").values,
                                         r.series.Get("test.sensor.ram_position").values,
                                         r.series.Get("bed.sensor.load_cell").values, o);
}

TEST(LostMotionOnTheBed, ReadsTheScrewDeadZoneBack) {
  for (const double b : {0.0, 25.0e-6, 50.0e-6, 100.0e-6, 150.0e-6}) {
    const prognostics::LostMotionEstimate e = Check("health-check-screw.yaml", b, 7);
    std::printf("backlash %6.1f um: estimate %7.2f um, sigma %.2f um, compliance %.3g m/N, "
                "%d samples, %d reversals\n",
                b * 1e6, e.backlash * 1e6, e.sigma * 1e6, e.compliance, e.samples, e.reversals);
    EXPECT_NEAR(e.backlash, b, 2.0e-6) << "backlash " << b;
    EXPECT_GT(e.sigma, 0.0);
    EXPECT_GE(e.reversals, 3);  // four load steps; the first may start below min_force
    // The fitted compliance is the screw's axial 1 / k (parameters.h: k = 1.5e8 N/m).
    EXPECT_NEAR(e.compliance, 1.0 / 1.5e8, 0.03 / 1.5e8);
  }
}

TEST(LostMotionOnTheBed, NeedsAReversingLoad) {
  EXPECT_THROW((void)Check("health-check.yaml", 50.0e-6, 7), InputError);
}

}  // namespace
}  // namespace emaphm
