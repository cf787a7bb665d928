# Prognostics: the particle-filter prognoser, RUL prediction, Saxena et al. metrics,
# synthetic-law evaluation and health indicators. Depends on core and degradation.
emaphm_add_library(NAME prognostics DEPS emaphm::degradation emaphm::core
                   nlohmann_json::nlohmann_json)
