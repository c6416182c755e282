# Python client tests: /usr/bin/python3 unittest (Debian's python3-grpcio and
# python3-protobuf) against the real cdr-server on 127.0.0.1 with ephemeral
# ports, with cdr-cli as the reference. One ctest entry per test module.
if(NOT TARGET cdr_python_client)
  return()  # clients/python warned why
endif()
find_program(CDR_PYTHON_TEST_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(CDR_PYTHON_TEST_PYTHON)
  execute_process(COMMAND ${CDR_PYTHON_TEST_PYTHON} -c "import grpc, google.protobuf"
                  RESULT_VARIABLE _cdr_python_grpc OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT CDR_PYTHON_TEST_PYTHON OR NOT _cdr_python_grpc EQUAL 0)
  cdr_test_dependency_missing("/usr/bin/python3 with python3-grpcio and python3-protobuf not found: "
                  "Python client tests not added")
  return()
endif()

set(_cdr_python_env
  "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python;PYTHONDONTWRITEBYTECODE=1;CDR_SOURCE_DIR=${PROJECT_SOURCE_DIR};CDR_BINARY_DIR=${PROJECT_BINARY_DIR};CDR_SERVER_PATH=$<TARGET_FILE:cdr-server>;CDR_CLI=$<TARGET_FILE:cdr-cli>;CDR_VERSION=${PROJECT_VERSION}")
foreach(_module client_test sector_client_test example_test readme_test pip_install_test healthcheck_test)
  add_test(NAME Python.${_module}
    COMMAND ${CDR_PYTHON_TEST_PYTHON} -m unittest -v ${_module}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(Python.${_module} PROPERTIES TIMEOUT 120 ENVIRONMENT "${_cdr_python_env}")
endforeach()
# The same snippets as written in docs/clients.md's "Python client" section.
add_test(NAME Python.clients_doc_test
  COMMAND ${CDR_PYTHON_TEST_PYTHON} -m unittest -v readme_test
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(Python.clients_doc_test PROPERTIES TIMEOUT 120 ENVIRONMENT
  "${_cdr_python_env};CDR_README=${PROJECT_SOURCE_DIR}/docs/clients.md")
