// `rayform bench`: run time per ray of every variant, query and transform kind, with the error of
// that variant on the same rays beside it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <random>
#include <string>
#include <vector>

namespace rayform::cases {

struct BenchOptions {
  std::string primitive = "all";  ///< one primitive's name, or all of them
  double seconds = 1;             ///< timing budget per primitive (at least 5 rounds are run)
  bool json = false;              ///< print {"results":[...]} instead of a table
  std::size_t rays = 1024;        ///< rays per primitive and transform kind
  std::uint64_t seed = 1;
};

/// Calls `run` with the stack `bytes` lower than here (alloca), so that its frame and its loops'
/// stack slots sit that much further down; the benchmark moves each timed pass by a random
/// multiple of 16 bytes within a page this way (time_passes, below).
double call_with_stack_lowered(std::size_t bytes, const std::function<double()>& run);

/// Times each loop of `all` (one pass over `rays` rays, returning a value that depends on every
/// answer) in rounds for about `seconds` in all, at least 5, and returns each loop's median ns
/// per ray; `rounds` is set to the rounds run. Every pass, timed or not, runs through
/// call_with_stack_lowered with a lowering drawn from `shuffle_rng` (bench.cpp says why).
std::vector<double> time_passes(const std::vector<std::function<double()>>& all, std::size_t rays, double seconds,
                                std::size_t& rounds, std::mt19937_64& shuffle_rng);

/// Runs the benchmark and prints it to `out`. Throws std::invalid_argument for an unknown
/// primitive.
void run_bench(const BenchOptions& options, std::ostream& out);

}  // namespace rayform::cases
