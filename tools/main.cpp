// The `rayform` command-line tool: the worked example, JSON-lines evaluation and checks.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <string>

#include "cases.hpp"
#include "bench.hpp"
#include "example.hpp"
#include "report.hpp"
#include "suites.hpp"
#include "variants.hpp"
#ifdef RAYFORM_HAVE_REFERENCE
#include "check.hpp"

#endif

namespace {

/// Opens FILE, or standard input for "-"; returns nullptr with a message when it cannot.
std::istream* open_input(const std::string& path, std::ifstream& file) {
  if (path == "-") return &std::cin;
  file.open(path);
  if (!file) {
    std::cerr << "rayform: cannot open " << path << "\n";
    return nullptr;
  }
  return &file;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rayform: ray / transformed-primitive intersection, fast and exact"};
  app.set_version_flag("--version", std::string("rayform ") + rayform::version, "Print rayform's version and exit");
  app.require_subcommand(1);

  app.add_subcommand("example", "Print the architecture's worked example step by step");

  auto* eval = app.add_subcommand("eval", "Evaluate JSON-lines cases, one result line per case");
  std::string mode = "fast";
  std::string input = "-";
  eval->add_option("--mode", mode, "fast, accurate, certified, a baseline (float, textbook, seed), or exact (the reference)")
      ->check(CLI::IsMember(rayform::cases::variant_names()));
  eval->add_option("file", input, "JSON-lines file, or - for standard input");

  auto* generate = app.add_subcommand("generate", "Write a built-in, seeded suite of cases");
  std::string suite = "benign";
  std::size_t count = 10000;
  std::uint64_t seed = 1;
  std::string shape = "all";
  generate->add_option("suite", suite, "suite name")->check(CLI::IsMember(rayform::cases::suite_names()));
  std::vector<std::string> shapes = rayform::cases::shape_names();
  shapes.insert(shapes.begin(), "all");
  generate->add_option("--shape", shape, "one primitive, or all of them in turn (default)")
      ->check(CLI::IsMember(shapes));
  generate->add_option("--cases", count, "number of cases")->check(CLI::PositiveNumber);
  generate->add_option("--seed", seed, "random seed");

#ifdef RAYFORM_HAVE_REFERENCE
  auto* check = app.add_subcommand(
      "check", "Compare a variant with the exact reference: one JSON line per case on stdout, "
               "a summary table on stderr");
  check->add_option("--mode", mode, "the variant to check (default fast)")
      ->check(CLI::IsMember(rayform::cases::variant_names()));
  check->add_option("file", input, "JSON-lines file, or - for standard input");

  auto* report = app.add_subcommand(
      "report", "Every variant against the exact reference, per primitive and suite family: "
                "DIR/report.md, DIR/report.json and plots (gnuplot)");
  rayform::cases::ReportOptions report_options;
  std::string report_suite = "all";
  report->add_option("--suite", report_suite,
                     "a built-in family, all of them (default), or a JSON-lines file of cases");
  report->add_option("--cases", report_options.cases, "cases per primitive and family (default 1000)")
      ->check(CLI::PositiveNumber);
  report->add_option("--seed", report_options.seed, "random seed (default 1)");
  report->add_option("--out", report_options.out, "output directory (default report)");
  auto* bench = app.add_subcommand(
      "bench", "Time every variant per primitive, query and transform kind (median ns per ray, "
               "interleaved rounds), with its error on the same rays beside it");
  rayform::cases::BenchOptions bench_options;
  std::vector<std::string> bench_primitives = rayform::cases::shape_names();
  bench_primitives.insert(bench_primitives.begin(), "all");
  bench_primitives.push_back("scenes");
  bench->add_option("--primitive", bench_options.primitive, "one primitive, the scenes (spheres-10000, mixed-10000), or all of them (default)")
      ->check(CLI::IsMember(bench_primitives));
  bench->add_option("--seconds", bench_options.seconds, "timing budget per primitive (default 1)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--rays", bench_options.rays, "rays per primitive and transform kind (default 1024)")
      ->check(CLI::PositiveNumber);
  bench->add_flag("--json", bench_options.json, "print {\"results\":[...]} instead of a table");
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    app.exit(error);
    return 2;  // every usage error, whatever CLI11's own code for it
  }

  if (app.got_subcommand("example")) {
    rayform::tools::print_worked_example(std::cout);
    return 0;
  }
  if (app.got_subcommand("generate")) {
    rayform::cases::write_suite(std::cout, suite, shape, count, seed);
    return 0;
  }
#ifdef RAYFORM_HAVE_REFERENCE
  if (app.got_subcommand("bench")) {
    rayform::cases::run_bench(bench_options, std::cout);
    return 0;
  }
  if (app.got_subcommand("report")) {
    const auto families = rayform::cases::suite_names();
    if (report_suite == "all") {
      report_options.families = families;
    } else if (std::find(families.begin(), families.end(), report_suite) != families.end()) {
      report_options.families = {report_suite};
    } else {
      report_options.file = report_suite;
    }
    try {
      return rayform::cases::run_report(report_options);
    } catch (const std::exception& error) {
      std::cerr << "rayform report: " << error.what() << "\n";
      return 2;
    }
  }
#endif
  std::ifstream file;
  std::istream* in = open_input(input, file);
  if (!in) return 2;
  std::ios::sync_with_stdio(false);
#ifdef RAYFORM_HAVE_REFERENCE
  if (app.got_subcommand("check")) {
    rayform::cases::check_stream(*in, std::cout, std::cerr, rayform::cases::evaluator(mode));
    return 0;  // a measurement: disagreements are its result, not a failure
  }
#endif
  const long refused = rayform::cases::eval_stream(*in, std::cout, rayform::cases::line_writer(mode));
  return refused == 0 ? 0 : 1;
}
