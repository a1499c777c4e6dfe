# The layer fences: each probe includes one header with the include roots of
# one layer (as a file of that layer would). The allowed include builds; every
# upward include fails to build, which is what the tests expect.
function(aedem_layer_probe name layer expect_failure)
  add_library(layer_probe_${name} OBJECT EXCLUDE_FROM_ALL ${name}.cpp)
  target_link_libraries(layer_probe_${name} PRIVATE ${layer})
  add_test(NAME layer_${name}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layer_probe_${name})
  set_tests_properties(layer_${name} PROPERTIES WILL_FAIL ${expect_failure})
endfunction()

aedem_layer_probe(core_sees_core aedem_core FALSE)
aedem_layer_probe(core_sees_kernels aedem_core TRUE)
aedem_layer_probe(laws_sees_scene aedem_laws TRUE)
aedem_layer_probe(ae_sees_scene aedem_ae TRUE)
aedem_layer_probe(sim_sees_io aedem_sim TRUE)
aedem_layer_probe(kernels_sees_sim aedem_kernels TRUE)
aedem_layer_probe(io_sees_app aedem_io TRUE)
if(TARGET aedem_mpi)
  aedem_layer_probe(mpi_sees_sim aedem_mpi TRUE)
endif()
