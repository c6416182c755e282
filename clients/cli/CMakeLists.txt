# cdr-cli: detect / resolve a request file with the embedded engine, print a
# human report or the response's JSON mapping.
cdr_cc_library(NAME cli_report
  SRCS report.cc table.cc
  HDRS report.h table.h
  DEPS cdr::proto absl::strings)

add_executable(cdr-cli main.cc)
target_link_libraries(cdr-cli PRIVATE cdr::cli_report cdr::api CLI11::CLI11)
