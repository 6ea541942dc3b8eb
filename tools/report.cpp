// The error report: reference answers in parallel, each variant compared and timed per group.
#include "report.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "check.hpp"
#include "parallel.hpp"
#include "suites.hpp"
#include "variants.hpp"

namespace rayform::cases {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }

/// One row of the report: a variant on a group of cases of one primitive and family.
struct Row {
  std::string primitive, family, variant;
  Summary summary;
  double ns_per_case = 0;
};

/// A group: the cases of one primitive and family, with their reference answers.
struct Group {
  std::string primitive, family;
  std::vector<Case> cases;
  std::vector<reference::Answer> exact;
};

/// Reference answers for every group, all groups in one parallel run.
void solve_exact(std::vector<Group>& groups) {
  std::vector<const Case*> all;
  for (const Group& g : groups) {
    for (const Case& c : g.cases) all.push_back(&c);
  }
  std::vector<reference::Answer> answers = exact_answers(all, g_interrupted);
  std::size_t k = 0;
  for (Group& g : groups) {
    for (std::size_t i = 0; i < g.cases.size(); ++i) g.exact.push_back(std::move(answers[k++]));
  }
}

/// Median over repetitions of the time to evaluate every case of the group once.
double ns_per_case(const Evaluator& evaluate, const std::vector<Case>& cases) {
  std::vector<double> samples;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    std::size_t hits = 0;
    for (const Case& c : cases) {
      try {
        hits += evaluate(c).has_value();
      } catch (const CaseError&) {
      }
    }
    const auto stop = std::chrono::steady_clock::now();
    volatile std::size_t sink = hits;  // keeps the loop from being optimised away
    (void)sink;
    samples.push_back(std::chrono::duration<double, std::nano>(stop - start).count() /
                      static_cast<double>(std::max<std::size_t>(cases.size(), 1)));
  }
  std::nth_element(samples.begin(), samples.begin() + 2, samples.end());
  return samples[2];
}

std::vector<Row> measure(const std::vector<Group>& groups, const std::vector<std::string>& variants) {
  std::vector<Row> rows;
  for (const Group& g : groups) {
    for (const std::string& name : variants) {
      if (g_interrupted) return rows;
      if (name == "exact") continue;
      const Evaluator evaluate = evaluator(name);
      Row row{g.primitive, g.family, name, {}, 0};
      for (std::size_t i = 0; i < g.cases.size(); ++i) {
        try {
          row.summary.add(compare(evaluate(g.cases[i]), g.exact[i]));
        } catch (const CaseError&) {
          ++row.summary.refused;
        }
      }
      if (row.summary.cases == 0) continue;  // the variant does not apply (textbook, float mesh)
      row.ns_per_case = ns_per_case(evaluate, g.cases);
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

nlohmann::ordered_json row_json(const Row& r) {
  return {{"primitive", r.primitive},
          {"family", r.family},
          {"variant", r.variant},
          {"cases", r.summary.cases},
          {"hit_miss_wrong", r.summary.hit_miss_wrong},
          {"wrong_root", r.summary.wrong_root},
          {"t_ulp",
           {{"median", r.summary.t_ulp_quantile(0.5)}, {"p99", r.summary.t_ulp_quantile(0.99)},
            {"max", r.summary.t_ulp_quantile(1.0)}}},
          {"normal_rad_max", r.summary.normal_radians_max},
          {"ns_per_case", r.ns_per_case}};
}

std::string markdown(const std::vector<Row>& rows, const ReportOptions& options) {
  std::ostringstream out;
  fmt::print(out, "# rayform error report\n\n");
  fmt::print(out, "Every variant against the exact reference, case by case. t errors are in units in the last "
                  "place of double (the float variant too); `wrong root` counts hits nearer another crossing of "
                  "the line than the exact one; ns per case is the median of 5 runs over the group, one core, "
                  "including the tool's dispatch.\n\n");
  fmt::print(out, "Cases: {} per primitive and family, seed {}{}.\n\n", options.cases, options.seed,
             options.file.empty() ? "" : ", file " + options.file);
  std::string primitive;
  for (const Row& r : rows) {
    if (r.primitive != primitive) {
      primitive = r.primitive;
      fmt::print(out, "\n## {}\n\n| family | variant | cases | hit/miss wrong | wrong root | t ulp median | t ulp p99 "
                      "| t ulp max | normal rad max | ns/case |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
                 primitive);
    }
    fmt::print(out, "| {} | {} | {} | {} | {} | {} | {} | {} | {:.3g} | {:.0f} |\n", r.family, r.variant,
               r.summary.cases, r.summary.hit_miss_wrong, r.summary.wrong_root, r.summary.t_ulp_quantile(0.5),
               r.summary.t_ulp_quantile(0.99), r.summary.t_ulp_quantile(1.0), r.summary.normal_radians_max,
               r.ns_per_case);
  }
  fmt::print(out, "\n## Plots\n\n![error distribution](errors.svg)\n\n![time against error](pareto.svg)\n");
  return out.str();
}

/// Writes `text` to `path` through a temporary file and a rename: complete or absent.
void write_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = path.string() + ".partial";
  {
    std::ofstream file(temporary, std::ios::binary);
    file << text;
    if (!file) throw std::runtime_error("cannot write " + temporary.string());
  }
  std::filesystem::rename(temporary, path);
}

/// The error distribution per variant over all groups: the sorted t errors as a CDF, one
/// gnuplot data block per variant (at most about 400 points each).
std::string plot_data(const std::vector<Row>& rows) {
  std::map<std::string, std::vector<std::uint64_t>> errors;
  std::map<std::string, std::vector<double>> times;
  for (const Row& r : rows) {
    auto& e = errors[r.variant];
    e.insert(e.end(), r.summary.t_ulps.begin(), r.summary.t_ulps.end());
    times[r.variant].push_back(r.ns_per_case);
  }
  std::ostringstream out;
  for (auto& [variant, e] : errors) {
    std::sort(e.begin(), e.end());
    if (out.tellp() > 0) fmt::print(out, "\n\n");  // blocks apart; none after the last
    fmt::print(out, "# {}\n", variant);
    for (std::size_t i = 0; i < e.size(); i += std::max<std::size_t>(1, e.size() / 400)) {
      fmt::print(out, "{} {}\n", std::log10(1.0 + static_cast<double>(e[i])), static_cast<double>(i + 1) / static_cast<double>(e.size()));
    }
  }
  return out.str();
}

/// The plot command of the error distribution: one line per variant, in errors.dat's order.
std::string error_plot_command(const std::vector<Row>& rows) {
  std::map<std::string, bool> variants;
  for (const Row& r : rows) variants[r.variant] = true;
  std::string command = "plot";
  int index = 0;
  for (const auto& [variant, unused] : variants) {
    command += fmt::format("{} 'errors.dat' index {} with lines lw 2 title '{}'", index ? "," : "", index, variant);
    ++index;
  }
  return command + "\n";
}

/// Per variant: the median ns per case over the groups against the p99 t error over all hits.
std::string pareto_data(const std::vector<Row>& rows) {
  std::map<std::string, std::pair<std::vector<double>, Summary>> by_variant;
  for (const Row& r : rows) {
    auto& [times, summary] = by_variant[r.variant];
    times.push_back(r.ns_per_case);
    summary.t_ulps.insert(summary.t_ulps.end(), r.summary.t_ulps.begin(), r.summary.t_ulps.end());
  }
  std::ostringstream out;
  for (auto& [variant, entry] : by_variant) {
    auto& [times, summary] = entry;
    std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2), times.end());
    fmt::print(out, "{} {} {}\n", times[times.size() / 2], 1.0 + static_cast<double>(summary.t_ulp_quantile(0.99)), variant);
  }
  return out.str();
}

const char* const k_gnuplot_script = R"(set terminal svg size 800,500 dynamic background rgb 'white'
set output 'errors.svg'
set title 'Distribution of t error against the exact reference (all primitives and families)'
set xlabel 'log10(1 + |t error| in double ulps)'
set ylabel 'fraction of hits'
set key bottom right
load 'errors.plot'
set output 'pareto.svg'
set title 'Time per case against error (median over groups; p99 over all hits)'
set xlabel 'ns per case (median)'
set ylabel '1 + t error p99, double ulps'
set logscale xy
unset key
plot 'pareto.dat' using 1:2 with points pt 7 ps 1.5, '' using 1:2:3 with labels offset 1,1
)";

}  // namespace

int run_report(const ReportOptions& options) {
  g_interrupted = false;
  const auto previous = std::signal(SIGINT, on_interrupt);
  std::vector<Group> groups;
  if (!options.file.empty()) {
    std::ifstream in(options.file);
    if (!in) throw std::runtime_error("cannot read " + options.file);
    std::map<std::string, std::size_t> index;
    for_each_case(
        in,
        [&](const Case& c, long) {
          const std::string name = shape_name(c.shape);
          if (!index.count(name)) {
            index[name] = groups.size();
            groups.push_back({name, "file", {}, {}});
          }
          groups[index[name]].cases.push_back(c);
        },
        [](const nlohmann::ordered_json& error) { std::cerr << "report: skipped " << dump_line(error) << '\n'; });
  } else {
    for (const std::string& primitive : shape_names()) {
      for (const std::string& family : options.families) {
        groups.push_back({primitive, family, suite_cases(family, primitive, options.cases, options.seed), {}});
      }
    }
  }
  solve_exact(groups);
  std::vector<Row> rows;
  if (!g_interrupted) rows = measure(groups, variant_names());
  std::signal(SIGINT, previous);
  if (g_interrupted) {
    std::cerr << "report: interrupted, nothing written\n";
    return 130;
  }

  const std::filesystem::path dir(options.out);
  std::filesystem::create_directories(dir);
  nlohmann::ordered_json json;
  json["suite"] = options.file.empty() ? nlohmann::ordered_json(options.families) : nlohmann::ordered_json(options.file);
  json["cases_per_group"] = options.cases;
  json["seed"] = options.seed;
  json["variants"] = nlohmann::ordered_json::array();
  for (const Row& r : rows) json["variants"].push_back(row_json(r));
  write_atomically(dir / "errors.dat", plot_data(rows));
  write_atomically(dir / "pareto.dat", pareto_data(rows));
  write_atomically(dir / "errors.plot", error_plot_command(rows));
  write_atomically(dir / "plots.gp", k_gnuplot_script);
  write_atomically(dir / "report.json", json.dump(2) + "\n");
  write_atomically(dir / "report.md", markdown(rows, options));
  const std::string command = "cd '" + dir.string() + "' && gnuplot plots.gp";
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) {
    std::cerr << "report: gnuplot not found; plot data and plots.gp written, no SVG\n";
  } else if (std::system(command.c_str()) != 0) {
    std::cerr << "report: gnuplot failed; plot data and plots.gp are in " << dir << "\n";
  }
  std::cout << "report: " << rows.size() << " rows written to " << (dir / "report.md").string() << "\n";
  return 0;
}

}  // namespace rayform::cases
