#pragma once
// Seeded faults of the Cranfield rig as changes of the twin's physical parameters, from the
// screw's geometry and contact physics only (never fitted to the recorded faulty runs;
// docs/twin.md, "Fault models"). Every constant below is an assumption with its source there.

#include <string>

#include "emaphm/twin/rig_params.h"

namespace emaphm::twin {

/// Geometry and tribology assumptions shared by the fault models.
struct FaultPhysics {
  double contact_angle = 0.785398;    ///< alpha [rad] (45 deg gothic-arch contact)
  double preload = 300.0;             ///< F_p [N] anti-backlash nut preload (~3 % of C_a ~ 10 kN)
  double preload_drag_factor = 0.05;  ///< K in T_p = K tan(lambda)^-1/2 F_p l / 2 pi, lubricated
  double rolling_friction_lubricated = 0.005;  ///< mu of the ball contacts, greased
  double rolling_friction_dry = 0.012;         ///< mu after degreasing (boundary lubrication)
  double viscous_dry_fraction = 0.5;           ///< grease churning lost with the grease
  double seal_pressure = 1.0e6;        ///< [Pa] seal-on-screw contact pressure, bolts tightened
  double seal_width = 2.0e-3;          ///< [m] seal lip contact width
  int seals = 2;
  double seal_friction = 0.25;         ///< polymer on steel, dry
  double unloaded_stiffness_fraction = 0.5;  ///< Hertz: k ~ F^(1/3) without the preload
  double spall_position = 0.080;       ///< [m] nut position over the first defect (mid-stroke)
  double pit_depth = 0.2e-3;           ///< [m] depth of a 4 mm spall (others in proportion)
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Applies the seeded fault named by a Cranfield condition label ("normal", "lackLubrication1",
/// "lackLubrication2", "backlash1", "backlash2", "spalling1".."spalling8") to `healthy`.
/// Throws InputError for an unknown label.
[[nodiscard]] RigParams ApplyRigFault(const RigParams& healthy, const std::string& condition,
                                      const FaultPhysics& physics = {});

/// Ball-screw efficiency from the lead angle lambda = atan(l / (pi D_p)) and the contact
/// friction angle rho = atan(mu): eta = tan(lambda) / tan(lambda + rho).
[[nodiscard]] double ScrewEfficiency(const ScrewParams& screw, double mu);
/// Axial play [m] when the balls of diameter d_0 are replaced by smaller ones d: the grooves no
/// longer touch both flanks; the ball-to-groove clearance Delta d = d_0 - d along the contact
/// normal opens an axial play Delta d / sin(alpha).
[[nodiscard]] double AxialPlay(double nominal_ball, double ball, double contact_angle);
/// Sink [m] of a ball of diameter d over a pit of length a (chord sagitta, capped by the depth).
[[nodiscard]] double BallDrop(double ball, double pit_length, double pit_depth);

}  // namespace emaphm::twin
