# cdr-server tests. worker_pool_test and options_test use no gRPC (the pool
# can run under TSan); server_test drives the real cdr-server binary on
# 127.0.0.1 with ephemeral ports through gRPC stubs, HTTP and cdr-cli.
cdr_cc_test(NAME server_pool_test
  SRCS worker_pool_test.cc
  DEPS cdr::server_pool cdr::testing
  LABELS tsan-safe)

cdr_cc_test(NAME server_options_test
  SRCS options_test.cc
  DEPS cdr::server_options cdr::testing)

# Client-side copies of grpc.health.v1 and grpc.reflection.v1alpha.
add_library(cdr_server_test_proto STATIC proto/health.proto proto/reflection.proto)
target_link_libraries(cdr_server_test_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${_gen})
target_include_directories(cdr_server_test_proto PUBLIC ${_gen})
protobuf_generate(TARGET cdr_server_test_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/proto
  PROTOC_OUT_DIR ${_gen})
protobuf_generate(TARGET cdr_server_test_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/proto
  PROTOC_OUT_DIR ${_gen})

# The tests' HTTP(S) client (libcurl), for every test that includes
# server_harness.h (tests/load and tests/cli too).
add_library(cdr_server_test_http STATIC http_client.cc http_client.h)
target_include_directories(cdr_server_test_http PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cdr_server_test_http PUBLIC CURL::libcurl)

find_program(CDR_PROMTOOL promtool)
if(NOT CDR_PROMTOOL)
  set(CDR_PROMTOOL "")
endif()

cdr_cc_test(NAME server_test
  SRCS grpc_test.cc rest_test.cc robustness_test.cc metrics_test.cc cli_server_test.cc
       tls_test.cc bad_input_wire_test.cc fault_test.cc http_limits_test.cc abuse_test.cc
       shed_test.cc
       sector_test.cc
  DEPS cdr::api cdr::server_options cdr_server_test_proto cdr_server_test_http cdr::testing)
target_compile_definitions(server_test PRIVATE
  CDR_SERVER_PATH="$<TARGET_FILE:cdr-server>"
  CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>"
  CDR_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}"
  CDR_PROMTOOL="${CDR_PROMTOOL}")
target_link_libraries(server_test PRIVATE cdr::version)
add_dependencies(server_test cdr-server cdr-cli)

# The curl examples of the README and of docs/api.md, run as written against a real server.
add_test(NAME ServerReadme.CurlExampleWorksAsWritten
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_curl_test.sh $<TARGET_FILE:cdr-server> ${PROJECT_SOURCE_DIR})
add_test(NAME ServerDocs.ApiCurlExampleWorksAsWritten
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/readme_curl_test.sh $<TARGET_FILE:cdr-server> ${PROJECT_SOURCE_DIR}
          docs/api.md)
set_tests_properties(ServerReadme.CurlExampleWorksAsWritten ServerDocs.ApiCurlExampleWorksAsWritten
  PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
