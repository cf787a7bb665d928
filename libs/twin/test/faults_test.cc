#include "emaphm/twin/faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "emaphm/core/error.h"
#include "emaphm/twin/rig_sim.h"

namespace emaphm::twin {
namespace {

double Mean(const std::vector<double>& v, std::size_t a, std::size_t b) {
  double s = 0.0;
  for (std::size_t k = a; k < b; ++k) s += v[k];
  return s / static_cast<double>(b - a);
}

TEST(Faults, ScrewEfficiencyOfTheLeadAngle) {
  const ScrewParams s;  // 5 mm lead on 16 mm: tan(lambda) = 5 / (16 pi) = 0.0995
  const double lambda = std::atan(5.0 / (16.0 * std::numbers::pi));
  EXPECT_NEAR(ScrewEfficiency(s, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(ScrewEfficiency(s, 0.005), std::tan(lambda) / std::tan(lambda + std::atan(0.005)), 1e-12);
  EXPECT_NEAR(ScrewEfficiency(s, 0.005), 0.951, 1e-3);  // catalogue range for ground screws
  EXPECT_LT(ScrewEfficiency(s, 0.012), ScrewEfficiency(s, 0.005));
}

TEST(Faults, SmallerBallsInTheGothicArch) {
  // f = 0.55, d_0 = 3.15 mm, alpha_0 = 45 deg: c = 0.1 d_0 = 0.315 mm, c cos 45 = c sin 45 =
  // 0.222739 mm. 2.5 mm balls: 2 R - d = 0.965 mm, c sin 45 + dz = sqrt(0.965^2 - 0.222739^2) =
  // 0.9389422 mm, b = 2 (0.9389422 - 0.2227386) = 1.432407 mm, sin alpha = 0.938942 / 0.965.
  const double a0 = std::numbers::pi / 4;
  const GrooveContact g25 = BallInGothicArch(3.15e-3, 2.5e-3, a0, 0.55);
  EXPECT_NEAR(g25.axial_play, 1.432407e-3, 1e-9);
  EXPECT_NEAR(std::sin(g25.contact_angle), 0.938942 / 0.965, 1e-6);
  // 3.0 mm: 2 R - d = 0.465 mm, sqrt(0.465^2 - 0.222739^2) = 0.408182 mm, b = 0.370886 mm.
  EXPECT_NEAR(BallInGothicArch(3.15e-3, 3.0e-3, a0, 0.55).axial_play, 0.370886e-3, 1e-9);
  // The design ball: no play, the design angle; a small undersize Delta d: b -> 2 Delta d / sin alpha_0.
  EXPECT_NEAR(BallInGothicArch(3.15e-3, 3.15e-3, a0, 0.55).axial_play, 0.0, 1e-15);
  EXPECT_NEAR(BallInGothicArch(3.15e-3, 3.15e-3, a0, 0.55).contact_angle, a0, 1e-9);
  EXPECT_NEAR(BallInGothicArch(3.15e-3, 3.15e-3 - 1e-7, a0, 0.55).axial_play, 2e-7 / std::sin(a0), 1e-10);
  const RigParams healthy;
  EXPECT_NEAR(ApplyRigFault(healthy, "backlash1").screw.backlash, 0.370887e-3, 5e-9);
  EXPECT_NEAR(ApplyRigFault(healthy, "backlash2").screw.backlash, 1.432407e-3, 5e-9);
  EXPECT_EQ(ApplyRigFault(healthy, "normal").screw.backlash, 0.0);
}

TEST(Faults, BallDropOverAPit) {
  // Sagitta of a 3.15 mm ball over a 1 mm pit: r - sqrt(r^2 - 0.25 mm^2).
  const double r = 1.575e-3;
  EXPECT_NEAR(BallDrop(3.15e-3, 1e-3, 1.0), r - std::sqrt(r * r - 0.25e-6), 1e-12);
  EXPECT_EQ(BallDrop(3.15e-3, 4e-3, 0.2e-3), 0.2e-3);  // wider than the ball: to the pit's floor
}

TEST(Faults, DryContactsScaleThePreloadDrag) {
  const FaultPhysics f;
  EXPECT_NEAR(DryContactFriction(f), 0.005 * 0.42 / 0.08, 1e-15);  // 0.02625
  EXPECT_NEAR(PreloadLiftOffLoad(300.0), 848.528, 1e-3);          // 2^(3/2) F_p
  const RigParams healthy;
  const RigParams l1 = ApplyRigFault(healthy, "lackLubrication1");
  const RigParams l2 = ApplyRigFault(healthy, "lackLubrication2");
  // Preload drag K tan(lambda)^-1/2 F_p = 0.05 / sqrt(5 / (16 pi)) 300 = 47.560 N at the nut,
  // times (0.02625 / 0.005 - 1) = 4.25: +202.13 N in both directions.
  EXPECT_NEAR(l1.friction.coulomb_extend - healthy.friction.coulomb_extend, 202.130, 1e-3);
  EXPECT_NEAR(l1.friction.coulomb_retract - healthy.friction.coulomb_retract, 202.130, 1e-3);
  EXPECT_EQ(l1.friction.load_coefficient, healthy.friction.load_coefficient);  // below lift-off
  EXPECT_EQ(l1.friction.seal_drag, 0.0);
  // 2 seals x 0.25 x 1 MPa x pi x 16 mm x 2 mm = 50.3 N.
  EXPECT_NEAR(l2.friction.seal_drag, 50.27, 0.01);
}

TEST(Faults, SpallsRelieveThePreloadOfTheBallsOverThem) {
  // T_p = 47.560 N x 5 mm / 2 pi = 0.0378470 N*m; a 1 mm pit holds 1 / 3.175 of a ball of 60.
  const RigParams p = ApplyRigFault(RigParams{}, "spalling1");
  ASSERT_EQ(p.screw.spalls.size(), 1u);
  EXPECT_NEAR(p.screw.spalls[0].preload_relief, 0.0378470 / (3.175 * 60.0), 1e-9);
}

TEST(Faults, SpallDragGrowsWithTheStages) {
  const RigParams healthy;
  double previous = 0.0;
  for (int stage : {1, 2, 4, 6, 8}) {
    const RigParams p = ApplyRigFault(healthy, "spalling" + std::to_string(stage));
    double drag = 0.0;
    for (const auto& s : p.screw.spalls) drag += s.drag_torque;
    EXPECT_GT(drag, previous) << stage;
    previous = drag;
  }
  EXPECT_EQ(ApplyRigFault(healthy, "spalling7").screw.spalls.size(), 3u);
  EXPECT_THROW((void)ApplyRigFault(healthy, "spalling9"), InputError);
  EXPECT_THROW((void)ApplyRigFault(healthy, "rust1"), InputError);
}

// The faults' signatures in the simulated cycle: more current with dry friction; with backlash
// the lost preload drag (-47.6 N of the nut's friction, -47.6 v / (eta_d V) of supply current)
// and no position step at +20 kgf, where the load keeps the play closed.
TEST(Faults, SignaturesInTheSimulatedCycle) {
  RigParams healthy = LoadRigParams(EMAPHM_SOURCE_DIR "/examples/twin/cranfield-rig.yaml");
  healthy.drive.supply_current_limit = 0.0;
  const CycleRequest req{.load = 196.1, .noise = false};
  const auto h = SimulateRigCycle(healthy, req);
  const auto lub = SimulateRigCycle(ApplyRigFault(healthy, "lackLubrication2"), req);
  EXPECT_GT(Mean(lub.cycle.current, 60, 120), Mean(h.cycle.current, 60, 120) + 0.01);
  const RigParams b2 = ApplyRigFault(healthy, "backlash2");
  EXPECT_EQ(b2.screw.stiffness, healthy.screw.stiffness);
  const auto bl = SimulateRigCycle(b2, req);
  const double drop = 47.560 * 0.024 / (healthy.drive.efficiency * healthy.drive.bus_voltage);
  EXPECT_NEAR(Mean(bl.cycle.current, 60, 120) - Mean(h.cycle.current, 60, 120), -drop, 2e-3);
  EXPECT_NEAR(Mean(bl.cycle.current, 260, 320) - Mean(h.cycle.current, 260, 320), -drop, 2e-3);
  double largest = 0.0;
  for (std::size_t k = 0; k < h.position_error.size(); ++k) {
    largest = std::max(largest, std::fabs(bl.position_error[k] - h.position_error[k]));
  }
  EXPECT_LT(largest, 0.05 * b2.screw.backlash);
}

}  // namespace
}  // namespace emaphm::twin
