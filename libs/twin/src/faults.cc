#include "emaphm/twin/faults.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "emaphm/core/error.h"
#include "emaphm/core/units.h"
#include "emaphm/validation/cranfield_labels.h"

namespace emaphm::twin {
namespace {

constexpr double kNominalBall = 3.15e-3;  // README

double LeadAngleTangent(const ScrewParams& s) { return s.lead / (units::kPi * s.pitch_diameter); }

// Preload drag torque T_p = K tan(lambda)^-1/2 F_p l / (2 pi) (ball-screw catalogue formula).
double PreloadDragForce(const ScrewParams& s, const FaultPhysics& f, double k) {
  const double torque =
      k / std::sqrt(LeadAngleTangent(s)) * f.preload * s.lead / (2.0 * units::kPi);
  return torque / (s.lead / (2.0 * units::kPi));  // as an axial force at the nut [N]
}

// Degreasing scales the contacts' friction by mu_s,dry / mu_s,lub (DryContactFriction): the
// preload drag with it. The external loads (<= 392 N) stay below the preload's lift-off load
// (849 N), so the sum of the ball loads stays 2 F_p and the load term mu |F_ext| is unchanged.
void LackOfLubrication(int stage, const FaultPhysics& f, RigParams* p) {
  const double ratio = DryContactFriction(f) / f.rolling_friction_lubricated;
  const double extra = (ratio - 1.0) * PreloadDragForce(p->screw, f, f.preload_drag_factor);
  p->friction.coulomb_extend += extra;
  p->friction.coulomb_retract += extra;
  p->friction.viscous *= f.viscous_dry_fraction;
  if (stage >= 2) {
    p->friction.seal_drag += f.seals * f.seal_friction * f.seal_pressure * units::kPi *
                             p->screw.pitch_diameter * f.seal_width;
  }
}

void Backlash(int stage, const FaultPhysics& f, RigParams* p) {
  const double ball = stage == 1 ? 3.0e-3 : 2.5e-3;
  p->screw.backlash =
      BallInGothicArch(kNominalBall, ball, f.contact_angle, f.groove_conformity).axial_play;
  p->screw.ball_diameter = ball;
  const double drag = PreloadDragForce(p->screw, f, f.preload_drag_factor);  // preload lost
  p->friction.coulomb_extend = std::max(0.0, p->friction.coulomb_extend - drag);
  p->friction.coulomb_retract = std::max(0.0, p->friction.coulomb_retract - drag);
}

// Stage geometry (README): 1-4 one defect of 1..4 mm; 5 a second 4 mm defect in the
// neighbouring channel (one lead further); 6 both enlarged into the wall between them (the ball
// loses the wall's support: 1.5 x the pit depth); 7 a third 4 mm defect on the other side;
// 8 the wall between two defects partly removed (twice the depth for those two).
void Spalling(int stage, const FaultPhysics& f, RigParams* p) {
  struct Defect {
    double offset_leads, length, depth_factor;
  };
  std::vector<Defect> defects;
  if (stage <= 4) {
    defects.push_back({0.0, 1.0e-3 * stage, 1.0});
  } else {
    const double wall = stage >= 6 ? 1.5 : 1.0;
    defects.push_back({0.0, 4.0e-3, stage >= 8 ? 2.0 : wall});
    defects.push_back({1.0, 4.0e-3, stage >= 8 ? 2.0 : wall});
    if (stage >= 7) defects.push_back({-1.0, 4.0e-3, 1.0});
  }
  const auto& s = p->screw;
  const double balls_per_turn = units::kPi * s.pitch_diameter / s.ball_diameter;
  // Each ball crossing a pit sinks by h and is lifted out against its load P_b, the work P_b h
  // lost per crossing; N_pt / 2 balls cross per screw revolution, so the mean drag is
  // T = P_b h N_pt / (4 pi), P_b = (F_p + |F_ax|) / (z sin alpha). The a / d_b balls over a pit
  // carry no preload (its depth is far beyond their Hertz deflection): the preload drag T_p
  // falls by their share a / (d_b z) while the defect is under the nut.
  const double per_ball = 1.0 / (s.balls * std::sin(f.contact_angle));
  const double preload_torque =
      PreloadDragForce(s, f, f.preload_drag_factor) * s.lead / (2.0 * units::kPi);
  for (const auto& d : defects) {
    const double depth = f.pit_depth * d.depth_factor * d.length / 4.0e-3;  // grows with the pit
    const double h = BallDrop(s.ball_diameter, d.length, depth);
    const double c = per_ball * h * balls_per_turn / (4.0 * units::kPi);
    const double relief = preload_torque * d.length / (s.ball_diameter * s.balls);
    p->screw.spalls.push_back(
        {f.spall_position + d.offset_leads * s.lead, c * f.preload, c, 1.0, relief});
  }
}

}  // namespace

bool FaultPhysics::IsValid(std::string* error) const {
  const bool ok = contact_angle > 0.0 && contact_angle < units::kPi / 2 && preload >= 0.0 &&
                  rolling_friction_lubricated > 0.0 && sliding_friction_lubricated > 0.0 &&
                  sliding_friction_dry > 0.0 && groove_conformity > 0.5 &&
                  viscous_dry_fraction >= 0.0 && seal_pressure >= 0.0 && seal_width >= 0.0 &&
                  seals >= 0 && seal_friction >= 0.0 &&
                  pit_depth > 0.0;
  if (!ok && error) *error = "fault physics: a constant is out of its physical range";
  return ok;
}

double ScrewEfficiency(const ScrewParams& screw, double mu) {
  const double lambda = std::atan(LeadAngleTangent(screw));
  return std::tan(lambda) / std::tan(lambda + std::atan(mu));
}

double DryContactFriction(const FaultPhysics& f) {
  return f.rolling_friction_lubricated * f.sliding_friction_dry / f.sliding_friction_lubricated;
}

double PreloadLiftOffLoad(double preload) { return std::pow(2.0, 1.5) * preload; }

GrooveContact BallInGothicArch(double nominal_ball, double ball, double contact_angle,
                               double conformity) {
  const double c = (2.0 * conformity - 1.0) * nominal_ball;
  const double span = std::max(2.0 * conformity * nominal_ball - ball, c);  // 2 R - d, >= c
  const double axial = std::sqrt(span * span - std::pow(c * std::cos(contact_angle), 2));
  return {2.0 * (axial - c * std::sin(contact_angle)), std::asin(axial / span)};
}

double BallDrop(double ball, double pit_length, double pit_depth) {
  const double r = 0.5 * ball, half = 0.5 * pit_length;
  const double sagitta = half >= r ? r : r - std::sqrt(r * r - half * half);
  return std::min(sagitta, pit_depth);
}

RigParams ApplyRigFault(const RigParams& healthy, const std::string& condition,
                        const FaultPhysics& physics) {
  std::string error;
  EMAPHM_CHECK(physics.IsValid(&error), error);
  RigParams p = healthy;
  validation::RigFault fault = validation::RigFault::kNone;
  int stage = 0;
  if (!validation::ParseRigCondition(condition, &fault, &stage)) {
    throw InputError(fmt::format("unknown rig condition '{}' (expected {})", condition,
                                 validation::RigConditionChoices()));
  }
  const int max_stage[] = {2, 2, 8};
  if (fault != validation::RigFault::kNone && stage > max_stage[static_cast<int>(fault)]) {
    throw InputError(fmt::format("rig condition '{}': the twin models stages 1..{} of this fault",
                                 condition, max_stage[static_cast<int>(fault)]));
  }
  switch (fault) {
    case validation::RigFault::kNone:
      break;
    case validation::RigFault::kLubrication:
      LackOfLubrication(stage, physics, &p);
      break;
    case validation::RigFault::kBacklash:
      Backlash(stage, physics, &p);
      break;
    case validation::RigFault::kSpalling:
      Spalling(stage, physics, &p);
      break;
  }
  return p;
}

}  // namespace emaphm::twin
