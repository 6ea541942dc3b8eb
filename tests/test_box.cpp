// The cube [-1, 1]³: face, edge and corner hits, rays from inside, zero and −0 components.
#include <catch2/catch.hpp>
#include <cmath>

#include "rayform/rayform.hpp"

using namespace rayform;

namespace {
const Instance<Box> k_cube{Box{}, Transform()};
}

TEST_CASE("Box, a face hit has the face's outward normal", "[box]") {
  const auto hit = intersect(k_cube, Ray{{0.5, 0.25, -5}, {0, 0, 2}});  // z = −1 at t = 2
  REQUIRE(hit);
  CHECK(hit->t == 2);
  CHECK(hit->point == Eigen::Vector3d(0.5, 0.25, -1));
  CHECK(hit->normal == Eigen::Vector3d(0, 0, -1));
}

TEST_CASE("Box, edge and corner hits report the normal of one of the faces there", "[box]") {
  // Along +x at y = 1, z = 0: enters at the edge x = −1, y = 1 at t = 4.
  const auto edge = intersect(k_cube, Ray{{-5, 1, 0}, {1, 0, 0}});
  REQUIRE(edge);
  CHECK(edge->t == 4);
  CHECK(edge->point == Eigen::Vector3d(-1, 1, 0));
  CHECK((edge->normal == Eigen::Vector3d(-1, 0, 0) || edge->normal == Eigen::Vector3d(0, 1, 0)));
  // Along the diagonal (1, 1, 1) from (−4, −4, −4): the corner (−1, −1, −1) at t = 3.
  const auto corner = intersect(k_cube, Ray{{-4, -4, -4}, {1, 1, 1}});
  REQUIRE(corner);
  CHECK(corner->t == 3);
  CHECK(corner->point == Eigen::Vector3d(-1, -1, -1));
  CHECK(corner->normal.cwiseAbs().sum() == 1);
  CHECK(corner->normal.sum() == -1);
  // Just off the edge (y a hair above 1) the ray misses: the box is closed, nothing more.
  CHECK_FALSE(intersect(k_cube, Ray{{-5, std::nextafter(1.0, 2.0), 0}, {1, 0, 0}}));
}

TEST_CASE("Box, rays from inside hit the exit face with its outward normal", "[box]") {
  const auto hit = intersect(k_cube, Ray{{0, 0, 0}, {0, 0.5, 0}});
  REQUIRE(hit);
  CHECK(hit->t == 2);
  CHECK(hit->normal == Eigen::Vector3d(0, 1, 0));
  // From on a face, going in (t_min = 0 is open): the far face.
  const auto through = intersect(k_cube, Ray{{0, 0, -1}, {0, 0, 1}});
  REQUIRE(through);
  CHECK(through->t == 2);
  CHECK(through->normal == Eigen::Vector3d(0, 0, 1));
}

TEST_CASE("Box, zero and −0 direction components give no NaN, origins on slab planes included",
          "[box]") {
  // Direction (1, 0, −0) from y = 1 exactly (on the slab plane y = 1): (1 − 1)/0 would be
  // 0/0 = NaN in a naive slab test; the ray runs along the face y = 1 and enters at x = −1.
  for (const double zero : {0.0, -0.0}) {
    const auto hit = intersect(k_cube, Ray{{-3, 1, 1}, {1, zero, -zero}});
    REQUIRE(hit);
    CHECK(hit->t == 2);
    CHECK(hit->point == Eigen::Vector3d(-1, 1, 1));
    CHECK(std::isfinite(hit->normal.norm()));
    // Outside a slab with a zero component: a miss, however long the ray.
    CHECK_FALSE(intersect(k_cube, Ray{{-3, 1.5, 0}, {1, zero, zero}}));
    CHECK_FALSE(occluded(k_cube, Ray{{-3, -1.5, 0}, {1, zero, zero}}));
  }
}

TEST_CASE("Box, non-uniform scale: face normals through the inverse transpose", "[box]") {
  // Sc(2, 1, 1) then Rz(45°): the face x = 1 becomes a face of normal (cos 45°, sin 45°, 0).
  const Instance<Box> box{Box{}, Transform::rotate_z_degrees(45) * Transform::scale({2, 1, 1})};
  const double c = std::sqrt(0.5);
  const auto hit = intersect(box, Ray{{10 * c, 10 * c, 0}, {-c, -c, 0}});
  REQUIRE(hit);
  // t: with c₀ = fl(√½), the kernel's cos and sin of 45° and c₀ each within u of √½, and the
  // origin's fl(10·c₀), the exact t of these doubles is 10(1 + δ) − 1/k, k = ½(c + s)c₀, within
  // about 2u of 8. The kernel forms o'_x ≈ 5 within gamma(3)·5, which 1 − o'_x ≈ −4 turns into
  // 15u/4 relative; the subtraction, v'_x's gamma(3) and the division add 5u: about 11u in all.
  CHECK(hit->t == Approx(8).epsilon(gamma(12)));
  // The normal is normalise(X_kᵀ·e_x) = normalise(½(cos, sin, 0)): the direction is within u of
  // the diagonal (cos and sin within u of √½ each), normalising rounds the squared norm, the
  // square root and the quotient (gamma(4)), and the test's c is within u of √½: gamma(7).
  CHECK(hit->normal.x() == Approx(c).epsilon(gamma(7)));
  CHECK(hit->normal.y() == Approx(c).epsilon(gamma(7)));
}
