// The plane z = 0: crossings, parallel and in-plane rays, the open interval, transformed planes.
#include <catch2/catch.hpp>

#include "rayform/rayform.hpp"

using namespace rayform;

TEST_CASE("Plane, a ray crossing z = 0 hits with normal +z from either side", "[plane]") {
  const Instance<Plane> plane{Plane{}, Transform()};
  // From z = 3 along (1, 0, −2): z = 3 − 2t = 0 at t = 1.5, x = 1.5.
  const auto down = intersect(plane, Ray{{0, 0, 3}, {1, 0, -2}});
  REQUIRE(down);
  CHECK(down->t == 1.5);
  CHECK(down->point == Eigen::Vector3d(1.5, 0, 0));
  CHECK(down->normal == Eigen::Vector3d(0, 0, 1));
  // From below the normal is still +z: open shapes are not flipped toward the ray.
  const auto up = intersect(plane, Ray{{0, 0, -4}, {0, 0, 2}});
  REQUIRE(up);
  CHECK(up->t == 2);
  CHECK(up->normal == Eigen::Vector3d(0, 0, 1));
}

TEST_CASE("Plane, parallel and in-plane rays miss, with +0 and −0 direction components", "[plane]") {
  const Instance<Plane> plane{Plane{}, Transform()};
  CHECK_FALSE(intersect(plane, Ray{{0, 0, 1}, {1, 0, 0}}));
  CHECK_FALSE(intersect(plane, Ray{{0, 0, 0}, {1, 0, 0}}));      // lying in the plane
  CHECK_FALSE(intersect(plane, Ray{{0, 0, 0}, {1, 0, -0.0}}));   // −0 is still parallel
  CHECK_FALSE(occluded(plane, Ray{{0, 0, 0}, {0, 1, -0.0}}));
  CHECK_FALSE(intersect(plane, Ray{{0, 0, 1}, {0, 0, 1}}));      // pointing away
}

TEST_CASE("Plane, the interval is open: a ray starting on the plane does not hit it", "[plane]") {
  const Instance<Plane> plane{Plane{}, Transform()};
  CHECK_FALSE(intersect(plane, Ray{{0, 0, 0}, {0, 0, 1}}));
  CHECK_FALSE(intersect(plane, Ray{{0, 0, 2}, {0, 0, -1}, 0, 2}));  // t = 2 = t_max excluded
  CHECK(intersect(plane, Ray{{0, 0, 2}, {0, 0, -1}, 0, 2.5}));
}

TEST_CASE("Plane, rotated a quarter turn about x it is the plane y = 0 with normal −y", "[plane]") {
  // Rx(90°) maps +z to −y, so the plane z = 0 becomes y = 0 with normal (0, −1, 0).
  const Instance<Plane> plane{Plane{}, Transform::translate({0, 2, 0}) * Transform::rotate_x_degrees(90)};
  const auto hit = intersect(plane, Ray{{1, 5, 1}, {0, -1, 0}});
  REQUIRE(hit);
  CHECK(hit->t == 3);
  CHECK(hit->point == Eigen::Vector3d(1, 2, 1));
  CHECK(hit->normal == Eigen::Vector3d(0, -1, 0));
}
