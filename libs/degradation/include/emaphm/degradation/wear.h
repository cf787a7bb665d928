#pragma once
// Sliding wear of a loaded rolling contact (Archard), and the severity it causes: the extra
// friction of a worn bearing, the backlash of a worn ball screw. One law, two parameter sets.
//
// Archard: worn volume V [m^3] grows with the normal load F [N] and the sliding distance s [m]
//   dV = k F_eff ds / H,   k [1] wear coefficient, H [Pa] hardness of the softer surface.
// The contact slides a fixed ratio rho of the ram travel (rho = slip x rolling path per metre of
// travel), and it carries the ram's axial load, so per unit time
//   dV/dt = m k rho |F v| / H (1 + x / x_c)
// where |F v| [W] is the mechanical power through the ram, m a unit's multiplier of k (1 =
// nominal; lognormal across units, ln m ~ N(0, scatter^2)), and the last factor is the wear
// feedback: the effective load doubles when the severity x = c V reaches x_c (rougher
// raceways, impact loads across the play); x_c = 0 is pure Archard (linear in the work).
// Exact solution at constant power, with a = m k rho |F v| / H and V_c = x_c / c:
//   V(t + dt) = (V + V_c) exp(a dt / V_c) - V_c       (V + a dt when x_c = 0).

#include <string>

namespace emaphm::degradation {

struct WearParams {
  double wear_coefficient = 1.0e-8;  ///< [1] k, Archard dimensionless wear coefficient
  double hardness = 7.0e9;           ///< [Pa] H
  double sliding_ratio = 0.3;        ///< [1] rho, sliding distance per metre of ram travel
  /// [severity unit / m^3] c: severity per worn volume (friction fraction or backlash [m]).
  double severity_per_volume = 1.0e8;
  /// [severity unit] x_c: severity at which the effective load has doubled; 0 = no feedback.
  double feedback_severity = 0.05;
  double coefficient_scatter = 0.5;  ///< [1] lognormal sigma of m between units
  double rate_volatility = 0.0;      ///< [1/sqrt(s)] random-walk volatility of ln m in service

  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Bearing wear driving test.bearing.friction (extra friction as a fraction of the motor's
/// torque capacity). k = 1e-8 (lubricated steel, mild wear; assumption), H = 7.0 GPa (AISI
/// 52100 at about 60 HRC, 700 HV), rho = xi r_m 2 pi / lead = 0.02 x 12 mm x 2 pi / 5 mm = 0.30
/// (2 % micro-slip at the support bearing's 12 mm pitch radius, the test bed's 5 mm lead),
/// c = 1e8 /m^3 (1 mm^3 of raceway wear adds 0.1 of the torque capacity; assumption),
/// x_c = 0.05.
[[nodiscard]] WearParams BearingWearDefaults();

/// Ball-screw wear driving test.screw.backlash [m]. k = 1e-8, H = 7.0 GPa (raceways at
/// 58-62 HRC), rho = xi pi d_m / lead = 0.05 x pi x 16 mm / 5 mm = 0.50 (5 % spin-slide of the
/// balls along the helix), c = 1 / (A sin 45 deg) = 1.876e4 m/m^3 (wear spread over the nut's
/// track, A = 3 turns x pi d_m x 0.5 mm = 7.5e-5 m^2, seen axially through the 45 deg contact
/// angle), x_c = 50 um (impact loads across the play).
[[nodiscard]] WearParams ScrewWearDefaults();

/// a = m k rho power / H [m^3/s]: the worn-volume rate at zero feedback. power = |F v| [W].
[[nodiscard]] double WearVolumeRate(const WearParams& p, double power, double scale);

/// dV/dt [m^3/s] at worn volume V: WearVolumeRate (1 + c V / x_c).
[[nodiscard]] double WearDerivative(const WearParams& p, double volume, double power, double scale);

/// Exact solution over dt [s] at constant power (header comment).
[[nodiscard]] double AdvanceWear(const WearParams& p, double volume, double power, double scale,
                                 double dt);

/// Severity x = c V.
[[nodiscard]] inline double WearSeverity(const WearParams& p, double volume) {
  return p.severity_per_volume * volume;
}

/// Time [s] until the severity reaches `threshold` at constant power: (V_th - V) / a, or
/// V_c / a ln((V_th + V_c) / (V + V_c)) with feedback; 0 if already there, +inf if a = 0.
[[nodiscard]] double WearTimeToSeverity(const WearParams& p, double volume, double power,
                                        double scale, double threshold);

}  // namespace emaphm::degradation
