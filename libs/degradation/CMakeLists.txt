# Degradation (progression) laws: used by the simulator to drive fault targets from the
# simulated physics and by the prognoser as its state-transition model. Depends on core only.
emaphm_add_library(NAME degradation DEPS emaphm::core)
