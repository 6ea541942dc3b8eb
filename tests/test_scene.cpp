// Scenes: world bounds contain their objects, and the BVH's answers equal brute force.
#include <catch2/catch.hpp>
#include <random>

#include "rayform/scene.hpp"

using namespace rayform;

namespace {

Mesh tetrahedron() {
  return Mesh({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

/// A random placement: per-axis scales 10^±1, any rotation, a translation within ±50.
Transform placement(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1, 1), angle(-180, 180);
  const auto scale = [&] { return std::pow(10.0, unit(random)); };
  return Transform::translate({50 * unit(random), 50 * unit(random), 50 * unit(random)}) *
         Transform::rotate_z_degrees(angle(random)) * Transform::rotate_y_degrees(angle(random)) *
         Transform::rotate_x_degrees(angle(random)) * Transform::scale({scale(), scale(), scale()});
}

Scene mixed_scene(std::mt19937_64& random, int count) {
  Scene scene;
  const Mesh mesh = tetrahedron();
  for (int i = 0; i < count; ++i) {
    const Transform m = placement(random);
    switch (i % 6) {
      case 0: scene.add(Instance{Sphere{}, m}); break;
      case 1: scene.add(Instance{Disk{}, m}); break;
      case 2: scene.add(Instance{Box{}, m}); break;
      case 3: scene.add(Instance{Cylinder{}, m}); break;
      case 4: scene.add(Instance{Cone{}, m}); break;
      default: scene.add(Instance{mesh, m}); break;
    }
  }
  scene.add(Instance{Plane{}, Transform::translate({0, 0, -70})});
  scene.build();
  return scene;
}

Ray random_ray(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const Eigen::Vector3d origin(80 * unit(random), 80 * unit(random), 80 * unit(random));
  const Eigen::Vector3d target(50 * unit(random), 50 * unit(random), 50 * unit(random));
  Ray ray{origin, target - origin};
  if (unit(random) > 0.8) ray.direction[static_cast<int>(random() % 3)] = 0;  // axis-parallel components
  if (ray.direction.isZero(0)) ray.direction = Eigen::Vector3d::UnitX();
  return ray;
}

}  // namespace

TEST_CASE("Scene, the BVH's closest hit and occlusion equal brute force over the objects", "[scene]") {
  std::mt19937_64 random(20261219);
  Scene scene = mixed_scene(random, 3000);
  REQUIRE(scene.size() == 3001);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const Ray ray = random_ray(random);
    const auto expected = scene.intersect_brute_force(ray);
    const auto got = scene.intersect(ray);
    CAPTURE(i, ray.origin.transpose(), ray.direction.transpose());
    REQUIRE(got.has_value() == expected.has_value());
    CHECK(scene.occluded(ray) == expected.has_value());
    if (!expected) continue;
    ++hits;
    CHECK(got->hit.t == expected->hit.t);
    CHECK(got->object == expected->object);
    CHECK(got->hit.normal == expected->hit.normal);
  }
  CHECK(hits > 2000);
}

TEST_CASE("Scene, world bounds contain every hit point of their object", "[scene]") {
  // Hits from every direction onto each object sample its surface; the bound's padding covers
  // the fast kernel's rounding of the point (a relative few u), far below 2^-50 of the extent.
  std::mt19937_64 random(20261220);
  std::uniform_real_distribution<double> unit(-1, 1);
  const Mesh mesh = tetrahedron();
  for (int i = 0; i < 300; ++i) {
    const Transform m = placement(random);
    const auto check = [&](const auto& instance) {
      const Bounds b = world_bounds(instance);
      for (int k = 0; k < 50; ++k) {
        const Eigen::Vector3d target = m.world_from_object().topLeftCorner<3, 3>() *
                                           Eigen::Vector3d(unit(random), unit(random), unit(random)) +
                                       m.world_from_object().topRightCorner<3, 1>();
        const Eigen::Vector3d origin = target + 500 * Eigen::Vector3d(unit(random), unit(random), unit(random));
        if (const auto hit = intersect(instance, Ray{origin, target - origin})) {
          CHECK((hit->point.array() >= b.lo.array()).all());
          CHECK((hit->point.array() <= b.hi.array()).all());
        }
      }
    };
    check(Instance{Sphere{}, m});
    check(Instance{Disk{}, m});
    check(Instance{Box{}, m});
    check(Instance{Cylinder{}, m});
    check(Instance{Cone{}, m});
    check(Instance{mesh, m});
  }
}

TEST_CASE("Scene, the sphere's bound is its exact extent, padded only for rounding", "[scene]") {
  // x² / 9 + y² / 4 + z² = 1 moved to (1, 2, 3): extent exactly (±3, ±2, ±1) around it.
  const Bounds b = world_bounds(Instance{Sphere{}, Transform::translate({1, 2, 3}) * Transform::scale({3, 2, 1})});
  const Eigen::Vector3d lo(-2, 0, 2), hi(4, 4, 4), centre(1, 2, 3), half(3, 2, 1);
  for (int i = 0; i < 3; ++i) {
    // The padding world_bounds adds: (|c| + h)·2^-50, then Interval's outward step
    // |x|·2^-51 + 2^-1074 on an end of magnitude at most |c| + h, doubled for the roundings
    // of the sums themselves.
    const double s = centre[i] + half[i];
    const double pad = 2 * (s * 0x1p-50 + s * 0x1p-51 + 0x1p-1074);
    CHECK(b.lo[i] <= lo[i]);
    CHECK(b.hi[i] >= hi[i]);
    CHECK(lo[i] - b.lo[i] <= pad);
    CHECK(b.hi[i] - hi[i] <= pad);
  }
}
