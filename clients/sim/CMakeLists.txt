# cdr-sim: the closed loop of docs/design.md#closed-loop (core/simulation) on the paper's
# request files; reports as markdown and JSON; --svg pictures when cdr::plot
# (clients/plot) is built.
cdr_cc_library(NAME sim_report
  SRCS report.cc trace_report.cc
  HDRS report.h trace_report.h
  DEPS cdr::simulation absl::strings absl::str_format)

add_executable(cdr-sim main.cc sector_sim.cc sector_sim.h)
target_compile_definitions(cdr-sim PRIVATE CDR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(cdr-sim PRIVATE cdr::version cdr::sim_report cdr::simulation cdr::api cdr::flags CLI11::CLI11
  absl::status absl::statusor absl::strings Threads::Threads)

# --svg: a picture of a closed-loop run (clients/sim/picture.h). clients/
# folders are added in alphabetical order, so clients/plot is configured
# before this folder and TARGET cdr::plot is known here.
if(TARGET cdr::plot)
  cdr_cc_library(NAME sim_picture
    SRCS picture.cc
    HDRS picture.h
    DEPS cdr::plot cdr::simulation cdr::resolver absl::status absl::statusor absl::strings)
  target_link_libraries(cdr-sim PRIVATE cdr::sim_picture)
  target_compile_definitions(cdr-sim PRIVATE CDR_SIM_WITH_PLOT)
endif()
