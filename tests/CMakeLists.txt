find_package(doctest REQUIRED)

add_executable(aedem_tests
  test_main.cpp
  test_bond_two_spheres.cpp
  test_bonded_rest.cpp
  test_local_damping.cpp
  test_rolling_resistance.cpp
  test_twisting_resistance.cpp
  test_contact.cpp
  test_elastic_cluster.cpp
  test_timestep.cpp
  test_thread_governor.cpp
  test_record_gather.cpp
  test_generator.cpp
  test_cells.cpp
  test_domain_decomposition.cpp
  test_case_config.cpp
  test_kernel_equivalence.cpp
  test_ae.cpp
  test_loading_protocol.cpp
  test_break_log.cpp
  test_sensors.cpp
  test_moment_tensor.cpp
  test_dynamic_moment.cpp
  test_location.cpp
  test_wave_location.cpp
  test_strain_gauges.cpp
  test_simulation.cpp
  test_schedule.cpp
  test_results_rebuild.cpp
)
target_link_libraries(aedem_tests PRIVATE aedem_app doctest::doctest aedem_warnings)
add_test(NAME unit COMMAND aedem_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

add_test(NAME bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/run_bad_inputs.sh $<TARGET_FILE:aedem>)

# The end-to-end scripts name their tests themselves (`--list`): one test_NAME
# function is one ctest test PREFIX_NAME; an edited script reconfigures.
function(aedem_e2e_names script out)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/${script})
  execute_process(COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/${script} --list
                  OUTPUT_VARIABLE names RESULT_VARIABLE failed OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(failed OR names STREQUAL "")
    message(FATAL_ERROR "tests/e2e/${script} --list named no tests")
  endif()
  string(REPLACE "\n" ";" names "${names}")
  set(${out} ${names} PARENT_SCOPE)
endfunction()
foreach(pair runs:e2e faults:faults stability:stability rock:rock)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 script)
  list(GET pair 1 prefix)
  aedem_e2e_names(test_${script}.py names)
  foreach(name IN LISTS names)
    add_test(NAME ${prefix}_${name}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_${script}.py $<TARGET_FILE:aedem> ${name}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  endforeach()
endforeach()
add_subdirectory(layers)

# the sources as clang-format writes them, and their size rules (files, and functions in app/ io/ sim/)
add_test(NAME source_format COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_format.sh)
add_test(NAME source_sizes COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_sizes.py ${CMAKE_SOURCE_DIR})

# the README's tables are what the committed results give
add_test(NAME docs_tables COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/docs_tables.py --check)

# the Python module (pytest): the same runs as the binary, views, Ctrl-C, statistics, install, examples
if(TARGET aedem_python)
  foreach(name module install)
    add_test(NAME python_${name}
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${name}.py
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(python_${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;AEDEM_BINARY=$<TARGET_FILE:aedem>;AEDEM_BUILD=${CMAKE_BINARY_DIR}")
  endforeach()
endif()

# The MPI layer on 1 to 4 ranks (oversubscribed on a 2-core machine). Open MPI
# refuses to run as root unless told, and in a container its shared-memory
# transport cannot always map another process's memory: both set here.
if(TARGET aedem_mpi)
  add_executable(mpi_tests mpi/mpi_main.cpp mpi/test_halo_exchange.cpp mpi/test_distributed_kernel.cpp
                         mpi/test_kernel_state_records.cpp)
  target_link_libraries(mpi_tests PRIVATE aedem_mpi doctest::doctest aedem_warnings)
  foreach(np 1 2 3 4)
    add_test(NAME mpi_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:mpi_tests> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(mpi_np${np} PROPERTIES TIMEOUT 120
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMP_NUM_THREADS=1")
  endforeach()
  # `mpirun -np N aedem run` against the one-rank run
  aedem_e2e_names(test_mpi.py mpi_names)
  foreach(name IN LISTS mpi_names)
    add_test(NAME mpi_run_${name}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_mpi.py $<TARGET_FILE:aedem> ${MPIEXEC_EXECUTABLE} ${name}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(mpi_run_${name} PROPERTIES TIMEOUT 900
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")
  endforeach()
endif()
