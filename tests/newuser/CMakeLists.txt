# What a new user meets (issue 18): the README tour run top to bottom as written (commands
# extracted from README.md, short durations where the README says so), and the mistakes a
# newcomer makes (each check names the issue item it covers). Both scripts take the emaphm
# binary and the source tree, so they can be pointed at an older binary to see them fail.
# Under the sanitizers only the mistakes run (error paths, files, signals): the tour and the
# healthy scenarios are long simulations whose code the unit tests cover under ASan.
add_test(NAME newuser_mistakes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mistakes_test.sh $<TARGET_FILE:emaphm>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(newuser_mistakes PROPERTIES TIMEOUT 600)
if(NOT EMAPHM_SANITIZE)
  add_test(NAME newuser_tour
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tour_test.sh $<TARGET_FILE:emaphm>
                   ${PROJECT_SOURCE_DIR})
  add_test(NAME newuser_healthy_scenarios
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/healthy_test.sh $<TARGET_FILE:emaphm>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(newuser_tour newuser_healthy_scenarios PROPERTIES TIMEOUT 600)
endif()
