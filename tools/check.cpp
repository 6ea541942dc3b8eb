// Comparison of a variant with the exact reference.
#include "check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <istream>
#include <ostream>

namespace rayform::cases {

reference::Answer exact_answer(const Case& c) {
  return std::visit([&](const auto& shape) { return reference::intersect(shape, c.transform, c.ray); },
                    c.shape);
}

Comparison compare(const std::optional<Hit>& variant, const reference::Answer& exact) {
  Comparison result;
  if (variant.has_value() != exact.hit.has_value()) {
    result.hit_miss_wrong = true;
    return result;
  }
  if (!variant) return result;
  const double t_exact = exact.hit->rounded.t;
  const double error = std::abs(variant->t - t_exact);
  for (const double t_other : exact.line_hits) {
    if (t_other != t_exact && std::abs(variant->t - t_other) < error) {
      result.wrong_root = true;
      return result;
    }
  }
  result.t_ulp = std::isfinite(variant->t) ? ulp_distance(variant->t, t_exact)
                                           : std::numeric_limits<std::uint64_t>::max();
  // At an edge, rim or shared vertex every surface part through the point has a right normal.
  const Eigen::Vector3d& n = variant->normal;
  const auto angle = [&](const Eigen::Vector3d& m) { return std::atan2(n.cross(m).norm(), n.dot(m)); };
  double best = angle(exact.hit->rounded.normal);
  for (const Eigen::Vector3d& m : exact.hit->other_normals) best = std::min(best, angle(m));
  result.normal_radians = best;
  return result;
}

void Summary::add(const Comparison& comparison) {
  ++cases;
  hit_miss_wrong += comparison.hit_miss_wrong;
  wrong_root += comparison.wrong_root;
  if (comparison.t_ulp) t_ulps.push_back(*comparison.t_ulp);
  if (comparison.normal_radians) {
    normal_radians_max = std::max(normal_radians_max, *comparison.normal_radians);
  }
}

std::uint64_t Summary::t_ulp_quantile(double q) const {
  if (t_ulps.empty()) return 0;
  std::vector<std::uint64_t> sorted = t_ulps;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  const std::size_t index = std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1);
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(index), sorted.end());
  return sorted[index];
}

namespace {

nlohmann::ordered_json comparison_json(const Case& c, const std::optional<Hit>& variant,
                                       const reference::Answer& exact, const Comparison& comparison) {
  nlohmann::ordered_json line;
  line["id"] = c.id;
  line["variant"] = answer_json(c.id, variant);
  line["exact"] = answer_json(c.id, exact.hit ? std::optional<Hit>(exact.hit->rounded) : std::nullopt);
  line["variant"].erase("id");
  line["exact"].erase("id");
  line["hit_miss_wrong"] = comparison.hit_miss_wrong;
  line["wrong_root"] = comparison.wrong_root;
  if (comparison.t_ulp) line["t_ulp"] = *comparison.t_ulp;
  if (comparison.normal_radians) line["normal_rad"] = *comparison.normal_radians;
  if (exact.tangency_margin) line["tangency_margin"] = *exact.tangency_margin;
  return line;
}

}  // namespace

Summary check_stream(std::istream& in, std::ostream& out, std::ostream& table,
                     const Evaluator& variant) {
  Summary summary;
  const auto refuse = [&](const nlohmann::ordered_json& error) {
    ++summary.refused;
    out << dump_line(error) << '\n';
  };
  for_each_case(
      in,
      [&](const Case& c, long line_number) {
        try {
          const std::optional<Hit> answer = variant(c);
          const reference::Answer exact = exact_answer(c);
          const Comparison comparison = compare(answer, exact);
          summary.add(comparison);
          out << dump_line(comparison_json(c, answer, exact, comparison)) << '\n';
        } catch (const CaseError& error) {
          refuse({{"id", c.id}, {"line", line_number}, {"error", error.what()}});
        }
      },
      refuse);
  print_summary(table, summary);
  return summary;
}

void print_summary(std::ostream& out, const Summary& s) {
  fmt::print(out, "{:<28}{:>12}\n", "cases compared", s.cases);
  fmt::print(out, "{:<28}{:>12}\n", "lines refused", s.refused);
  fmt::print(out, "{:<28}{:>12}\n", "hit/miss disagreements", s.hit_miss_wrong);
  fmt::print(out, "{:<28}{:>12}\n", "wrong-root disagreements", s.wrong_root);
  fmt::print(out, "{:<28}{:>12}\n", "t error, ulp, median", s.t_ulp_quantile(0.5));
  fmt::print(out, "{:<28}{:>12}\n", "t error, ulp, p99", s.t_ulp_quantile(0.99));
  fmt::print(out, "{:<28}{:>12}\n", "t error, ulp, max", s.t_ulp_quantile(1.0));
  fmt::print(out, "{:<28}{:>12.3g}\n", "normal angle, rad, max", s.normal_radians_max);
}

}  // namespace rayform::cases
