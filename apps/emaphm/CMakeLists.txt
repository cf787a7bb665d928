# The CLI: main.cc plus one file per subcommand. Command files only parse options, call a
# library and print; no product logic lives here. Everything except main.cc goes into a small
# library so integration tests and benchmarks can drive commands in-process.
file(GLOB cmd_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM cmd_srcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(emaphm_cli STATIC ${cmd_srcs})
# libgvc (Debian libgraphviz-dev): `design graph -o model.svg` lays the graph out in-process.
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc)
target_include_directories(emaphm_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(emaphm_cli PUBLIC emaphm::ema emaphm::design emaphm::diagnosis
                      emaphm::validation emaphm::fusion emaphm::workflow emaphm::io emaphm::report
                      emaphm::prognostics emaphm::codegen emaphm::cluster emaphm::twin CLI11::CLI11
                      fmt::fmt PRIVATE PkgConfig::GVC)
target_compile_definitions(emaphm_cli PRIVATE EMAPHM_VERSION="${PROJECT_VERSION}")
emaphm_set_warnings(emaphm_cli)
emaphm_unity(emaphm_cli)
add_executable(emaphm main.cc)
target_link_libraries(emaphm PRIVATE emaphm_cli)
target_compile_definitions(emaphm PRIVATE EMAPHM_VERSION="${PROJECT_VERSION}")
emaphm_set_warnings(emaphm)
