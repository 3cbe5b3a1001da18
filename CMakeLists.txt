cmake_minimum_required(VERSION 3.24)
project(twmock VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TWMOCK_WITH_MPI "Build MPI campaign support (ON when OpenMPI is found)" ON)
set(TWMOCK_SANITIZE "" CACHE STRING "Semicolon list of sanitizers, e.g. address;undefined")
option(TWMOCK_BUILD_TESTS "Build the Catch2 tests" ON)
option(TWMOCK_BUILD_BENCH "Build the benchmarks under tests/bench" ON)
option(TWMOCK_FUZZ "Build the libFuzzer targets fuzz_* (clang; scripts/fuzz.sh)" OFF)
option(TWMOCK_WITH_PYTHON "Build the Python package (python/; ON when pybind11 is found)" ON)

# Warnings on, zero in our code; never -ffast-math (it removes NaN checks).
add_compile_options(-Wall -Wextra -Wshadow)
if(TWMOCK_SANITIZE)
  foreach(s IN LISTS TWMOCK_SANITIZE)
    add_compile_options(-fsanitize=${s} -fno-omit-frame-pointer)
    add_link_options(-fsanitize=${s})
  endforeach()
  add_compile_options(-fno-sanitize-recover=all)
endif()
if(TWMOCK_FUZZ)
  # Coverage instrumentation for libFuzzer in all of our code.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # twcore's radial TW (Debian: libeigen3-dev)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_library(FFTW3_OMP_LIBRARY NAMES fftw3_omp REQUIRED)
pkg_check_modules(CFITSIO REQUIRED IMPORTED_TARGET cfitsio)
pkg_check_modules(WCSLIB REQUIRED IMPORTED_TARGET wcslib)

if(TWMOCK_WITH_MPI)
  find_package(MPI COMPONENTS C)
  if(NOT MPI_FOUND)
    message(STATUS "OpenMPI not found: building without MPI campaigns")
    set(TWMOCK_WITH_MPI OFF)
  endif()
endif()

# Version and git hash, written at every build into twmock_version.hpp
# (twmock --version, manifest.json).
set(TWMOCK_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(twmock_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${TWMOCK_GENERATED_DIR}/twmock_version.hpp -P ${CMAKE_SOURCE_DIR}/cmake/WriteVersionHeader.cmake
  BYPRODUCTS ${TWMOCK_GENERATED_DIR}/twmock_version.hpp
  COMMENT "twmock version header")

include(cmake/TwmockComponent.cmake)

add_subdirectory(twcore)
add_subdirectory(mock)
add_subdirectory(pipelines)

if(TWMOCK_WITH_PYTHON AND (TWMOCK_SANITIZE OR TWMOCK_FUZZ))
  # An instrumented module cannot load into an uninstrumented python3.
  message(STATUS "Sanitizer or fuzzing build: building without the Python package")
  set(TWMOCK_WITH_PYTHON OFF)
endif()
if(TWMOCK_WITH_PYTHON)
  # The interpreter is -DPython_EXECUTABLE=... (pip install . passes its own,
  # setup.py); by default Debian's /usr/bin/python3 (numpy, matplotlib,
  # astropy), not the first python3 on PATH.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter the module is built for")
  endif()
  find_package(Python 3 COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  if(Python_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 or Python development files not found: building without the Python package")
    set(TWMOCK_WITH_PYTHON OFF)
  endif()
endif()

if(TWMOCK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
