# Decides EMAPHM_BUILD_PYTHON before the libraries are added: the module links the static
# libraries into a shared object, so they are compiled as position-independent code then.
# -fno-semantic-interposition keeps the code the compiler generates for the executables as it
# is without -fPIC (calls within a library may still be inlined).
set(_emaphm_python_default OFF)
if(NOT EMAPHM_SANITIZE)
  # Debian's interpreter (the one python3-numpy and python3-pybind11 are built for), not one
  # earlier on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(Python_FOUND AND Python_NumPy_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(_emaphm_python_default ON)
    endif()
  endif()
endif()
option(EMAPHM_BUILD_PYTHON "Build the Python module emaphm (build/python)" ${_emaphm_python_default})
if(EMAPHM_BUILD_PYTHON)
  if(EMAPHM_SANITIZE)
    message(FATAL_ERROR "EMAPHM_BUILD_PYTHON needs EMAPHM_SANITIZE=OFF (the interpreter is not instrumented)")
  endif()
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "EMAPHM_BUILD_PYTHON: install python3-dev python3-numpy python3-pybind11 (scripts/install-deps.sh)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
  message(STATUS "Python module: ${Python_EXECUTABLE} (${Python_VERSION}), numpy ${Python_NumPy_VERSION}, pybind11 ${pybind11_VERSION}")
endif()
