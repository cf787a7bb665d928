emaphm_add_library(NAME design DEPS emaphm::core nlohmann_json::nlohmann_json)
