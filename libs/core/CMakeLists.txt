# libyaml (Debian libyaml-dev) is core's YAML event parser; it stays private to core.
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)
emaphm_add_library(NAME core DEPS fmt::fmt Eigen3::Eigen nlohmann_json::nlohmann_json
                   PRIVATE_DEPS PkgConfig::LIBYAML)
