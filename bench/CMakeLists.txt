find_package(benchmark REQUIRED)

foreach(name bench_cells bench_kernels bench_scaling bench_phases)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE aedem_app benchmark::benchmark aedem_warnings)
  target_compile_definitions(${name} PRIVATE AEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # the O(N^2) neighbour oracle of the tests is the baseline of bench_cells
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endforeach()

# not a timing: the ghost and neighbour counts of real decompositions (tools/comm_model.py)
add_executable(comm_counts comm_counts.cpp)
target_link_libraries(comm_counts PRIVATE aedem_core aedem_warnings)

# steps on 1, 2 and 4 ranks in one mpirun job (bench/run_mpi_scaling.sh)
if(TARGET aedem_mpi)
  add_executable(mpi_scaling mpi_scaling.cpp)
  target_link_libraries(mpi_scaling PRIVATE aedem_app aedem_mpi fmt::fmt aedem_warnings)
  target_compile_definitions(mpi_scaling PRIVATE AEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
