emaphm_add_library(NAME codegen DEPS emaphm::diagnosis emaphm::core PRIVATE_DEPS fmt::fmt)
