find_package(benchmark REQUIRED)

foreach(name bench_cells bench_kernels bench_scaling bench_phases)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE aedem_app benchmark::benchmark aedem_warnings)
  target_compile_definitions(${name} PRIVATE AEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # the O(N^2) neighbour oracle of the tests is the baseline of bench_cells
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
endforeach()
