// The exact reference against hand-derived truths, and the fast kernel against the reference.
#include <boost/multiprecision/cpp_dec_float.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "rayform/reference/reference.hpp"
#include "rayform_testing/fast_bounds.hpp"
#include "check.hpp"
#include "suites.hpp"
#include "variants.hpp"

using namespace rayform;
using Decimal = boost::multiprecision::cpp_dec_float_100;

namespace {

/// Whether d is the double nearest to x (x given to 100 digits, computed without the
/// reference's GMP/MPFR code): no neighbour of d is closer.
bool is_nearest_double(double d, const Decimal& x) {
  const Decimal error = abs(Decimal(d) - x);
  return error <= abs(Decimal(std::nextafter(d, -INFINITY)) - x) &&
         error <= abs(Decimal(std::nextafter(d, INFINITY)) - x);
}

reference::Answer exact(const Transform& m, const Ray& ray) {
  return reference::intersect(Sphere{}, m, ray);
}

}  // namespace

TEST_CASE("Reference, rational answers are exact", "[reference]") {
  // Radius-2 sphere from z = −10 along +z: enters at z = −2, t = 8.
  const auto a = exact(Transform::scale({2, 2, 2}), Ray{{0, 0, -10}, {0, 0, 1}});
  REQUIRE(a.hit);
  CHECK(a.hit->rounded.t == 8);
  CHECK(a.hit->root == 0);
  CHECK(a.hit->rounded.point == Eigen::Vector3d(0, 0, -2));
  CHECK(a.hit->rounded.object_point == Eigen::Vector3d(0, 0, -1));
  CHECK(a.hit->rounded.normal == Eigen::Vector3d(0, 0, -1));
  CHECK(a.line_hits == std::vector<double>{8, 12});
}

TEST_CASE("Reference, tangency and the open interval are decided exactly", "[reference]") {
  const Ray tangent{{1, 0, -5}, {0, 0, 1}};
  const auto touch = exact(Transform(), tangent);
  REQUIRE(touch.hit);
  CHECK(touch.hit->rounded.t == 5);
  CHECK(*touch.tangency_margin == 0);
  // The smallest step off the tangent line misses: exactly, where a double test may not tell.
  const auto off = exact(Transform(), Ray{{std::nextafter(1.0, 2.0), 0, -5}, {0, 0, 1}});
  CHECK_FALSE(off.hit);
  CHECK_FALSE(off.line_meets());
  CHECK(*off.tangency_margin < 0);
  // Roots 4 and 6: open bounds exclude them exactly.
  const Eigen::Vector3d o(0, 0, -5), v(0, 0, 1);
  CHECK(exact(Transform(), Ray{o, v, 4, 100}).hit->rounded.t == 6);
  CHECK(exact(Transform(), Ray{o, v, 4, 100}).hit->root == 1);
  CHECK_FALSE(exact(Transform(), Ray{o, v, 4, 6}).hit);
  CHECK(exact(Transform(), Ray{o, v, 0, std::nextafter(4.0, 5.0)}).hit->rounded.t == 4);
  CHECK_FALSE(exact(Transform(), Ray{o, v, 0, 4}).hit);
}

TEST_CASE("Reference, surds are correctly rounded", "[reference]") {
  // Unit sphere, x = 0.5: t = 5 − √(3/4).
  const auto a = exact(Transform(), Ray{{0.5, 0, -5}, {0, 0, 1}});
  REQUIRE(a.hit);
  CHECK(is_nearest_double(a.hit->rounded.t, 5 - sqrt(Decimal(3) / 4)));
  CHECK(is_nearest_double(a.hit->rounded.normal.z(), -sqrt(Decimal(3) / 4)));

  // Sc(3,1,1) from x = −10 at height 0.5: o' = (−10/3, 0.5, 0), v' = (1/3, 0, 0), so
  // (t − 10)²/9 = 3/4 and t = 10 − 3√3/2. Object point (−√3/2, 1/2, 0); world normal
  // ∝ (M⁻¹)ᵀ·p' = (−√3/6, 1/2, 0), of length √(1/12 + 1/4) = 1/√3: unit (−1/2, √3/2, 0).
  const auto b = exact(Transform::scale({3, 1, 1}), Ray{{-10, 0.5, 0}, {1, 0, 0}});
  REQUIRE(b.hit);
  const Decimal root3 = sqrt(Decimal(3));
  CHECK(is_nearest_double(b.hit->rounded.t, 10 - 3 * root3 / 2));
  CHECK(is_nearest_double(b.hit->rounded.point.x(), -10 + 10 - 3 * root3 / 2));
  CHECK(is_nearest_double(b.hit->rounded.object_point.x(), -root3 / 2));
  CHECK(b.hit->rounded.normal.x() == -0.5);
  CHECK(is_nearest_double(b.hit->rounded.normal.y(), root3 / 2));
}

TEST_CASE("Reference, the worked example's t to 1e-30 against its closed form", "[reference]") {
  const Transform m = Transform::translate({-3, 1, 0}) * Transform::rotate_z_degrees(45) *
                      Transform::scale({3, 2, 1});
  const auto a = exact(m, Ray{{3, 4, 0}, {-2, -1, 0}});
  REQUIRE(a.hit);
  // With the doubles of M's linear part A = [m00 m01; m10 m11] and translation (−3, 1):
  // o − Tr = (6, 3) = (3 − t)·(2, 1) − … so p'(t) = (3 − t)·A⁻¹(2, 1), and |p'| = 1 gives
  // t = 3 − |det A| / |(2·m11 − m01, m00 − 2·m10)|. Evaluated in 100 digits, no GMP or MPFR.
  const Eigen::Matrix4d& f = m.world_from_object();
  const Decimal m00 = f(0, 0), m01 = f(0, 1), m10 = f(1, 0), m11 = f(1, 1);
  const Decimal det = m00 * m11 - m01 * m10;
  const Decimal t = 3 - abs(det) / sqrt((2 * m11 - m01) * (2 * m11 - m01) + (m00 - 2 * m10) * (m00 - 2 * m10));
  CHECK(abs(Decimal(a.hit->t_decimal) - t) < Decimal("1e-30"));
  CHECK(is_nearest_double(a.hit->rounded.t, t));
}

TEST_CASE("Reference, the fast kernel agrees on 10^4 seeded benign cases within derived bounds",
          "[reference][kernel]") {
  const std::uint64_t seed = 20261212;
  const auto cases = cases::suite_cases("benign", "sphere", 10000, seed);
  long separated = 0, hits = 0;
  double worst_t_ratio = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const auto a = exact(c.transform, c.ray);
    const auto fast = intersect(Instance{Sphere{}, c.transform}, c.ray);
    const testing::FastBounds bounds = testing::fast_bounds(c.transform, c.ray, a);
    CAPTURE(seed, i, c.transform.world_from_object(), c.ray.origin.transpose(),
            c.ray.direction.transpose(), *a.tangency_margin, bounds.tangency);
    if (std::abs(*a.tangency_margin) <= bounds.tangency) continue;
    ++separated;
    REQUIRE(fast.has_value() == a.hit.has_value());
    if (!a.hit) continue;
    ++hits;
    const double error = std::abs(fast->t - a.hit->rounded.t);
    const double allowed = bounds.t + 0.5 * (std::nextafter(a.hit->rounded.t, INFINITY) - a.hit->rounded.t);
    CAPTURE(fast->t, a.hit->rounded.t, error, allowed);
    REQUIRE(error <= allowed);
    worst_t_ratio = std::max(worst_t_ratio, error / allowed);
  }
  // Half the rays aim inside the object and must hit: the checks above ran on thousands of
  // separated cases and thousands of hits, not on a handful.
  CHECK(separated > 9900);
  CHECK(hits == 5000);  // the even cases, by construction
  WARN("worst |t error| / bound = " << worst_t_ratio << " over " << hits << " hits");
}

TEST_CASE("Reference, the fast kernel agrees on seeded benign cases of every primitive", "[reference][kernel]") {
  // The suite builds every case with a margin of 0.1 in object space: even cases pass through
  // a point 0.1 deep inside (they hit), odd ones pass 0.1 outside the circumscribed ball (they
  // miss). The kernel's object-space line is within d_o + |t|·d_v of the exact one along the
  // part that matters (t up to 40/|v'|: origins are at most 33 from the centre); where that is
  // below 0.05 the decision cannot flip, because the kernel's own rounding of its O(1)
  // decision quantities (discriminants, |z| ≤ 1, x² + y² ≤ 1, edge functions) is a few gamma(10)
  // times (1 + |o'|)² < 2·10⁻¹², far below the remaining 0.05.
  const std::uint64_t seed = 20261213;
  for (const std::string& shape : cases::shape_names()) {
    const auto cases = cases::suite_cases("benign", shape, 2000, seed);
    long hits = 0;
    double worst_t_ratio = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const auto& c = cases[i];
      CAPTURE(shape, seed, i, c.transform.world_from_object(), c.ray.origin.transpose(), c.ray.direction.transpose());
      const auto [d_o, d_v] = testing::object_ray_errors(c.transform, c.ray.origin, c.ray.direction);
      const double v = to_object_space(c.transform, c.ray).direction.norm();
      REQUIRE(d_o + 40 / v * d_v < 0.05);
      const auto a = cases::exact_answer(c);
      const auto fast = cases::evaluator("fast")(c);
      REQUIRE(a.hit.has_value() == (i % 2 == 0));  // the suite's construction, checked exactly
      REQUIRE(fast.has_value() == a.hit.has_value());
      if (!a.hit) continue;
      ++hits;
      const double allowed =
          std::visit([&](const auto& s) { return testing::fast_t_bound(s, c.transform, c.ray, a); }, c.shape) +
          0.5 * (std::nextafter(a.hit->rounded.t, INFINITY) - a.hit->rounded.t);
      const double error = std::abs(fast->t - a.hit->rounded.t);
      CAPTURE(fast->t, a.hit->rounded.t, error, allowed);
      REQUIRE(error <= allowed);
      worst_t_ratio = std::max(worst_t_ratio, error / allowed);
    }
    CHECK(hits == 1000);
    WARN(shape << ": worst |t error| / bound = " << worst_t_ratio << " over " << hits << " hits");
  }
}

TEST_CASE("Reference, planar primitives: rational crossings are exact, boundaries decided exactly",
          "[reference]") {
  // Plane rotated by Rx(90°) (exact quarter turn) and moved to y = 2: t = 3, normal −y.
  const auto plane = reference::intersect(Plane{}, Transform::translate({0, 2, 0}) * Transform::rotate_x_degrees(90),
                                          Ray{{1, 5, 1}, {0, -1, 0}});
  REQUIRE(plane.hit);
  CHECK(plane.hit->rounded.t == 3);
  CHECK(plane.hit->rounded.normal == Eigen::Vector3d(0, -1, 0));
  CHECK_FALSE(reference::intersect(Plane{}, Transform(), Ray{{0, 0, 0}, {1, 0, 0}}).hit);
  // Disk: the rim x = 1 belongs to it, the next double outward does not.
  CHECK(reference::intersect(Disk{}, Transform(), Ray{{1, 0, 1}, {0, 0, -1}}).hit);
  CHECK_FALSE(reference::intersect(Disk{}, Transform(), Ray{{std::nextafter(1.0, 2.0), 0, 1}, {0, 0, -1}}).hit);
  // Box corner from (−4, −4, −4) along (1, 1, 1): t = 3, exit t = 5, three faces meet there.
  const auto corner = reference::intersect(Box{}, Transform(), Ray{{-4, -4, -4}, {1, 1, 1}});
  REQUIRE(corner.hit);
  CHECK(corner.hit->rounded.t == 3);
  CHECK(corner.line_hits == std::vector<double>{3, 5});
  CHECK(corner.hit->other_normals.size() == 2);
  // (1/3, 0, 0) is not a double: the exact t = (1 − 1/3)/... is rounded correctly.
  const auto third = reference::intersect(Box{}, Transform(), Ray{{0, 0, 0}, {3, 0, 0}});
  REQUIRE(third.hit);
  CHECK(is_nearest_double(third.hit->rounded.t, Decimal(1) / 3));
}

TEST_CASE("Reference, cylinder and cone: surd roots rounded correctly, rims carry both normals",
          "[reference]") {
  // Cylinder from (−5, 0.5, 0) along +x: x = −√(1 − 0.25) = −√0.75, t = 5 − √0.75.
  const auto side = reference::intersect(Cylinder{}, Transform(), Ray{{-5, 0.5, 0}, {1, 0, 0}});
  REQUIRE(side.hit);
  CHECK(is_nearest_double(side.hit->rounded.t, 5 - sqrt(Decimal("0.75"))));
  CHECK(side.hit->other_normals.empty());
  const auto rim = reference::intersect(Cylinder{}, Transform(), Ray{{-5, 0, 1}, {1, 0, 0}});
  REQUIRE(rim.hit);
  CHECK(rim.hit->rounded.t == 4);
  CHECK(rim.hit->other_normals.size() == 1);
  // Cone along +x at z = 0.2: w = 0.4 (0.2 is not a double: w is the exact (1 − fl(0.2))/2).
  const Decimal w = (1 - Decimal(0.2)) / 2;
  const auto cone = reference::intersect(Cone{}, Transform(), Ray{{-5, 0, 0.2}, {1, 0, 0}});
  REQUIRE(cone.hit);
  CHECK(is_nearest_double(cone.hit->rounded.t, 5 - w));
  const auto apex = reference::intersect(Cone{}, Transform(), Ray{{0, 0, 5}, {0, 0, -1}});
  REQUIRE(apex.hit);
  CHECK(apex.hit->rounded.t == 4);
  CHECK(apex.hit->rounded.normal == Eigen::Vector3d(0, 0, 1));
}

TEST_CASE("Reference, mesh: a shared edge gives both triangles' crossings at one t", "[reference]") {
  const Mesh quad({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
  const auto a = reference::intersect(quad, Transform(), Ray{{0.25, 0.25, 1}, {0, 0, -1}});
  REQUIRE(a.hit);
  CHECK(a.hit->rounded.t == 1);
  CHECK(a.line_hits == std::vector<double>{1});
  CHECK(a.hit->rounded.normal == Eigen::Vector3d(0, 0, 1));
  CHECK_FALSE(reference::intersect(quad, Transform(), Ray{{std::nextafter(1.0, 2.0), 0, 1}, {0, 0, -1}}).hit);
}
