# The Python package emaphm (docs/python.md): the extension module emaphm._core, built from the
# libraries, and the pure-Python layer beside it, laid out in build/python so that
# PYTHONPATH=build/python imports the package from the build tree.
set(EMAPHM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
pybind11_add_module(emaphm_python MODULE src/module.cc src/common.cc src/workflow.cc)
set_target_properties(emaphm_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${EMAPHM_PYTHON_DIR}/emaphm)
target_link_libraries(emaphm_python PRIVATE emaphm::ema emaphm::design emaphm::diagnosis
                      emaphm::workflow emaphm::io emaphm::prognostics fmt::fmt)
target_compile_definitions(emaphm_python PRIVATE EMAPHM_VERSION="${PROJECT_VERSION}")
emaphm_set_warnings(emaphm_python)
# Python's own headers are not -Wpedantic/-Wshadow clean.
target_compile_options(emaphm_python PRIVATE -Wno-pedantic)

file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/emaphm/*.py)
foreach(f ${py_sources})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${EMAPHM_PYTHON_DIR}/emaphm/${name} COPYONLY)
endforeach()

if(EMAPHM_BUILD_TESTS)
  # One ctest per test file (pytest, Debian's python3-pytest), run from the repository root
  # against the package in the build tree and the CLI of the same build.
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(stem ${t} NAME_WE)
    add_test(NAME python_${stem}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python_${stem} PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${EMAPHM_PYTHON_DIR};EMAPHM_CLI=$<TARGET_FILE:emaphm>")
  endforeach()
endif()
