emaphm_add_library(NAME diagnosis DEPS emaphm::core nlohmann_json::nlohmann_json
                   PRIVATE_DEPS Ceres::ceres)
target_compile_options(emaphm_diagnosis PRIVATE -ffp-contract=off)  # onboard_monitor.h: bit-equal to the generated C
