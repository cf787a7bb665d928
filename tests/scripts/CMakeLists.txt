# The scripts shipped in examples/ that compute figures (Python standard library only): their
# arithmetic against hand-worked reports.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME scripts_envelope_scorecard
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/envelope_scorecard_test.py)
endif()
# The whole script on a tiny draw (the simulations are slow under the sanitizers, and the code
# they run is unit-tested there).
if(Python3_Interpreter_FOUND AND NOT EMAPHM_SANITIZE)
  add_test(NAME scripts_envelope_scorecard_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/envelope_scorecard_smoke.sh
                   $<TARGET_FILE:emaphm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(scripts_envelope_scorecard_smoke PROPERTIES TIMEOUT 300)
endif()
