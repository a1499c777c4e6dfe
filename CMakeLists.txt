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

# Position-independent throughout: the Python module links the same static
# layers as the binary (Debian builds executables as PIE anyway).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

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
# Fused multiply-adds only where the source writes them: GCC otherwise fuses
# a * b + c wherever it likes (in ISO C++ mode too), and its choice differs
# between the step's specialisations, so turning on a recorder (the energy
# budget) or building with clang changed the round-off and, through the
# breakage cascade, the run. Costs 5-10 % of a step (measured).
target_compile_options(aedem_warnings INTERFACE -ffp-contract=off)
if(AEDEM_WERROR)
  target_compile_options(aedem_warnings INTERFACE -Werror)
  # GCC 12's own AVX-512 intrinsics (_mm512_undefined_pd in avx512fintrin.h)
  # trip -Wmaybe-uninitialized wherever Eigen's packet code is inlined, so a
  # -march=native build on an AVX-512 machine failed (GCC bug 105593, fixed
  # in 13). The warning stays on and printed; only its promotion to an error
  # goes for those compilers.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(aedem_warnings INTERFACE -Wno-error=maybe-uninitialized)
  endif()
endif()
if(AEDEM_NATIVE)
  target_compile_options(aedem_warnings INTERFACE -march=native)
endif()

# Version string stored in every output file: written at configure time and
# refreshed before every build (a commit or an edit after configuring changes it).
set(AEDEM_VERSION_HPP ${CMAKE_BINARY_DIR}/generated/core/version.hpp)
set(AEDEM_VERSION_ARGS -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${AEDEM_VERSION_HPP}
    -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${AEDEM_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/core/version.cmake)
add_custom_target(aedem_version
  COMMAND ${CMAKE_COMMAND} ${AEDEM_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/core/version.cmake
  BYPRODUCTS ${AEDEM_VERSION_HPP}
  COMMENT "version.hpp from git describe")

# Layers. Each folder is a target whose links are the layers it may use, and
# each target's include root holds links to its own folder only: a header of a
# layer that is not linked (an upward include) is not found and the build
# fails (tests/layers checks that it does).
#   base:    core/{vec3,inline,aligned,random}.hpp, the math every layer uses,
#            core/case_keys.hpp, how a part declares and reads case keys
#   laws:    laws/, the pure per-pair laws and their parameters -> base
#   core:    stores, scene, cells, Verlet list, Morton order, integrator,
#            bonds, generator, critical time step                     -> laws
#   kernels: the Kernel interface, reference/ and fast/                 -> core
#   ae:      events, Gutenberg-Richter, Kaiser/Felicity, picking         -> base
#   sim:     measurements, load control, energy ledger, sensors, kinetic
#            and moment-tensor recorders               -> core, kernels, ae
#   io:      case schema and configuration, CSV, HDF5, results, checkpoint,
#            XDMF, the AE analysis of a results file           -> sim, ae
#   app:     the commands, the scene builder, progress, figures       -> io
# aedem_layer(NAME EXPOSE paths... [SOURCES files...] [LINKS targets...]):
# the target aedem_NAME whose include root links to the exposed paths only.
function(aedem_layer name)
  cmake_parse_arguments(L "" "" "EXPOSE;SOURCES;LINKS" ${ARGN})
  set(root ${CMAKE_BINARY_DIR}/layers/${name})
  foreach(rel IN LISTS L_EXPOSE)
    get_filename_component(parent ${root}/${rel} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    if(NOT EXISTS ${root}/${rel})
      file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${rel} ${root}/${rel} SYMBOLIC)
    endif()
  endforeach()
  if(L_SOURCES)
    add_library(aedem_${name} STATIC ${L_SOURCES})
    target_include_directories(aedem_${name} PUBLIC ${root})
    target_link_libraries(aedem_${name} PUBLIC ${L_LINKS} PRIVATE aedem_warnings)
  else()
    add_library(aedem_${name} INTERFACE)
    target_include_directories(aedem_${name} INTERFACE ${root})
    target_link_libraries(aedem_${name} INTERFACE ${L_LINKS})
  endif()
endfunction()

aedem_layer(base EXPOSE core/vec3.hpp core/inline.hpp core/aligned.hpp core/random.hpp core/case_keys.hpp)
aedem_layer(laws EXPOSE laws LINKS aedem_base)
aedem_layer(core EXPOSE core
  SOURCES core/cell_grid.cpp core/leapfrog.cpp core/bond_factory.cpp core/critical_timestep.cpp
          core/specimen_generator.cpp core/fabric.cpp core/verlet_list.cpp core/morton.cpp
          core/domain_decomposition.cpp
  LINKS aedem_laws OpenMP::OpenMP_CXX Eigen3::Eigen)
target_include_directories(aedem_core PUBLIC ${CMAKE_BINARY_DIR}/generated) # core/version.hpp
add_dependencies(aedem_core aedem_version) # its dependents, which include the header, wait for it
aedem_layer(kernels EXPOSE kernels
  SOURCES kernels/reference/reference_kernel.cpp kernels/fast/fast_kernel.cpp kernels/fast/fast_kernel_double.cpp
          kernels/fast/fast_kernel_mixed.cpp
  LINKS aedem_core)
aedem_layer(ae EXPOSE ae
  SOURCES ae/event_clustering.cpp ae/gutenberg_richter.cpp ae/kaiser.cpp ae/picking.cpp ae/moment_tensor.cpp
          ae/location.cpp ae/pipeline.cpp ae/wave_speed.cpp
  LINKS aedem_base Eigen3::Eigen)
aedem_layer(sim EXPOSE sim
  SOURCES sim/measurements.cpp sim/strain_gauges.cpp sim/confinement.cpp sim/loading_protocol.cpp sim/sensors.cpp sim/kinetic_recorder.cpp sim/simulation.cpp
          sim/thread_governor.cpp sim/protocols/load_protocol.cpp sim/protocols/monotonic.cpp sim/protocols/cyclic.cpp
          sim/protocols/confined.cpp sim/protocols/lateral_servo.cpp sim/protocols/stress_rate.cpp sim/source_forces.cpp sim/moment_recorder.cpp sim/active_source.cpp sim/softening_recorder.cpp
  LINKS aedem_kernels aedem_ae)
target_link_libraries(aedem_sim PRIVATE fmt::fmt)
aedem_layer(io EXPOSE io
  SOURCES io/case_schema.cpp io/case_config.cpp io/case_spec.cpp io/csv_reader.cpp io/catalogue_columns.cpp io/h5_writer.cpp io/h5_rebuild.cpp
          io/results_file.cpp io/results_recorders.cpp io/xdmf_writer.cpp io/checkpoint.cpp io/sha256.cpp io/ae_analysis.cpp
          io/analysis_write.cpp io/analysis_sensors.cpp io/analysis_moments.cpp io/analysis_location.cpp io/analysis_readings.cpp
  LINKS aedem_sim aedem_ae tomlplusplus::tomlplusplus fmt::fmt OpenSSL::Crypto ${HDF5_C_LIBRARIES})
target_include_directories(aedem_io PUBLIC ${HDF5_INCLUDE_DIRS})
# mpi: running one scene on many ranks over MPI (the halo exchange, the
# distributed kernel; the decomposition itself is geometry, in core) -> kernels
option(AEDEM_MPI "Build the MPI layer and its mpirun tests (Open MPI: libopenmpi-dev)" ON)
if(AEDEM_MPI AND NOT AEDEM_SANITIZE)
  find_package(MPI REQUIRED COMPONENTS CXX)
  aedem_layer(mpi EXPOSE mpi SOURCES mpi/halo_exchange.cpp mpi/break_log_merge.cpp mpi/distributed_kernel.cpp mpi/mirrored_kernel.cpp mpi/gather.cpp mpi/kernel_state_records.cpp
    LINKS aedem_kernels MPI::MPI_CXX)
endif()
aedem_layer(app EXPOSE app
  SOURCES app/scene_builder.cpp app/figures.cpp app/progress.cpp app/run_driver.cpp app/case_run.cpp app/run_setup.cpp
          app/run_report.cpp app/kernel_factory.cpp app/resume_checks.cpp app/analysis_console.cpp app/output_lock.cpp app/stop_signal.cpp app/disk_space.cpp
          app/mpi_launch.cpp app/plausibility.cpp app/run_status.cpp app/active_sources.cpp
  LINKS aedem_io)
if(TARGET aedem_mpi) # `mpirun -np N aedem run CASE`
  target_link_libraries(aedem_app PUBLIC aedem_mpi)
  target_compile_definitions(aedem_app PRIVATE AEDEM_HAVE_MPI)
endif()
# `aedem plot` and `aedem study` run the scripts of tools/: installed beside
# the binary, else the source tree's; with the Python found here unless told
# otherwise (app/figures.hpp)
# Debian's Python (with python3-h5py, -numpy, -matplotlib) before any other python3 on PATH
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter)
set(AEDEM_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE FILEPATH "the Python that draws the figures (AEDEM_PYTHON overrides it at run time)")
set(AEDEM_INSTALL_TOOLS share/aedem/tools)
target_compile_definitions(aedem_app PRIVATE AEDEM_SOURCE_TOOLS="${CMAKE_SOURCE_DIR}/tools"
                           AEDEM_TOOLS_FROM_BINARY="../${AEDEM_INSTALL_TOOLS}"
                           AEDEM_CONFIGURED_PYTHON="${AEDEM_PYTHON_EXECUTABLE}")

add_executable(aedem app/main.cpp)
target_link_libraries(aedem PRIVATE aedem_app CLI11::CLI11 aedem_warnings)
set_target_properties(aedem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Python module (build/python/aedem; not in sanitizer builds, whose
# runtime a plain Python cannot load)
option(AEDEM_PYTHON "Build the Python module" ON)
if(AEDEM_PYTHON AND NOT AEDEM_SANITIZE)
  add_subdirectory(python)
endif()

install(TARGETS aedem RUNTIME DESTINATION bin)
install(FILES tools/plot.py tools/study.py tools/ensemble.py tools/calibrate.py tools/summarize.py tools/compare_runs.py
              tools/triaxial.py
        DESTINATION ${AEDEM_INSTALL_TOOLS})
# the cases (the paper's, the rock tests, the scenes, the stability and study cases) and the Python examples,
# so an installed aedem runs them from any folder; the committed results stay in the source tree
install(DIRECTORY cases/ DESTINATION share/aedem/cases PATTERN "results" EXCLUDE)
install(DIRECTORY examples/ DESTINATION share/aedem/examples)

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
