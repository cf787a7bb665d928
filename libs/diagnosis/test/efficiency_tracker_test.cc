// The driving-efficiency tracker recovers a unit's eta_d from the ratio of the back-driven to
// the driving load slopes, whatever the torque-constant ratio and the friction (data from the
// reduced model's own equations, synthetic_plant.h); and in the window pipeline it removes the
// bias a low-efficiency unit otherwise puts on kappa (the confusion with a winding short).
#include "emaphm/diagnosis/efficiency_tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/synthetic_plant.h"

namespace emaphm::diagnosis {
namespace {

constexpr double kNominalEta = 0.855;
constexpr double kLowEta = 0.855 * 0.984;  // -1.6 %, the campaign's outlier unit

SyntheticPlantOptions Plant(double eta_d, double kappa, double friction) {
  SyntheticPlantOptions o;
  o.duration = 30.0;
  o.model.coulomb = 0.05;
  o.model.viscous = 2e-4;
  o.model.inertia = 2e-4;
  o.model.efficiency_drive = eta_d;
  o.encoder_counts = 16384;
  o.kappa = [kappa](double) { return kappa; };
  o.friction_fraction = [friction](double) { return friction; };
  return o;
}

// Tracker state at the end of the run; the estimator's model has the nominal efficiency and is
// given kappa and tau_c as the window estimates would give them.
EfficiencyEstimate Track(const SyntheticPlantOptions& o, const EfficiencyTrackerOptions& opt,
                         double kappa = 1.0, double friction = 0.0) {
  const SampleData d = ExtractSamples(GenerateSyntheticRun(o), SignalNames{}, ExtractOptions{});
  ReducedModelParams model = o.model;
  model.efficiency_drive = kNominalEta;
  EfficiencyTracker tr(model, opt);
  ModelState latest = NominalState(model);
  latest.kappa = kappa;
  latest.coulomb = model.coulomb + friction * model.TorqueCapacity();
  for (const Bin& b : MakeBins(d, 0, d.size(), 10, 5)) tr.Add(b, 0.01, latest);
  return tr.Estimate();
}

TEST(EfficiencyTracker, RecoversDrivingEfficiencyOfTheUnit) {
  for (double eta : {kNominalEta, kLowEta}) {
    const EfficiencyEstimate e = Track(Plant(eta, 1.0, 0.0), EfficiencyTrackerOptions{});
    ASSERT_TRUE(e.identified) << eta;
    EXPECT_NEAR(e.value, eta, 0.002) << eta;
    EXPECT_GT(e.sigma, 0.0);
    EXPECT_LT(std::abs(e.value - eta), 4.0 * e.sigma + 1e-4);
  }
}

TEST(EfficiencyTracker, DoesNotSeeAWindingShortOrBearingWear) {
  // Given the window estimates of kappa and tau_c, a winding short or bearing wear leaves the
  // tracked value unchanged (the hold rules are opened wide to let it learn under the fault).
  EfficiencyTrackerOptions opt;
  opt.max_kappa_deviation = 0.5;
  opt.max_friction_deviation = 0.5;
  const double ref = Track(Plant(kLowEta, 1.0, 0.0), opt).value;
  const EfficiencyEstimate ws = Track(Plant(kLowEta, 0.9, 0.0), opt, 0.9);  // 30 % of a phase
  const EfficiencyEstimate bw = Track(Plant(kLowEta, 1.0, 0.05), opt, 1.0, 0.05);
  ASSERT_TRUE(ws.identified);
  ASSERT_TRUE(bw.identified);
  EXPECT_NEAR(ws.value, ref, 0.002);
  EXPECT_NEAR(bw.value, ref, 0.002);
  // Given a wrong kappa (1 under a 30 % short), the slopes pick up (1/kappa - 1) (J dw + b w),
  // which correlates with the load sequence: the tracked value moves. This is why the tracker
  // holds while the latest kappa deviates (next test), and it keeps this test able to fail.
  EXPECT_GT(std::abs(Track(Plant(kLowEta, 0.9, 0.0), opt, 1.0).value - ref), 0.004);
}

TEST(EfficiencyTracker, ConstantLoadIsNotIdentified) {
  // Without load variation within a quadrant, slope and intercept cannot be told apart.
  auto o = Plant(kLowEta, 1.0, 0.0);
  o.load_step = 0.0;
  EXPECT_FALSE(Track(o, EfficiencyTrackerOptions{}).identified);
}

TEST(EfficiencyTracker, HoldsWhileKappaDeviates) {
  const auto o = Plant(kLowEta, 1.0, 0.0);
  const SampleData d = ExtractSamples(GenerateSyntheticRun(o), SignalNames{}, ExtractOptions{});
  EfficiencyTracker tr(o.model, EfficiencyTrackerOptions{});
  ModelState latest = NominalState(o.model);
  latest.kappa = 0.9;
  for (const Bin& b : MakeBins(d, 0, d.size(), 10, 5)) tr.Add(b, 0.01, latest);
  EXPECT_FALSE(tr.Estimate().identified);  // learned nothing
}

// Mean kappa over the identifiable windows after t0.
double MeanKappa(const std::vector<WindowEstimate>& w, double t0) {
  double s = 0.0;
  int n = 0;
  for (const auto& e : w) {
    if (e.t_start >= t0 && e.electrical_identifiable) {
      s += e.value[kKappa];
      ++n;
    }
  }
  EXPECT_GT(n, 20);
  return n > 0 ? s / n : 0.0;
}

TEST(EfficiencyTracker, LowEfficiencyUnitIsNotTakenForAWindingShort) {
  const auto o = Plant(kLowEta, 1.0, 0.0);
  const SampleData d = ExtractSamples(GenerateSyntheticRun(o), SignalNames{}, ExtractOptions{});
  ReducedModelParams model = o.model;  // the calibrated (nominal) unit
  model.efficiency_drive = kNominalEta;
  ResidualScales sc;
  sc.torque = 0.01;
  sc.power = 3.0;
  sc.position = 1e-5;
  DiagnosisOptions opt;
  const auto tracked = EstimateWindows(d, model, sc, opt);
  opt.efficiency_tracking.time_constant = 0.0;  // eta_d held at the calibrated value
  const auto fixed = EstimateWindows(d, model, sc, opt);
  const double k_tracked = MeanKappa(tracked, 15.0);
  const double k_fixed = MeanKappa(fixed, 15.0);
  // Held at the nominal efficiency, the extra driving current reads as a torque-constant loss
  // (severity 3 (1 - kappa) of several %); tracked, kappa stays at 1.
  EXPECT_LT(k_fixed, 0.994) << k_tracked;
  EXPECT_NEAR(k_tracked, 1.0, 0.003) << k_fixed;
  EXPECT_NEAR(tracked.back().efficiency_prior, kLowEta, 0.003);
}

}  // namespace
}  // namespace emaphm::diagnosis
