# cmake -DPROGRAM=<binary> -DEXPECTED="<name> <version>" -P check_version.cmake:
# fails unless `PROGRAM --version` exits 0 printing exactly EXPECTED (one line)
# on stdout and nothing on stderr.
execute_process(COMMAND ${PROGRAM} --version
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 20)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} --version: exit ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT out STREQUAL "${EXPECTED}\n")
  message(FATAL_ERROR "${PROGRAM} --version printed '${out}', expected '${EXPECTED}'")
endif()
if(NOT err STREQUAL "")
  message(FATAL_ERROR "${PROGRAM} --version wrote to stderr: ${err}")
endif()
