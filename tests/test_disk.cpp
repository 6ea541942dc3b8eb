// The unit disk: inside, on the rim (included), outside, parallel rays, scaled disks.
#include <catch2/catch.hpp>

#include "rayform/rayform.hpp"

using namespace rayform;

TEST_CASE("Disk, the closed unit disk: centre and rim hit, just outside misses", "[disk]") {
  const Instance<Disk> disk{Disk{}, Transform()};
  const auto centre = intersect(disk, Ray{{0, 0, 2}, {0, 0, -1}});
  REQUIRE(centre);
  CHECK(centre->t == 2);
  CHECK(centre->normal == Eigen::Vector3d(0, 0, 1));
  // On the rim, x² + y² = 1 exactly: the boundary counts; the next double outward misses.
  CHECK(intersect(disk, Ray{{1, 0, 1}, {0, 0, -1}}));
  CHECK(intersect(disk, Ray{{0, -1, -1}, {0, 0, 1}}));
  CHECK_FALSE(intersect(disk, Ray{{std::nextafter(1.0, 2.0), 0, 1}, {0, 0, -1}}));
  CHECK_FALSE(occluded(disk, Ray{{0, std::nextafter(-1.0, -2.0), 1}, {0, 0, -1}}));
}

TEST_CASE("Disk, a ray parallel to the disk misses even through its centre", "[disk]") {
  const Instance<Disk> disk{Disk{}, Transform()};
  CHECK_FALSE(intersect(disk, Ray{{-5, 0, 0}, {1, 0, 0}}));
  CHECK_FALSE(intersect(disk, Ray{{-5, 0, 0}, {1, 0, -0.0}}));
}

TEST_CASE("Disk, scaled by (2, 1, 1) it is the ellipse x²/4 + y² ≤ 1", "[disk]") {
  const Instance<Disk> disk{Disk{}, Transform::scale({2, 1, 1})};
  CHECK(intersect(disk, Ray{{1.9, 0, 1}, {0, 0, -1}}));
  CHECK_FALSE(intersect(disk, Ray{{0, 1.1, 1}, {0, 0, -1}}));
  const auto hit = intersect(disk, Ray{{2, 0, 3}, {0, 0, -1}});  // the rim point (2, 0, 0)
  REQUIRE(hit);
  CHECK(hit->object_point == Eigen::Vector3d(1, 0, 0));
}
