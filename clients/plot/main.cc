// cdr-plot: charts of cdr's benchmark output.
//
//   cdr-plot bench-chart --input TABLE.json [--svg OUT.svg] [--png OUT.png]
//                        [--title TEXT] [--subtitle TEXT]
//
// TABLE.json is `cdr-bench table --json` output ("-" = stdin). Exit codes: 0
// success; 2 bad usage or bad input; 1 any other error (a file that cannot
// be written, rsvg-convert missing or failing for --png).
#include <cstdio>
#include <iostream>
#include <iterator>
#include <string>

#include <CLI/CLI.hpp>

#include "clients/plot/bench_chart.h"
#include "clients/plot/bench_json.h"
#include "clients/plot/png.h"
#include "core/common/text_file.h"

namespace {

int Fail(int code, const std::string& message) {
  std::cerr << "cdr-plot: " << message << "\n";
  return code;
}

int BenchChart(const std::string& input, const std::string& svg_path,
               const std::string& png_path, const cdr::plot::BenchChartOptions& options) {
  std::string text;
  if (input == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), {});
  } else {
    absl::StatusOr<std::string> file = cdr::ReadTextFile(input);
    if (!file.ok()) return Fail(2, std::string(file.status().message()));
    text = *std::move(file);
  }
  const auto rows = cdr::plot::ParseBenchJson(text);
  if (!rows.ok()) return Fail(2, input + ": " + std::string(rows.status().message()));
  if (rows->empty()) return Fail(2, input + ": no rows");
  if (!png_path.empty() && !cdr::plot::HavePngConverter())
    return Fail(1, "--png needs rsvg-convert on PATH (Debian package librsvg2-bin)");
  const std::string svg = cdr::plot::RenderBenchChartSvg(*rows, options);
  if (svg_path.empty() && png_path.empty()) {
    std::cout << svg;
    return 0;
  }
  const std::string source = svg_path.empty() ? png_path + ".tmp.svg" : svg_path;
  if (const auto s = cdr::plot::WriteTextFile(source, svg); !s.ok())
    return Fail(1, std::string(s.message()));
  if (!png_path.empty()) {
    const auto s = cdr::plot::ConvertSvgToPng(source, png_path);
    if (svg_path.empty()) std::remove(source.c_str());
    if (!s.ok()) return Fail(1, std::string(s.message()));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdr-plot: charts of cdr-bench output"};
  app.option_defaults()->always_capture_default();  // --help prints every default
  app.set_version_flag("--version", "cdr-plot " CDR_VERSION, "print \"cdr-plot VERSION\" and exit");
  app.require_subcommand(1);
  std::string input, svg, png;
  cdr::plot::BenchChartOptions options;
  CLI::App* chart =
      app.add_subcommand("bench-chart", "Table IV chart: PC checks and search time (log scales)");
  chart->add_option("--input", input, "cdr-bench table --json output ('-' = stdin)")->required();
  chart->add_option("--svg", svg, "SVG file to write (default: SVG on stdout)");
  chart->add_option("--png", png, "PNG file to write (needs rsvg-convert on PATH)");
  chart->add_option("--title", options.title, "chart title");
  chart->add_option("--subtitle", options.subtitle, "a line under the title");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return BenchChart(input, svg, png, options);
}
