# Client programs. cdr-cli: the command-line client (embedded engine).
add_subdirectory(cli)
