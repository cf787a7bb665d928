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
  double rolling_friction_lubricated = 0.005;  ///< mu_c of the ball contacts, greased (eta 95 %)
  /// Sliding friction in the contacts' micro-slip zones: greased steel (boundary/mixed film,
  /// handbook 0.03-0.12) and clean dry hard steel on hard steel (handbook sliding 0.42).
  double sliding_friction_lubricated = 0.08;
  double sliding_friction_dry = 0.42;
  double viscous_dry_fraction = 0.5;           ///< grease churning lost with the grease
  double seal_pressure = 1.0e6;        ///< [Pa] seal-on-screw contact pressure, bolts tightened
  double seal_width = 2.0e-3;          ///< [m] seal lip contact width
  int seals = 2;
  double seal_friction = 0.25;         ///< polymer on steel, dry
  double groove_conformity = 0.55;     ///< f = groove arc radius / design ball diameter
  double spall_position = 0.080;       ///< [m] nut position over the first defect (mid-stroke)
  double pit_depth = 0.2e-3;           ///< [m] depth of a 4 mm spall (others in proportion)
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Applies the seeded fault named by a Cranfield condition label ("normal", "lackLubrication1",
/// "lackLubrication2", "backlash1", "backlash2", "spalling1".."spalling8") to `healthy`.
/// Throws InputError for an unknown label.
[[nodiscard]] RigParams ApplyRigFault(const RigParams& healthy, const std::string& condition,
                                      const FaultPhysics& physics = {});

/// Equivalent rolling friction of the dry contacts. A rolling contact's friction comes from
/// micro-slip (differential slip and spin in the conforming groove): mu_c = xi mu_s, with the
/// slip fraction xi fixed by the contact kinematics. Degreasing changes mu_s, not xi:
///   mu_c,dry = mu_c,lub mu_s,dry / mu_s,lub.
[[nodiscard]] double DryContactFriction(const FaultPhysics& physics);
/// External axial load [N] at which one half of a preloaded double nut unloads: the halves'
/// Hertz deflections delta ~ Q^(2/3) share the load until F = 2^(3/2) F_p; below it the sum of
/// the ball loads stays 2 F_p whatever the external load.
[[nodiscard]] double PreloadLiftOffLoad(double preload);

/// Ball-screw efficiency from the lead angle lambda = atan(l / (pi D_p)) and the contact
/// friction angle rho = atan(mu): eta = tan(lambda) / tan(lambda + rho).
[[nodiscard]] double ScrewEfficiency(const ScrewParams& screw, double mu);
/// A ball of diameter d in gothic-arch grooves made for d_0 (arc radius R = f d_0, design
/// contact angle alpha_0), the nut located concentric with the screw. Under axial load the ball
/// bridges the loaded screw flank and the opposite nut flank, whose arc centres lie
/// c = (2 f - 1) d_0 apart along the design normal; the nut moves axially by Delta z until they
/// are 2 R - d apart:
///   (c sin alpha_0 + Delta z)^2 + (c cos alpha_0)^2 = (2 R - d)^2,
///   sin alpha = (c sin alpha_0 + Delta z) / (2 R - d),   play b = 2 Delta z (both directions).
struct GrooveContact {
  double axial_play = 0.0;     ///< b [m] total, from one flank contact to the other
  double contact_angle = 0.0;  ///< alpha [rad] loaded contact angle
};
[[nodiscard]] GrooveContact BallInGothicArch(double nominal_ball, double ball, double contact_angle,
                                             double conformity);
/// Sink [m] of a ball of diameter d over a pit of length a (chord sagitta, capped by the depth).
[[nodiscard]] double BallDrop(double ball, double pit_length, double pit_depth);

}  // namespace emaphm::twin
