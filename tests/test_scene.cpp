// Scenes: world bounds contain their objects, and the BVH's answers equal brute force.
#include <catch2/catch.hpp>
#include <random>

#include "rayform/scene.hpp"

using namespace rayform;

namespace {

Mesh tetrahedron() {
  return Mesh({{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}});
}

/// Three draws in the order z, y, x, returned as (x, y, z): the tests' random vectors are drawn
/// through this rather than as one constructor's three arguments, whose evaluation order C++
/// leaves unspecified (GCC's is right to left, kept here; Clang's left to right), so that a
/// GCC and a Clang build test the same cases.
template <class Draw>
Eigen::Vector3d drawn_zyx(Draw&& draw) {
  const double z = draw(), y = draw(), x = draw();
  return {x, y, z};
}

/// A random placement: per-axis scales 10^±1, any rotation, a translation within ±50. Drawn
/// in reverse (the scales, x first; the angles about x, y and z; the centre, x first), as a
/// GCC build evaluated the product's factors.
Transform placement(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1, 1), angle(-180, 180);
  const auto scale = [&] { return std::pow(10.0, unit(random)); };
  const Eigen::Vector3d scales{scale(), scale(), scale()};
  const double about_x = angle(random), about_y = angle(random), about_z = angle(random);
  const Eigen::Vector3d centre{50 * unit(random), 50 * unit(random), 50 * unit(random)};
  return Transform::translate(centre) * Transform::rotate_z_degrees(about_z) * Transform::rotate_y_degrees(about_y) *
         Transform::rotate_x_degrees(about_x) * Transform::scale(scales);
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
  const Eigen::Vector3d origin = drawn_zyx([&] { return 80 * unit(random); });
  const Eigen::Vector3d target = drawn_zyx([&] { return 50 * unit(random); });
  Ray ray{origin, target - origin};
  if (unit(random) > 0.8) ray.direction[static_cast<int>(random() % 3)] = 0;  // axis-parallel components
  if (ray.direction.isZero(0)) ray.direction = Eigen::Vector3d::UnitX();
  return ray;
}

/// Checks the scene's closest hit and occlusion of `ray` against brute force over its objects
/// (same t, same object, same normal: the same doubles, or NaN in both where a ray lies outside
/// the fast kernel's range); returns whether brute force found a hit.
bool equals_brute_force(Scene& scene, const Ray& ray) {
  const auto expected = scene.intersect_brute_force(ray);
  const auto got = scene.intersect(ray);
  CAPTURE(ray.origin.transpose(), ray.direction.transpose());
  REQUIRE(got.has_value() == expected.has_value());
  CHECK(scene.occluded(ray) == expected.has_value());
  if (!expected) return false;
  CHECK(got->hit.t == expected->hit.t);
  CHECK(got->object == expected->object);
  for (int i = 0; i < 3; ++i) {
    const double a = got->hit.normal[i], b = expected->hit.normal[i];
    CHECK((a == b || (std::isnan(a) && std::isnan(b))));
  }
  return true;
}

}  // namespace

TEST_CASE("Scene, the BVH's closest hit and occlusion equal brute force over the objects", "[scene]") {
  std::mt19937_64 random(20261219);
  Scene scene = mixed_scene(random, 3000);
  REQUIRE(scene.size() == 3001);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    CAPTURE(i);
    hits += equals_brute_force(scene, random_ray(random));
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
                                           drawn_zyx([&] { return unit(random); }) +
                                       m.world_from_object().topRightCorner<3, 1>();
        const Eigen::Vector3d origin = target + 500 * drawn_zyx([&] { return unit(random); });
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

namespace {

/// A node whose children are the given boxes (at most k_bvh_width), every slot valid.
detail::WideNode node_of(const std::vector<Bounds>& boxes) {
  detail::WideNode n;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      n.bound[0][i][k] = boxes[k].lo[i];
      n.bound[1][i][k] = boxes[k].hi[i];
    }
    n.valid |= 1u << k;
  }
  return n;
}

}  // namespace

TEST_CASE("BVH, the slab test never misses a box the exact ray touches", "[scene][bvh]") {
  // Rays with exact arithmetic: o and v small integers times powers of two, so o + t·v is
  // exact for small integer t. Each box has a corner exactly on the ray at t; per axis it lies
  // on the side the ray enters through there or on the side it leaves through, at random. With
  // sides mixed, the exact ray touches the closed box at that corner only: it enters one slab
  // exactly as it leaves another, the hardest case for a rounded slab test. Every such box must
  // be met, at an entry no later than t.
  std::mt19937_64 random(20261221);
  std::uniform_int_distribution<int> small(-20, 20), scale(-40, 40), step(1, 9), coin(0, 1);
  int tested = 0;
  for (int i = 0; i < 20000; ++i) {
    const double s = std::ldexp(1.0, scale(random));
    const auto coordinate = [&] { return static_cast<double>(small(random)); };
    Eigen::Vector3d o = drawn_zyx(coordinate), v = drawn_zyx(coordinate);
    if (v.isZero(0)) v.x() = 1;
    o *= s;
    v *= s;
    const Ray ray{o, v};
    const double t = step(random);
    const Eigen::Vector3d touch = o + t * v;  // exact: small integers times one power of two
    std::vector<Bounds> boxes;
    for (int k = 0; k < detail::k_bvh_width; ++k) {
      Bounds b;
      for (int a = 0; a < 3; ++a) {
        const double size = std::ldexp(1.0, scale(random) / 2) * s;
        // ahead: the part of the axis the ray moves into after t (either side when v_a = 0).
        const bool ahead = coin(random) == 1;
        const bool upward = v[a] > 0 || (v[a] == 0 && coin(random) == 1);
        const bool above = ahead == upward;
        b.lo[a] = above ? touch[a] : touch[a] - size;
        b.hi[a] = above ? touch[a] + size : touch[a];
      }
      boxes.push_back(b);
    }
    detail::WideBvh bvh;
    std::vector<detail::BoxRef> refs;
    for (std::uint32_t k = 0; k < boxes.size(); ++k) refs.push_back({boxes[k], k});
    bvh.build(refs);
    detail::SlabRay slab;
    REQUIRE(detail::slab_ray(ray, bvh.extent(), slab));
    const detail::WideNode n = node_of(boxes);
    double entry[detail::k_bvh_width], entry_portable[detail::k_bvh_width];
    const unsigned all = (1u << detail::k_bvh_width) - 1;
    CAPTURE(i, o.transpose(), v.transpose(), t);
    CHECK(detail::meets(n, slab, 0, std::numeric_limits<double>::infinity(), entry) == all);
    CHECK(detail::meets_portable(n, slab, 0, std::numeric_limits<double>::infinity(), entry_portable) == all);
    for (int k = 0; k < detail::k_bvh_width; ++k) {
      CHECK(entry[k] <= t);
      CHECK(entry[k] == entry_portable[k]);
    }
    // t_max exactly at the touching point still meets it (the interval is closed there).
    CHECK(detail::meets(n, slab, 0, t, entry) == all);
    ++tested;
  }
  CHECK(tested == 20000);
}

TEST_CASE("BVH, the SIMD slab test equals the portable one on random boxes", "[scene][bvh]") {
  std::mt19937_64 random(20261222);
  std::uniform_real_distribution<double> unit(-1, 1);
  int met = 0, missed = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<Bounds> boxes;
    for (int k = 0; k < detail::k_bvh_width; ++k) {
      const Eigen::Vector3d c = drawn_zyx([&] { return 20 * unit(random); });
      const Eigen::Vector3d h = 10 * drawn_zyx([&] { return unit(random); }).cwiseAbs();
      boxes.push_back({c - h, c + h});
    }
    Ray ray = random_ray(random);
    detail::SlabRay slab;
    REQUIRE(detail::slab_ray(ray, Eigen::Vector3d::Constant(30), slab));
    const detail::WideNode n = node_of(boxes);
    double a[detail::k_bvh_width], b[detail::k_bvh_width];
    const double t_max = 1 + unit(random);  // the ray reaches its target at t = 1
    const unsigned simd = detail::meets(n, slab, 0, t_max, a), portable = detail::meets_portable(n, slab, 0, t_max, b);
    REQUIRE(simd == portable);
    for (int k = 0; k < detail::k_bvh_width; ++k) {
      if ((simd >> k) & 1) {
        CHECK(a[k] == b[k]);
        ++met;
      } else {
        ++missed;
      }
    }
  }
  CHECK(met > 1000);  // both outcomes were exercised
  CHECK(missed > 1000);
}

TEST_CASE("Scene, rays and objects outside the traversal's range still equal brute force", "[scene]") {
  std::mt19937_64 random(20261223);
  Scene scene;
  for (int i = 0; i < 200; ++i) scene.add(Instance{Sphere{}, placement(random)});
  // Bounds beyond 2^500: kept out of the BVH and tested on every ray.
  const ObjectId huge = scene.add(Instance{Sphere{}, Transform::translate({0, 0, 0x1p501}) * Transform::scale({0x1p501, 1, 1})});
  scene.add(Instance{Plane{}, Transform::translate({0, 0, -70})});
  scene.build();
  REQUIRE(scene.unbounded().size() == 2);
  CHECK(scene.unbounded()[0] == huge);
  int compared = 0;
  for (int i = 0; i < 2000; ++i) {
    Ray ray = random_ray(random);
    switch (i % 4) {
      case 0: ray.direction.x() = 1e-200; break;           // a component below 2^-500, not zero
      case 1: ray.origin.z() = 0x1p501; ray.direction.z() = -0x1p501; break;  // origin beyond 2^500
      case 2: ray.direction *= 0x1p501; break;             // direction beyond 2^500
      default: break;
    }
    CAPTURE(i);
    compared += equals_brute_force(scene, ray);
  }
  CHECK(compared > 500);
}

TEST_CASE("Scene, empty and one-object scenes", "[scene]") {
  Scene empty;
  const Ray ray{{0, 0, -5}, {0, 0, 1}};
  CHECK_FALSE(empty.intersect(ray).has_value());
  CHECK_FALSE(empty.occluded(ray));
  Scene one;
  one.add(Instance{Sphere{}, Transform::translate({0, 0, 1})});
  const auto hit = one.intersect(ray);
  REQUIRE(hit.has_value());
  CHECK(hit->hit.t == 5);  // the sphere |p − (0, 0, 1)| = 1 is entered at z = 0
  CHECK(one.occluded(ray));
  CHECK_FALSE(one.occluded(Ray{{0, 0, -5}, {0, 0, 1}, 0, 4}));
}
