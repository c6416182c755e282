# clients/plot: the SVG writer and transform, pictures of resolutions, the
# bench chart, and cdr-cli --svg / cdr-plot end to end.
cdr_cc_test(NAME plot_test
  SRCS svg_writer_test.cc picture_test.cc bench_chart_test.cc
  DEPS cdr::plot cdr::plot_bench_json cdr::testing)

cdr_cc_test(NAME plot_cli_test
  SRCS cli_svg_test.cc
  DEPS cdr::api cdr::testing)
target_compile_definitions(plot_cli_test PRIVATE
  CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>"
  CDR_PLOT_PATH="$<TARGET_FILE:cdr-plot>"
  CDR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/clients/scenarios/paper")
add_dependencies(plot_cli_test cdr-cli cdr-plot)
