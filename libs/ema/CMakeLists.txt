emaphm_add_library(NAME ema DEPS emaphm::sim emaphm::core)
