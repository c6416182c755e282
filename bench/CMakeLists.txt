# cdr-bench: our own Table IV (paper §IV-C) and the micro figures of docs/design.md#numbers.
add_executable(cdr-bench cdr_bench.cc micro.cc table.cc pc_methods.cc exact_worst.cc scaling.cc sector.cc)
target_link_libraries(cdr-bench PRIVATE cdr::version cdr::api cdr::resolver cdr::sector cdr::plot cdr::flags CLI11::CLI11)
target_compile_definitions(cdr-bench PRIVATE
  CDR_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/clients/scenarios/paper")
