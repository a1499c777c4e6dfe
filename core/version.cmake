# Writes core/version.hpp from version.hpp.in with the source tree's
# `git describe`. Run at configure time and again before every build, so the
# version stored in output files is the one the binary was built from, not
# the one of the last configure. configure_file leaves an unchanged file
# untouched, so nothing recompiles unless the description changed.
# In: SOURCE_DIR, OUTPUT, PROJECT_VERSION.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE AEDEM_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT AEDEM_GIT)
  set(AEDEM_GIT "unknown")
endif()
configure_file(${SOURCE_DIR}/core/version.hpp.in ${OUTPUT} @ONLY)
