emaphm_add_library(NAME validation DEPS emaphm::monitor emaphm::fusion emaphm::core)
