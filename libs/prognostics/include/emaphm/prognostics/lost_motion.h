#pragma once
// Lost-motion (ball-screw backlash) indicator from a health check under a reversing load.
//
// The drivetrain deflection seen by the two position sensors is
//   delta(t) = r theta_m(t) - x(t) = c0 + F(t) / k + (b / 2) sgn F(t)      (|F| > F_min)
// with r = lead / (2 pi ratio) [m/rad] the ram travel per motor radian, theta_m the motor angle
// sensor, x the ram position sensor, F the load-cell force, k the axial stiffness and b the total
// free play: while the load holds the nut on one flank the play is taken up on that side, so a
// load reversal shifts delta by b (the dead zone of the simulator's screw, and of a worn screw).
// c0 absorbs the sensors' zero offsets. Least squares on the samples with |F| >= min_force and
// at least settle_time after the last sign change of F (the play being crossed, the impact):
//   rows [1, F, sgn(F) / 2], so b is the third coefficient, sigma_b = sqrt(s^2 [(A^T A)^-1]_bb n / n_eff),
// s^2 the residual variance and n_eff = n (1 - rho1) / (1 + rho1) (rho1 the residuals' lag-one
// autocorrelation, >= 0): the residuals are sensor noise and the drivetrain's own vibration,
// correlated over samples, and an AR(1) effective sample size keeps sigma honest.

#include <span>
#include <string>

namespace emaphm::prognostics {

struct LostMotionOptions {
  double transmission = 0.0;  ///< [m/rad] r = lead / (2 pi gearbox ratio); must be > 0
  double min_force = 500.0;   ///< [N] samples with |F| below it are left out
  double settle_time = 0.05;  ///< [s] samples this soon after a load reversal are left out
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct LostMotionEstimate {
  double backlash = 0.0;    ///< [m] b
  double sigma = 0.0;       ///< [m] one-sigma uncertainty of b
  double compliance = 0.0;  ///< [m/N] 1 / k
  double offset = 0.0;      ///< [m] c0
  int samples = 0;          ///< samples used
  int reversals = 0;        ///< load sign changes seen
};

/// Fits the deflection model above on one health check's samples (equal-length spans: time [s],
/// motor angle [rad], ram position [m], load-cell force [N]). Throws InputError when the spans
/// differ in length, the options are invalid, or the check has no load reversal or too few
/// samples on either flank (the play is then not observable).
[[nodiscard]] LostMotionEstimate EstimateLostMotion(std::span<const double> time,
                                                    std::span<const double> motor_angle,
                                                    std::span<const double> ram_position,
                                                    std::span<const double> force,
                                                    const LostMotionOptions& options);

}  // namespace emaphm::prognostics
