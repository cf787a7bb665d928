emaphm_add_library(NAME sim DEPS emaphm::core PRIVATE_DEPS emaphm_sundials)
