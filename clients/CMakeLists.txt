# Client programs. cdr-cli: the command-line client (embedded engine).
# cdr-load: the gRPC load generator.
add_subdirectory(cli)
add_subdirectory(load)
