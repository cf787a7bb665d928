# Helpers shared by every library. Each library exposes only its own include/ directory, so an
# include of a library that is not a declared dependency fails to compile.

function(emaphm_set_warnings target)
  # -Wno-restrict: GCC 12 false positive on std::string at -O3 (GCC bug 105329).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                         $<$<BOOL:${EMAPHM_WERROR}>:-Werror>)
endfunction()

if(EMAPHM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# EMAPHM_UNITY_BUILD compiles a library's sources as unity batches (CMake UNITY_BUILD): the
# headers every file of a library includes (Eigen, nlohmann/json, the project's own) are parsed
# once per batch instead of once per file. scripts/test.sh (one full build, CI) turns it on;
# an incremental developer build keeps it off (one edited file recompiles only itself).
function(emaphm_unity target)
  if(EMAPHM_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${EMAPHM_UNITY_BATCH_SIZE})
  endif()
endfunction()

# emaphm_add_library(NAME <name> [DEPS <public deps>...] [PRIVATE_DEPS <deps>...]
#                    [NO_SANITIZER_TESTS])
# Sources: src/*.cc; public headers: include/emaphm/<name>/*.h; tests: test/*_test.cc, each a
# GoogleTest executable named <name>_<file>_test linked with the library.
function(emaphm_add_library)
  cmake_parse_arguments(ARG "NO_SANITIZER_TESTS" "NAME" "DEPS;PRIVATE_DEPS;TEST_DEPS" ${ARGN})
  set(dir ${CMAKE_CURRENT_SOURCE_DIR})
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/src/*.cc)
  file(GLOB hdrs CONFIGURE_DEPENDS ${dir}/include/emaphm/${ARG_NAME}/*.h)
  set(target emaphm_${ARG_NAME})
  if(NOT srcs)  # a library still being written: keep the target linkable
    set(stub ${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}_empty.cc)
    file(WRITE ${stub} "// no sources yet\n")
    set(srcs ${stub})
  endif()
  add_library(${target} STATIC ${srcs} ${hdrs})
  add_library(emaphm::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${dir}/include>
                             PRIVATE ${dir}/src)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_definitions(${target} PRIVATE EMAPHM_VERSION="${PROJECT_VERSION}")
  emaphm_set_warnings(${target})
  emaphm_unity(${target})
  if(EMAPHM_BUILD_TESTS AND NOT (EMAPHM_SANITIZE AND ARG_NO_SANITIZER_TESTS))
    file(GLOB tests CONFIGURE_DEPENDS ${dir}/test/*_test.cc)
    foreach(t ${tests})
      get_filename_component(stem ${t} NAME_WE)
      # tests/support holds helpers shared by the tests of several libraries (counting_new.h);
      # only the tests that include one get the directory (the others' commands are unchanged).
      file(STRINGS ${t} support REGEX "#include \"counting_new.h\"")
      set(support_dir "")
      if(support)
        set(support_dir ${PROJECT_SOURCE_DIR}/tests/support)
      endif()
      emaphm_add_test(NAME ${ARG_NAME}_${stem} SOURCES ${t}
                      LIBS ${target} ${ARG_TEST_DEPS} INCLUDES ${dir}/src ${support_dir})
    endforeach()
  endif()
endfunction()

# The options every test translation unit is compiled with (the test executables and the
# precompiled header they share must agree, or GCC rejects the header).
function(emaphm_test_options target)
  target_link_libraries(${target} PRIVATE emaphm::core GTest::gtest GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    EMAPHM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EMAPHM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    EMAPHM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  emaphm_set_warnings(${target})
  # Test code is GoogleTest scaffolding around calls into the optimised libraries. In Release
  # it is compiled at -O1 (about a third less compile time than -O3 per test file, CI builds
  # ~95); under the sanitizers at -O0 (the libraries keep -O1): 19.6 -> 8.4 s CPU for
  # core's yaml_test, BENCHMARKS.md "Build and CI time". No result changes: ISO C++ mode keeps
  # floating-point contraction off at every level.
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O1>
                         $<$<BOOL:${EMAPHM_SANITIZE}>:-O0>)
endfunction()

# EMAPHM_TEST_PCH: the test executables share one precompiled header of GoogleTest, Eigen,
# nlohmann/json, fmt and the standard headers (tests/support/test_pch.h). scripts/test.sh turns
# it on for the sanitizer pass, where test code is compiled at -O0. With optimised test code
# (Release, -O1) GCC 12 reports false -Warray-bounds inside libstdc++'s std::string through the
# header in six test files, so the Release pass does without it. Incremental developer builds
# keep it off: ccache does not cache a compile that uses a precompiled header.
function(emaphm_test_pch target)
  if(NOT EMAPHM_TEST_PCH)
    return()
  endif()
  if(NOT TARGET emaphm_test_pch)
    # An executable like the tests (not a test), so it gets their flags by construction: with
    # the Python module on, libraries are compiled -fPIC and executables not
    # (cmake/EmaphmPython.cmake), and GCC refuses a header built as position-independent code.
    add_executable(emaphm_test_pch ${PROJECT_SOURCE_DIR}/tests/support/test_pch.cc)
    target_link_libraries(emaphm_test_pch PRIVATE GTest::gtest_main)
    emaphm_test_options(emaphm_test_pch)
    target_precompile_headers(emaphm_test_pch PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/test_pch.h)
  endif()
  target_precompile_headers(${target} REUSE_FROM emaphm_test_pch)
endfunction()

# emaphm_add_test(NAME <name> SOURCES <files> LIBS <libs> [INCLUDES <dirs>])
function(emaphm_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;INCLUDES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_include_directories(${ARG_NAME} PRIVATE ${ARG_INCLUDES})
  emaphm_test_options(${ARG_NAME})
  emaphm_test_pch(${ARG_NAME})
  gtest_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}." DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()
