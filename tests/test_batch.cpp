// The SIMD batch of rays against one sphere gives the scalar kernel's answers, bit for bit.
#include <catch2/catch.hpp>

#include "rayform/batch.hpp"
#include "suites.hpp"

using namespace rayform;

TEST_CASE("Batch, every answer equals the scalar kernel's bit for bit, for every transform kind", "[batch]") {
  for (const char* family : {"benign", "far", "scale", "flat", "grazing", "surface", "axis", "extreme"}) {
    const auto suite = cases::suite_cases(family, "sphere", 2000, 20261221);
    // One batch per case's instance would be a batch of one: group the rays by transform
    // instead, each case's ray against every one of 8 instances.
    for (std::size_t k = 0; k < 8; ++k) {
      const Instance<Sphere> instance{Sphere{}, suite[k * 97 % suite.size()].transform};
      RayBatch rays;  // 1997 rays: 249 blocks of 8 and 5 left for the scalar tail
      for (std::size_t j = 0; j + 3 < suite.size(); ++j) rays.push_back(suite[j].ray);
      HitBatch hits;
      intersect_batch(instance, rays, hits);
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const std::optional<Hit> scalar = intersect(instance, rays[i]);
        const std::optional<Hit> batch = hits[i];
        CAPTURE(family, k, i, to_string(instance.world_from_object.kind()));
        REQUIRE(batch.has_value() == scalar.has_value());
        if (!scalar) continue;
        REQUIRE(batch->t == scalar->t);
        REQUIRE(batch->point == scalar->point);
        REQUIRE(batch->normal == scalar->normal);
      }
    }
  }
}

TEST_CASE("Batch, each transform kind's path is taken and hits", "[batch]") {
  const Transform kinds[] = {Transform(), Transform::translate({1, 2, 3}), Transform::rotate_z_degrees(30),
                             Transform::scale({2, 2, 2}), Transform::scale({3, 2, 1}) * Transform::rotate_x_degrees(10)};
  for (const Transform& m : kinds) {
    const Instance<Sphere> instance{Sphere{}, m};
    RayBatch rays;
    const Eigen::Vector3d centre = m.world_from_object().topRightCorner<3, 1>();
    for (int i = 0; i < 64; ++i) rays.push_back(Ray{centre + Eigen::Vector3d(0.01 * i, 0.02, 10), {0, 0, -1}});
    HitBatch hits;
    intersect_batch(instance, rays, hits);
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const auto scalar = intersect(instance, rays[i]);
      CAPTURE(to_string(m.kind()), i);
      REQUIRE(scalar.has_value());
      REQUIRE(hits[i].has_value());
      REQUIRE(hits[i]->t == scalar->t);
      REQUIRE(hits[i]->normal == scalar->normal);
    }
  }
}

TEST_CASE("Batch, b = +0 lanes (where only the sign of zero picks the root's formula) equal the scalar kernel", "[batch]") {
  // o·v = −0 exactly, so b = −(o·v) = +0: the scalar kernel's copysign gives q = +√Δ, the
  // select without the sign bit would give −√Δ and the other formula for each root, which
  // rounds differently. The batch hands these lanes to the scalar kernel.
  const Instance<Sphere> instance{Sphere{}, Transform()};
  RayBatch rays;
  for (int i = 0; i < 64; ++i) {
    const double x = 0.01 + 0.0137 * i;  // inside the sphere: the far root is the hit
    rays.push_back(Ray{{x, -0.0, -0.0}, {-0.0, 1, 1 + 0.01 * i}});
  }
  HitBatch hits;
  intersect_batch(instance, rays, hits);
  int differ = 0;  // lanes where the other formula would round differently: the test's teeth
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const Ray& r = rays[i];
    REQUIRE(-(r.origin.dot(r.direction)) == 0.0);
    REQUIRE(!std::signbit(-(r.origin.x() * r.direction.x() + r.origin.y() * r.direction.y() + r.origin.z() * r.direction.z())));
    const auto scalar = intersect(instance, r);
    CAPTURE(i);
    REQUIRE(scalar.has_value());
    REQUIRE(hits[i].has_value());
    REQUIRE(hits[i]->t == scalar->t);
    REQUIRE(hits[i]->normal == scalar->normal);
    const double a = r.direction.squaredNorm(), c = r.origin.squaredNorm() - 1;
    const double root = std::sqrt(unit_sphere_discriminant(r.origin, r.direction));
    differ += c / -root != root / a;
  }
  CHECK(differ > 0);
}
