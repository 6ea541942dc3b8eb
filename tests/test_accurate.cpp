// The accurate mode against the exact reference: faithful t and near-exact normals on every
// primitive and every well-conditioned suite family.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <boost/multiprecision/eigen.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "check.hpp"
#include "rayform/accurate.hpp"
#include "rayform_testing/error_bounds.hpp"
#include "rayform_testing/normal_bound.hpp"
#include "suites.hpp"
#include "variants.hpp"

using namespace rayform;

namespace {

/// The accurate answer to `c` against the exact reference: the same hit/miss, t within one ulp
/// (faithful), a unit normal (|‖n‖ − 1| ≤ 4u: normalising rounds three squares, a sum, a root
/// and a division; the sphere's unnormalised shortcut is within 2.5u of 1 and the test's own
/// norm adds about 1.5u; an axis normal is exact), and the normal within normal_angle_bound
/// for an object point off by gamma(8)·(|p| + 1): the refined line's point is within about
/// u·(|p| + 1), and gamma(8) covers it with the rounding of the gradient. Returns the hit, if
/// any, with the exact answer's correctly rounded t.
struct FaithfulHit {
  std::optional<Hit> hit;
  double exact_t = 0;
};
FaithfulHit require_faithful(const cases::Evaluator& accurate, const cases::Case& c) {
  const auto exact = cases::exact_answer(c);
  const auto hit = accurate(c);
  REQUIRE(hit.has_value() == exact.hit.has_value());
  if (!hit) return {};
  CAPTURE(hit->t, exact.hit->rounded.t);
  REQUIRE(ulp_distance(hit->t, exact.hit->rounded.t) <= 1);
  REQUIRE(std::abs(hit->normal.norm() - 1) <= 4 * unit_roundoff<double>);
  const double point_error = gamma(8) * (hit->object_point.norm() + 1);
  REQUIRE(*cases::compare(hit, exact).normal_radians <=
          testing::normal_angle_bound(c.transform, *hit, c.shape, point_error));
  return {hit, exact.hit->rounded.t};
}

/// A case written out as `rayform generate` writes it, which the exact line, the accurate mode
/// and the fast mode all hit: its id, the exact answer's correctly rounded t and the modes' t.
struct HitTs {
  std::string id;
  double exact = 0, accurate = 0, fast = 0;
};
HitTs hit_ts(const char* line) {
  const cases::Case c = cases::parse_case(nlohmann::json::parse(line));
  CAPTURE(c.id.dump());
  const auto exact = cases::exact_answer(c);
  const auto a = cases::evaluator("accurate")(c), f = cases::evaluator("fast")(c);
  REQUIRE(exact.hit.has_value());
  REQUIRE(a.has_value());
  REQUIRE(f.has_value());
  return {c.id.dump(), exact.hit->rounded.t, a->t, f->t};
}

/// A benign case's object-space ray placed in the world by `m` instead of its own transform:
/// origin A·o + c and direction A·v, rounded once per component.
cases::Case placed(const cases::Case& benign, const Transform& m) {
  const Ray object_ray = to_object_space(benign.transform, benign.ray);
  const Eigen::Matrix4d& f = m.world_from_object();
  return {benign.id, benign.shape, m,
          Ray{f.topLeftCorner<3, 3>() * object_ray.origin + f.topRightCorner<3, 1>(),
              f.topLeftCorner<3, 3>() * object_ray.direction}};
}

}  // namespace

TEST_CASE("Accurate, faithful t and near-exact normals on every primitive's well-conditioned families",
          "[accurate][reference]") {
  // Every family whose cases are built with a margin: benign hits and misses, aimed rays from
  // 10² to 10¹² away, objects of size 10^±8, anisotropy to 10⁶, axis-aligned transforms with
  // ±0 components, objects of size 10^±(100..150). Grazing rays and rays starting on the
  // surface are outside the mode's promise.
  const cases::Evaluator accurate = cases::evaluator("accurate");
  for (const std::string family : {"benign", "far", "scale", "flat", "axis", "extreme"}) {
    for (const std::string& shape : cases::shape_names()) {
      const std::uint64_t seed = 20261214;
      const auto suite = cases::suite_cases(family, shape, 200, seed);
      long hits = 0;
      for (std::size_t i = 0; i < suite.size(); ++i) {
        const cases::Case& c = suite[i];
        CAPTURE(family, shape, seed, i, c.transform.world_from_object(), c.ray.origin.transpose(),
                c.ray.direction.transpose());
        hits += require_faithful(accurate, c).hit.has_value();
      }
      CHECK(hits >= 100);  // coverage only: every family aims at least half its rays inside
    }
  }
}

TEST_CASE("Accurate, identity and translation transforms: the shortcuts stay faithful and unit", "[accurate][reference]") {
  // The near path's shortcuts apply only here: the plane's and the disk's t taken as the fast
  // kernel's under the identity (one correctly rounded division), every other face's and cap's
  // t from the fast t and its exact remainder (detail::face_hit_by_division), the faces' axis
  // normals and the sphere's refined point used as unit normals without normalising. The
  // benign family's object-space rays, placed by the identity and by two translations: one
  // whose components the world origins cancel exactly (o − c is exact), one of small inexact
  // components, so that o − c rounds and its lo part counts.
  const cases::Evaluator accurate = cases::evaluator("accurate");
  const Transform move = Transform::translate({3.25, -7.5, 1e3 / 3});
  const Transform nudge = Transform::translate({1.0 / 3, -0.1, 0.7});
  for (const std::string& shape : cases::shape_names()) {
    long hits = 0, face_hits = 0;
    for (const cases::Case& benign : cases::suite_cases("benign", shape, 200, 20261215)) {
      const Ray object_ray = to_object_space(benign.transform, benign.ray);
      for (const Transform& m : {Transform(), move, nudge}) {
        const Eigen::Vector3d offset = m.world_from_object().topRightCorner<3, 1>();
        const cases::Case c{benign.id, benign.shape, m, Ray{object_ray.origin + offset, object_ray.direction}};
        CAPTURE(shape, c.id.dump(), to_string(m.kind()), c.ray.origin.transpose(), c.ray.direction.transpose());
        const auto [hit, exact_t] = require_faithful(accurate, c);
        if (!hit) continue;
        ++hits;
        // A face's or cap's t is rounded once from within about u² of the exact t: correctly
        // rounded unless the exact t lies within about 2^-52 ulp of a midpoint, which random
        // rays do not meet. An axis normal (two exact zeros) marks a face hit.
        if ((hit->normal.array() == 0).count() == 2) {
          ++face_hits;
          REQUIRE(hit->t == exact_t);
        }
      }
    }
    CHECK(hits >= 300);  // coverage only: about half of the 3 × 200 rays hit
    if (shape != "sphere" && shape != "mesh") CHECK(face_hits >= 50);  // coverage only: the caps and the base get fewer
  }
}

TEST_CASE("Accurate, faces and caps under linear transforms: t from the face's world plane, correctly rounded",
          "[accurate][reference]") {
  // detail::world_face_crossing: t = n·(q − o)/(n·d) with n the cross product of two of A's
  // columns as pairs, q − o exact as pairs, N and D by Dot2 and the division's exact
  // remainder, so t is rounded once from within about u²/cos θ of the exact t: correctly
  // rounded unless the exact t lies within about 2^-52 ulp of a midpoint. The benign family's
  // object-space rays, placed by a rigid, a similarity and an affine transform; a face hit is
  // one whose object point has its face coordinate exactly (±1 for the box's faces and the
  // caps, which the refined point of a side hit does not meet; every hit of the plane and the
  // disk). Dropping n's lo parts or q − o's lo parts fails the faithful check here; dropping
  // the remainder or N's lo part the correctly rounded one. Should the box's faces or the caps go
  // back to the object-space path (whose refined point is not exactly on the face), their
  // coverage count fails.
  const cases::Evaluator accurate = cases::evaluator("accurate");
  const Transform rigid = Transform::translate({3.25, -7.5, 1e3 / 3}) * Transform::rotate_z(0.7) *
                          Transform::rotate_y(-2.1) * Transform::rotate_x(1.3);
  const Transform similar = rigid * Transform::scale({2.5, 2.5, 2.5});
  const Transform stretched = rigid * Transform::scale({0.3, 4.0, 1.0 / 3});
  for (const std::string shape : {"plane", "disk", "box", "cylinder", "cone"}) {
    const bool flat = shape == "plane" || shape == "disk";
    long face_hits = 0;
    for (const cases::Case& benign : cases::suite_cases("benign", shape, 200, 20261216)) {
      for (const Transform& m : {rigid, similar, stretched}) {
        const cases::Case c = placed(benign, m);
        CAPTURE(shape, c.id.dump(), to_string(m.kind()), c.ray.origin.transpose(), c.ray.direction.transpose());
        const auto [hit, exact_t] = require_faithful(accurate, c);
        if (!hit || !(flat || (hit->object_point.array().abs() == 1).any())) continue;
        ++face_hits;
        REQUIRE(hit->t == exact_t);
      }
    }
    CHECK(face_hits >= (flat ? 250 : shape == "box" ? 250 : 50));  // coverage only: the caps get fewer
  }
}

TEST_CASE("Accurate, a face crossed at a grazing world angle: n·d rounded from its pair", "[accurate][reference]") {
  // A case of the flat family (fuzz_suites found it: `rayform generate flat --shape plane
  // --cases 3 --seed 13596650593`, the third): the plane squashed to 2.6·10⁻⁴ in z, so that
  // the world direction lies within cos θ ≈ 10⁻⁹ of the world plane. D = n·d cancels from terms
  // of about 7 to 2.5·10⁻⁸, and its pair's lo part, the terms' roundings, is 2^-25 of its hi
  // part. world_face_crossing divided its step by D_hi alone and gave t 3 ulps off; with D
  // rounded from the pair it is correctly rounded, as the test above asks of every face hit.
  const cases::Case c = cases::parse_case(nlohmann::json::parse(
      R"({"id":"flat-plane-2","shape":"plane","transform":[{"scale":[1.0,1.0,0.0002551705342367561]},{"rotate_x":-67.41185446177239},{"rotate_y":-140.25653681056872},{"rotate_z":147.49508972520897},{"translate":[5.822270113595703,-4.791002520473956,-9.106438391174857]}],"ray":{"origin":[-1.3320069010805984,-8.560701845036125,9.51815988050574],"direction":[8.248071829441743,4.925147596494537,-23.257599451309364],"t_min":0.0}})"));
  REQUIRE(c.transform.kind() == TransformKind::affine);
  // The case itself: the ray is within 10⁻⁸ of parallel to the world plane.
  const Eigen::Matrix3d a = c.transform.world_from_object().topLeftCorner<3, 3>();
  const Eigen::Vector3d n = a.col(0).cross(a.col(1));
  REQUIRE(std::abs(n.dot(c.ray.direction)) < 1e-8 * n.norm() * c.ray.direction.norm());
  const auto [hit, exact_t] = require_faithful(cases::evaluator("accurate"), c);
  REQUIRE(hit.has_value());
  CHECK(hit->t == exact_t);
}

namespace {

/// Whether two answers are the same bit for bit (a miss equals a miss).
bool identical(const std::optional<Hit>& a, const std::optional<Hit>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  const auto same = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    return std::memcmp(x.data(), y.data(), sizeof(double) * 3) == 0;
  };
  return std::memcmp(&a->t, &b->t, sizeof(double)) == 0 && same(a->point, b->point) && same(a->normal, b->normal) &&
         same(a->object_point, b->object_point);
}

}  // namespace

TEST_CASE("Accurate, spheres under rigid and similarity transforms: t from the world-space quadric, correctly rounded",
          "[accurate][reference]") {
  // detail::world_sphere_hit: F(w) = |w|² + wᵀHw − r with r = (A·Aᵀ)₀₀ and H = −E from
  // E = A·Aᵀ/r − I, w = (o − c) + t·d as pairs, |w|² by Dot2, and Newton's steps from the
  // fast t. Each step's correction is a few ulps of t carrying a relative error of a few u,
  // and F's own error is about u² of |w|², so t is rounded once from within about 2^-40 ulp of
  // the exact t: correctly rounded unless the exact t lies that near a midpoint, which random
  // rays do not meet. The benign family's object-space rays, placed by a rigid transform and
  // by similarities of scale 2.5, −3 (a reflection: the normal must still point out), 10⁻⁷ and
  // 10¹⁴⁰ (r = 10²⁸⁰ is beyond the quadric's range, 2^900: the object-space path decides).
  // Prepared and unprepared instances must agree bit for bit. Dropping the H term, or the
  // first-order terms of w's lo parts, fails the correctly rounded check.
  const cases::Evaluator accurate = cases::evaluator("accurate");
  const Transform rigid = Transform::translate({3.25, -7.5, 1e3 / 3}) * Transform::rotate_z(0.7) *
                          Transform::rotate_y(-2.1) * Transform::rotate_x(1.3);
  const double scales[] = {1, 2.5, -3, 1e-7, 1e140};
  for (const double scale : scales) {
    const Transform m = scale == 1 ? rigid : rigid * Transform::scale({scale, scale, scale});
    CAPTURE(scale, to_string(m.kind()));
    REQUIRE(m.kind() == (scale == 1 ? TransformKind::rigid : TransformKind::similarity));
    REQUIRE(detail::world_sphere(m).usable == (scale != 1e140));
    const Instance<Sphere> instance{Sphere{}, m};
    const AccurateInstance<Sphere> prepared = prepare_accurate(instance);
    long hits = 0;
    for (const cases::Case& benign : cases::suite_cases("benign", "sphere", 400, 20261220)) {
      const cases::Case c = placed(benign, m);
      CAPTURE(c.id.dump(), c.ray.origin.transpose(), c.ray.direction.transpose());
      const auto [hit, exact_t] = require_faithful(accurate, c);
      REQUIRE(identical(intersect_accurate(prepared, c.ray), intersect_accurate(instance, c.ray)));
      if (!hit) continue;
      ++hits;
      if (scale != 1e140) REQUIRE(hit->t == exact_t);
    }
    CHECK(hits >= 150);  // coverage only: half the benign rays hit
  }
}

TEST_CASE("Accurate, the world sphere's normal normalised by its known length: within 3.5u per component",
          "[accurate]") {
  // detail::unit_normal_near: g/|g| as g·k, k = ρ + ρ·e·(3e/8 − 1/2) with e = |g|²·ρ² − 1 and
  // ρ² exact, each component within (3.5u + 2^-61)·|ĝ_i| of ĝ = g/|g| (the derivation is in its
  // comment), checked here in 100-digit arithmetic. ρ as world_sphere forms it (26 significant
  // bits) for r from 2^-900 to 2^900; g in random directions, some with a zero or tiny
  // component, and |g|·ρ from 1 − 2^-21 to 1 + 2^-21, so that e reaches about 2^-20, where the
  // series' 3e²/8 term is about 2^-42 (without it the check fails). Beyond |e| = 2^-20 the
  // answer is unit_vector's, bit for bit. And world_sphere's own ρ: ρ² exact, ρ within 2^-25 of
  // 1/√r_hi.
  using Big = boost::multiprecision::cpp_bin_float_100;
  const double u = unit_roundoff<double>;
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> unit(-1, 1), fraction(0, 1);
  long near = 0, far = 0;
  for (int i = 0; i < 20000; ++i) {
    const double r = std::ldexp(1 + fraction(rng), static_cast<int>(std::floor(1800 * fraction(rng))) - 900);
    const double rho = detail::short_mantissa(1 / std::sqrt(r));
    const double rho_squared = rho * rho;
    REQUIRE(Big(rho) * Big(rho) == Big(rho_squared));
    Eigen::Vector3d direction(unit(rng), unit(rng), unit(rng));
    if (i % 7 == 0) direction[i % 3] = 0;
    if (i % 11 == 0) direction[(i + 1) % 3] *= 1e-200;
    if (direction.isZero(0.0)) continue;
    const bool beyond = i % 10 == 0;
    const double f = std::ldexp(fraction(rng) < 0.5 ? -1.0 : 1.0, beyond ? -19 : -21 - static_cast<int>(40 * fraction(rng)));
    const Eigen::Vector3d g = direction.normalized() * ((1 + f) / rho);
    CAPTURE(r, rho, g.transpose(), f);
    const Eigen::Vector3d n = detail::unit_normal_near(g, rho, rho_squared);
    if (beyond) {
      ++far;
      const Eigen::Vector3d expected = unit_vector(g);
      REQUIRE(std::memcmp(n.data(), expected.data(), sizeof(double) * 3) == 0);
      continue;
    }
    ++near;
    const Big length = sqrt(Big(g[0]) * Big(g[0]) + Big(g[1]) * Big(g[1]) + Big(g[2]) * Big(g[2]));
    for (int k = 0; k < 3; ++k) {
      const Big exact = Big(g[k]) / length;
      CAPTURE(k);
      REQUIRE(abs(Big(n[k]) - exact) <= (3.5 * u + 0x1p-61) * abs(exact));
    }
  }
  CHECK(near >= 17000);  // coverage only: 9 in 10 draws, less the few zero directions
  CHECK(far >= 1900);
  const Transform m = Transform::translate({3.25, -7.5, 1e3 / 3}) * Transform::rotate_z(0.7) *
                      Transform::rotate_y(-2.1) * Transform::rotate_x(1.3) * Transform::scale({2.5, 2.5, 2.5});
  const detail::WorldSphere sphere = detail::world_sphere(m);
  REQUIRE(sphere.usable);
  REQUIRE(Big(sphere.rho) * Big(sphere.rho) == Big(sphere.rho_squared));
  REQUIRE(abs(Big(sphere.rho) * sqrt(Big(sphere.r.hi)) - 1) <= 0x1p-25);
}

TEST_CASE("Accurate, the cylinder's and the cone's side normals normalised by their known length",
          "[accurate][reference]") {
  // detail::side_normal: under identity, translation, rigid and similarity transforms the side
  // normal A·g (g under identity and translation) has length 2/ρ_s (the cylinder) or
  // √5·|w|/ρ_s (the cone, w = (1 − z)/2) at the refined point, to within its distance from
  // the surface, so unit_normal_near's series applies with ρ from side_rho. Benign rays placed
  // by each kind; on every side hit: the near path taken (|e| ≤ 2^-20: it fails with the
  // cone's √5 left out), the hit's normal that path's answer bit for bit, each component
  // within unit_normal_near's (3.5u + 2^-61)·|ŵ_i| of ŵ = w/|w| in 100-digit arithmetic, and
  // the hit faithful against the reference. A similarity of scale 10¹⁴⁰ (s² beyond 2^900) and
  // an affine transform keep the root and divisions: side_scale is 0 there.
  using Big = boost::multiprecision::cpp_bin_float_100;
  const double u = unit_roundoff<double>;
  const cases::Evaluator accurate = cases::evaluator("accurate");
  const Transform rotation = Transform::rotate_z(0.7) * Transform::rotate_y(-2.1) * Transform::rotate_x(1.3);
  const Transform move = Transform::translate({3.25, -7.5, 1e3 / 3});
  const std::vector<Transform> transforms = {
      Transform(), move, move * rotation, move * rotation * Transform::scale({2.5, 2.5, 2.5}),
      move * rotation * Transform::scale({-3, -3, -3}), rotation * Transform::scale({1e-7, 1e-7, 1e-7}),
      rotation * Transform::scale({1e140, 1e140, 1e140}), move * rotation * Transform::scale({2, 0.5, 3})};
  for (const std::string shape : {"cylinder", "cone"}) {
    const bool cone = shape == "cone";
    for (const Transform& m : transforms) {
      const double scale = detail::side_scale(m);
      const bool shortcut = m.kind() != TransformKind::affine &&
                            m.world_from_object().col(0).head<3>().squaredNorm() <= 0x1p900;
      CAPTURE(shape, to_string(m.kind()), m.world_from_object(), scale);
      REQUIRE((scale != 0) == shortcut);
      if (m.kind() == TransformKind::similarity && shortcut) {
        const Eigen::Vector3d column = m.world_from_object().col(0).head<3>();
        REQUIRE(Big(scale) * Big(scale) == Big(scale * scale));
        // Truncated to 26 bits: below 2^-25 relative; the sum of squares (FMAs, within 2u),
        // its root and the division round about 3u more.
        REQUIRE(abs(Big(scale) * sqrt(Big(column.squaredNorm())) - 1) <= 0x1p-25 + 4 * u);
      } else if (shortcut) {
        REQUIRE(scale == 1);
      }
      long sides = 0;
      for (const cases::Case& benign : cases::suite_cases("benign", shape, 200, 20261222)) {
        const cases::Case c = placed(benign, m);
        CAPTURE(c.id.dump(), c.ray.origin.transpose(), c.ray.direction.transpose());
        const std::optional<Hit> hit = require_faithful(accurate, c).hit;
        REQUIRE(identical(cone ? intersect_accurate(prepare_accurate(Instance<Cone>{Cone{}, m}), c.ray)
                               : intersect_accurate(prepare_accurate(Instance<Cylinder>{Cylinder{}, m}), c.ray),
                          hit));
        if (!hit) continue;
        const Eigen::Vector3d& p = hit->object_point;
        const bool side = cone ? p.z() > -1 + 1e-9 : std::abs(p.z()) < 1 - 1e-9;
        if (!side || !shortcut) continue;
        ++sides;
        const Eigen::Vector3d g(2 * p.x(), 2 * p.y(), cone ? (1 - p.z()) / 2 : 0.0);
        const Eigen::Vector3d w = m.kind() == TransformKind::identity || m.kind() == TransformKind::translation
                                      ? g
                                      : apply_linear(m.world_from_object(), g);
        const double rho = cone ? detail::side_rho<Cone>(g, scale) : detail::side_rho<Cylinder>(g, scale);
        const double k = detail::reciprocal_length_near(w, rho, rho * rho);
        CAPTURE(g.transpose(), w.transpose(), rho);
        REQUIRE(!std::isnan(k));
        const Eigen::Vector3d n(w[0] * k, w[1] * k, w[2] * k);
        REQUIRE(std::memcmp(n.data(), hit->normal.data(), sizeof(double) * 3) == 0);
        const Big length = sqrt(Big(w[0]) * Big(w[0]) + Big(w[1]) * Big(w[1]) + Big(w[2]) * Big(w[2]));
        for (int i = 0; i < 3; ++i) {
          const Big exact = Big(w[i]) / length;
          CAPTURE(i);
          REQUIRE(abs(Big(n[i]) - exact) <= (3.5 * u + 0x1p-61) * abs(exact));
        }
      }
      if (shortcut) CHECK(sides >= 40);  // coverage only: about half the rays hit, most on the side
    }
  }
}

TEST_CASE("Accurate, affine hits' normals normalised by the length at the fast point", "[accurate][reference]") {
  // detail::affine_normal_rho: under an affine A with orthogonal columns the world normal
  // w = N·g (N = inverse_transpose's A⁻ᵀ, g the part's gradient at the refined point) is
  // normalised by unit_normal_near's series with ρ = 1/|N·g₀| from the fast point y₀ (26
  // bits), formed before the Newton steps (the sphere's w as N·2y − δ·N·2ṽ, formed again
  // below). Benign rays of the sphere, the cylinder and the
  // cone under two such transforms; on every curved hit: ρ formed again from y₀ (the fast
  // kernel's root on the kernel's object ray), the near path taken (|e| ≤ 2^-20), the hit's
  // normal that path's answer bit for bit, each component within (3.5u + 2^-61)·|ŵ_i| of
  // ŵ = w/|w| in 100-digit arithmetic, prepared against unprepared bit for bit, and the hit
  // faithful against the reference. With the path disabled the bit-for-bit check fails on
  // some hits (counted below: the root and divisions round differently). A sheared A (N not
  // usable) keeps the solve and the root: only faithfulness and preparation are checked there.
  using Big = boost::multiprecision::cpp_bin_float_100;
  const double u = unit_roundoff<double>;
  const cases::Evaluator accurate = cases::evaluator("accurate");
  const Transform rotation = Transform::rotate_z(0.7) * Transform::rotate_y(-2.1) * Transform::rotate_x(1.3);
  const Transform move = Transform::translate({3.25, -7.5, 1e3 / 3});
  Eigen::Matrix4d shear = Eigen::Matrix4d::Identity();
  shear(0, 1) = 0.75;
  const std::vector<Transform> transforms = {move * rotation * Transform::scale({2, 0.5, 3}),
                                             rotation * Transform::scale({1e-3, 4e-3, 2e-3}),
                                             move * Transform::from_matrix(shear) * Transform::scale({2, 0.5, 3})};
  for (const std::string shape : {"sphere", "cylinder", "cone"}) {
    for (const Transform& m : transforms) {
      REQUIRE(m.kind() == TransformKind::affine);
      const detail::InverseTranspose inverse = detail::inverse_transpose(m);
      CAPTURE(shape, m.world_from_object(), inverse.usable);
      long curved = 0, differs = 0, one_step = 0;
      for (const cases::Case& benign : cases::suite_cases("benign", shape, 200, 20261223)) {
        const cases::Case c = placed(benign, m);
        CAPTURE(c.id.dump(), c.ray.origin.transpose(), c.ray.direction.transpose());
        const std::optional<Hit> hit = require_faithful(accurate, c).hit;
        std::optional<ObjectHit<double>> fast;
        const Ray r = to_object_space(m, c.ray);
        std::visit(
            [&](const auto& s) {
              const Instance instance{s, m};
              REQUIRE(identical(intersect_accurate(prepare_accurate(instance), c.ray), hit));
              REQUIRE(identical(intersect_accurate(instance, c.ray), hit));
              if constexpr (!std::is_same_v<std::decay_t<decltype(s)>, Mesh>) fast = s.intersect(r);
            },
            c.shape);
        if (!hit || !fast || !inverse.usable) continue;
        const auto gradient = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
          if (shape == "sphere") return 2 * p;
          if (shape == "cylinder") return {2 * p.x(), 2 * p.y(), 0};
          return {2 * p.x(), 2 * p.y(), (1 - p.z()) / 2};
        };
        const Eigen::Vector3d& p = hit->object_point;
        const bool on_side = shape == "sphere" || (shape == "cylinder" ? std::abs(p.z()) < 1 - 1e-9 : p.z() > -1 + 1e-9);
        if (!on_side) continue;
        ++curved;
        const Eigen::Vector3d g = gradient(p), g0 = gradient(at(r, fast->t));
        Eigen::Vector3d w = detail::inverse_transpose_times(inverse.n, g);
        if (shape == "sphere") {
          // The sphere's w is N·2y − δ·N·2ṽ, y the refined object point before the step δ
          // (refined_hit), formed again here: y by object_point_pair, δ by its first Newton
          // step. Rays whose hits took more steps are skipped (counted in one_step).
          const Vector3Pair y = detail::object_point_pair(m, c.ray, fast->t, r);
          const Eigen::Vector3d& v = r.direction;
          const double slope = dot3(Eigen::Vector3d(2 * y.hi), v);
          const double delta = detail::sum_of_squares_minus_one<3, true>(y) * (1 / slope);
          const bool slope_off = !(std::abs(dot3(Eigen::Vector3d(2 * y.lo), v)) <= 0x1p-26 * std::abs(slope));
          if (std::abs(delta) > 0x1p-32 * std::abs(fast->t) || slope_off) continue;
          ++one_step;
          const Eigen::Vector3d at_point = detail::inverse_transpose_times(inverse.n, 2 * (y.hi + y.lo));
          const Eigen::Vector3d along = detail::inverse_transpose_times(inverse.n, 2 * v);
          for (int i = 0; i < 3; ++i) w[i] = std::fma(-delta, along[i], at_point[i]);
        }
        const double rho = detail::affine_normal_rho(inverse.n, g0);
        REQUIRE(Big(rho) * Big(rho) == Big(rho * rho));
        const double k = detail::reciprocal_length_near(w, rho, rho * rho);
        CAPTURE(g.transpose(), g0.transpose(), w.transpose(), rho);
        REQUIRE(!std::isnan(k));
        const Eigen::Vector3d n(w[0] * k, w[1] * k, w[2] * k);
        REQUIRE(std::memcmp(n.data(), hit->normal.data(), sizeof(double) * 3) == 0);
        const Eigen::Vector3d rooted = unit_vector(w);
        if (std::memcmp(rooted.data(), n.data(), sizeof(double) * 3) != 0) ++differs;
        const Big length = sqrt(Big(w[0]) * Big(w[0]) + Big(w[1]) * Big(w[1]) + Big(w[2]) * Big(w[2]));
        for (int i = 0; i < 3; ++i) {
          const Big exact = Big(w[i]) / length;
          CAPTURE(i);
          REQUIRE(abs(Big(n[i]) - exact) <= (3.5 * u + 0x1p-61) * abs(exact));
        }
      }
      if (inverse.usable) {
        CHECK(curved >= 40);  // coverage only: about half the rays hit, most on the curved part
        CHECK(differs >= 1);  // the series' roundings are not the root's on every hit
        if (shape == "sphere") CHECK(one_step >= curved / 2);  // coverage only: the sphere's w formed again
      }
    }
  }
}

TEST_CASE("Accurate, prepared instances answer as unprepared ones, bit for bit", "[accurate]") {
  // prepare_accurate forms the face planes once; an unprepared instance forms the hit face's
  // plane by the same function on every face hit. Every family, the ill-conditioned ones
  // included, since the claim is identity, not accuracy. Coverage: the face hits under linear
  // transforms over all the families, the only answers the prepared planes reach.
  for (const std::string& shape : cases::shape_names()) {
    long face_hits = 0;
    for (const std::string& family : cases::suite_names()) {
      for (const cases::Case& c : cases::suite_cases(family, shape, 200, 20261217)) {
        std::visit(
            [&](const auto& s) {
              const Instance instance{s, c.transform};
              const std::optional<Hit> unprepared = intersect_accurate(instance, c.ray);
              const std::optional<Hit> prepared = intersect_accurate(prepare_accurate(instance), c.ray);
              CAPTURE(family, shape, c.id.dump(), c.ray.origin.transpose(), c.ray.direction.transpose());
              REQUIRE(identical(prepared, unprepared));
              const bool linear = c.transform.kind() != TransformKind::identity &&
                                  c.transform.kind() != TransformKind::translation;
              const bool flat = shape == "plane" || shape == "disk";
              if (prepared && linear && (flat || (prepared->object_point.array().abs() == 1).any())) ++face_hits;
            },
            c.shape);
      }
    }
    // Coverage only: measured 1024, 914, 941, 256 and 219 with GCC 12 for the plane, the disk,
    // the box, the cylinder and the cone (a Clang build drew other suites until its draws were
    // sequenced, and counted 1024, 904, 944, 252 and 188); the caps get fewer.
    if (shape != "sphere" && shape != "mesh") CHECK(face_hits >= (shape == "cylinder" || shape == "cone" ? 100 : 400));
  }
}

TEST_CASE("Accurate, faces of a tiny object far from the world origin: a fast t that lost digits is not reused",
          "[accurate][reference]") {
  // detail::world_face_crossing starts from the fast kernel's t₀ and corrects it by the
  // remainder; when the correction exceeds 2^-30·|t₀| it divides N by D for t₀ instead. Here the
  // fast object ray cancels (world coordinates near 10⁶, an object of size 10⁻³: its object-space
  // error is about 10⁻⁷), so the fast t is off by far more than 2^-30 and that branch runs; the t
  // returned must still be the correctly rounded one. Counted: the hits whose fast t was off by
  // more than 2^-30 relative (the branch's coverage; measured 80, 75 and 85 of 100). The branch
  // is a safeguard: at these offsets the remainder form alone would also round correctly (its
  // error is u times the correction), so this test shows the branch sound, not needed.
  const cases::Evaluator accurate = cases::evaluator("accurate");
  const Transform m = Transform::translate({1e6, -2e6 / 3, 1e6 / 7}) * Transform::rotate_z(0.4) *
                      Transform::rotate_y(1.1) * Transform::rotate_x(-0.6) * Transform::scale({1e-3, 2e-3, 1e-3});
  for (const std::string shape : {"plane", "disk", "box"}) {
    long far_off = 0, hits = 0;
    for (const cases::Case& benign : cases::suite_cases("benign", shape, 200, 20261218)) {
      const cases::Case c = placed(benign, m);
      CAPTURE(shape, c.id.dump(), c.ray.origin.transpose(), c.ray.direction.transpose());
      const auto [hit, exact_t] = require_faithful(accurate, c);
      if (!hit || !(shape != "box" || (hit->object_point.array().abs() == 1).any())) continue;
      ++hits;
      REQUIRE(hit->t == exact_t);
      const std::optional<Hit> fast = cases::evaluator("fast")(c);
      if (fast && std::abs(fast->t - exact_t) > 0x1p-30 * std::abs(exact_t)) ++far_off;
    }
    CHECK(hits >= 50);     // coverage only
    CHECK(far_off >= 10);  // coverage only: the division branch ran
  }
}

TEST_CASE("Accurate, small objects far from the world origin: Newton steps from a fast t that cancelled",
          "[accurate][reference]") {
  // Objects of size 10^-3.5 to 10⁻² placed 10⁴ to 10⁹ from the world origin, under affine
  // transforms (every fourth a similarity), the ray's origin 3 to 500 sizes away (the near
  // path): the fast object ray cancels, so its t is off by up to about 10⁻⁵ and the refined
  // point's lo part (the pair is not renormalised, detail::object_point_pair) by up to that
  // much of the object. Three
  // things are needed, and each, removed, fails here (measured before the similarities were
  // added, which then failed too, at 6 ulps, until world_sphere_hit took the same steps): up
  // to k_newton_steps steps while the last exceeds 2^-32 of t (with two, 41 ulps on a sphere and
  // 36 on a cylinder whose fast t was off by 2·10⁻⁶); the residual's lo² terms (without, a
  // sphere normal past its bound); a second step from the renormalised point where lo moves
  // the slope by more than 2^-26 (without, 5–7 ulps and eleven normals past their bound).
  // Coverage: the hits whose fast t is more than 2^-40 off.
  const cases::Evaluator accurate = cases::evaluator("accurate"), fast = cases::evaluator("fast");
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> unit(-1, 1), fraction(0, 1);
  for (const std::string& shape : cases::shape_names()) {
    const cases::AnyShape object = cases::suite_cases("benign", shape, 1, 1).front().shape;
    long hits = 0, far_off = 0;
    for (int i = 0; i < 2000; ++i) {
      const double offset = std::pow(10.0, 4 + 5 * fraction(rng));
      const Eigen::Vector3d c(unit(rng) * offset, unit(rng) * offset, unit(rng) * offset);
      Eigen::Vector3d scale(std::pow(10.0, -3.5 + 1.5 * fraction(rng)), std::pow(10.0, -3.5 + 1.5 * fraction(rng)),
                            std::pow(10.0, -3.5 + 1.5 * fraction(rng)));
      if (i % 4 == 0) scale.setConstant(scale.x());  // a similarity (the sphere's world quadric)
      const Transform m = Transform::translate(c) * Transform::rotate_z(3 * unit(rng)) *
                          Transform::rotate_y(3 * unit(rng)) * Transform::rotate_x(3 * unit(rng)) *
                          Transform::scale(scale);
      const double size = scale.maxCoeff(), distance = size * (3 + 497 * fraction(rng));
      const Eigen::Vector3d origin = c + distance * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      const Eigen::Vector3d aim = c + 0.8 * size * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      const cases::Case k{i, object, m, Ray{origin, aim - origin}};
      CAPTURE(shape, i, m.world_from_object(), k.ray.origin.transpose(), k.ray.direction.transpose());
      const auto [hit, exact_t] = require_faithful(accurate, k);
      if (!hit) continue;
      ++hits;
      const std::optional<Hit> f_hit = fast(k);
      if (f_hit && std::abs(f_hit->t - exact_t) > 0x1p-40 * std::abs(exact_t)) ++far_off;
    }
    CAPTURE(shape, hits, far_off);
    CHECK(hits >= 400);     // coverage only: measured 583 (the disk) to 1997 (the plane)
    CHECK(far_off >= 400);  // coverage only: measured 547 to 1914
  }
}

TEST_CASE("Accurate, grazing rays whose fast t lies between two nearly equal roots: no worse than fast",
          "[accurate][reference]") {
  // Outside the mode's promise, but it must not make things worse. Three grazing cases, as
  // `rayform generate grazing --cases 7000 --seed 5` writes them (written out here, so that the
  // test keeps its cases should the generator change). The fast s0 sits near the vertex of the
  // line's quadratic: Newton's first step overshot by up to 10% of t and its second came half
  // of the way back, leaving t 1.5·10¹⁴ to 3.6·10¹⁴ ulps off where the fast t is 2.2·10⁷ to
  // 4.5·10⁷ ulps off (refined_hit now answers fast there: a second step against the first by
  // more than 0.45 of it). The exact t is the reference's.
  for (const char* line : {
           R"({"id":"grazing-cylinder-7","shape":"cylinder","transform":[{"scale":[0.4064418315941571,1.3000539364413144,3.4788676518874198]},{"rotate_x":130.15682864228836},{"rotate_y":-87.7139842557585},{"rotate_z":-69.03808521629041},{"translate":[-5.952944831419852,-8.034232702968746,-3.909656190252817]}],"ray":{"origin":[-3.2724870899003102,-12.618940012191542,-2.6011867311011736],"direction":[-1.5108141112070912,0.8439559291701824,-0.3338602697550363],"t_min":0.0}})",
           R"({"id":"grazing-sphere-448","shape":"sphere","transform":[{"scale":[5.649343044952864,2.0537503299096707,0.291059212603574]},{"rotate_x":-89.53516990683804},{"rotate_y":120.7453359029866},{"rotate_z":85.74151459833053},{"translate":[0.46466604081512486,-2.559443218963322,7.051615546966389]}],"ray":{"origin":[0.33190249497432445,-1.8503688988388922,-9.407959334659171],"direction":[-0.038718870701856506,-0.35622334211411594,2.3298486800992833],"t_min":0.0}})",
           R"({"id":"grazing-cylinder-986","shape":"cylinder","transform":[{"scale":[0.39480861267281275,4.2386509447572225,3.884661166156072]},{"rotate_x":136.87917761278362},{"rotate_y":87.71710249879595},{"rotate_z":97.50435408595024},{"translate":[3.3471671213731966,0.09377508977122417,5.2032010272900955]}],"ray":{"origin":[0.9354234940990946,-1.3789808963593708,3.158872967555514],"direction":[1.3236185346226097,1.585063602398351,0.6340093737891617],"t_min":0.0}})",
       }) {
    const HitTs t = hit_ts(line);
    CAPTURE(t.id, t.accurate, t.fast, t.exact);
    REQUIRE(ulp_distance(t.accurate, t.exact) <= ulp_distance(t.fast, t.exact));
  }
}

TEST_CASE("Accurate, rays from a sphere's surface: Newton steps from a fast t that is mostly rounding",
          "[accurate][reference]") {
  // Outside the mode's promise (rays starting on the surface), but the steps must not be
  // refused there: the fast t of about 10⁻¹⁶ is rounding noise of a root the exact line has at
  // 3·10⁻¹⁷ to 3·10⁻¹⁵, and the steps to it move the object point by 10⁻¹⁶ of the unit
  // sphere. Measured against |s0| alone, refined_hit's basin test took them for a jump out of
  // the root's basin and answered fast, t 4·10¹⁴ to 10¹⁶ ulps off. Three cases of `rayform
  // generate surface --shape sphere --cases 1000 --seed 1`, written out; the exact t is the
  // reference's. The mode promises no error bound on these rays, so the threshold is not one:
  // it tells the two outcomes apart. Steps taken leave t 3, 0 and 17 ulps off (measured; about
  // 2^-48 of t at most), steps refused leave the fast t, off by 0.5 to 5 times t (asserted
  // above it), and 2^-32 of t, the steps' own stopping scale, lies far between the two.
  for (const char* line : {
           R"({"id":"surface-sphere-0","shape":"sphere","transform":[{"scale":[0.7987848286193748,0.18741919696793544,0.18524789768721597]},{"rotate_x":148.08889724802367},{"rotate_y":-53.67667903814895},{"rotate_z":-172.43127776997827},{"translate":[1.3969429740419326,-8.511499198576665,-0.5849573501953529]}],"ray":{"origin":[1.3979532433963404,-8.377896148230011,-0.8155147925343085],"direction":[0.32140256931792943,-0.12144997724799231,-0.48112543822763915],"t_min":0.0}})",
           R"({"id":"surface-sphere-8","shape":"sphere","transform":[{"scale":[2.7920443578906413,2.0722465582324237,5.830135267377182]},{"rotate_x":4.755437084239304},{"rotate_y":-162.84287501106135},{"rotate_z":-46.905999292854204},{"translate":[-2.10552046385593,-2.6794506440703234,2.283674748428119]}],"ray":{"origin":[-3.402748056860741,-1.7051356763284686,-3.287386541190112],"direction":[1.556237190480267,-1.1278443880951827,4.896995266572436],"t_min":0.0}})",
           R"({"id":"surface-sphere-996","shape":"sphere","transform":[{"scale":[0.9308131685855939,0.1069592971002557,0.6163797021143566]},{"rotate_x":88.24511603529311},{"rotate_y":112.58278719244242},{"rotate_z":55.43057746783276},{"translate":[-3.7663217555018393,-5.363497318617768,-9.149023896568385]}],"ray":{"origin":[-3.218758476219019,-5.485874633234326,-8.74839359905888],"direction":[-0.28378828738562517,0.0001444318038580539,-0.3696967224881983],"t_min":0.0}})",
       }) {
    const HitTs t = hit_ts(line);
    CAPTURE(t.id, t.accurate, t.fast, t.exact);
    REQUIRE(t.exact < 1e-14);  // the near root, the one the fast kernel rounded
    REQUIRE(std::abs(t.fast - t.exact) > 0.5 * t.exact);  // refused steps leave this error
    REQUIRE(std::abs(t.accurate - t.exact) <= 0x1p-32 * t.exact);
  }
}

namespace {

/// R·diag(s) + c for the rotation Rz(z)·Ry(y)·Rx(x) (radians), given as a matrix (so that the
/// inverse is from_matrix's adjugate) or composed from the builders (their closed forms).
Transform rotated_scale(const Eigen::Vector3d& s, double x, double y, double z, const Eigen::Vector3d& c,
                        bool as_matrix) {
  const Transform built = Transform::translate(c) * Transform::rotate_z(z) * Transform::rotate_y(y) *
                          Transform::rotate_x(x) * Transform::scale(s);
  return as_matrix ? Transform::from_matrix(built.world_from_object()) : built;
}

}  // namespace

TEST_CASE("Accurate, the affine normal's inverse transpose from A alone: within 5u per column whatever κ",
          "[accurate]") {
  // detail::inverse_transpose: N = A·G⁻¹ to first order in E (G = AᵀA = D(I + E)D), each column
  // within 5u/|a_j| of the exact A⁻ᵀ's (the derivation is in its comment). The exact A⁻ᵀ here
  // is the double A's, inverted in 100-digit arithmetic; 5u/|a_j| is the derived bound, plus
  // the dropped E² term (below 2^-77/|a_j|). Rotated scales from 1.5 to 10¹², as matrices and
  // from the builders, and one whose columns are orthogonal only to 10⁻¹³; a shear, columns
  // orthogonal to 10⁻¹¹ only (above 2^-40) and the non-affine kinds get none.
  using Big = boost::multiprecision::cpp_bin_float_100;
  const double u = unit_roundoff<double>;
  std::vector<Transform> usable;
  for (const bool as_matrix : {false, true}) {
    usable.push_back(rotated_scale({1, 1.5, 1}, 0.3, -1.2, 2.9, {1, 2, 3}, as_matrix));
    usable.push_back(rotated_scale({0.3, 4.0, 1.0 / 3}, 1.3, -2.1, 0.7, {3.25, -7.5, 1e3 / 3}, as_matrix));
    usable.push_back(rotated_scale({1e6, 1, 1e-6}, 2.2, 0.4, -1.7, {-2.4, 0.1, -0.5}, as_matrix));
    usable.push_back(rotated_scale({3, 1e-5, 7e5}, -0.9, 1.9, 0.2, {5, -5, 5}, as_matrix));
  }
  Eigen::Matrix4d nearly = rotated_scale({2, 3, 0.5}, 0.5, 0.6, 0.7, {0, 0, 0}, false).world_from_object();
  Eigen::Matrix4d skewed = nearly;
  nearly.col(0) += 1e-13 * nearly.col(1);  // columns 0 and 1 now at cos 1.5·10⁻¹³
  skewed.col(0) += 1e-11 * skewed.col(1);
  usable.push_back(Transform::from_matrix(nearly));
  for (const Transform& m : usable) {
    CAPTURE(m.world_from_object());
    REQUIRE(m.kind() == TransformKind::affine);
    const detail::InverseTranspose it = detail::inverse_transpose(m);
    REQUIRE(it.usable);
    Eigen::Matrix<Big, 3, 3> a;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a(i, j) = m.world_from_object()(i, j);
    }
    const Eigen::Matrix<Big, 3, 3> exact = a.inverse().transpose();
    for (int j = 0; j < 3; ++j) {
      Big error = 0;
      for (int k = 0; k < 3; ++k) error += (Big(it.n(k, j)) - exact(k, j)) * (Big(it.n(k, j)) - exact(k, j));
      // The column's error in units of u/|a_j|.
      const double scaled = static_cast<double>(sqrt(error)) * m.world_from_object().col(j).head<3>().norm() / u;
      CAPTURE(j);
      REQUIRE(scaled <= 5 + 0x1p-77 / u);
    }
  }
  const Transform shear = Transform::scale({1, 2, 3}) * Transform::rotate_z(0.5) * Transform::scale({1, 5, 1});
  for (const Transform& m : {shear, Transform::from_matrix(skewed), Transform::rotate_x(0.5),
                             Transform::scale({2, 2, 2}), Transform::translate({1, 2, 3})}) {
    CAPTURE(m.world_from_object());
    REQUIRE_FALSE(detail::inverse_transpose(m).usable);
  }
}

TEST_CASE("Accurate, ill-conditioned rotated scales (κ to 10¹²): the ray refined before deciding, t faithful",
          "[accurate][reference]") {
  // Past κ∞ = 2^20 (k_refined_ray_condition) the fast object ray is too far off for two Newton
  // steps from its t: with the fast kernel deciding, these rays' t was off by up to 10¹¹ ulps
  // (R·diag(10⁶, 1, 10⁻⁶)). The benign family's object-space rays, placed by rotated scales with
  // κ from 10⁹ to 10¹², given as matrices and from the builders; prepared and unprepared
  // instances must agree bit for bit. Coverage: the hits whose fast t is more than 2^-30 off
  // (measured 94 of the box's 300 hits to 296 of the mesh's, GCC 12), where the near path's
  // two Newton steps would have started too far away.
  const cases::Evaluator accurate = cases::evaluator("accurate"), fast = cases::evaluator("fast");
  std::vector<Transform> transforms;
  for (const bool as_matrix : {false, true}) {
    transforms.push_back(rotated_scale({1e6, 1, 1e-6}, 2.2, 0.4, -1.7, {-2.4, 0.1, -0.5}, as_matrix));
    transforms.push_back(rotated_scale({3, 1e-5, 7e5}, -0.9, 1.9, 0.2, {5, -5, 5}, as_matrix));
    transforms.push_back(rotated_scale({1, 1, 1e-9}, 0.8, -0.3, 1.1, {0.5, 0.25, 1}, as_matrix));
  }
  for (const std::string& shape : cases::shape_names()) {
    long hits = 0, far_off = 0;
    for (const Transform& m : transforms) {
      REQUIRE(detail::ill_conditioned(m));
      for (const cases::Case& benign : cases::suite_cases("benign", shape, 100, 20261221)) {
        const cases::Case c = placed(benign, m);
        CAPTURE(shape, c.id.dump(), m.world_from_object(), c.ray.origin.transpose(), c.ray.direction.transpose());
        const auto [hit, exact_t] = require_faithful(accurate, c);
        std::visit(
            [&](const auto& s) {
              const Instance instance{s, m};
              REQUIRE(identical(intersect_accurate(prepare_accurate(instance), c.ray),
                                intersect_accurate(instance, c.ray)));
            },
            c.shape);
        if (!hit) continue;
        ++hits;
        const std::optional<Hit> f_hit = fast(c);
        if (f_hit && std::abs(f_hit->t - exact_t) > 0x1p-30 * std::abs(exact_t)) ++far_off;
      }
    }
    CHECK(hits >= 250);    // coverage only: half of the 6 × 100 rays hit
    CHECK(far_off >= 50);  // coverage only
  }
}
