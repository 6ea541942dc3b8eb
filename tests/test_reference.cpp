// The exact reference against hand-derived truths, and the fast kernel against the reference.
#include <boost/multiprecision/cpp_dec_float.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "rayform/reference/reference.hpp"
#include "rayform_testing/fast_bounds.hpp"
#include "suites.hpp"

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
  CHECK(a.line_roots == std::array<double, 2>{8, 12});
}

TEST_CASE("Reference, tangency and the open interval are decided exactly", "[reference]") {
  const Ray tangent{{1, 0, -5}, {0, 0, 1}};
  const auto touch = exact(Transform(), tangent);
  REQUIRE(touch.hit);
  CHECK(touch.hit->rounded.t == 5);
  CHECK(touch.tangency_margin == 0);
  // The smallest step off the tangent line misses: exactly, where a double test may not tell.
  const auto off = exact(Transform(), Ray{{std::nextafter(1.0, 2.0), 0, -5}, {0, 0, 1}});
  CHECK_FALSE(off.hit);
  CHECK_FALSE(off.line_meets);
  CHECK(off.tangency_margin < 0);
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
  const auto cases = cases::suite_cases("benign", 10000, seed);
  long separated = 0, hits = 0;
  double worst_t_ratio = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const auto a = exact(c.transform, c.ray);
    const auto fast = intersect(Instance{Sphere{}, c.transform}, c.ray);
    const testing::FastBounds bounds = testing::fast_bounds(c.transform, c.ray, a);
    CAPTURE(seed, i, c.transform.world_from_object(), c.ray.origin.transpose(),
            c.ray.direction.transpose(), a.tangency_margin, bounds.tangency);
    if (std::abs(a.tangency_margin) <= bounds.tangency) continue;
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
  CHECK(hits > 5000);
  WARN("worst |t error| / bound = " << worst_t_ratio << " over " << hits << " hits");
}
