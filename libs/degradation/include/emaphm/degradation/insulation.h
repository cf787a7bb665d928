#pragma once
// Winding insulation: thermal ageing, inter-turn short initiation and growth of the shorted
// turns of one phase. Free functions over InsulationParams; SI units, temperatures in K.
//
// Life (Arrhenius; the activation energy is fixed by the halving interval HIC at T_ref):
//   L(T)  = L_ref exp(B (1/T - 1/T_ref)),   B = E_a / k_B = ln 2 T_ref (T_ref + HIC) / HIC  [K]
//   AF(T) = L_ref / L(T)                     (acceleration factor; AF(T_ref + HIC) = 2 exactly)
// Consumed life (Miner's rule over the temperature history), D(0) = 0:
//   dD/dt = m_L AF(T) / L_ref
// Initiation: the first inter-turn short forms when D reaches D_init; the shorted fraction of
// the phase's turns then starts at s_0 (one turn).
// Growth: the short's circulating current heats the neighbouring turns, so the shorted fraction
// grows in proportion to itself, thermally activated like the ageing:
//   ds/dt = m_g r_ref AF(T) s,   s <= 1.
// m_L, m_g are a unit's multipliers of the two rates (1 = nominal); across units they are
// lognormal, ln m ~ N(0, scatter^2), and in service ln m may drift as a random walk of
// volatility sigma_q [1/sqrt(s)]. The simulator's fault target is
// test.motor.phase_a.turns_fraction = 1 - s; diagnosis's winding_short severity estimates s.

#include <string>

namespace emaphm::degradation {

struct InsulationParams {
  /// [s] L_ref: life at T_ref. IEC 60216-1 defines a material's thermal index as the
  /// temperature for a 20,000 h thermal-endurance life.
  double reference_life = 20000.0 * 3600.0;
  /// [K] T_ref: thermal class 155 (F) of IEC 60085, as ema::ThermalParams::insulation_limit.
  double reference_temperature = 428.15;
  /// [K] HIC: temperature rise that halves the life at T_ref (IEC 60216-1 "halving interval";
  /// Montsinger's 10 K rule).
  double halving_interval = 10.0;
  /// [1] D_init: consumed life at which the first inter-turn short forms.
  double initiation_life = 1.0;
  /// [1] s_0: shorted fraction at initiation (one turn of a 50-turn phase; assumption).
  double initial_short_fraction = 0.02;
  /// [1/s] r_ref: relative growth rate of the shorted fraction at T_ref (an e-folding time of
  /// 1 h at T_ref, about 5 days at 85 degC; assumption).
  double growth_rate = 1.0 / 3600.0;
  /// [1] lognormal sigma of m_L between units (assumption: thermal-endurance scatter).
  double life_scatter = 0.3;
  /// [1] lognormal sigma of m_g between units (assumption).
  double growth_scatter = 0.5;
  /// [1/sqrt(s)] random-walk volatility of ln m_L and ln m_g in service (0 = constant).
  double rate_volatility = 0.0;

  /// Empty error and true if every value is in range.
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// B = E_a / k_B [K] from the halving interval: ln 2 T_ref (T_ref + HIC) / HIC.
[[nodiscard]] double ActivationTemperature(const InsulationParams& p);

/// AF(T) = exp(B (1/T_ref - 1/T)) [1]; 1 at T_ref, 2 at T_ref + HIC.
[[nodiscard]] double ThermalAcceleration(const InsulationParams& p, double temperature);

/// L(T) = L_ref / AF(T) [s].
[[nodiscard]] double InsulationLife(const InsulationParams& p, double temperature);

/// Consumed life D and shorted fraction s (0 until initiation).
struct InsulationState {
  double consumed_life = 0.0;     ///< [1] D
  double shorted_fraction = 0.0;  ///< [1] s; 0 before initiation, s_0..1 after
};

/// Rates of D and s at acceleration factor `af` with multipliers m_L, m_g (the ODE form, for
/// integrators that carry the state themselves): dD/dt = m_L af / L_ref, ds/dt = m_g r_ref af s.
struct InsulationRates {
  double consumed_life = 0.0;     ///< [1/s]
  double shorted_fraction = 0.0;  ///< [1/s]
};
[[nodiscard]] InsulationRates InsulationDerivatives(const InsulationParams& p,
                                                    const InsulationState& x, double af,
                                                    double life_scale, double growth_scale);

/// Exact solution over dt [s] at constant acceleration factor `af`: D grows linearly; if D
/// reaches D_init at tau inside the step, s = s_0 exp(m_g r_ref af (dt - tau)); an existing
/// short grows as s exp(m_g r_ref af dt); s is capped at 1.
void AdvanceInsulation(const InsulationParams& p, double af, double dt, double life_scale,
                       double growth_scale, InsulationState* x);

/// Time [s] until s reaches `threshold` at constant `af` (closed form of AdvanceInsulation:
/// the time to initiation plus ln(threshold / s_0) / (m_g r_ref af)); 0 if already there,
/// +inf if never (af or a rate 0, or threshold > 1).
[[nodiscard]] double InsulationTimeToShort(const InsulationParams& p, const InsulationState& x,
                                           double af, double life_scale, double growth_scale,
                                           double threshold);

}  // namespace emaphm::degradation
