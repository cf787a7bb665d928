file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(b ${benches})
  get_filename_component(stem ${b} NAME_WE)
  add_executable(${stem} ${b})
  target_link_libraries(${stem} PRIVATE emaphm::ema emaphm::design emaphm::diagnosis
                        emaphm::validation emaphm::workflow emaphm::io emaphm_cli
                        benchmark::benchmark)
  target_compile_definitions(${stem} PRIVATE EMAPHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EMAPHM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  emaphm_set_warnings(${stem})
endforeach()

# yaml_bench compares core's reader with the parsers it was chosen against; each comparison is
# built only when its package is installed (scripts/install-deps.sh installs them).
pkg_check_modules(BENCH_LIBYAML QUIET IMPORTED_TARGET yaml-0.1)
pkg_check_modules(BENCH_LIBFYAML QUIET IMPORTED_TARGET libfyaml)
find_package(yaml-cpp QUIET)
if(TARGET PkgConfig::BENCH_LIBYAML)
  target_link_libraries(yaml_bench PRIVATE PkgConfig::BENCH_LIBYAML)
  target_compile_definitions(yaml_bench PRIVATE EMAPHM_BENCH_LIBYAML)
endif()
if(TARGET PkgConfig::BENCH_LIBFYAML)
  target_link_libraries(yaml_bench PRIVATE PkgConfig::BENCH_LIBFYAML)
  target_compile_definitions(yaml_bench PRIVATE EMAPHM_BENCH_LIBFYAML)
endif()
if(TARGET yaml-cpp)
  target_link_libraries(yaml_bench PRIVATE yaml-cpp)
  target_compile_definitions(yaml_bench PRIVATE EMAPHM_BENCH_YAML_CPP)
endif()

# codegen_bench runs the monitor generated from the bundled config (libs/codegen, issue 16).
set(codegen_dir ${CMAKE_CURRENT_BINARY_DIR}/codegen_monitor)
add_custom_command(
  OUTPUT ${codegen_dir}/monitor.c ${codegen_dir}/monitor.h
  COMMAND emaphm codegen monitor ${PROJECT_SOURCE_DIR}/examples/diagnosis/landing-gear.yaml
          -o ${codegen_dir}
  DEPENDS emaphm ${PROJECT_SOURCE_DIR}/examples/diagnosis/landing-gear.yaml
          ${PROJECT_SOURCE_DIR}/examples/diagnosis/landing-gear.calibration.json
  COMMENT "emaphm codegen monitor (bench)")
target_sources(codegen_bench PRIVATE ${codegen_dir}/monitor.c)
set_source_files_properties(${codegen_dir}/monitor.c PROPERTIES
                            COMPILE_OPTIONS "-std=c99;-O2;-ffp-contract=off")
target_include_directories(codegen_bench PRIVATE ${codegen_dir})
target_link_libraries(codegen_bench PRIVATE emaphm::codegen)
# The monitor's detection against the full pipeline's (docs/codegen.md); not a benchmark.
add_executable(codegen_compare codegen_compare.cc)
target_link_libraries(codegen_compare PRIVATE emaphm::codegen emaphm::workflow fmt::fmt)
target_compile_definitions(codegen_compare PRIVATE EMAPHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
emaphm_set_warnings(codegen_compare)
