# The HTML report opened in headless Chromium (Debian's package, driven by playwright-core from
# tools/report-js). A fixture writes the bundled examples' outputs and their report; the browser
# test checks that every figure renders, no script error, no network request, the open time and
# a non-blank screenshot (report_browser.mjs). It skips (exit 77) only when chromium or
# playwright-core is not installed; scripts/install-deps.sh installs both, so CI runs it.
find_program(EMAPHM_NODE node)
set(bundle ${CMAKE_CURRENT_BINARY_DIR}/bundle)
add_test(NAME report_browser_bundle
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make-bundled-report.sh $<TARGET_FILE:emaphm>
                 ${bundle})
set_tests_properties(report_browser_bundle PROPERTIES FIXTURES_SETUP report_bundle TIMEOUT 600)
if(EMAPHM_NODE)
  add_test(NAME report_browser_render
           COMMAND ${EMAPHM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.mjs
                   --report ${bundle}/report.html --expect-figures 24
                   --expect-kinds design,simulation,simulation-summary,diagnosis,evaluation,prognostics-evaluation,rig-validation,twin
                   --screenshot ${bundle}/screenshot.png --dom ${bundle}/rendered-dom.html)
else()
  add_test(NAME report_browser_render
           COMMAND sh -c "echo 'SKIP: node not on PATH (apt-get install nodejs)'; exit 77")
endif()
set_tests_properties(report_browser_render PROPERTIES FIXTURES_REQUIRED report_bundle
                     SKIP_RETURN_CODE 77 TIMEOUT 180)
