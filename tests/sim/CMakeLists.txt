# The reduced closed loop on the paper scenarios (docs/validation.md) and cdr-sim end to end.
cdr_cc_test(NAME sim_closed_loop_test
  SRCS closed_loop_paper_test.cc
  DEPS cdr::simulation cdr::api cdr::testing)
cdr_cc_test(NAME sim_cli_test
  SRCS sim_cli_test.cc
  DEPS cdr::testing)
target_compile_definitions(sim_cli_test PRIVATE CDR_SIM_PATH="$<TARGET_FILE:cdr-sim>")
add_dependencies(sim_cli_test cdr-sim)

# cdr-sim --svg on the paper scenarios, the SVGs parsed and counted
# (tests/plot/svg_xml.h). Only when cdr-sim is built with cdr::plot.
if(TARGET cdr::sim_picture)
  cdr_cc_test(NAME sim_svg_test
    SRCS sim_svg_test.cc
    DEPS cdr::api cdr::testing)
  target_compile_definitions(sim_svg_test PRIVATE CDR_SIM_PATH="$<TARGET_FILE:cdr-sim>")
  add_dependencies(sim_svg_test cdr-sim)
endif()

# cdr-sim --sector / --sector-aircraft end to end on a small generated sector.
cdr_cc_test(NAME sim_sector_cli_test
  SRCS sim_sector_cli_test.cc
  DEPS cdr::testing protobuf::libprotobuf)
target_compile_definitions(sim_sector_cli_test PRIVATE CDR_SIM_PATH="$<TARGET_FILE:cdr-sim>")
add_dependencies(sim_sector_cli_test cdr-sim)
