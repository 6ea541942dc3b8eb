// Transformed unit sphere: the worked example, hand-derived edge cases, and the baselines.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>

#include "rayform/baselines.hpp"
#include "rayform/rayform.hpp"

using namespace rayform;

namespace {

Instance<Sphere> worked_example_sphere() {
  return {Sphere{}, Transform::translate({-3, 1, 0}) * Transform::rotate_z_degrees(45) *
                        Transform::scale({3, 2, 1})};
}

const Ray k_worked_example_ray{{3, 4, 0}, {-2, -1, 0}};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Instance<Sphere> unit_sphere() { return {Sphere{}, Transform()}; }

}  // namespace

TEST_CASE("Sphere, worked example: t, points and normal match the closed form", "[sphere]") {
  // By hand: o' = −3·v' with |v'|² = 5/8, so |o' + t·v'| = |t − 3|·√(5/8) = 1 and the near root
  // is t = 3 − √(8/5). Object point −√(8/5)·v' = (2/√5, −1/√5, 0); world normal ∝ (M⁻¹)ᵀ·p' ∝
  // (7, 1, 0). Truths in long double (64-bit significand) so they carry no double rounding.
  const long double t_true = 3.0L - std::sqrt(8.0L / 5.0L);
  const auto hit = intersect(worked_example_sphere(), k_worked_example_ray);
  REQUIRE(hit);
  CHECK(std::abs(hit->t - t_true) <= 1e-15L * t_true);

  // t in world space, measured independently: project M·p' back onto the world ray.
  const Transform& m = worked_example_sphere().world_from_object;
  const Eigen::Vector3d world_point = m.world_from_object().topLeftCorner<3, 3>() * hit->object_point +
                                      m.world_from_object().topRightCorner<3, 1>();
  const double t_world = (world_point - k_worked_example_ray.origin).dot(k_worked_example_ray.direction) /
                         k_worked_example_ray.direction.squaredNorm();
  CHECK(std::abs(t_world - t_true) <= 1e-15L * t_true);

  const long double sqrt5 = std::sqrt(5.0L), sqrt50 = std::sqrt(50.0L);
  CHECK(std::abs(hit->point.x() - (3 - 2 * t_true)) <= 1e-15L);
  CHECK(std::abs(hit->point.y() - (4 - t_true)) <= 1e-15L);
  CHECK(hit->point.z() == 0);
  CHECK(std::abs(hit->object_point.x() - 2 / sqrt5) <= 1e-15L);
  CHECK(std::abs(hit->object_point.y() + 1 / sqrt5) <= 1e-15L);
  CHECK(std::abs(hit->normal.x() - 7 / sqrt50) <= 1e-15L);
  CHECK(std::abs(hit->normal.y() - 1 / sqrt50) <= 1e-15L);
  CHECK(hit->normal.z() == 0);
}

TEST_CASE("Sphere, worked example: the seed baseline's normal is 18.43° off", "[sphere][baseline]") {
  const auto right = intersect(worked_example_sphere(), k_worked_example_ray);
  const auto seed = baseline::intersect_seed(worked_example_sphere(), k_worked_example_ray);
  REQUIRE(right);
  REQUIRE(seed);
  CHECK(seed->t == right->t);
  // The seed normal is ∝ M·p' ∝ (2, 1, 0); the right one ∝ (7, 1, 0): atan(1/2) − atan(1/7).
  // Each computed normal is within about 4u of its true direction (the object point to a few
  // ulps, a 3-term product and a normalisation, amplified at most by κ(A) = 3/2 here), and
  // atan2 with its inputs adds a few u more: 64u is a generous sum of these.
  const double expected = std::atan(0.5) - std::atan(1.0 / 7.0);
  CHECK(std::abs(angle_between(seed->normal, right->normal) - expected) <= 64 * unit_roundoff<double>);
  // The architecture quotes 18.43°: the true angle rounds to that at two decimals.
  CHECK(std::abs(expected * 180 / 3.14159265358979323846 - 18.43) < 0.005);
}

TEST_CASE("Sphere, ray from inside takes the far root", "[sphere]") {
  const auto hit = intersect(unit_sphere(), Ray{{0, 0, 0}, {0, 0, 2}});
  REQUIRE(hit);
  CHECK(hit->t == 0.5);
  CHECK(hit->normal == Eigen::Vector3d(0, 0, 1));
}

TEST_CASE("Sphere, a tangent ray touches at one point and a slightly offset one misses", "[sphere]") {
  // The line x = 1, y = 0 touches |p| = 1 at (1, 0, 0), five units along the ray.
  const auto touch = intersect(unit_sphere(), Ray{{1, 0, -5}, {0, 0, 1}});
  REQUIRE(touch);
  CHECK(touch->t == 5);
  CHECK(touch->normal == Eigen::Vector3d(1, 0, 0));
  // 10⁻⁷ outside: the exact discriminant is 1 − (1 + 10⁻⁷)² ≈ −2·10⁻⁷, and the kernel's is
  // computed to within a few u of 1 (all terms are O(1)), so its sign cannot flip.
  CHECK_FALSE(intersect(unit_sphere(), Ray{{1 + 1e-7, 0, -5}, {0, 0, 1}}));
  CHECK(occluded(unit_sphere(), Ray{{1, 0, -5}, {0, 0, 1}}));
}

TEST_CASE("Sphere, t_min and t_max are open bounds that exclude roots", "[sphere]") {
  // Roots at t = 4 and t = 6.
  const Eigen::Vector3d o(0, 0, -5), v(0, 0, 1);
  CHECK(intersect(unit_sphere(), Ray{o, v, 0, 100})->t == 4);
  CHECK_FALSE(intersect(unit_sphere(), Ray{o, v, 0, 4}));
  CHECK(intersect(unit_sphere(), Ray{o, v, 0, 4.5})->t == 4);
  CHECK(intersect(unit_sphere(), Ray{o, v, 4, 100})->t == 6);
  CHECK_FALSE(intersect(unit_sphere(), Ray{o, v, 4, 6}));
  CHECK_FALSE(intersect(unit_sphere(), Ray{o, v, 6, 100}));
  CHECK_FALSE(occluded(unit_sphere(), Ray{o, v, 4, 6}));
  CHECK_FALSE(intersect(unit_sphere(), Ray{o, -v}));
}

TEST_CASE("Sphere, scaling the direction by k divides t by k", "[sphere]") {
  const Instance<Sphere> ellipsoid{Sphere{}, Transform::rotate_x(0.3) * Transform::scale({2, 3, 0.5})};
  const Ray ray{{0.5, -4, 1}, {0.1, 1, -0.2}};
  const auto base = intersect(ellipsoid, ray);
  REQUIRE(base);
  // Powers of two scale every intermediate exactly: t/k to the bit.
  for (double k : {0.125, 2.0, 1024.0}) {
    const auto scaled = intersect(ellipsoid, Ray{ray.origin, k * ray.direction});
    REQUIRE(scaled);
    CHECK(scaled->t == base->t / k);
    CHECK(scaled->normal == base->normal);
  }
  // k = 3 on the axis: roots of |(0,0,−5) + t·(0,0,3)| = 1 are t = 4/3 and 2. Every step is
  // exact (a = 9, b = 15, c = 24, o × v = 0, discriminant 9, q = 18) but the last division
  // c/q = 24/18: t is 4/3 correctly rounded.
  const auto three = intersect(unit_sphere(), Ray{{0, 0, -5}, {0, 0, 3}});
  REQUIRE(three);
  CHECK(three->t == 4.0 / 3.0);
}

TEST_CASE("Sphere, a zero or non-finite direction, or bounds with no double between, are refused by ray_error", "[sphere]") {
  CHECK(ray_error(Ray{{0, 0, 0}, {0, 0, 0}}) == std::optional<std::string>("ray direction is zero"));
  CHECK(ray_error(Ray{{0, 0, 0}, {0, -0.0, 0}}).has_value());
  CHECK(ray_error(Ray{{0, 0, 0}, {0, std::nan(""), 0}}).has_value());
  CHECK(ray_error(Ray{{0, 0, 0}, {0, 0, 1}, 2, 1}).has_value());
  CHECK(ray_error(Ray{{0, 0, 0}, {0, 0, 1}, 1, 1}).has_value());
  CHECK_FALSE(ray_error(Ray{{0, 0, 0}, {0, 0, 1}}).has_value());
  // An open interval that holds no double, (0, 2^-1074), and the narrowest that holds one.
  CHECK(ray_error(Ray{{0, 0, 0}, {0, 0, 1}, 0, 0x1p-1074}) ==
        std::optional<std::string>("no double lies between t_min and t_max"));
  CHECK(ray_error(Ray{{0, 0, 0}, {0, 0, 1}, -INFINITY, -std::numeric_limits<double>::max()}).has_value());
  CHECK_FALSE(ray_error(Ray{{0, 0, 0}, {0, 0, 1}, 0, 0x1p-1073}).has_value());
  // A NaN ray that skipped the check misses instead of answering garbage.
  CHECK_FALSE(intersect(unit_sphere(), Ray{{0, 0, 0}, {0, std::nan(""), 1}}));
}

TEST_CASE("Sphere, occluded agrees with intersect on a fan of rays", "[sphere]") {
  const auto ellipsoid = worked_example_sphere();
  int hits = 0;
  for (int i = -40; i <= 40; ++i) {
    const Ray ray{{3, 4, 0}, {-2, -1 + 0.05 * i, 0.01 * i}};
    CAPTURE(i);
    const bool hit = intersect(ellipsoid, ray).has_value();
    CHECK(occluded(ellipsoid, ray) == hit);
    hits += hit;
  }
  CHECK(hits > 0);
  CHECK(hits < 81);
}

TEST_CASE("Sphere, the textbook baseline is exact where every step is", "[sphere][baseline]") {
  // a = 1, b = −10, c = 24, b² − 4ac = 4: all exact, roots (10 ∓ 2)/2 = 4 and 6.
  const auto near = baseline::intersect_textbook(unit_sphere(), Ray{{0, 0, -5}, {0, 0, 1}});
  REQUIRE(near);
  CHECK(near->t == 4);
  CHECK(near->normal == Eigen::Vector3d(0, 0, -1));
  const auto far = baseline::intersect_textbook(unit_sphere(), Ray{{0, 0, -5}, {0, 0, 1}, 4});
  REQUIRE(far);
  CHECK(far->t == 6);
}
