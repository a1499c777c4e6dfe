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

# Layers. Each folder is a target whose links are the layers it may use, and
# each target's include root holds links to its own folder only: a header of a
# layer that is not linked (an upward include) is not found and the build
# fails (tests/layers checks that it does).
#   base:    core/{vec3,inline,aligned,random}.hpp, the math every layer uses
#   laws:    kernels/laws, the pure per-pair laws and their parameters -> base
#   core:    stores, scene, cells, Verlet list, Morton order, integrator,
#            bonds, generator, critical time step                     -> laws
#   kernels: the Kernel interface, reference/ and fast/                 -> core
#   ae:      events, Gutenberg-Richter, Kaiser/Felicity, picking         -> base
#   sim:     measurements, load control, energy ledger, sensors, kinetic
#            recorder                                          -> core, kernels
#   io:      case schema and configuration, CSV, HDF5, results, checkpoint,
#            XDMF, the AE analysis of a results file           -> sim, ae
#   app:     the commands, the scene builder, progress, figures       -> io
function(aedem_layer_root target)
  set(root ${CMAKE_BINARY_DIR}/layers/${target})
  foreach(rel IN LISTS ARGN)
    get_filename_component(parent ${root}/${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    if(NOT EXISTS ${root}/${rel})
      file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${rel} ${root}/${rel} SYMBOLIC)
    endif()
  endforeach()
  set(${target}_ROOT ${root} PARENT_SCOPE)
endfunction()

aedem_layer_root(base core/vec3.hpp core/inline.hpp core/aligned.hpp core/random.hpp)
add_library(aedem_base INTERFACE)
target_include_directories(aedem_base INTERFACE ${base_ROOT})

aedem_layer_root(laws kernels/laws)
add_library(aedem_laws INTERFACE)
target_include_directories(aedem_laws INTERFACE ${laws_ROOT})
target_link_libraries(aedem_laws INTERFACE aedem_base)

aedem_layer_root(core core)
add_library(aedem_core STATIC
  core/cell_grid.cpp
  core/leapfrog.cpp
  core/bond_factory.cpp
  core/critical_timestep.cpp
  core/specimen_generator.cpp
  core/fabric.cpp
  core/verlet_list.cpp
  core/morton.cpp
)
target_include_directories(aedem_core PUBLIC ${core_ROOT} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(aedem_core PUBLIC aedem_laws OpenMP::OpenMP_CXX Eigen3::Eigen PRIVATE aedem_warnings)

aedem_layer_root(kernels kernels)
add_library(aedem_kernels STATIC
  kernels/reference/reference_kernel.cpp
  kernels/fast/fast_kernel.cpp
  kernels/fast/fast_kernel_double.cpp
  kernels/fast/fast_kernel_mixed.cpp
)
target_include_directories(aedem_kernels PUBLIC ${kernels_ROOT})
target_link_libraries(aedem_kernels PUBLIC aedem_core PRIVATE aedem_warnings)

aedem_layer_root(ae ae)
add_library(aedem_ae STATIC
  ae/event_clustering.cpp
  ae/gutenberg_richter.cpp
  ae/kaiser.cpp
  ae/picking.cpp
)
target_include_directories(aedem_ae PUBLIC ${ae_ROOT})
target_link_libraries(aedem_ae PUBLIC aedem_base PRIVATE aedem_warnings)

aedem_layer_root(sim sim)
add_library(aedem_sim STATIC
  sim/measurements.cpp
  sim/loading_protocol.cpp
  sim/sensors.cpp
  sim/kinetic_recorder.cpp
  sim/simulation.cpp
)
target_include_directories(aedem_sim PUBLIC ${sim_ROOT})
target_link_libraries(aedem_sim PUBLIC aedem_kernels PRIVATE fmt::fmt aedem_warnings)

aedem_layer_root(io io)
add_library(aedem_io STATIC
  io/case_schema.cpp
  io/case_config.cpp
  io/case_spec.cpp
  io/csv_reader.cpp
  io/h5_writer.cpp
  io/results_file.cpp
  io/xdmf_writer.cpp
  io/checkpoint.cpp
  io/sha256.cpp
  io/ae_analysis.cpp
)
target_include_directories(aedem_io PUBLIC ${io_ROOT} ${HDF5_INCLUDE_DIRS})
target_link_libraries(aedem_io PUBLIC aedem_sim aedem_ae tomlplusplus::tomlplusplus fmt::fmt OpenSSL::Crypto
                      ${HDF5_C_LIBRARIES} PRIVATE aedem_warnings)

aedem_layer_root(app app)
add_library(aedem_app STATIC
  app/scene_builder.cpp
  app/figures.cpp
  app/progress.cpp
  app/run_driver.cpp
)
target_include_directories(aedem_app PUBLIC ${app_ROOT})
# `aedem plot` and `aedem study` run the scripts of tools/ from the source tree
target_compile_definitions(aedem_app PRIVATE AEDEM_PYTHON_DIR="${CMAKE_SOURCE_DIR}/tools")
target_link_libraries(aedem_app PUBLIC aedem_io PRIVATE aedem_warnings)

add_executable(aedem app/main.cpp)
target_link_libraries(aedem PRIVATE aedem_app CLI11::CLI11 aedem_warnings)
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
