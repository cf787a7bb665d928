# Tests that exercise several libraries together (e.g. the simulator feeding diagnosis).
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
# Under the sanitizers (CI's second pass) the tests that reproduce reference figures over long
# simulated or recorded runs are left out: their code paths are the library code the unit tests
# run under ASan, and the same numbers under instrumentation cost more CI time than all the rest.
# The CLI, bad-input and streaming tests (files, options, error paths) do run.
set(EMAPHM_SANITIZE_SKIP sim_reference_test diagnosis_reference_test diagnosis_efficiency_test
    validate_cranfield_test prognostics_cranfield_test codegen_replay_test
    campaign_mpi_cli_test)  # the MPI runtime's own allocations (libs/cluster/CMakeLists.txt)
foreach(t ${tests})
  get_filename_component(stem ${t} NAME_WE)
  if(EMAPHM_SANITIZE AND stem IN_LIST EMAPHM_SANITIZE_SKIP)
    continue()
  endif()
  emaphm_add_test(NAME integration_${stem} SOURCES ${t}
                  LIBS emaphm::ema emaphm::design emaphm::diagnosis emaphm::validation
                  emaphm::workflow emaphm::prognostics emaphm::io emaphm::report emaphm_cli)
endforeach()
# The generated monitor's replay compiles C with the host compiler (libs/codegen, issue 16);
# under the sanitizers it is left out with the reference tests above (the generated C is not
# instrumented; OnboardMonitor's unit tests run under ASan).
if(TARGET integration_codegen_replay_test)
  target_compile_definitions(integration_codegen_replay_test PRIVATE
                             EMAPHM_C_COMPILER="${CMAKE_C_COMPILER}")
endif()
# `mpirun -n 2 emaphm campaign run` (libs/cluster).
if(TARGET integration_campaign_mpi_cli_test)
  target_compile_definitions(integration_campaign_mpi_cli_test PRIVATE
                             EMAPHM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
