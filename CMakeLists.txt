cmake_minimum_required(VERSION 3.25)
project(aedem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(AEDEM_WERROR "Treat warnings as errors (CI)" OFF)
option(AEDEM_NATIVE "Optimise for the building machine's CPU" ON)
option(AEDEM_BUILD_TESTS "Build the tests" ON)
option(AEDEM_BUILD_BENCH "Build the benchmarks" ON)
# Sanitizer builds for CI: "address,undefined" or "thread" (a separate build folder each).
set(AEDEM_SANITIZE "" CACHE STRING "-fsanitize= list for every target (empty: none)")
if(AEDEM_SANITIZE)
  add_compile_options(-fsanitize=${AEDEM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g)
  add_link_options(-fsanitize=${AEDEM_SANITIZE})
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto) # SHA-256 of case texts

add_library(aedem_warnings INTERFACE)
target_compile_options(aedem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
# sqrt may not set errno: otherwise every sqrt is a side effect that keeps
# loops from being if-converted and vectorised. Nothing reads errno after math.
target_compile_options(aedem_warnings INTERFACE -fno-math-errno)
# Nothing enables FP traps either: without this GCC will not if-convert a
# select whose arm converts a double to float (it "could trap"), and the
# mixed-precision loops stay scalar. Values are unchanged (no reassociation).
target_compile_options(aedem_warnings INTERFACE -fno-trapping-math)
if(AEDEM_WERROR)
  target_compile_options(aedem_warnings INTERFACE -Werror)
endif()
if(AEDEM_NATIVE)
  target_compile_options(aedem_warnings INTERFACE -march=native)
endif()

# Version string stored in every output file.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE AEDEM_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT AEDEM_GIT)
  set(AEDEM_GIT "unknown")
endif()
configure_file(core/version.hpp.in ${CMAKE_BINARY_DIR}/generated/core/version.hpp @ONLY)

# core + kernels: no file formats
add_library(aedem_core STATIC
  core/cell_grid.cpp
  core/leapfrog.cpp
  core/bond_factory.cpp
  core/critical_timestep.cpp
  core/specimen_generator.cpp
  core/measurements.cpp
  core/fabric.cpp
  core/loading_protocol.cpp
  core/ae/event_clustering.cpp
  core/ae/gutenberg_richter.cpp
  core/ae/kaiser.cpp
  core/ae/picking.cpp
  core/ae/kinetic_recorder.cpp
  core/sensors.cpp
  kernels/reference/reference_kernel.cpp
  kernels/fast/fast_kernel.cpp
  kernels/fast/fast_kernel_double.cpp
  kernels/fast/fast_kernel_mixed.cpp
  core/verlet_list.cpp
  core/morton.cpp
)
target_include_directories(aedem_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(aedem_core PUBLIC OpenMP::OpenMP_CXX Eigen3::Eigen PRIVATE aedem_warnings)

# io: case files, CSV, HDF5, the run driver
add_library(aedem_io STATIC
  io/case_schema.cpp
  io/case_config.cpp
  io/csv_reader.cpp
  io/scene_builder.cpp
  io/h5_writer.cpp
  io/results_file.cpp
  io/xdmf_writer.cpp
  io/checkpoint.cpp
  io/sha256.cpp
  io/figures.cpp
  io/progress.cpp
  io/run_driver.cpp
  io/ae_analysis.cpp
)
target_include_directories(aedem_io PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
# `aedem plot` runs the plotting script from the source tree
target_compile_definitions(aedem_io PRIVATE AEDEM_PYTHON_DIR="${CMAKE_SOURCE_DIR}/io/python")
target_link_libraries(aedem_io PUBLIC aedem_core tomlplusplus::tomlplusplus fmt::fmt OpenSSL::Crypto ${HDF5_C_LIBRARIES}
                      PRIVATE aedem_warnings)

add_executable(aedem io/main.cpp)
target_link_libraries(aedem PRIVATE aedem_io CLI11::CLI11 aedem_warnings)
set_target_properties(aedem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(AEDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# libFuzzer targets (clang; configure with AEDEM_SANITIZE=address,undefined,fuzzer-no-link)
option(AEDEM_FUZZ "Build the libFuzzer targets in tests/fuzz" OFF)
if(AEDEM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(AEDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
