# cdr::plot — pictures of encounters (paper Figs. 2-4) and of cdr-bench's
# Table IV as SVG; core only (no gRPC, no protobuf). cdr-plot: the chart tool.
cdr_cc_library(NAME plot
  SRCS svg_writer.cc view_transform.cc picture.cc render_svg.cc png.cc bench_chart.cc scaling_chart.cc
       sector_svg.cc
  HDRS svg_writer.h view_transform.h picture.h render_svg.h png.h bench_chart.h scaling_chart.h
       sector_svg.h
  DEPS cdr::resolver absl::status absl::statusor)

# The JSON of cdr-bench's table, for the chart tool (protobuf's JSON parser).
cdr_cc_library(NAME plot_bench_json
  SRCS bench_json.cc
  HDRS bench_json.h
  DEPS cdr::plot protobuf::libprotobuf absl::statusor)

add_executable(cdr-plot main.cc)
target_link_libraries(cdr-plot PRIVATE cdr::version cdr::plot cdr::plot_bench_json CLI11::CLI11)
