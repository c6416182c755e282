# cdr-cli: detect / resolve a request file with the embedded engine (or a
# cdr-server over gRPC with --server), print a human report or the
# response's JSON mapping.
cdr_cc_library(NAME cli_report
  SRCS report.cc table.cc sector_report.cc
  HDRS report.h table.h sector_report.h
  DEPS cdr::proto absl::strings absl::str_format)

cdr_cc_library(NAME cli_remote
  SRCS remote.cc
  HDRS remote.h
  DEPS cdr::proto gRPC::grpc++ absl::statusor absl::time)

add_executable(cdr-cli main.cc picture_output.cc picture_output.h sector_commands.cc
               sector_commands.h)
target_link_libraries(cdr-cli PRIVATE cdr::version cdr::cli_report cdr::cli_remote cdr::api cdr::plot
                      cdr::flags CLI11::CLI11)
