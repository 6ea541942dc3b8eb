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

namespace {
void require_same(const std::optional<SetHit>& batch, const std::optional<SetHit>& scalar) {
  REQUIRE(batch.has_value() == scalar.has_value());
  if (!scalar) return;
  REQUIRE(batch->index == scalar->index);
  REQUIRE(batch->hit.t == scalar->hit.t);
  REQUIRE(batch->hit.point == scalar->hit.point);
  REQUIRE(batch->hit.normal == scalar->hit.normal);
}
}  // namespace

TEST_CASE("Sphere set, one ray against many spheres equals brute force with the scalar kernel", "[batch]") {
  int hits = 0, tested = 0;
  for (const char* family : {"benign", "far", "scale", "flat", "grazing", "surface", "axis", "extreme"}) {
    const auto suite = cases::suite_cases(family, "sphere", 600, 20261212);
    // 203 spheres (25 blocks of 8 and 3 for the scalar tail), every transform kind the family
    // has; each case's ray against all of them, so the nearest is often not the ray's own.
    std::vector<Instance<Sphere>> spheres;
    for (std::size_t k = 0; k < 203; ++k) spheres.push_back({Sphere{}, suite[k].transform});
    const SphereSet set(spheres);
    for (const auto& c : suite) {
      CAPTURE(family, c.id);
      const auto scalar = intersect_nearest_brute_force(set, c.ray);
      require_same(intersect_nearest(set, c.ray), scalar);
      hits += scalar.has_value();
      ++tested;
    }
  }
  CHECK(hits > tested / 4);  // the comparison covers hits, not only misses
}

TEST_CASE("Sphere set, equal t goes to the lowest index, b = +0 spheres and an empty set", "[batch]") {
  // Nineteen copies of the same unit sphere and a farther one: every copy has the same t, so
  // the answer must be index 0 (a block of 8 ties among its lanes, the next block ties with
  // it, and the scalar tail with both).
  std::vector<Instance<Sphere>> spheres(19, Instance<Sphere>{Sphere{}, Transform()});
  spheres.push_back({Sphere{}, Transform::translate({0, 0, -5})});
  const Ray ray{{0.25, 0.5, 10}, {0, 0, -1}};
  const auto found = intersect_nearest(SphereSet(spheres), ray);
  REQUIRE(found.has_value());
  CHECK(found->index == 0);
  // The same with the farther sphere moved nearer, into the second block: it must win.
  spheres[9] = {Sphere{}, Transform::translate({0, 0, 1})};
  const auto nearer = intersect_nearest(SphereSet(spheres), ray);
  REQUIRE(nearer.has_value());
  CHECK(nearer->index == 9);
  require_same(nearer, intersect_nearest_brute_force(SphereSet(spheres), ray));

  // Rays with o·v = −0 (b = +0 for the scalar kernel, whose identity path keeps the −0s; the
  // set's general path makes them +0, so its b is −0): the set hands b = ±0 spheres to the
  // scalar kernel. Sphere 0 sits in the vector block, its copy 8 in the scalar tail, seven
  // far spheres fill the block: brute force ties them and answers 0; a set that trusted its
  // own t for sphere 0 would pick 8 wherever that t rounds above the scalar one.
  std::vector<Instance<Sphere>> pair(9, Instance<Sphere>{Sphere{}, Transform::translate({100, 0, 0})});
  pair[0] = pair[8] = {Sphere{}, Transform()};
  const SphereSet centred(pair);
  for (int i = 0; i < 64; ++i) {
    const Ray r{{0.01 + 0.0137 * i, -0.0, -0.0}, {-0.0, 1, 1 + 0.01 * i}};
    CAPTURE(i);
    require_same(intersect_nearest(centred, r), intersect_nearest_brute_force(centred, r));
  }
  CHECK(!intersect_nearest(SphereSet(), ray).has_value());
}

TEST_CASE("intersect_t, the t-only query, gives intersect's t bit for bit for every primitive and family", "[batch][query]") {
  int hits = 0;
  for (const char* family : {"benign", "far", "scale", "flat", "grazing", "surface", "axis", "extreme"}) {
    for (const char* shape : {"sphere", "plane", "disk", "box", "cylinder", "cone", "mesh"}) {
      for (const auto& c : cases::suite_cases(family, shape, 300, 20261212)) {
        std::visit(
            [&](const auto& s) {
              const Instance instance{s, c.transform};
              const std::optional<Hit> full = intersect(instance, c.ray);
              const std::optional<double> t = intersect_t(instance, c.ray);
              CAPTURE(c.id);
              REQUIRE(t.has_value() == full.has_value());
              if (t) REQUIRE(*t == full->t);
              hits += t.has_value();
            },
            c.shape);
      }
    }
  }
  CHECK(hits > 8 * 7 * 300 / 4);  // coverage only: the comparison reaches hits, not only misses
}
