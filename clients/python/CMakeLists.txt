# cdr_client, the Python client (clients/python/cdr_client over Debian's
# python3-grpcio and python3-protobuf). The build tree's clients/python/ is
# its import root: the protobuf / gRPC stubs of proto/cdr/v1/cdr.proto are
# generated there (cdr/v1/cdr_pb2.py, cdr_pb2_grpc.py, cdr_pb2.pyi; never
# committed) and cdr_client/ is a symlink to the sources, so
#   PYTHONPATH=build/clients/python /usr/bin/python3 -c 'import cdr_client'
# works after a default build. `pip install ./clients/python` (pyproject.toml)
# generates the same stubs in its own build (setup.py), for use without a
# build tree.
find_program(CDR_GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(NOT CDR_GRPC_PYTHON_PLUGIN)
  cdr_test_dependency_missing("grpc_python_plugin not found (Debian package protobuf-compiler-grpc): "
                  "the Python client's stubs are not generated")
  return()
endif()

set(_root ${CMAKE_CURRENT_BINARY_DIR})
set(_proto_dir ${PROJECT_SOURCE_DIR}/proto)
set(_proto ${_proto_dir}/cdr/v1/cdr.proto)
set(_stubs ${_root}/cdr/v1/cdr_pb2.py ${_root}/cdr/v1/cdr_pb2.pyi ${_root}/cdr/v1/cdr_pb2_grpc.py)
add_custom_command(
  OUTPUT ${_stubs}
  COMMAND protobuf::protoc -I ${_proto_dir} --python_out=${_root} --pyi_out=${_root}
          --grpc_python_out=${_root}
          --plugin=protoc-gen-grpc_python=${CDR_GRPC_PYTHON_PLUGIN} ${_proto}
  DEPENDS ${_proto} protobuf::protoc
  COMMENT "Generating the Python stubs of cdr/v1/cdr.proto"
  VERBATIM)
add_custom_target(cdr_python_client ALL DEPENDS ${_stubs})

file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/cdr_client ${_root}/cdr_client SYMBOLIC COPY_ON_ERROR)
