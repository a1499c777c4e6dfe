find_package(doctest REQUIRED)

add_executable(aedem_tests
  test_main.cpp
  test_bond_two_spheres.cpp
  test_bonded_rest.cpp
  test_local_damping.cpp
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
  test_location.cpp
  test_strain_gauges.cpp
  test_simulation.cpp
  test_results_rebuild.cpp
)
target_link_libraries(aedem_tests PRIVATE aedem_app doctest::doctest aedem_warnings)
add_test(NAME unit COMMAND aedem_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

add_test(NAME bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/run_bad_inputs.sh $<TARGET_FILE:aedem>)

foreach(name instability refusal layout two_spheres sphere_rests_on_platen killed_run_is_readable lab_catalogue
             determinism deterministic_mode recorders_leave_physics kaiser_cyclic snapshots paraview_xdmf plots reduced_study restart_equal
             resume_refusals energy_balance paper_specimen_balance
             kill_resume ensemble calibrate)
  add_test(NAME e2e_${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_runs.py $<TARGET_FILE:aedem> ${name}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

foreach(name one_writer simultaneous_runs signals stop_during_figures newline_override resume_anywhere figures_without_data disk_full damaged_results surprises)
  add_test(NAME faults_${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_faults.py $<TARGET_FILE:aedem> ${name}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()

foreach(name stiff polydisperse tiny_particles impact critical_dt undamped_cluster zero_strength large_overlaps leaving_domain)
  add_test(NAME stability_${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_stability.py $<TARGET_FILE:aedem> ${name}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()
foreach(name servo bulk_modulus resume envelope direct_tension brazilian)
  add_test(NAME rock_${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_rock.py $<TARGET_FILE:aedem> ${name}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endforeach()
add_subdirectory(layers)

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
if(TARGET aedem_dist)
  add_executable(mpi_tests mpi/mpi_main.cpp mpi/test_halo_exchange.cpp mpi/test_distributed_kernel.cpp
                         mpi/test_kernel_state_records.cpp)
  target_link_libraries(mpi_tests PRIVATE aedem_dist doctest::doctest aedem_warnings)
  foreach(np 1 2 3 4)
    add_test(NAME mpi_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:mpi_tests> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(mpi_np${np} PROPERTIES TIMEOUT 120
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMP_NUM_THREADS=1")
  endforeach()
  # `mpirun -np N aedem run` against the one-rank run
  foreach(name equal_before_breaking through_failure restart_equal kill_resume refusals)
    add_test(NAME mpi_run_${name}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/test_mpi.py $<TARGET_FILE:aedem> ${MPIEXEC_EXECUTABLE} ${name}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(mpi_run_${name} PROPERTIES TIMEOUT 900
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")
  endforeach()
endif()
