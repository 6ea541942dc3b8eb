// Extreme magnitudes, per primitive and mode: answered right where the computation can be
// scaled or stays in range, refused (fast, accurate) or decided by rationals (certified) where
// it cannot. docs/input.md states the same, case by case.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "check.hpp"
#include "rayform_testing/fast_bounds.hpp"
#include "rayform_testing/normal_bound.hpp"
#include "rayform/certified.hpp"
#include "suites.hpp"

using namespace rayform;

namespace {

/// Every primitive, each seen along a line that crosses it transversally: from (0.25, 0.2, 5)
/// straight down in object space (the mesh is the suites' octahedron).
std::vector<cases::AnyShape> shapes() {
  return {Sphere{}, Plane{}, Disk{}, Box{}, Cylinder{}, Cone{}, cases::octahedron()};
}

struct Answers {
  std::optional<Hit> fast, accurate;
  CertifiedAnswer certified;
  reference::Answer exact;
};

Answers answer(const cases::AnyShape& shape, const Transform& m, const Ray& ray) {
  return std::visit(
      [&](const auto& s) {
        const Instance instance{s, m};
        return Answers{intersect(instance, ray), intersect_accurate(instance, ray),
                       intersect_certified(certify(instance), ray), cases::exact_answer({nullptr, shape, m, ray})};
      },
      shape);
}

/// Whether a hit is right to the derived bounds: its t within `t_allowed` of the exact t, a
/// unit normal (|‖n‖ − 1| ≤ 4u: three squares, a sum, a root and a division), and the normal
/// within normal_angle_bound of the exact one, for an object point off by at most
/// |v'|·t_allowed + δo + |t|·δv (the object ray's errors, error_bounds.hpp) + u·|p| (its FMA).
void require_right(const std::optional<Hit>& hit, const cases::Case& c, const reference::Answer& exact,
                   double t_allowed) {
  REQUIRE(hit.has_value() == exact.hit.has_value());
  if (!hit) return;
  const double t = exact.hit->rounded.t;
  CAPTURE(hit->t, t, t_allowed);
  CHECK(std::abs(hit->t - t) <= t_allowed);
  CHECK(std::abs(hit->normal.norm() - 1) <= 4 * unit_roundoff<double>);
  const auto comparison = cases::compare(hit, exact);
  REQUIRE(comparison.normal_radians.has_value());
  const auto [d_o, d_v] = testing::object_ray_errors(c.transform, c.ray.origin, c.ray.direction);
  const double v = to_object_space(c.transform, c.ray).direction.norm();
  const double point_error = v * t_allowed + d_o + std::abs(t) * d_v + gamma(2) * (hit->object_point.norm() + 1);
  CHECK(*comparison.normal_radians <= testing::normal_angle_bound(c.transform, *hit, c.shape, point_error));
}

/// The fast kernel's t bound (fast_bounds.hpp, the same as test_reference's) plus half an ulp
/// for the reference's own rounding of t.
double fast_allowed(const cases::Case& c, const reference::Answer& exact) {
  return std::visit([&](const auto& s) { return testing::fast_t_bound(s, c.transform, c.ray, exact); }, c.shape) +
         0.5 * (std::nextafter(exact.hit->rounded.t, INFINITY) - exact.hit->rounded.t);
}

/// One ulp of the exact t: the accurate mode's promise on well-conditioned cases (faithful).
double one_ulp(const reference::Answer& exact) {
  return std::nextafter(std::abs(exact.hit->rounded.t), INFINITY) - std::abs(exact.hit->rounded.t);
}

/// Every mode right on a case the reference hits: fast and certified (fast's t when its filter
/// decides) within the fast kernel's bound, accurate within an ulp.
void require_every_mode_right(const Answers& a, const cases::Case& c) {
  require_right(a.fast, c, a.exact, fast_allowed(c, a.exact));
  require_right(a.accurate, c, a.exact, one_ulp(a.exact));
  require_right(a.certified.hit, c, a.exact, fast_allowed(c, a.exact));
}

/// The fuzz target's matrix with entries near 2e-307 (fuzz/corpus/kernel/overflowed-inverse-norm):
/// its kernel inverse has entries up to 1.1e308 and a row sum ‖X‖∞ beyond the largest double,
/// so no object-ray bound can be formed and every certified query goes to the rationals.
Eigen::Matrix4d overflowed_inverse_norm_matrix() {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.row(0) << 1.7765824089018436e-307, 0.0, 2.049981332229192e-307, 2.037968744207943e-307;
  matrix.row(1) << 3.2910955008592435e-306, 1.7765824089018436e-307, 1.7731057309979261e-307, 0.0;
  matrix.row(2) << 0.0, 0.0, 1.7765824089018436e-307, 1.7696290530940086e-307;
  return matrix;
}

/// The certified answer against the reference: the same hit or miss, and for a hit an
/// enclosure that holds the exact t (t_floor and t_ceil, the doubles either side of it).
void require_certified_matches_reference(const Answers& a) {
  REQUIRE(a.certified.hit.has_value() == a.exact.hit.has_value());
  if (!a.exact.hit) return;
  CHECK(a.certified.t_lo <= a.exact.hit->t_floor);
  CHECK(a.certified.t_hi >= a.exact.hit->t_ceil);
}

}  // namespace

TEST_CASE("Extreme, objects of size 1e±300 seen from as far: every mode answers right", "[extreme][reference]") {
  for (const double size : {1e-300, 1e300, 1e-307}) {
    const Transform m = Transform::translate({3 * size, -2 * size, size}) * Transform::rotate_z_degrees(30) *
                        Transform::scale({size, 2 * size, size});
    const Eigen::Vector3d target = m.world_from_object().topLeftCorner<3, 3>() * Eigen::Vector3d(0.25, 0.2, 0) +
                                   m.world_from_object().topRightCorner<3, 1>();
    const Ray ray{target + Eigen::Vector3d(0, 0, 5 * size), Eigen::Vector3d(0, 0, -size)};
    for (const cases::AnyShape& shape : shapes()) {
      CAPTURE(size, cases::shape_name(shape));
      REQUIRE_FALSE(range_error(m, ray).has_value());
      const Answers a = answer(shape, m, ray);
      REQUIRE(a.exact.hit.has_value());
      const cases::Case c{nullptr, shape, m, ray};
      require_every_mode_right(a, c);
      CHECK(a.certified.t_lo <= a.exact.hit->t_floor);
      CHECK(a.certified.t_hi >= a.exact.hit->t_ceil);
    }
  }
}

TEST_CASE("Extreme, a transform whose inverse would overflow is refused when it is built", "[extreme]") {
  // A subnormal scale's reciprocal, or a matrix inverse's entries, beyond double: no mode
  // could take a ray to object space, so the transform itself is refused.
  CHECK_THROWS_AS(Transform::scale({0x1p-1060, 1, 1}), InvalidTransform);
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.topLeftCorner<3, 3>() *= 0x1p-1060;
  CHECK_THROWS_AS(Transform::from_matrix(matrix), InvalidTransform);
}

TEST_CASE("Extreme, out of the double modes' range: fast and accurate refuse, certified decides", "[extreme][reference]") {
  struct Setting {
    const char* what;
    Transform m;
    Ray ray;
  };
  const Setting settings[] = {
      // Object-space origin 10^250 units away, the line through the object.
      {"far origin", Transform::scale({1, 2, 3}), Ray{{0.25, 0.4, 1e250}, {0, 0, -1}}},
      // A direction below 2^-240 in every object-space component.
      {"tiny direction", Transform::translate({0, 0, -1}), Ray{{0.25, 0.2, 4}, {0, 0, -1e-300}}},
      // A subnormal direction: the exact t is beyond the largest double for every primitive.
      {"subnormal direction", Transform(), Ray{{0.25, 0.2, 4}, {0, 0, -0x1p-1070}}},
      // A matrix whose inverse maps a moderate world ray far out of range.
      {"huge inverse", Transform::scale({1e-200, 1e-200, 1e-200}), Ray{{0.25e-200, 0.2e-200, 1e100}, {0, 0, -1e-200}}},
  };
  for (const Setting& s : settings) {
    CAPTURE(s.what);
    const auto refusal = range_error(s.m, s.ray);
    REQUIRE(refusal.has_value());
    for (const cases::AnyShape& shape : shapes()) {
      CAPTURE(cases::shape_name(shape));
      const Answers a = answer(shape, s.m, s.ray);
      REQUIRE(a.exact.hit.has_value());  // each is a true hit, far from tangency
      REQUIRE(a.certified.hit.has_value());
      CHECK(a.certified.t_lo <= a.exact.hit->t_floor);
      CHECK(a.certified.t_hi >= a.exact.hit->t_ceil);
      CHECK(a.certified.hit->t > s.ray.t_min);
    }
  }
}

TEST_CASE("Extreme, subnormal components beside normal ones are answered right", "[extreme][reference]") {
  // A direction and a matrix with subnormal entries: the products they make underflow, and
  // only drop terms far below u times those kept.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix(0, 1) = 0x1p-1060;
  matrix(2, 0) = -0x1p-1070;
  const Transform m = Transform::from_matrix(matrix);
  const Ray ray{{0.25, 0.2, 5}, {0x1p-1065, -0x1p-1074, -1}};
  for (const cases::AnyShape& shape : shapes()) {
    CAPTURE(cases::shape_name(shape));
    REQUIRE_FALSE(range_error(m, ray).has_value());
    const Answers a = answer(shape, m, ray);
    REQUIRE(a.exact.hit.has_value());
    const cases::Case c{nullptr, shape, m, ray};
    require_every_mode_right(a, c);
  }
}

TEST_CASE("Extreme, a sphere hit whose point cancels to the centre still has a unit normal", "[extreme]") {
  // Found by the fuzz target (fuzz/corpus/kernel/cancelled-point): a sphere of radius 1e-300
  // seen from 1.35e-232 along its axis, 1.35e68 radii away. In object space o + t·v cancels to
  // exactly 0, which gave every mode a NaN normal; nonzero_normal takes −v there.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.topLeftCorner<3, 3>() *= 1e-300;
  const Transform m = Transform::from_matrix(matrix);
  const Ray ray{{0, 0, 1.347997333357532e-232}, {0, 0, -1e-300}};
  REQUIRE_FALSE(range_error(m, ray).has_value());
  const Instance<Sphere> instance{Sphere{}, m};
  const Ray object_ray = to_object_space(m, ray);
  const std::optional<double> t = unit_sphere_nearest_root(object_ray.origin, object_ray.direction, 0.0,
                                                           std::numeric_limits<double>::infinity());
  REQUIRE(t.has_value());
  REQUIRE(at(object_ray, *t) == Eigen::Vector3d::Zero());  // the case itself: the point cancelled
  const CertifiedAnswer certified = intersect_certified(certify(instance), ray);
  for (const std::optional<Hit>& hit : {intersect(instance, ray), intersect_accurate(instance, ray), certified.hit}) {
    REQUIRE(hit.has_value());
    // n/|n| rounded: |n|² within 3u, its square root within u more, each division u, and the
    // check's own norm() about 2u: 8u is the fuzz target's bound for the same invariant.
    CHECK(std::abs(hit->normal.norm() - 1) <= 8 * unit_roundoff<double>);
    CHECK(hit->normal.z() > 0);  // −v: facing the ray, which comes down the z axis
  }
}

TEST_CASE("Extreme, a cylinder hit whose point cancels onto the axis still has a unit normal", "[extreme]") {
  // The sphere's case above on the cylinder's side (fuzz/corpus/kernel/cancelled-axis): radius
  // 1e-300, seen from 1.35e68 radii out along x. o + t·v cancels to (0, 0, 0) on the axis,
  // whose side normal (x, y, 0) was zero; nonzero_normal takes −v there.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.topLeftCorner<3, 3>() *= 1e-300;
  const Transform m = Transform::from_matrix(matrix);
  const Ray ray{{1.347997333357532e-232, 0, 0}, {-1e-300, 0, 0}};
  REQUIRE_FALSE(range_error(m, ray).has_value());
  const Instance<Cylinder> instance{Cylinder{}, m};
  const std::optional<ObjectHit<double>> object_hit = Cylinder{}.intersect(to_object_space(m, ray));
  REQUIRE(object_hit.has_value());
  REQUIRE(object_hit->point == Eigen::Vector3d::Zero());  // the case itself: the point cancelled
  const CertifiedAnswer certified = intersect_certified(certify(instance), ray);
  for (const std::optional<Hit>& hit : {intersect(instance, ray), intersect_accurate(instance, ray), certified.hit}) {
    REQUIRE(hit.has_value());
    CHECK(std::abs(hit->normal.norm() - 1) <= 8 * unit_roundoff<double>);  // the sphere case's 8u
    CHECK(hit->normal.x() > 0);  // −v: facing the ray, which comes down the x axis
  }
}

TEST_CASE("Extreme, a normal whose transform overflows is formed rescaled", "[extreme]") {
  // Found by the fuzz target (fuzz/corpus/kernel/overflowed-normal): a cone scaled by 1e-300 with
  // a shear of 2.1e-314 (affine), seen from 1.35e68 object units out. The computed object point
  // cancels to (2.6e38, 0, 0), off the cone, so the object normal (2x, 2y, (1 − z)/2) is
  // (5.1e38, 0, 0.5); A = (M⁻¹)ᵀ has entries 1e300, and A·n overflowed to a NaN normal.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.topLeftCorner<3, 3>() *= 1e-300;
  matrix(0, 2) = 2.1219957895e-314;
  const Transform m = Transform::from_matrix(matrix);
  REQUIRE(m.kind() == TransformKind::affine);
  const Ray ray{{0, 0, 1.347997333357532e-232}, {0, 0, -1e-300}};
  REQUIRE_FALSE(range_error(m, ray).has_value());
  const Instance<Cone> instance{Cone{}, m};
  const std::optional<ObjectHit<double>> object_hit = Cone{}.intersect(to_object_space(m, ray));
  REQUIRE(object_hit.has_value());
  const Eigen::Vector3d n = object_hit->normal;
  const Eigen::Matrix3d a = m.object_from_world().topLeftCorner<3, 3>().transpose();
  REQUIRE_FALSE((a * n).allFinite());  // the case itself: the plain product overflows
  // The expected direction: A·(n·2^-200), the same product on n scaled exactly by a power of
  // two, which stays in range here, normalised.
  const Eigen::Vector3d expected = (a * (n * 0x1p-200)).normalized();
  // The angle bound: each component of A·n has at most two nonzero terms, of one sign or apart
  // by 10²⁵ (no cancellation), so both products are within gamma(2) ≈ 2u of A·n per component,
  // an angle of at most 2u; normalising adds u (the division; a common scale factor turns
  // nothing). So each is within 3u of A·n's direction, 6u of each other; |a × b| for unit-ish
  // vectors is sin θ·(1 + 16u) plus its own roundings, under 2u per component (two products,
  // a subtraction), 4u in norm: 6u + 4u + u (norm()) ≤ 16u.
  const auto check_normal = [&](const Hit& hit) {
    CHECK(std::abs(hit.normal.norm() - 1) <= 8 * unit_roundoff<double>);  // the sphere case's 8u
    CHECK(hit.normal.cross(expected).norm() <= 16 * unit_roundoff<double>);
  };
  const std::optional<Hit> fast = intersect(instance, ray);
  REQUIRE(fast.has_value());
  check_normal(*fast);
  const CertifiedAnswer certified = intersect_certified(certify(instance), ray);
  REQUIRE(certified.hit.has_value());  // the rationals say the exact ray hits
  check_normal(*certified.hit);
  // The accurate mode decides on its recentred ray as the fast kernel does and misses here, a
  // ray 10⁶⁸ object units out with the cone ~10⁻¹⁴ of a radius across its path: outside its
  // promise (docs/accuracy.md). A hit from it would have to meet the same bound.
  if (const std::optional<Hit> accurate = intersect_accurate(instance, ray)) check_normal(*accurate);
}

TEST_CASE("Extreme, normal_to_world under a scale whose product with the normal overflows", "[extreme]") {
  // Similarity 1e300 (M's linear part applied) and an object normal of 1e10 along x: the plain
  // product overflows; the direction is (1e10, 0, 1)·1e300 ∝ (1, 0, 1e-10).
  const Transform m = Transform::scale({1e300, 1e300, 1e300});
  REQUIRE(m.kind() == TransformKind::similarity);
  const Eigen::Vector3d normal = normal_to_world(m, {1e10, 0, 1});
  const Eigen::Vector3d expected = Eigen::Vector3d(1, 0, 1e-10).normalized();
  CHECK(std::abs(normal.norm() - 1) <= 8 * unit_roundoff<double>);
  // x: the product 1e310 (one rounding, u) over a length that rounds to it (u): within 2u of
  // 1, as is expected's x; z, about 1e-10, carries relative errors of a few u, 1e-10 of that.
  // |difference| ≤ 4u + 1e-9·u, under 8u.
  CHECK((normal - expected).norm() <= 8 * unit_roundoff<double>);
  // Affine, the inverse transposed: scale (1e-300, 1e-300, 2e-300) has inverse entries 1e300
  // and 5e299, so (1e10, 0, 1) goes to (1e310, 0, 5e299) ∝ (1, 0, 5e-11).
  const Transform affine = Transform::scale({1e-300, 1e-300, 2e-300});
  REQUIRE(affine.kind() == TransformKind::affine);
  const Eigen::Vector3d skewed = normal_to_world(affine, {1e10, 0, 1});
  CHECK((skewed - Eigen::Vector3d(1, 0, 5e-11).normalized()).norm() <= 8 * unit_roundoff<double>);
}

TEST_CASE("Extreme, a normal whose transform underflows to zero is formed rescaled", "[extreme]") {
  // Found by the fuzz target (fuzz/corpus/kernel/underflowed-normal): a cone under scales of
  // −4.4e14 with subnormal shears (affine), hit at its apex. The computed point is off the apex
  // by one subnormal, so the object normal (2x, 2y, (1 − z)/2) is (0, −1e-323, 0), not the
  // apex's +z; A = (M⁻¹)ᵀ has entries about 2e-15, so A·n underflowed to zero and the normal
  // was NaN in the fast and certified modes.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.row(0) << -422487342972725.56, 1.36455235e-316, 0, 0;
  matrix.row(1) << 0, -438935188668416.0, 1.3928e-319, 0;
  matrix.row(2) << 0, 0, -438935188668416.0, 1.36455235e-316;
  const Transform m = Transform::from_matrix(matrix);
  REQUIRE(m.kind() == TransformKind::affine);
  const Ray ray{{0, 1.390671161567e-309, -1.4430062967224573e-59}, {1.48551266e-316, 0, -438935188668416.0}};
  REQUIRE_FALSE(range_error(m, ray).has_value());
  const Instance<Cone> instance{Cone{}, m};
  const std::optional<ObjectHit<double>> object_hit = Cone{}.intersect(to_object_space(m, ray));
  REQUIRE(object_hit.has_value());
  const Eigen::Vector3d n = object_hit->normal;
  const Eigen::Matrix3d a = m.object_from_world().topLeftCorner<3, 3>().transpose();
  REQUIRE(n != Eigen::Vector3d::Zero());
  REQUIRE((a * n).isZero(0.0));  // the case itself: the plain product underflows to zero
  // The expected direction: the same product on n scaled exactly by 2^1000, normalised.
  const Eigen::Vector3d expected = (a * (n * 0x1p1000)).normalized();
  for (const std::optional<Hit>& hit : {intersect(instance, ray), intersect_certified(certify(instance), ray).hit}) {
    REQUIRE(hit.has_value());
    CHECK(std::abs(hit->normal.norm() - 1) <= 8 * unit_roundoff<double>);  // the sphere case's 8u
    // One nonzero term per component, exact scaling by 2^1000: the overflow case's 16u holds.
    CHECK(hit->normal.cross(expected).norm() <= 16 * unit_roundoff<double>);
  }
  // The accurate mode refines the point first, so its normal is another point's gradient
  // (along the axis here); it must be unit too.
  const std::optional<Hit> accurate = intersect_accurate(instance, ray);
  REQUIRE(accurate.has_value());
  CHECK(std::abs(accurate->normal.norm() - 1) <= 8 * unit_roundoff<double>);
}

TEST_CASE("Extreme, an inverse whose norm overflows leaves every certified query to the rationals", "[extreme][reference]") {
  // Found by the fuzz target (fuzz/corpus/kernel/overflowed-inverse-norm): entries near 2e-307,
  // so the kernel's inverse has entries up to 1.1e308 and a row sum ‖X‖∞ beyond the largest
  // double. object_ray_bound's η = ‖E‖∞·‖X‖∞/(1 − ‖E‖∞) multiplied [0, e] by ∞ and its interval
  // threw Undecided out of certify(). The bound is now marked invalid instead.
  const Eigen::Matrix4d matrix = overflowed_inverse_norm_matrix();
  const Transform m = Transform::from_matrix(matrix);
  REQUIRE(m.object_from_world().topLeftCorner<3, 3>().cwiseAbs().rowwise().sum().maxCoeff() == INFINITY);
  ObjectRayBound bound;
  REQUIRE_NOTHROW(bound = object_ray_bound(m));
  CHECK_FALSE(bound.valid);
  // A ray through the object, down its z axis from 5 units out (object space), and the
  // fuzz target's ray, which misses: the rationals decide both as the reference does.
  const Eigen::Matrix3d a = matrix.topLeftCorner<3, 3>();
  const Eigen::Vector3d c = matrix.topRightCorner<3, 1>();
  const Ray through{a * Eigen::Vector3d(0.25, 0.2, 5) + c, a * Eigen::Vector3d(0, 0, -1)};
  const Ray fuzzed{{-1.8827498946116282e-183, 1.764761704028524e-307, 0}, {1.7765824089018436e-307, 0, 2.049981332229192e-307}};
  for (const Ray& ray : {through, fuzzed}) {
    for (const cases::AnyShape& shape : shapes()) {
      CAPTURE(cases::shape_name(shape), ray.origin.x());
      const Answers answers = answer(shape, m, ray);
      if (ray.origin == through.origin) REQUIRE(answers.exact.hit.has_value());  // it crosses every shape
      CHECK(answers.certified.exact_fallback);
      require_certified_matches_reference(answers);
    }
  }
}

TEST_CASE("Extreme, a sphere line whose |v|² underflows: the filter does not decide it on rounding alone",
          "[extreme][reference]") {
  // Found by the fuzz target (fuzz/corpus/kernel/sphere-underflowed-a, 2026-12-24): an affine
  // transform with near-equal rows maps the ray to an object origin near 4e59 and a direction
  // near 1e-199, whose squares underflow, so ã = fl(ṽ·ṽ) = 0 where |ṽ|² ≈ 1.6e-398. The exact
  // line passes 0.76 from the centre (t ≈ 4.8e258); the kernel's cross product is rounding of
  // a 3e-141 cancellation, so D̃ = ã − |õ × ṽ|² came out negative, and E_D, a multiple of ã,
  // was its subnormal term alone: the sphere's filter decided a miss. ã + 2^-1072 in E_D
  // (static_filter.hpp) leaves the case to the balls and the rationals.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.row(0) << 0x1.56e1fc2f8f359p-997, 0x1.0000009p+785, 0x1.a717171712d71p+788, 0x1.0b0000876f471p-1017;
  matrix.row(1) << 0x1.17171717171p+792, 0x1.1717171717171p+792, 0x1.1717171717171p+792, 0x0.0000000007171p-1022;
  matrix.row(2) << 0x1.171p+792, 0x1.1717171717171p+792, 0x1.171717171f171p+792, -0x1.c710000717171p+480;
  const Transform m = Transform::from_matrix(matrix);
  Ray ray{{-0x1.dddddddddddddp+478, -0x1.cfcfcfcfcfcfcp+976, 0x1.1fcfcfcfcfcfcp+792},
          {0x0.0000071717171p-1022, 0x1.7p+117, 0x0.0000000474747p-1022}};
  const Answers answers = answer(Sphere{}, m, ray);
  REQUIRE(answers.exact.hit.has_value());
  REQUIRE(answers.certified.hit.has_value());
  CHECK(answers.certified.exact_fallback);
  require_certified_matches_reference(answers);
  // The filter itself is undecided there (it had decided a miss).
  const Ray object_ray = to_object_space(m, ray);
  REQUIRE(dot3(object_ray.direction, object_ray.direction) == 0);
  CHECK(detail::sphere_static_filter(object_ray, certify(Instance{Sphere{}, m}).filter).outcome ==
        detail::StaticFilter::Outcome::undecided);
}

TEST_CASE("Extreme, an exact t beyond the largest double, bracketed by a walk that steps onto infinity", "[extreme][reference]") {
  // Found by the fuzz target (fuzz/corpus/kernel/walk-past-largest-double): a subnormal
  // direction from next to the object's centre, so the exact t is beyond every double and the
  // exact fallback's walk from its guess steps from the largest double onto +∞. It asked for
  // that double's rational, which GMP answers with SIGFPE (Boost's cpp_rational threw).
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix(0, 0) = 1.0000000000027853;
  const Transform m = Transform::from_matrix(matrix);
  const Ray ray{{2.0522684006719364e-289, 6.7e-322, 6.1568052019475855e-288}, {0, 5.562684646268003e-309, 6.8967454e-317}};
  for (const cases::AnyShape& shape : shapes()) {
    CAPTURE(cases::shape_name(shape));
    const Answers answers = answer(shape, m, ray);
    require_certified_matches_reference(answers);
    if (answers.certified.hit) CHECK(answers.certified.hit->t < INFINITY);
  }
  // The sphere's exact t is beyond the largest double: t is that double, t_hi = ∞.
  const Answers sphere = answer(Sphere{}, m, ray);
  REQUIRE(sphere.certified.hit.has_value());
  CHECK(sphere.certified.hit->t == std::numeric_limits<double>::max());
  CHECK(sphere.certified.t_hi == INFINITY);
}

TEST_CASE("Extreme, the exact fallback with t_min = −∞ answers as with a finite t_min below every crossing", "[extreme]") {
  // t_min = −∞ is a valid ray (ray_error accepts it); the exact fallback took its rational,
  // which GMP answers with SIGFPE. With every crossing within a few units of the origin,
  // t_min = −1e300 bounds nothing more, so both answers must be the same. The transform of the
  // overflowed-inverse case above sends every certified query to the rationals.
  const Eigen::Matrix4d matrix = overflowed_inverse_norm_matrix();
  const Transform m = Transform::from_matrix(matrix);
  REQUIRE_FALSE(object_ray_bound(m).valid);
  const Eigen::Matrix3d a = matrix.topLeftCorner<3, 3>();
  const Eigen::Vector3d c = matrix.topRightCorner<3, 1>();
  Ray unbounded{a * Eigen::Vector3d(0.25, 0.2, 0.5) + c, a * Eigen::Vector3d(0, 0, -1)};  // inside most shapes
  unbounded.t_min = -INFINITY;
  REQUIRE_FALSE(ray_error(unbounded).has_value());
  Ray finite = unbounded;
  finite.t_min = -1e300;
  for (const cases::AnyShape& shape : shapes()) {
    CAPTURE(cases::shape_name(shape));
    // The reference on the finite ray: the nearest crossing after t_min, behind the origin
    // for the shapes the point is inside of.
    const Answers reference = answer(shape, m, finite);
    REQUIRE(reference.exact.hit.has_value());  // the line crosses every shape
    std::visit(
        [&](const auto& s) {
          const CertifiedInstance prepared = certify(Instance{s, m});
          const CertifiedAnswer left = intersect_certified(prepared, unbounded), right = intersect_certified(prepared, finite);
          CHECK(left.exact_fallback);
          REQUIRE(left.hit.has_value());
          REQUIRE(right.hit.has_value());
          CHECK(left.hit->t == right.hit->t);
          CHECK(left.t_lo == right.t_lo);
          CHECK(left.t_hi == right.t_hi);
          CHECK(left.t_lo <= reference.exact.hit->t_floor);
          CHECK(left.t_hi >= reference.exact.hit->t_ceil);
        },
        shape);
  }
  // The point is inside the sphere: its nearest crossing in (−∞, ∞) is the one behind.
  const CertifiedAnswer sphere = intersect_certified(certify(Instance{Sphere{}, m}), unbounded);
  REQUIRE(sphere.hit.has_value());
  CHECK(sphere.hit->t < 0);
}

TEST_CASE("Extreme, a ray leaving the cone's apex upward: certified decides the miss", "[extreme][reference]") {
  // Found by the fuzz target (fuzz/corpus/kernel/cone-apex-decided-miss): the untransformed
  // cone, a ray from 1.1e-72 off the apex in the apex plane z = 1, going up. For every t > 0
  // the exact ray is above the plane, so it misses; the side's second root, t ≈ 2, is on the
  // upper nappe. The fast kernel's point there, z = 1 + 2.3e-72, rounds onto the plane and
  // passes its height test, so it reports that root: its rounding, inside its bound. The
  // certified filter's spans (docs/accuracy.md) put the slab before t = 0 and decide the miss.
  const Ray ray{{0, 1.131959884853339e-72, 1}, {0, 5.0927898983166536e-312, 1.131959884853339e-72}};
  const Answers answers = answer(Cone{}, Transform(), ray);
  CHECK_FALSE(answers.exact.hit.has_value());
  CHECK_FALSE(answers.certified.hit.has_value());
  CHECK_FALSE(answers.certified.exact_fallback);
}

TEST_CASE("Extreme, a ray from the cone's apex along its axis: certified decides the root the fast kernel rounds away", "[extreme][reference]") {
  // Found by the fuzz target (fuzz/corpus/kernel/cone-apex-decided-root): the untransformed
  // cone, a ray from ε = 1.7e-77 off the apex in the apex plane z = 1, along −z with t_min
  // far below 0. The line meets the double cone at t = ±2ε/|v_z|: the root behind is on the
  // upper nappe (z = 1 + 2ε), the one ahead on the cone. The fast kernel's point at the root
  // behind, z = 1 + 3.4e-77, rounds onto the plane and passes its z ≤ 1 test, so it reports
  // t < 0. The certified filter puts the slab's end at t = 0 exactly and decides the root
  // ahead, without its exact fallback: its decided hit is not the fast kernel's here, and the
  // fast t is outside its enclosure (docs/accuracy.md).
  const Ray ray{{0, 1.727233711018889e-77, 1}, {0, 0, -438935188669344.0}, -3.1057942500504263e+231,
                std::numeric_limits<double>::infinity()};
  const Answers answers = answer(Cone{}, Transform(), ray);
  REQUIRE(answers.exact.hit.has_value());
  CHECK(answers.exact.hit->t_floor > 0);
  REQUIRE(answers.certified.hit.has_value());
  CHECK_FALSE(answers.certified.exact_fallback);
  CHECK(answers.certified.t_lo <= answers.exact.hit->t_floor);
  CHECK(answers.certified.t_hi >= answers.exact.hit->t_ceil);
  REQUIRE(answers.fast.has_value());
  // What makes the case: the fast kernel's t, below the enclosure (the fuzz target's invariant
  // allows a decided hit that is not fast's only so).
  CHECK(answers.fast->t < 0);
  CHECK(answers.fast->t < answers.certified.t_lo);
  CHECK(answers.certified.hit->t > 0);
}

TEST_CASE("Extreme, a ray from the cone's apex along its axis whose |v_w|² overflows: certified does not decide on ∞", "[extreme][reference]") {
  // Found by the fuzz target (fuzz/corpus/kernel/cone-apex-overflowed-a): the untransformed
  // cone, a ray from ε = 1.7e-77 off the apex in the apex plane z = 1, along −z at
  // 2.68e154 with t_min 1.7e-307. v_w = −v_z/2 = 1.3407807929942597e154 is just above
  // √(largest double), so the cone filter's ã = |v_xy|² − v_w² is −∞ while its bound E_a
  // stayed finite; its root q̃/ã came out 0 with a bound of 2^-1040, and the filter decided the
  // base at t = 2/|v_z| = 7.5e-155. The exact line enters the cone at t = ε/v_w = 1.3e-231,
  // inside (t_min, t_max). Now bounded_roots refuses an infinite ã and the ball filter or the
  // rationals decide. (The ray is outside the fast and accurate modes' range.)
  const Ray ray{{0, 1.727233711018889e-77, 1}, {0, 5.781135821515401e-274, -2.6815615859885194e+154},
                1.724432240343081e-307, std::numeric_limits<double>::infinity()};
  const detail::StaticFilter filter = detail::cone_static_filter(ray, 0, 0);
  CHECK(filter.outcome == detail::StaticFilter::Outcome::undecided);
  const CertifiedAnswer certified = intersect_certified(Instance<Cone>{Cone{}, Transform()}, ray);
  const reference::Answer exact = cases::exact_answer({nullptr, cases::AnyShape{Cone{}}, Transform(), ray});
  REQUIRE(exact.hit.has_value());
  REQUIRE(certified.hit.has_value());
  CHECK(certified.t_lo <= exact.hit->t_floor);
  CHECK(certified.t_hi >= exact.hit->t_ceil);
  CHECK(certified.hit->t < 1e-230);  // the side at 1.3e-231, not the base at 7.5e-155
}

TEST_CASE("Extreme, exact rays from 2^66 to 2^128 object units: the accurate far path stays faithful", "[extreme][reference]") {
  // One recentring step s = −o·v/(v·v), rounded, leaves about u of the origin's offset along
  // the ray: from 2^n object units, 2^(n−53). The steps now repeat while the last moved the
  // origin by more than k_recentring_distance. (These rays are answered right with one step
  // too: the fast kernels' cross-product discriminants do not lose the offset along the ray.
  // What one step broke is the next test's.) Exact rays through the object point
  // (0, 0.25, 0.2), nearly along −x: origin (2^n, 0.25 − 2^40, 0.2), direction
  // (−1, 2^(40−n), 0), which is at (0, 0.25, 0.2) at t = 2^n, every component exact; under the
  // identity, so the object ray is the world ray exactly.
  for (const int n : {66, 100, 128}) {
    const Ray ray{{std::ldexp(1.0, n), 0.25 - 0x1p40, 0.2}, {-1, std::ldexp(1.0, 40 - n), 0}};
    for (const cases::AnyShape& shape : {cases::AnyShape{Sphere{}}, cases::AnyShape{Cylinder{}}, cases::AnyShape{Cone{}}}) {
      CAPTURE(n, cases::shape_name(shape));
      const Answers answers = answer(shape, Transform(), ray);
      REQUIRE(answers.exact.hit.has_value());
      REQUIRE(answers.accurate.has_value());
      CHECK(std::abs(answers.accurate->t - answers.exact.hit->rounded.t) <= one_ulp(answers.exact));
      CHECK(std::abs(answers.accurate->normal.norm() - 1) <= 4 * unit_roundoff<double>);  // require_right's 4u
    }
  }
}

TEST_CASE("Extreme, a far hit point whose pair cancels to the cone's axis takes no wild Newton step", "[extreme]") {
  // Found by the fuzz target (fuzz/corpus/kernel/far-origin-recentred-twice): an affine cone
  // 10³⁹ along x and a ray from near the world origin, so the object-space origin is 4·10³⁸ out.
  // One recentring step left the origin 2·10²² from the closest approach; the hit point's pair
  // came out with hi exactly on the axis and lo 4·10⁵ off it, the Newton step's slope at hi
  // was 5·10⁻²⁵⁶, and the step 5·10²⁵⁴: t = 5·10²⁵⁴ and a NaN normal. The exact answer is a
  // miss (the certified mode's); the accurate mode promises nothing on a ray this far, but a
  // hit it reports must be a hit.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.row(0) << 2.1213203435596424, -1.4142135623730951, 0, -1.0208471007628154e+39;
  matrix.row(1) << 2.1213203435596424, 1.4142135623730951, 0, 3.6455610097781987e-304;
  matrix.row(2) << 2.0398824284486718e-317, 0, 1, 8.4879831638610893e-314;
  const Transform m = Transform::from_matrix(matrix);
  Ray ray{{3, 4, 1.1052765683199525e-155}, {-2.0199330873833707e+62, -5.4635469005908501e-108, 1.3581322414609265e-312}};
  ray.t_min = -5.4635469005579989e-108;
  REQUIRE_FALSE(range_error(m, ray).has_value());
  for (const cases::AnyShape& shape : shapes()) {
    CAPTURE(cases::shape_name(shape));
    const Answers answers = answer(shape, m, ray);
    if (!answers.accurate) continue;
    CHECK(std::isfinite(answers.accurate->t));
    CHECK(answers.accurate->t > ray.t_min);
    CHECK(std::abs(answers.accurate->normal.norm() - 1) <= 4 * unit_roundoff<double>);  // require_right's 4u
  }
}

namespace {

/// The fuzz target's find (fuzz/corpus/kernel/sphere-affine-overflowed-residual): a sheared
/// matrix with entries near 2^792 and a ray whose object direction is near 2^236, so that
/// the accurate mode's residuals against M (TwoProds of the two) overflow and their
/// infinities cancel to NaN.
struct OverflowedResidual {
  Transform m;
  Ray ray;
};
OverflowedResidual overflowed_residual() {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.row(0) << 0x1.56e1fc2f8f359p-997, 0x1p+785, 0x1.1717171717171p+792, 0x0.060b0000876f4p-1022;
  matrix.row(1) << 0x1.1717171717171p+792, 0x1.1717171717171p+792, 0x1.1717171717171p+792, 0x1.1717171717171p+792;
  matrix.row(2) << 0x1.1717171717171p+792, 0x1.1717171717171p+792, 0x0.0000000000071p-1022, 0x1.171717171p+792;
  Ray ray{{0x0.0717171717171p-1022, 0, 0}, {0x0.000007fp-1022, 0, -0x1.6p+1021}};
  ray.t_min = -0x1.e1fc2f803a6ffp-521;
  return {Transform::from_matrix(matrix), ray};
}

/// For every shape the ray hits: the accurate mode's answer is the fast one, bit for bit,
/// where `overflowed(fast_t)` says the case overflows, and a finite, unit one wherever it
/// hits; it hits where fast does. Returns how many hits overflowed.
template <class Overflowed>
int require_fast_where_overflowed(const Transform& m, const Ray& ray, Overflowed overflowed) {
  int count = 0;
  for (const cases::AnyShape& shape : shapes()) {
    CAPTURE(cases::shape_name(shape));
    std::visit(
        [&](const auto& s) {
          const Instance instance{s, m};
          const std::optional<Hit> fast = intersect(instance, ray), accurate = intersect_accurate(instance, ray);
          REQUIRE(fast.has_value() == accurate.has_value());
          if (!fast) return;
          CHECK(std::isfinite(accurate->t));
          CHECK(std::abs(accurate->normal.norm() - 1) <= 4 * unit_roundoff<double>);  // require_right's 4u
          CHECK(accurate->object_point.allFinite());
          if (overflowed(fast->t)) {
            ++count;
            CHECK(accurate->t == fast->t);
            CHECK(accurate->normal == fast->normal);
            CHECK(accurate->object_point == fast->object_point);
          }
        },
        shape);
  }
  return count;
}

}  // namespace

TEST_CASE("Extreme, an object point whose residual overflows: the accurate mode answers fast", "[extreme]") {
  // object_point_pair's NaN correction reached the sphere's normal and the object points of
  // the plane's, the disk's and the box's hits (the fuzz target's check that an object point
  // is not NaN found those). With a point that is not finite the Newton steps are refused and the
  // mode gives the fast answer, as it does for steps that leave the root's basin.
  // Named, not a structured binding: C++17 lambdas cannot capture one (Clang refuses).
  const OverflowedResidual found = overflowed_residual();
  const Transform& m = found.m;
  const Ray& ray = found.ray;
  REQUIRE(m.kind() == TransformKind::affine);
  REQUIRE_FALSE(range_error(m, ray).has_value());
  const Ray object_ray = to_object_space(m, ray);
  const int overflowed = require_fast_where_overflowed(m, ray, [&](double t) {
    return !detail::object_point_pair(m, ray, t, object_ray).lo.allFinite();  // the case itself
  });
  // Measured: every shape that hits here (the cone misses). Fewer, and the case no longer
  // tests the refusal for some of them.
  CHECK(overflowed == 6);
}

TEST_CASE("Extreme, an object ray whose residual overflows on the far path: the accurate mode answers fast",
          "[extreme]") {
  // The same matrix and direction from an origin moved back along the line until the object
  // origin is about 10⁴ out, past k_recentring_distance: the far path's object ray as pairs
  // (object_ray_pair) overflows the same way, and the NaN ray it decided on missed every
  // shape the fast kernel hits. It now gives the fast answer.
  OverflowedResidual found = overflowed_residual();
  const Transform& m = found.m;
  Ray& ray = found.ray;
  const Ray near = to_object_space(m, ray);
  const Eigen::Vector3d object_origin = near.origin - 1e4 * near.direction.normalized();
  ray.origin = (m.world_from_object() * object_origin.homogeneous()).head<3>();
  ray.t_min = -std::numeric_limits<double>::infinity();
  REQUIRE_FALSE(range_error(m, ray).has_value());
  REQUIRE(to_object_space(m, ray).origin.norm() > k_recentring_distance);
  const ObjectRayPair pair = object_ray_pair(m, ray);
  REQUIRE_FALSE((pair.origin.hi.allFinite() && pair.direction.hi.allFinite()));  // the case itself
  const int overflowed = require_fast_where_overflowed(m, ray, [](double) { return true; });
  CHECK(overflowed == 4);  // measured: the sphere, the plane, the box and the cylinder; the others miss
}

TEST_CASE("Extreme, a plane crossed beyond the doubles: the accurate object point overflows as fast's, not to NaN",
          "[extreme]") {
  // Found by the fuzz target (fuzz/corpus/kernel/plane-far-overflowed-point): a plane with a
  // shear of 2^-991 (rigid to within rounding), an origin 1.5·2^141 below it and a direction
  // of 2^141 in x and y that climbs 4·10⁻³¹² in z, so t = 2^990 and the object point's x and y
  // are beyond the largest double. The origin is far, so the accurate mode takes its far
  // path, whose hit point as a pair had hi −∞ and lo NaN; the NaN reached the object point.
  // Now the mode gives the fast answer, whose point overflows to −∞ (a correct rounding of
  // an exact point beyond the doubles).
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix(2, 0) = 0x1p-991;
  matrix(2, 3) = 0x0.0b7b7b7b7b7b7p-1022;
  const Transform m = Transform::from_matrix(matrix);
  Ray ray{{0, 0x0.06c000000c5p-1022, -0x1.8p+141}, {-0x1.8c8c8c8c8c8c8p+141, -0x1.8c8c8c8c8c8c8p+141, 0x0.000c8c8c8c8c8p-1022}};
  ray.t_min = 0x0.000000000c802p-1022;
  REQUIRE_FALSE(range_error(m, ray).has_value());
  REQUIRE(to_object_space(m, ray).origin.norm() > k_recentring_distance);  // the far path
  const Instance<Plane> instance{Plane{}, m};
  const std::optional<Hit> fast = intersect(instance, ray), accurate = intersect_accurate(instance, ray);
  REQUIRE(fast.has_value());
  REQUIRE(accurate.has_value());
  REQUIRE(std::isinf(fast->object_point.x()));  // the case itself: the point overflows
  CHECK_FALSE(accurate->object_point.hasNaN());
  CHECK(accurate->t == fast->t);
  CHECK(accurate->object_point == fast->object_point);
}

TEST_CASE("Extreme, an object direction that overflows is not decided by the balls", "[extreme][reference]") {
  // Found by the fuzz target once it checked every decided answer against the rationals
  // (fuzz/corpus/kernel/overflowed-object-direction): a plane scaled 1.7e-305 in z, a world
  // direction of 4.4e14, so the object direction's v_z overflows to −∞ while its bound, for
  // rounding, is 2.6e304. The balls divided by that "ball" and decided a hit at t = 0 with an
  // enclosure of ±8.4e-323; the exact t is 6.3e-321. Now enclose() leaves it to the rationals.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix(0, 0) = 1e-300;
  matrix(1, 1) = 1e-300;
  matrix(2, 2) = 1.687639418697787e-305;
  matrix(2, 3) = 1.8899025013284457e-314;
  const Transform m = Transform::from_matrix(matrix);
  Ray ray{{0, 0, 2.7590915845489297e-306}, {0, 0, -438935188669344}};
  ray.t_min = -2.2189163943588732e-128;
  REQUIRE(to_object_space(m, ray).direction.z() == -INFINITY);
  for (const cases::AnyShape& shape : shapes()) {
    CAPTURE(cases::shape_name(shape));
    require_certified_matches_reference(answer(shape, m, ray));
  }
}

TEST_CASE("Extreme, an object direction that overflows is not decided by the mesh's static filter",
          "[extreme][reference]") {
  // Found by fuzz_kernel on 2026-12-20 (fuzz/corpus/kernel/mesh-overflowed-direction): the
  // matrix of the test above with two more entries, and a world direction of −1.9e5, so the
  // object direction is (0, 8.2e306, −∞). The mesh's filter divides by |v_z| − r_v: the shear
  // came out exact zeros, every face's crossing at t = 0, before t_min = 1.6e-311, and it
  // decided a miss; the exact t is 1.04e-310. It now leaves an infinite v_k undecided.
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix(0, 0) = 1e-300;
  matrix(0, 3) = 4.4501477170144028e-308;
  matrix(1, 1) = 1e-300;
  matrix(1, 2) = 7.291121910910213e-304;
  matrix(2, 2) = 1.687639418697787e-305;
  matrix(2, 3) = 1.8899025013284457e-314;
  const Transform m = Transform::from_matrix(matrix);
  Ray ray{{0, 1.657809211691619e-316, 2.7590915845489297e-306}, {0, 0, -188820.37500043213}};
  ray.t_min = 1.612821334751955e-311;
  REQUIRE(to_object_space(m, ray).direction.z() == -INFINITY);
  for (const cases::AnyShape& shape : shapes()) {
    CAPTURE(cases::shape_name(shape));
    require_certified_matches_reference(answer(shape, m, ray));
  }
}
