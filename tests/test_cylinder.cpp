// The capped cylinder: side, rim and cap hits, rays from inside, axis-parallel rays.
#include <catch2/catch.hpp>
#include <cmath>

#include "rayform/rayform.hpp"

using namespace rayform;

namespace {
const Instance<Cylinder> k_cylinder{Cylinder{}, Transform()};
}

TEST_CASE("Cylinder, a side hit has the radial normal", "[cylinder]") {
  // From (−5, 0.6, 0.5) along +x: x² = 1 − 0.36 = 0.64, enters at x = −0.8, t = 4.2.
  const auto hit = intersect(k_cylinder, Ray{{-5, 0.6, 0.5}, {1, 0, 0}});
  REQUIRE(hit);
  // y = fl(0.6): the exact t of the doubles, 5 − √(1 − y²), is within 0.1u of 4.2 (the literal
  // within u). The kernel: c = 25 + y² − 1 ≈ 24.36 within 50u (2u relative), D = 1 − y² ≈ 0.64
  // within 1.6u relative, √D and q = 5.8 within 1.3u, the near root c/q one more: about 4.4u,
  // so t within gamma(8) relative.
  CHECK(hit->t == Approx(4.2).epsilon(gamma(8)));
  // The normal (p_x, p_y, 0) with p_x = −5 + t carries t's absolute error, 4.4u·4.2 < 19u, and
  // normalising a vector of length ≈ 1 adds gamma(4) per component: within gamma(24) absolute.
  CHECK(hit->normal.x() == Approx(-0.8).margin(gamma(24)));
  CHECK(hit->normal.y() == Approx(0.6).margin(gamma(24)));
  CHECK(hit->normal.z() == 0);
}

TEST_CASE("Cylinder, cap hits have normal ±z, the rim counts as either part", "[cylinder]") {
  const auto top = intersect(k_cylinder, Ray{{0.5, 0.5, 4}, {0, 0, -1}});
  REQUIRE(top);
  CHECK(top->t == 3);
  CHECK(top->normal == Eigen::Vector3d(0, 0, 1));
  const auto bottom = intersect(k_cylinder, Ray{{0, 0, -3}, {0, 0, 0.5}});
  REQUIRE(bottom);
  CHECK(bottom->t == 4);
  CHECK(bottom->normal == Eigen::Vector3d(0, 0, -1));
  // Along +x in the plane z = 1: touches the rim circle at (−1, 0, 1), t = 4.
  const auto rim = intersect(k_cylinder, Ray{{-5, 0, 1}, {1, 0, 0}});
  REQUIRE(rim);
  CHECK(rim->t == 4);
  CHECK((rim->normal == Eigen::Vector3d(-1, 0, 0) || rim->normal == Eigen::Vector3d(0, 0, 1)));
  // A vertical ray down the side x = 1 meets the top rim first, at t = 1.
  const auto down_side = intersect(k_cylinder, Ray{{1, 0, 2}, {0, 0, -1}});
  REQUIRE(down_side);
  CHECK(down_side->t == 1);
  CHECK_FALSE(intersect(k_cylinder, Ray{{std::nextafter(1.0, 2.0), 0, 2}, {0, 0, -1}}));
}

TEST_CASE("Cylinder, rays from inside leave through the side or a cap", "[cylinder]") {
  const auto side = intersect(k_cylinder, Ray{{0, 0, 0}, {0, 2, 0}});
  REQUIRE(side);
  CHECK(side->t == 0.5);
  CHECK(side->normal == Eigen::Vector3d(0, 1, 0));
  const auto cap = intersect(k_cylinder, Ray{{0, 0, 0}, {0.1, 0, 1}});  // z = 1 at t = 1, x = 0.1
  REQUIRE(cap);
  CHECK(cap->t == 1);
  CHECK(cap->normal == Eigen::Vector3d(0, 0, 1));
}

TEST_CASE("Cylinder, axis-parallel rays with zero and −0 components", "[cylinder]") {
  for (const double zero : {0.0, -0.0}) {
    const auto hit = intersect(k_cylinder, Ray{{zero, 0.5, -7}, {zero, -zero, 1}});
    REQUIRE(hit);
    CHECK(hit->t == 6);
    CHECK(hit->normal == Eigen::Vector3d(0, 0, -1));
    CHECK_FALSE(intersect(k_cylinder, Ray{{1.5, zero, -7}, {zero, zero, 1}}));
    const auto across = intersect(k_cylinder, Ray{{-3, zero, 0}, {1, zero, zero}});
    REQUIRE(across);
    CHECK(across->t == 2);
  }
}
