emaphm_add_library(NAME workflow DEPS emaphm::ema emaphm::diagnosis emaphm::prognostics emaphm::degradation
                   emaphm::core)
