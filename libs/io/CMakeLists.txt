emaphm_add_library(NAME io DEPS emaphm::core nlohmann_json::nlohmann_json PRIVATE_DEPS emaphm_hdf5)
