// Extended windows (WindowOptions::extend): where no 1 s window identifies the motor parameters
// (a slow motion: one direction per window), a 2x or 4x longer window ending at the same time
// does, on every k-th step only; the regular windows are untouched, and a duty cycle whose
// regular windows identify gives the same estimates with the extension on. Data from the
// reduced model's own equations (synthetic_plant.h) with a known torque-constant ratio.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/synthetic_plant.h"

namespace emaphm::diagnosis {
namespace {

constexpr double kTrueKappa = 0.9;  // a 30 % short's torque-constant ratio (severity 3(1-k))

SyntheticPlantOptions DwellPlant(double frequency, double dwell) {
  SyntheticPlantOptions o;
  o.duration = 24.0;
  o.frequency = frequency;
  o.dwell = dwell;
  o.amplitude = 0.03;
  o.model.coulomb = 0.05;
  o.model.viscous = 2e-4;
  o.model.inertia = 2e-4;
  o.encoder_counts = 16384;
  o.kappa = [](double) { return kTrueKappa; };
  return o;
}

struct Estimates {
  std::vector<WindowEstimate> regular, extended;
};

Estimates EstimateBoth(const SyntheticPlantOptions& o) {
  const SampleData d = ExtractSamples(GenerateSyntheticRun(o), SignalNames{}, ExtractOptions{});
  ResidualScales sc;
  sc.torque = 0.01;
  sc.power = 3.0;
  sc.position = 1e-5;
  DiagnosisOptions opt;
  Estimates e;
  e.regular = EstimateWindows(d, o.model, sc, opt);
  opt.window.extend = 4;
  e.extended = EstimateWindows(d, o.model, sc, opt);
  return e;
}

TEST(WindowExtension, ASlowMotionIsIdentifiedByLongerWindowsOnEveryKthStep) {
  // 0.25 Hz with 40 % dwell: 1.2 s moves between 0.8 s rests. A 1 s window holds one direction
  // of motion, or both around a rest with at most 0.2 s of motion (moving fraction below 0.3):
  // no 1 s window identifies kappa; 2 s windows around a rest hold both directions.
  const Estimates e = EstimateBoth(DwellPlant(0.25, 0.4));
  ASSERT_EQ(e.regular.size(), e.extended.size());
  int regular_ok = 0, extended_ok = 0;
  for (std::size_t i = 0; i < e.regular.size(); ++i) {
    const WindowEstimate& r = e.regular[i];
    const WindowEstimate& x = e.extended[i];
    regular_ok += r.electrical_identifiable ? 1 : 0;
    EXPECT_EQ(r.flags & kFlagExtended, 0u);
    if (r.electrical_identifiable) {
      // A window of `length` that identifies is never replaced.
      EXPECT_EQ(x.flags & kFlagExtended, 0u);
      EXPECT_EQ(x.value[kKappa], r.value[kKappa]);
      continue;
    }
    if (!(x.flags & kFlagExtended)) continue;
    ++extended_ok;
    ASSERT_TRUE(x.electrical_identifiable);
    // 2 or 4 lengths ending where the regular window ends, starting on a multiple of k steps.
    const double span = x.t_end - x.t_start;
    const double k = span > 3.0 ? 4.0 : 2.0;
    EXPECT_NEAR(span, k * 1.0, 0.002) << i;
    EXPECT_NEAR(x.t_end, r.t_end, 1e-12);
    EXPECT_EQ(i % static_cast<std::size_t>(k), 0u) << i;
    // The torque-constant ratio the plant has, within the window's own uncertainty.
    EXPECT_NEAR(x.value[kKappa], kTrueKappa, 4.0 * x.sigma[kKappa] + 1e-3) << i;
  }
  const int n = static_cast<int>(e.regular.size());
  EXPECT_LT(regular_ok, n / 4) << "the slow motion should leave most 1 s windows blind";
  EXPECT_GT(extended_ok, n / 6) << regular_ok;
}

TEST(WindowExtension, ADutyCycleThatRegularWindowsIdentifyIsUnchanged) {
  // 0.5 Hz sine: every 1 s window holds both directions; the extension never fires.
  const Estimates e = EstimateBoth(DwellPlant(0.5, 0.0));
  ASSERT_EQ(e.regular.size(), e.extended.size());
  for (std::size_t i = 0; i < e.regular.size(); ++i) {
    EXPECT_EQ(e.extended[i].flags, e.regular[i].flags) << i;
    for (int p = 0; p < kNumParams; ++p) {
      const double a = e.regular[i].value[p], b = e.extended[i].value[p];
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << i << " " << p;
    }
  }
}

TEST(WindowExtension, OnlyPowersOfTwoAreAccepted) {
  WindowOptions w;
  std::string err;
  w.extend = 3;
  EXPECT_FALSE(w.IsValid(&err));
  EXPECT_NE(err.find("window.extend"), std::string::npos);
  w.extend = 4;
  EXPECT_TRUE(w.IsValid(&err));
}

}  // namespace
}  // namespace emaphm::diagnosis
