// The eval contract: one answer per line in order, bad lines answered with errors, exact numbers.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench.hpp"
#include "cases.hpp"
#include "suites.hpp"
#include "variants.hpp"

using namespace rayform;
using nlohmann::json;

namespace {

const char* const k_worked_example =
    R"({"id":"a1","shape":"sphere","transform":[{"scale":[3,2,1]},{"rotate_z":45},)"
    R"({"translate":[-3,1,0]}],"ray":{"origin":[3,4,0],"direction":[-2,-1,0],"t_min":0}})";

struct EvalRun {
  std::vector<json> results;
  long refused;
};

EvalRun run_eval(const std::string& input) {
  std::istringstream in(input);
  std::ostringstream out;
  const long refused = cases::eval_stream(in, out, cases::evaluator("fast"));
  std::vector<json> results;
  std::istringstream lines(out.str());
  for (std::string line; std::getline(lines, line);) results.push_back(json::parse(line));
  return {results, refused};
}

}  // namespace

TEST_CASE("Generate, the suites are the same bytes in every build", "[generate]") {
  // tests/data/suites_seed5.jsonl holds the first 7 cases (one per primitive) of every family at
  // seed 5, as a GCC build wrote them before the generator's draws were sequenced (d1b5ad4):
  // the cases the tables in docs/ come from. The test runs in the GCC build and in the Clang
  // sanitizer build, so it fails if the draws' order changes or again depends on the compiler.
  std::ifstream golden(RAYFORM_TEST_DATA "/suites_seed5.jsonl");
  REQUIRE(golden.good());
  std::ostringstream expected;
  expected << golden.rdbuf();
  std::ostringstream written;
  for (const std::string& family : cases::suite_names()) cases::write_suite(written, family, "all", 7, 5);
  REQUIRE(written.str() == expected.str());
}

TEST_CASE("Eval, the worked example answers with the kernel's doubles", "[eval]") {
  const auto run = run_eval(k_worked_example);
  REQUIRE(run.results.size() == 1);
  REQUIRE(run.refused == 0);
  const json& r = run.results[0];
  const auto kernel = intersect(
      Instance{Sphere{}, Transform::translate({-3, 1, 0}) * Transform::rotate_z_degrees(45) *
                             Transform::scale({3, 2, 1})},
      Ray{{3, 4, 0}, {-2, -1, 0}});
  REQUIRE(kernel);
  CHECK(r["id"] == "a1");
  CHECK(r["hit"] == true);
  CHECK(r["t"].get<double>() == kernel->t);
  for (int i = 0; i < 3; ++i) {
    CHECK(r["point"][static_cast<std::size_t>(i)].get<double>() == kernel->point[i]);
    CHECK(r["normal"][static_cast<std::size_t>(i)].get<double>() == kernel->normal[i]);
  }
}

TEST_CASE("Eval, printed numbers read back to the same double", "[eval]") {
  const double values[] = {0.1, 1.0 / 3.0, -0.0, 5e-324, 2.2250738585072014e-308,
                           1.7976931348623157e308, 1.735088935932648, 123456789012345680.0,
                           std::nextafter(1.0, 2.0), -std::nextafter(0.3, 0.0)};
  for (double x : values) {
    Hit hit{x, {x, -x, 0}, {0, 0, 1}, {0, 0, 0}};
    const json back = json::parse(cases::dump_line(cases::answer_json("r", hit)));
    const double t = back["t"].get<double>();
    CAPTURE(x, cases::dump_line(cases::answer_json("r", hit)));
    CHECK(std::memcmp(&t, &x, sizeof x) == 0);
    CHECK(back["point"][1].get<double>() == -x);
  }
}

TEST_CASE("Eval, each kind of bad line is answered in its place and the run goes on", "[eval]") {
  const std::pair<std::string, std::string> bad[] = {
      {"this is not json", "not valid JSON"},
      {R"([1,2,3])", "must be a JSON object"},
      {R"({"id":"s","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "missing \"shape\""},
      {R"({"id":"s","shape":"teapot","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "unknown shape"},
      {R"({"id":"s","shape":7,"transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "shape must be a string"},
      {R"({"id":"s","shape":"sphere","ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "missing \"transform\""},
      {R"({"id":"s","shape":"sphere","transform":[{"shear":1}],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "unknown transform step"},
      {R"({"id":"s","shape":"sphere","transform":[{"scale":[1,0,1]}],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "singular"},
      {R"({"id":"s","shape":"sphere","transform":{"matrix":[[1,0,0,0],[0,1,0,0],[0,0,0,0]]},"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "singular"},
      {R"({"id":"s","shape":"sphere","transform":{"matrix":[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]},"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})", "bottom row"},
      {R"({"id":"s","shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,0]}})", "direction is zero"},
      {R"({"id":"s","shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1],"t_min":2,"t_max":1}})", "t_min must be less than t_max"},
      {R"({"id":"s","shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1],"t_min":0,"t_max":5e-324}})", "no double lies between"},
      {R"({"id":"s","shape":"sphere","transform":[],"ray":{"origin":[0,"x",5],"direction":[0,0,-1]}})", "ray.origin[1] must be a number"},
      {R"({"id":"s","shape":"sphere","transform":[],"ray":{"origin":[0,5],"direction":[0,0,-1]}})", "array of 3 numbers"},
      {R"({"id":"s","shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1],"tmax":3}})", "unknown field \"tmax\""},
      {R"({"id":"s","shape":"sphere","transform":[],"ray":{"origin":[0,0,1e999],"direction":[0,0,-1]}})", "not valid JSON"},
  };
  std::string input;
  for (std::size_t i = 0; i < std::size(bad); ++i) {
    input += std::string(k_worked_example) + "\n" + bad[i].first + "\n\n";
  }
  const auto run = run_eval(input);
  REQUIRE(run.results.size() == 2 * std::size(bad));
  CHECK(run.refused == static_cast<long>(std::size(bad)));
  for (std::size_t i = 0; i < std::size(bad); ++i) {
    const json& good = run.results[2 * i];
    const json& refused = run.results[2 * i + 1];
    CAPTURE(bad[i].first, refused.dump());
    CHECK(good["hit"] == true);
    REQUIRE(refused.contains("error"));
    CHECK_THAT(refused["error"].get<std::string>(), Catch::Contains(bad[i].second));
    // Input line numbers count the blank separator lines too: 3 per round, bad line second.
    CHECK(refused["line"] == 3 * i + 2);
  }
}

TEST_CASE("Eval, ids are echoed as given, even for refused lines", "[eval]") {
  const auto run = run_eval(
      R"({"id":17,"shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})"
      "\n"
      R"({"id":{"run":3},"shape":"torus","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})"
      "\n"
      R"({"shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,1]}})");
  REQUIRE(run.results.size() == 3);
  CHECK(run.results[0]["id"] == 17);
  CHECK(run.results[0]["t"] == 4.0);
  CHECK(run.results[1]["id"] == json{{"run", 3}});
  CHECK(run.results[1].contains("error"));
  CHECK(run.results[2]["id"].is_null());
  CHECK(run.results[2]["hit"] == false);
  CHECK_FALSE(run.results[2].contains("t"));
}

TEST_CASE("Eval, invalid UTF-8 is refused and the error line is still valid JSON", "[eval]") {
  const std::string line = std::string(R"({"id":"bad)") + "\xC3\x28" + R"(","shape":"sphere"})";
  const auto run = run_eval(line + "\n" + k_worked_example);
  REQUIRE(run.results.size() == 2);
  CHECK(run.results[0].contains("error"));
  CHECK(run.results[1]["hit"] == true);
}

TEST_CASE("Eval, empty input gives no output and no refusal", "[eval]") {
  const auto run = run_eval("");
  CHECK(run.results.empty());
  CHECK(run.refused == 0);
}

TEST_CASE("Eval, every primitive is accepted, and bad meshes are refused with a reason", "[eval]") {
  const std::string ray = R"("transform":[],"ray":{"origin":[0.25,0.25,5],"direction":[0,0,-1]})";
  std::string input;
  for (const std::string& shape : cases::shape_names()) {
    const std::string mesh = shape == "mesh" ? R"("mesh":{"vertices":[[-1,-1,0],[1,-1,0],[0,1,0]],"faces":[[0,1,2]]},)" : "";
    input += R"({"id":")" + shape + R"(","shape":")" + shape + R"(",)" + mesh + ray + "}\n";
  }
  const std::pair<const char*, const char*> bad[] = {
      {R"("shape":"mesh",)", "missing \"mesh\""},
      {R"("shape":"sphere","mesh":{"vertices":[],"faces":[]},)", "\"mesh\" is given but the shape is"},
      {R"("shape":"mesh","mesh":{"vertices":[[0,0,0]],"faces":[[0,0,-1]]},)", "non-negative integer"},
      {R"("shape":"mesh","mesh":{"vertices":[[0,0,0]],"faces":[[0,1.5,2]]},)", "non-negative integer"},
      {R"("shape":"mesh","mesh":{"vertices":[[0,0,0],[1,0,0],[0,1,0]],"faces":[[0,1,7]]},)", "vertex index 7"},
      {R"("shape":"mesh","mesh":{"vertices":[[0,0,0],[1,0,0],[2,0,0]],"faces":[[0,1,2]]},)", "zero area"},
      {R"("shape":"mesh","mesh":{"vertices":[[0,0,"x"]],"faces":[]},)", "must be a number"},
      {R"("shape":"mesh","mesh":{"vertices":[],"faces":[],"normals":[]},)", "unknown field \"normals\""},
      {R"("shape":"mesh","mesh":{"vertices":[],"faces":[]},)", "no faces"},
  };
  for (const auto& [members, reason] : bad) input += std::string("{") + members + ray + "}\n";
  const auto run = run_eval(input);
  const std::size_t shapes = cases::shape_names().size();
  REQUIRE(run.results.size() == shapes + std::size(bad));
  CHECK(run.refused == static_cast<long>(std::size(bad)));
  for (std::size_t i = 0; i < shapes; ++i) {
    CAPTURE(run.results[i]);
    CHECK(run.results[i]["hit"] == true);  // every primitive covers (0.25, 0.25) seen from above
  }
  for (std::size_t i = 0; i < std::size(bad); ++i) {
    CAPTURE(run.results[shapes + i]);
    CHECK_THAT(run.results[shapes + i]["error"].get<std::string>(), Catch::Contains(bad[i].second));
  }
}

TEST_CASE("Eval, deeply nested JSON and lines of megabytes are answered in their place", "[eval]") {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string deep_id = R"({"id":)" + std::string(100000, '[') + std::string(100000, ']') +
                              R"(,"shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})";
  const std::string long_line = R"({"id":"long","note":")" + std::string(5 << 20, 'x') +
                                R"(","shape":"sphere","transform":[],"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})";
  const auto run = run_eval(deep + "\n" + deep_id + "\n" + long_line + "\n" + k_worked_example);
  REQUIRE(run.results.size() == 4);
  CHECK(run.refused == 2);
  CHECK_THAT(run.results[0]["error"].get<std::string>(), Catch::Contains("nested deeper than 64"));
  CHECK_THAT(run.results[1]["error"].get<std::string>(), Catch::Contains("nested deeper than 64"));
  CHECK(run.results[2]["id"] == "long");
  CHECK(run.results[2]["t"] == 4.0);
  CHECK(run.results[3]["hit"] == true);
}

TEST_CASE("Eval, NaN literals and numerically singular matrices are refused", "[eval]") {
  const auto run = run_eval(
      R"({"id":1,"shape":"sphere","transform":[],"ray":{"origin":[0,0,NaN],"direction":[0,0,-1]}})"
      "\n"
      R"({"id":2,"shape":"sphere","transform":{"matrix":[[1,1,0,0],[1,1.0000000000001,0,0],[0,0,1,0]]},"ray":{"origin":[0,0,5],"direction":[0,0,-1]}})");
  REQUIRE(run.results.size() == 2);
  CHECK_THAT(run.results[0]["error"].get<std::string>(), Catch::Contains("not valid JSON"));
  CHECK_THAT(run.results[1]["error"].get<std::string>(), Catch::Contains("numerically singular"));
}

TEST_CASE("Eval, out of the double modes' range: fast and accurate refuse, certified answers", "[eval]") {
  const std::string line =
      R"({"id":"far","shape":"sphere","transform":[],"ray":{"origin":[0,0,1e250],"direction":[0,0,-1]}})";
  for (const char* mode : {"fast", "accurate", "seed", "textbook"}) {
    std::istringstream in(line);
    std::ostringstream out;
    CHECK(cases::eval_stream(in, out, cases::evaluator(mode)) == 1);
    CHECK_THAT(out.str(), Catch::Contains("beyond 2^240"));
  }
  std::istringstream in(line);
  std::ostringstream out;
  CHECK(cases::eval_stream(in, out, cases::line_writer("certified")) == 0);
  const json answer = json::parse(out.str());
  CHECK(answer["hit"] == true);
  CHECK(answer["t"] == 1e250 - 1);  // the double nearest 10^250 − 1 is 10^250's
  CHECK(answer["exact_fallback"] == true);
}

#ifdef RAYFORM_HAVE_REFERENCE
// `rayform bench` states issue 6's cost goals from its own rows: each primitive and transform
// kind's accurate and certified intersect times over fast's, in the same run.
TEST_CASE("bench: the cost against fast is each mode's intersect time over fast's, from the same rows") {
  cases::BenchOptions options;
  options.primitive = "disk";
  options.seconds = 0.01;
  options.rays = 64;
  options.json = true;
  std::ostringstream out;
  cases::run_bench(options, out);
  const json bench = json::parse(out.str());
  std::map<std::pair<std::string, std::string>, double> ns;  // (transform, variant) -> ns per ray
  for (const json& row : bench["results"]) {
    if (row["query"] == "intersect") ns[{row["transform"], row["variant"]}] = row["ns_per_ray"].get<double>();
  }
  const json& costs = bench["cost_against_fast"];
  REQUIRE(costs.size() == 5);  // one per transform kind
  for (const json& cost : costs) {
    const std::string kind = cost["transform"];
    CHECK(cost["primitive"] == "disk");
    REQUIRE(ns.at({kind, "fast"}) > 0);
    CHECK(cost["accurate"].get<double>() == ns.at({kind, "accurate"}) / ns.at({kind, "fast"}));
    CHECK(cost["certified"].get<double>() == ns.at({kind, "certified"}) / ns.at({kind, "fast"}));
  }

  options.json = false;
  std::ostringstream text;
  cases::run_bench(options, text);
  CHECK(text.str().find("cost against fast, intersect, this run") != std::string::npos);
  CHECK(text.str().find("accurate <= 2x fast in ") != std::string::npos);
  CHECK(text.str().find(" of 5 rows; certified <= 1.3x fast in ") != std::string::npos);
}

// The benchmark's passes run with the stack moved down (call_with_stack_lowered), so that their
// medians are over stack placements. A frame's local must then lie the pad's size lower: if
// the pad were optimised away, both calls would put it at the same address.
TEST_CASE("bench: a pass called with the stack lowered by n bytes has its frame n bytes lower") {
  const std::function<double()> where = [] {
    volatile char local = 0;
    return static_cast<double>(reinterpret_cast<std::uintptr_t>(&local));
  };
  const double high = cases::call_with_stack_lowered(16, where);
  const double low = cases::call_with_stack_lowered(16 + 1024, where);
  // 1024 more bytes of pad, and at most a 32-byte alignment of it more (ASan's redzones
  // align a dynamic alloca to 32).
  CHECK(high - low >= 1024);
  CHECK(high - low <= 1024 + 32);
}

// And the benchmark's timing loop runs every pass that way: a loop that records where its frame
// lies sees several places, at most 4096 bytes apart (16 to 4096 bytes of lowering, plus ASan's
// alignment). Called directly, as before the lowering, every pass would see the same one.
TEST_CASE("bench: the timing loop runs its passes at different stack placements") {
  std::set<std::uintptr_t> frames;
  const std::function<double()> where = [&frames] {
    volatile char local = 0;
    frames.insert(reinterpret_cast<std::uintptr_t>(&local));
    return 0.0;
  };
  std::mt19937_64 rng(7);
  std::size_t rounds = 0;
  const std::vector<double> medians = cases::time_passes({where}, 1, 0.0, rounds, rng);
  REQUIRE(medians.size() == 1);
  CHECK(rounds == 5);  // the least, for a budget of no time at all
  // 6 lowerings drawn (one for the calibration, one a round; each serves its untimed and its
  // timed pass), each one of 256 amounts: all alike has probability 256^-5, about 1e-12.
  CHECK(frames.size() > 1);
  CHECK(*frames.rbegin() - *frames.begin() <= 4096 + 32);
}
#endif
