# Knowledge-level fusion: isolation as a posterior over failure modes (FMECA rates as priors,
# measured confusion matrices as likelihoods). Core only, so that validation (rig data),
# workflow (campaigns) and the app can all use it (docs/architecture.md).
emaphm_add_library(NAME fusion DEPS emaphm::core nlohmann_json::nlohmann_json)
