# Tests that exercise several libraries together (e.g. the simulator feeding diagnosis).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(t ${tests})
  get_filename_component(stem ${t} NAME_WE)
  emaphm_add_test(NAME integration_${stem} SOURCES ${t}
                  LIBS emaphm::ema emaphm::design emaphm::diagnosis emaphm::validation
                  emaphm::workflow emaphm::prognostics emaphm::io emaphm::report emaphm_cli)
endforeach()
