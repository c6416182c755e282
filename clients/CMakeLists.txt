# Client programs, one folder each: cli (cdr-cli, embedded engine or --server),
# load (cdr-load, the gRPC load generator), and the others listed in docs/clients.md.
file(GLOB _cdr_client_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_dir ${_cdr_client_dirs})
  if(IS_DIRECTORY ${_dir} AND EXISTS ${_dir}/CMakeLists.txt)
    add_subdirectory(${_dir})
  endif()
endforeach()
