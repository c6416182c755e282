# The reduced closed loop on the paper scenarios (issue #4) and cdr-sim end to end.
cdr_cc_test(NAME sim_closed_loop_test
  SRCS closed_loop_paper_test.cc
  DEPS cdr::simulation cdr::api cdr::testing)
cdr_cc_test(NAME sim_cli_test
  SRCS sim_cli_test.cc
  DEPS cdr::testing)
target_compile_definitions(sim_cli_test PRIVATE CDR_SIM_PATH="$<TARGET_FILE:cdr-sim>")
add_dependencies(sim_cli_test cdr-sim)
