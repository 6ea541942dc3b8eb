// `rayform check`: the kernel against the exact reference, case by case, with a summary.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <vector>

#include "cases.hpp"
#include "rayform/reference/reference.hpp"

namespace rayform::cases {

/// How a variant's answer compares with the exact one on one case.
struct Comparison {
  bool hit_miss_wrong = false;  ///< one says hit, the other miss
  bool wrong_root = false;      ///< both hit, but the variant's t is nearer the other root
  std::optional<std::uint64_t> t_ulp;     ///< both hit the same root: |t − t_exact| in ulps
  std::optional<double> normal_radians;   ///< both hit the same root: angle between normals
};

/// The reference's answer for a case.
reference::Answer exact_answer(const Case& c);

/// Compares a variant's answer with the reference's.
Comparison compare(const std::optional<Hit>& variant, const reference::Answer& exact);

/// Totals over many comparisons: what `check` prints at the end and `report` tabulates.
struct Summary {
  long cases = 0;
  long refused = 0;
  long hit_miss_wrong = 0;
  long wrong_root = 0;
  std::vector<std::uint64_t> t_ulps;
  double normal_radians_max = 0;

  void add(const Comparison& comparison);
  /// The q-quantile (0 ≤ q ≤ 1) of the t errors in ulps, nearest rank; 0 when there are none.
  std::uint64_t t_ulp_quantile(double q) const;
};

/// Runs `variant` and the reference on every case line of `in`: one JSON comparison line per
/// case on `out` (refused lines as in eval), then the summary table on `table`.
Summary check_stream(std::istream& in, std::ostream& out, std::ostream& table,
                     const Evaluator& variant);

/// The summary as a small text table.
void print_summary(std::ostream& out, const Summary& summary);

}  // namespace rayform::cases
