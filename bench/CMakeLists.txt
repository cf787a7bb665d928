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
