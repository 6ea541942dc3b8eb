// The capped cone: apex, side, rim and base hits, rays from inside and along the axis.
#include <catch2/catch.hpp>
#include <cmath>

#include "rayform/rayform.hpp"

using namespace rayform;

namespace {
const Instance<Cone> k_cone{Cone{}, Transform()};
}

TEST_CASE("Cone, the apex hit has the axis +z as its normal", "[cone]") {
  const auto apex = intersect(k_cone, Ray{{0, 0, 5}, {0, 0, -1}});
  REQUIRE(apex);
  CHECK(apex->t == 4);
  CHECK(apex->point == Eigen::Vector3d(0, 0, 1));
  CHECK(apex->normal == Eigen::Vector3d(0, 0, 1));
}

TEST_CASE("Cone, a side hit has the normal (2x, 2y, w), normalised", "[cone]") {
  // Along +x at z = 0: radius w = 1/2, enters at x = −1/2, t = 4.5; the gradient
  // (2x, 2y, w) = (−1, 0, 1/2), normalised (−2, 0, 1)/√5.
  const auto hit = intersect(k_cone, Ray{{-5, 0, 0}, {1, 0, 0}});
  REQUIRE(hit);
  CHECK(hit->t == 4.5);
  const double r5 = std::sqrt(5.0);
  // Every intermediate is exact here (o_w = ½, D = ¼, c = 24.75, q = 5.5, t = 4.5, the gradient
  // (−1, 0, ½)); normalising rounds the square root and the quotient, and the test's ∓k/√5
  // rounds twice: within gamma(4).
  CHECK(hit->normal.x() == Approx(-2 / r5).epsilon(gamma(4)));
  CHECK(hit->normal.z() == Approx(1 / r5).epsilon(gamma(4)));
  CHECK(hit->normal.y() == 0);
}

TEST_CASE("Cone, base hits have normal −z; the rim belongs to side and base", "[cone]") {
  const auto base = intersect(k_cone, Ray{{0.5, 0, -3}, {0, 0, 1}});
  REQUIRE(base);
  CHECK(base->t == 2);
  CHECK(base->normal == Eigen::Vector3d(0, 0, -1));
  // Along +x in the base plane: the rim point (−1, 0, −1) at t = 4.
  const auto rim = intersect(k_cone, Ray{{-5, 0, -1}, {1, 0, 0}});
  REQUIRE(rim);
  CHECK(rim->t == 4);
  // On the side the root is exact (D = 1, c = 24, q = 6, t = 4), so the gradient is exactly
  // (−2, 0, 1) and its normalisation the same double operations as here.
  const Eigen::Vector3d side = Eigen::Vector3d(-2, 0, 1).normalized();
  CHECK((rim->normal == Eigen::Vector3d(0, 0, -1) || rim->normal == side));
  // Above the apex, on the other nappe of x² + y² = w², nothing is hit.
  CHECK_FALSE(intersect(k_cone, Ray{{-5, 0, 2}, {1, 0, 0}}));
}

TEST_CASE("Cone, rays from inside leave through the side or the base", "[cone]") {
  // From (0, 0, −0.5) along +y: w = 0.75, the side at y = 0.75, t = 0.75.
  const auto side = intersect(k_cone, Ray{{0, 0, -0.5}, {0, 1, 0}});
  REQUIRE(side);
  CHECK(side->t == 0.75);
  const auto base = intersect(k_cone, Ray{{0, 0, 0}, {0, -0.0, -1}});
  REQUIRE(base);
  CHECK(base->t == 1);
  CHECK(base->normal == Eigen::Vector3d(0, 0, -1));
  // Up the axis from inside: the apex, from below.
  const auto apex = intersect(k_cone, Ray{{0, 0, 0}, {-0.0, 0, 1}});
  REQUIRE(apex);
  CHECK(apex->t == 1);
  CHECK(apex->normal == Eigen::Vector3d(0, 0, 1));
}
