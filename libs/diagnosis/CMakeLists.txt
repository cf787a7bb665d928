emaphm_add_library(NAME diagnosis DEPS emaphm::core nlohmann_json::nlohmann_json
                   PRIVATE_DEPS Ceres::ceres)
