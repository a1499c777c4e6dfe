find_package(doctest REQUIRED)

add_executable(aedem_tests
  test_main.cpp
  test_bond_two_spheres.cpp
  test_contact.cpp
  test_elastic_cluster.cpp
  test_timestep.cpp
  test_generator.cpp
  test_cells.cpp
)
target_link_libraries(aedem_tests PRIVATE aedem_io doctest::doctest aedem_warnings)
add_test(NAME unit COMMAND aedem_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
