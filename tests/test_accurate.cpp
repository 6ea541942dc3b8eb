// The accurate mode against the exact reference: faithful t and near-exact normals on every
// primitive and every well-conditioned suite family.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "check.hpp"
#include "rayform/accurate.hpp"
#include "rayform_testing/error_bounds.hpp"
#include "rayform_testing/normal_bound.hpp"
#include "suites.hpp"
#include "variants.hpp"

using namespace rayform;

namespace {

}  // namespace

TEST_CASE("Accurate, faithful t and near-exact normals on every primitive's well-conditioned families",
          "[accurate][reference]") {
  // Every family whose cases are built with a margin: benign hits and misses, aimed rays from
  // 10² to 10¹² away, objects of size 10^±8, anisotropy to 10⁶, axis-aligned transforms with
  // ±0 components, objects of size 10^±(100..150). Grazing rays and rays starting on the
  // surface are outside the mode's promise.
  const cases::Evaluator accurate = cases::evaluator("accurate");
  for (const std::string family : {"benign", "far", "scale", "flat", "axis", "extreme"}) {
    for (const std::string& shape : cases::shape_names()) {
      const std::uint64_t seed = 20261214;
      const auto suite = cases::suite_cases(family, shape, 200, seed);
      long hits = 0;
      for (std::size_t i = 0; i < suite.size(); ++i) {
        const cases::Case& c = suite[i];
        CAPTURE(family, shape, seed, i, c.transform.world_from_object(), c.ray.origin.transpose(),
                c.ray.direction.transpose());
        const auto exact = cases::exact_answer(c);
        const auto hit = accurate(c);
        REQUIRE(hit.has_value() == exact.hit.has_value());
        if (!hit) continue;
        ++hits;
        CAPTURE(hit->t, exact.hit->rounded.t);
        REQUIRE(ulp_distance(hit->t, exact.hit->rounded.t) <= 1);
        const cases::Comparison comparison = cases::compare(hit, exact);
        // The accurate object point comes from the refined line within about u·(|p| + 1):
        // gamma(8)·(|p| + 1) covers it with the rounding of the gradient.
        const double point_error = gamma(8) * (hit->object_point.norm() + 1);
        REQUIRE(*comparison.normal_radians <= testing::normal_angle_bound(c.transform, *hit, c.shape, point_error));
      }
      CHECK(hits >= 100);  // every family aims at least half its rays inside
    }
  }
}
