// The accurate mode against the exact reference: faithful t and near-exact normals on every
// primitive and every well-conditioned suite family.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "check.hpp"
#include "rayform/accurate.hpp"
#include "rayform_testing/error_bounds.hpp"
#include "suites.hpp"
#include "variants.hpp"

using namespace rayform;

namespace {

/// Bound on the angle between the accurate normal and the exact one. The object point comes
/// from the refined line within about u·(|p| + 1), so the object gradient g's direction moves
/// by at most gamma(8)·(|p| + 1)/|g| (g is linear in p with coefficients at most 2, and the
/// rounding of g itself is u). A⁻ᵀ amplifies a change of direction by at most κ₂ ≤ 3κ∞. The
/// refined solve for A⁻ᵀ·g is within u + ρ² of it (ρ the kernel inverse's relative error),
/// the rigid and similarity path uses A itself, off by A's departure from orthogonality;
/// normalising adds gamma(3). Doubled for second-order terms.
double normal_bound(const Transform& m, const Hit& hit, const cases::AnyShape& shape) {
  const Eigen::Vector3d& p = hit.object_point;
  double g = 2 * p.norm();  // the sphere's gradient
  if (std::holds_alternative<Cylinder>(shape) && std::abs(p.z()) != 1) g = 2 * std::hypot(p.x(), p.y());
  if (std::holds_alternative<Cone>(shape) && p.z() != -1) g = std::sqrt(5.0) * (1 - p.z()) / 2;
  if (std::holds_alternative<Plane>(shape) || std::holds_alternative<Disk>(shape) || std::holds_alternative<Box>(shape) ||
      std::holds_alternative<Mesh>(shape) || (std::holds_alternative<Cylinder>(shape) && std::abs(p.z()) == 1) ||
      (std::holds_alternative<Cone>(shape) && p.z() == -1)) {
    g = INFINITY;  // a flat part: its gradient does not depend on the point
  }
  const double kappa = 3 * testing::condition_number(m);
  const double rho = testing::inverse_relative_error(m);
  double transform = unit_roundoff<double> + rho * rho;
  if (m.kind() == TransformKind::rigid || m.kind() == TransformKind::similarity) {
    const Eigen::Matrix3d a = m.world_from_object().topLeftCorner<3, 3>();
    const Eigen::Matrix3d ata = a.transpose() * a;
    transform = testing::infinity_norm(Eigen::Matrix3d(ata / ata(0, 0) - Eigen::Matrix3d::Identity())) + gamma(4);
  }
  const double point = std::isinf(g) ? 0 : gamma(8) * (p.norm() + 1) / g;
  return 2 * (kappa * (point + transform) + gamma(3));
}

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
        REQUIRE(*comparison.normal_radians <= normal_bound(c.transform, *hit, c.shape));
      }
      CHECK(hits >= 100);  // every family aims at least half its rays inside
    }
  }
}
