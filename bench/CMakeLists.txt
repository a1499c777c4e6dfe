find_package(benchmark REQUIRED)

foreach(name bench_cells bench_kernels bench_scaling bench_phases)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE aedem_io benchmark::benchmark aedem_warnings)
  target_compile_definitions(${name} PRIVATE AEDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
