# aedem for Python: the compiled engine (_core) inside the pure-Python package
# python/aedem, assembled in build/python/aedem so that
# PYTHONPATH=build/python imports it from the checkout.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)

set(package_dir ${CMAKE_BINARY_DIR}/python/aedem)
pybind11_add_module(aedem_python MODULE NO_EXTRAS module.cpp) # no LTO: minutes of linking for nothing the engine needs
target_link_libraries(aedem_python PRIVATE aedem_app aedem_warnings)
set_target_properties(aedem_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# the package's Python files, copied again whenever they change
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aedem/*.py)
list(FILTER package_sources EXCLUDE REGEX "_locations\\.py$")
foreach(source IN LISTS package_sources)
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${package_dir}/${name} COPYONLY)
endforeach()

# where the figure scripts are: the source tree's from the build tree; the
# installed ones, relative to the installed package, after cmake --install
set(AEDEM_PYTHON_INSTALL_DIR lib/python3.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "where cmake --install puts the package, under the prefix (on Debian's sys.path for /usr/local)")
set(tools_location "os.path.normpath(\"${CMAKE_SOURCE_DIR}/tools\")")
configure_file(aedem/_locations.py.in ${package_dir}/_locations.py @ONLY)
file(RELATIVE_PATH tools_relative ${CMAKE_INSTALL_PREFIX}/${AEDEM_PYTHON_INSTALL_DIR}/aedem
     ${CMAKE_INSTALL_PREFIX}/${AEDEM_INSTALL_TOOLS})
set(tools_location "os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), \"${tools_relative}\"))")
configure_file(aedem/_locations.py.in ${CMAKE_CURRENT_BINARY_DIR}/installed/_locations.py @ONLY)

install(TARGETS aedem_python LIBRARY DESTINATION ${AEDEM_PYTHON_INSTALL_DIR}/aedem)
install(FILES ${package_sources} ${CMAKE_CURRENT_BINARY_DIR}/installed/_locations.py
        DESTINATION ${AEDEM_PYTHON_INSTALL_DIR}/aedem)
