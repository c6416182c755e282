# Generated protobuf + gRPC code as its own library target, cdr::proto.
add_library(cdr_proto STATIC cdr/v1/cdr.proto)
add_library(cdr::proto ALIAS cdr_proto)
target_link_libraries(cdr_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(cdr_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET cdr_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET cdr_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
