cdr_cc_test(NAME scenario_test SRCS paper_scenarios_test.cc DEPS cdr::api cdr::testing)
target_compile_definitions(scenario_test PRIVATE
  CDR_CLI_PATH="$<TARGET_FILE:cdr-cli>"
  CDR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/clients/scenarios/paper"
  CDR_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
add_dependencies(scenario_test cdr-cli)
cdr_cc_test(NAME geodetic_scenarios_test SRCS geodetic_scenarios_test.cc DEPS cdr::api cdr::testing)
target_compile_definitions(geodetic_scenarios_test PRIVATE
  CDR_GEODETIC_PATH="$<TARGET_FILE:cdr-geodetic>"
  CDR_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/clients/scenarios")
add_dependencies(geodetic_scenarios_test cdr-geodetic)
