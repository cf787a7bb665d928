#include "emaphm/degradation/parameter_table.h"

#include <array>

namespace emaphm::degradation {

std::span<const ParameterEntry<InsulationParams>> InsulationParameterTable() {
  using P = InsulationParams;
  static constexpr std::array<ParameterEntry<P>, 9> kTable = {{
      {"reference_life", "s", "life L_ref at the reference temperature", &P::reference_life},
      {"reference_temperature", "K", "T_ref, the thermal class", &P::reference_temperature},
      {"halving_interval", "K", "temperature rise that halves the life at T_ref",
       &P::halving_interval},
      {"initiation_life", "1", "consumed life at which the first short forms", &P::initiation_life},
      {"initial_short_fraction", "1", "shorted fraction at initiation", &P::initial_short_fraction},
      {"growth_rate", "1/s", "relative growth rate of the shorted fraction at T_ref",
       &P::growth_rate},
      {"life_scatter", "1", "lognormal sigma of the life multiplier between units",
       &P::life_scatter},
      {"growth_scatter", "1", "lognormal sigma of the growth multiplier between units",
       &P::growth_scatter},
      {"rate_volatility", "1/sqrt(s)", "random-walk volatility of the log multipliers",
       &P::rate_volatility},
  }};
  return kTable;
}

std::span<const ParameterEntry<WearParams>> WearParameterTable() {
  using P = WearParams;
  static constexpr std::array<ParameterEntry<P>, 7> kTable = {{
      {"wear_coefficient", "1", "Archard wear coefficient k", &P::wear_coefficient},
      {"hardness", "Pa", "hardness H of the softer surface", &P::hardness},
      {"sliding_ratio", "1", "sliding distance at the contact per metre of ram travel",
       &P::sliding_ratio},
      {"severity_per_volume", "severity/m^3", "severity per worn volume", &P::severity_per_volume},
      {"feedback_severity", "severity", "severity at which the effective load has doubled",
       &P::feedback_severity},
      {"coefficient_scatter", "1", "lognormal sigma of the wear multiplier between units",
       &P::coefficient_scatter},
      {"rate_volatility", "1/sqrt(s)", "random-walk volatility of the log multiplier",
       &P::rate_volatility},
  }};
  return kTable;
}

}  // namespace emaphm::degradation
