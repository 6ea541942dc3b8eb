// The certified mode against the exact reference: decisions equal, enclosures hold, on every
// primitive and every suite family, grazing and surface rays included.
#include <catch2/catch.hpp>
#include <random>

#include "check.hpp"
#include "rayform/certified.hpp"
#include "suites.hpp"

using namespace rayform;

namespace {

CertifiedAnswer certified(const cases::Case& c) {
  return std::visit([&](const auto& shape) { return intersect_certified(Instance{shape, c.transform}, c.ray); }, c.shape);
}

/// How a static filter did on a shape's suites.
struct FilterCounts {
  long decided = 0, hits = 0, misses = 0, benign = 0, benign_decided = 0;
};

/// Runs a shape's static filter alone (`detail::static_filter`) on one case and requires what
/// it decides to be right: hit/miss as the reference's, the enclosure [t − E, t + E] around
/// the exact t, and a decided hit the fast kernel's own (t and object point).
template <class Shape>
void check_filter_case(const cases::Case& c, bool benign, FilterCounts& n) {
  const Transform& m = c.transform;
  const ObjectRayBound bound = object_ray_bound(m);
  if (!bound.valid) return;
  const Ray object_ray = to_object_space(m, c.ray);
  const detail::ObjectRayRadii r = detail::radii(c.ray, bound);
  const Shape& shape = std::get<Shape>(c.shape);
  // The sphere's filter as the certified query runs it, on its instance's constants, and the
  // cylinder's on its instance's relative radii under linear transforms (the world ray's
  // radii under the others).
  detail::StaticFilter f;
  if constexpr (std::is_same_v<Shape, Sphere>) {
    f = detail::sphere_static_filter(object_ray, certify(Instance{shape, m}).filter);
  } else if constexpr (std::is_same_v<Shape, Cylinder>) {
    f = detail::cylinder_static_filter(object_ray, r.origin, r.direction, r.origin, certify(Instance{shape, m}).filter);
  } else {
    f = detail::static_filter(shape, object_ray, r.origin, r.direction);
  }
  if (benign) ++n.benign;
  if (f.outcome == detail::StaticFilter::Outcome::undecided) return;
  ++n.decided;
  if (benign) ++n.benign_decided;
  const auto exact = cases::exact_answer(c);
  CAPTURE(Shape::name, c.id, f.t, f.error);
  REQUIRE((f.outcome == detail::StaticFilter::Outcome::hit) == exact.hit.has_value());
  if (!exact.hit) {
    ++n.misses;
    return;
  }
  ++n.hits;
  // The enclosure the certified query returns for this hit.
  const detail::Enclosure enclosed = detail::filter_enclosure<Shape>(f);
  REQUIRE(enclosed.lo <= exact.hit->t_floor);
  REQUIRE(enclosed.hi >= exact.hit->t_ceil);
  const std::optional<Hit> fast = intersect(Instance{shape, m}, c.ray);
  REQUIRE(fast.has_value());
  REQUIRE(fast->t == f.t);
  REQUIRE(fast->object_point == f.point);
  REQUIRE(fast->normal == normal_to_world(m, f.normal));  // the same part (the mesh: face)
}

/// check_filter_case on `count` cases of every family of `Shape`. Returns the counts, for each
/// test's coverage checks.
template <class Shape>
FilterCounts check_static_filter(std::size_t count, std::uint64_t seed) {
  FilterCounts n;
  for (const std::string& family : cases::suite_names()) {
    for (const cases::Case& c : cases::suite_cases(family, Shape::name, count, seed)) {
      CAPTURE(family);
      check_filter_case<Shape>(c, family == "benign", n);
    }
  }
  return n;
}

/// An answer decided by one of the certified query's own paths, checked against the reference:
/// the same hit or miss, an enclosure that holds, and a hit that is the fast kernel's (t,
/// object point, normal). Returns whether it is a hit.
template <class Shape>
bool check_decided_answer(const cases::Case& c, const CertifiedAnswer& a) {
  const auto exact = cases::exact_answer(c);
  REQUIRE(a.hit.has_value() == exact.hit.has_value());
  if (!exact.hit) return false;
  REQUIRE(a.t_lo <= exact.hit->t_floor);
  REQUIRE(a.t_hi >= exact.hit->t_ceil);
  const std::optional<Hit> fast = intersect(Instance{std::get<Shape>(c.shape), c.transform}, c.ray);
  REQUIRE(fast.has_value());
  REQUIRE(fast->t == a.hit->t);
  REQUIRE(fast->object_point == a.hit->object_point);
  REQUIRE(fast->normal == a.hit->normal);
  return true;
}

/// Calls check(o, v) with exact object rays (rationals) within r_o of õ and r_v of ṽ in each
/// component: the 64 corners of that box, then 8 points drawn inside it (each a double
/// multiple of the radius, exact in rationals). The filters' bounds must hold for all of them.
template <class Check>
void for_exact_rays_within(const Eigen::Vector3d& o, const Eigen::Vector3d& v, double ro, double rv,
                           std::mt19937_64& random, const Check& check) {
  std::uniform_real_distribution<double> unit(-1, 1);
  exact::Rational eo[3], ev[3];
  for (int corner = 0; corner < 64; ++corner) {
    for (int k = 0; k < 3; ++k) {
      eo[k] = exact::rational(o[k]) + ((corner >> k) & 1 ? 1 : -1) * exact::rational(ro);
      ev[k] = exact::rational(v[k]) + ((corner >> (k + 3)) & 1 ? 1 : -1) * exact::rational(rv);
    }
    check(eo, ev);
  }
  for (int inside = 0; inside < 8; ++inside) {
    for (int k = 0; k < 3; ++k) {
      const double po = unit(random), pv = unit(random);
      eo[k] = exact::rational(o[k]) + exact::rational(po) * exact::rational(ro);
      ev[k] = exact::rational(v[k]) + exact::rational(pv) * exact::rational(rv);
    }
    check(eo, ev);
  }
}

/// Requires every component of the kernel's object ray r to be within ro (origin) and rv
/// (direction) of the exact object ray e.
void require_within(const Ray& r, const exact::ExactRay& e, const exact::Rational& ro, const exact::Rational& rv) {
  for (int i = 0; i < 3; ++i) {
    const exact::Rational d_o = exact::rational(r.origin[i]) - e.o[i], dv = exact::rational(r.direction[i]) - e.v[i];
    REQUIRE(d_o <= ro);
    REQUIRE(-d_o <= ro);
    REQUIRE(dv <= rv);
    REQUIRE(-dv <= rv);
  }
}

/// The double ray r itself, as an exact ray.
exact::ExactRay exact_copy(const Ray& r) {
  exact::ExactRay e;
  for (int i = 0; i < 3; ++i) {
    e.o[i] = exact::rational(r.origin[i]);
    e.v[i] = exact::rational(r.direction[i]);
  }
  return e;
}

/// Requires a filter's decision f (a hit or a miss) to be the exact answer e: the same hit or
/// miss, and for a hit the enclosure the certified query returns (filter_enclosure) around
/// the exact t.
template <class Shape>
void require_decided_as(const detail::StaticFilter& f, const exact::ExactAnswer& e) {
  const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
  REQUIRE(e.hit == hit);
  if (!hit) return;
  const detail::Enclosure enclosed = detail::filter_enclosure<Shape>(f);
  REQUIRE(enclosed.lo <= e.t_lo);
  REQUIRE(enclosed.hi >= e.t_hi);
}

/// The exact reference's part number for a cylinder hit with the filter's normal: the side (0)
/// or the cap of the normal's z (6 top, 5 bottom; certified_exact.hpp's face_part).
int cylinder_part(const detail::StaticFilter& f) { return f.normal.z() == 0 ? 0 : f.normal.z() > 0 ? 6 : 5; }

/// The exact reference's part number for a cone hit the brackets decide: the side (0) or the
/// base (5, certified_exact.hpp's face_part(2, −1)); they never decide the apex.
int cone_part(const detail::StaticFilter& f) { return f.normal == Eigen::Vector3d(0, 0, -1) ? 5 : 0; }

/// Requires a bracket filter's decision f (a hit or a miss) on r to be the exact answer, with
/// the part `part(f)` for a hit, for every exact ray its path stands for: path 0 (the identity)
/// r itself; path 1 (a translation) every origin within u·|õ_i| of õ in each component, at the
/// eight corners of that box and four points drawn inside it, the direction exact; path 2 (a
/// linear transform) every ray within the radii k gives r (for_exact_rays_within).
template <class Shape, class Part>
void require_bracket_decision(const Shape& shape, int path, const Ray& r, const detail::RelativeRadii& k,
                              const detail::StaticFilter& f, std::mt19937_64& random, const Part& part) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const auto check_ray = [&](const exact::ExactRay& exact_ray) {
    const exact::ExactAnswer e = exact::answer(shape, exact_ray, r);
    require_decided_as<Shape>(f, e);
    if (f.outcome == detail::StaticFilter::Outcome::hit) REQUIRE(e.part == part(f));  // the part entered through
  };
  if (path == 0) {
    check_ray(exact_copy(r));
  } else if (path == 1) {
    exact::ExactRay moved = exact_copy(r);
    for (int point = 0; point < 12; ++point) {
      for (int j = 0; j < 3; ++j) {
        const double side = point < 8 ? ((point >> j) & 1 ? 1.0 : -1.0) : unit(random);
        moved.o[j] = exact::rational(r.origin[j]) +
                     exact::rational(side) * exact::rational(std::abs(r.origin[j])) * exact::rational(0x1p-53);
      }
      check_ray(moved);
    }
  } else {
    const auto check = [&](const exact::Rational (&eo)[3], const exact::Rational (&ev)[3]) {
      exact::ExactRay exact_ray;
      for (int j = 0; j < 3; ++j) {
        exact_ray.o[j] = eo[j];
        exact_ray.v[j] = ev[j];
      }
      check_ray(exact_ray);
    };
    for_exact_rays_within(r.origin, r.direction, k.origin_radius(r.origin), k.direction_radius(r.direction), random,
                          check);
  }
}

struct HitCounts {
  long hits = 0, misses = 0;
};

/// `count` rays from points drawn 3·10⁸ around the prepared instance's shape toward points of
/// its bounding cube scaled by `reach` (in world space): `filter(object_ray)` must leave each
/// undecided, and the certified query must answer it as the exact reference does, with an
/// enclosure that holds. Returns the hits and misses.
template <class Shape, class Filter>
HitCounts check_undecided_filter(const CertifiedInstance<Shape>& prepared, int count, double reach,
                                 std::mt19937_64& random, const Filter& filter) {
  const Transform& m = prepared.instance.world_from_object;
  std::uniform_real_distribution<double> unit(-1, 1);
  HitCounts n;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d target_object(unit(random), unit(random), unit(random));
    const Eigen::Vector3d target = m.world_from_object().topLeftCorner<3, 3>() * (reach * target_object) +
                                   m.world_from_object().topRightCorner<3, 1>();
    const Eigen::Vector3d origin = target + 3e8 * Eigen::Vector3d(unit(random), unit(random), unit(random));
    const Ray ray{origin, target - origin};
    CHECK(filter(to_object_space(m, ray)).outcome == detail::StaticFilter::Outcome::undecided);
    const CertifiedAnswer a = intersect_certified(prepared, ray);
    const auto exact = cases::exact_answer(cases::Case{nlohmann::json(i), prepared.instance.shape, m, ray});
    CAPTURE(Shape::name, i, origin.transpose(), target.transpose());
    REQUIRE(a.hit.has_value() == exact.hit.has_value());
    if (!exact.hit) {
      ++n.misses;
      continue;
    }
    ++n.hits;
    REQUIRE(a.t_lo <= exact.hit->t_floor);
    REQUIRE(a.t_hi >= exact.hit->t_ceil);
  }
  return n;
}

}  // namespace

TEST_CASE("Certified, exact decisions and enclosures that hold on every family of every primitive",
          "[certified][reference]") {
  const std::uint64_t seed = 20261215;
  for (const std::string& family : cases::suite_names()) {
    for (const std::string& shape : cases::shape_names()) {
      const auto suite = cases::suite_cases(family, shape, 150, seed);
      for (std::size_t i = 0; i < suite.size(); ++i) {
        const cases::Case& c = suite[i];
        CAPTURE(family, shape, seed, i, c.transform.world_from_object(), c.ray.origin.transpose(),
                c.ray.direction.transpose());
        const auto exact = cases::exact_answer(c);
        const CertifiedAnswer answer = certified(c);
        REQUIRE(answer.hit.has_value() == exact.hit.has_value());
        if (!exact.hit) continue;
        // The enclosure holds exactly: a double ≤ t is ≤ its floor, a double ≥ t ≥ its ceiling.
        CAPTURE(answer.t_lo, answer.t_hi, exact.hit->t_floor, exact.hit->t_ceil, answer.exact_fallback);
        REQUIRE(answer.t_lo <= exact.hit->t_floor);
        REQUIRE(answer.t_hi >= exact.hit->t_ceil);
        REQUIRE(answer.t_lo <= answer.hit->t);
        REQUIRE(answer.hit->t <= answer.t_hi);
        REQUIRE_FALSE(cases::compare(answer.hit, exact).wrong_root);
      }
    }
  }
}

TEST_CASE("Certified, the exact fallback is rare on benign cases", "[certified][reference]") {
  // The goal is at most one case in 10⁴; the suite's cases are decided with a margin, so the
  // ball filter should decide all of them.
  long fallbacks = 0;
  for (const cases::Case& c : cases::suite_cases("benign", "all", 10000, 20261216)) fallbacks += certified(c).exact_fallback;
  CHECK(fallbacks <= 1);
}

TEST_CASE("Certified, when the ball filter decides, the hit is the fast kernel's bit for bit", "[certified]") {
  // The balls' midpoints round exactly as the doubles do, so the filter costs no accuracy
  // relative to `fast` and changes no answer it decides.
  long decided = 0;
  for (const std::string& family : cases::suite_names()) {
    for (const cases::Case& c : cases::suite_cases(family, "all", 700, 20261217)) {
      const CertifiedAnswer answer = certified(c);
      if (answer.exact_fallback) continue;
      ++decided;
      const std::optional<Hit> fast =
          std::visit([&](const auto& shape) { return intersect(Instance{shape, c.transform}, c.ray); }, c.shape);
      CAPTURE(family, c.ray.origin.transpose(), c.ray.direction.transpose());
      REQUIRE(answer.hit.has_value() == fast.has_value());
      if (!fast) continue;
      REQUIRE(answer.hit->t == fast->t);
      REQUIRE(answer.hit->point == fast->point);
      REQUIRE(answer.hit->normal == fast->normal);
      REQUIRE(answer.hit->object_point == fast->object_point);
    }
  }
  CHECK(decided > 4000);
}

TEST_CASE("Certified, the error of the kernel's own inverse is inside the enclosure", "[certified][reference]") {
  // A transform whose stored inverse is off on purpose: composing from_matrix(M).inverse()
  // (forward X, inverse M) with from_matrix(M) (forward M, inverse X) stores fl(X·M) = I + F
  // as both the forward matrix and its inverse, though the exact inverse is about I − F. With
  // κ(M) ≈ 4·10⁶, |F| ≈ 10⁻¹⁰: about 10⁶ times the rounding of the fast kernel's products, so
  // only the a-posteriori term η ≥ ‖(I + F)⁻¹ − (I + F)‖∞ of object_ray_bound puts the exact
  // object ray inside the balls (the test fails without it).
  const Eigen::Matrix3d rotation = (Transform::rotate_z(0.7) * Transform::rotate_y(-1.1) * Transform::rotate_x(0.4))
                                       .world_from_object()
                                       .topLeftCorner<3, 3>();
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  matrix.topLeftCorner<3, 3>() = rotation * Eigen::Vector3d(2, 0.5, 1e-6).asDiagonal() * rotation.transpose();
  matrix.topRightCorner<3, 1>() = Eigen::Vector3d(0.25, -1.5, 2);
  const Transform ill = Transform::from_matrix(matrix);
  const Transform m = ill.inverse() * ill;
  REQUIRE(m.world_from_object() == m.object_from_world());
  REQUIRE((m.world_from_object() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() > 1e-12);
  std::mt19937_64 random(20261218);
  std::uniform_real_distribution<double> uniform(-1, 1);
  int hits = 0, decided = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d target = 0.5 * Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
    const Eigen::Vector3d origin = target + 1e3 * Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
    const cases::Case c{nullptr, i % 2 == 0 ? cases::AnyShape(Sphere{}) : cases::AnyShape(Box{}), m,
                        Ray{origin, target - origin}};
    const auto exact = cases::exact_answer(c);
    const CertifiedAnswer answer = certified(c);
    CAPTURE(i, answer.t_lo, answer.t_hi, answer.exact_fallback);
    REQUIRE(answer.hit.has_value() == exact.hit.has_value());
    if (!exact.hit) continue;
    ++hits;
    decided += !answer.exact_fallback;
    REQUIRE(answer.t_lo <= exact.hit->t_floor);
    REQUIRE(answer.t_hi >= exact.hit->t_ceil);
  }
  CHECK(hits > 300);
  CHECK(decided > 300);  // the filter decides them: the test is about its enclosures
}

TEST_CASE("Certified, the sphere's static filter: its decisions are the reference's and its enclosures hold",
          "[certified][reference]") {
  // Whatever it decides must be right, and it must decide nearly every benign case (else the
  // ball filter does the work and the mode is slow). The counts only check coverage.
  const FilterCounts n = check_static_filter<Sphere>(1500, 20261224);
  CHECK(n.decided > 6000);
  CHECK(n.benign_decided >= n.benign - 1);
}

TEST_CASE("Certified, reciprocal_bound is an upper bound on 1/|x| within a factor 2", "[certified]") {
  std::mt19937_64 random(20261225);
  std::uniform_int_distribution<int> exponent(-1021, 1022);
  std::uniform_real_distribution<double> mantissa(1, 2);
  for (int i = 0; i < 100000; ++i) {
    const double x = std::ldexp(mantissa(random), exponent(random)) * (i % 2 ? -1 : 1);
    const double r = detail::reciprocal_bound(x);
    CAPTURE(x, r);
    REQUIRE(r * std::abs(x) >= 1);  // r·|x| is exact: r is a power of two and no overflow
    REQUIRE(r * std::abs(x) < 2);
  }
  CHECK(std::isinf(detail::reciprocal_bound(0)));
  CHECK(std::isinf(detail::reciprocal_bound(0x1p-1060)));
  CHECK(std::isinf(detail::reciprocal_bound(std::numeric_limits<double>::quiet_NaN())));
  CHECK(detail::reciprocal_bound(0x1.8p1023) * 0x1.8p1023 >= 1);
}

TEST_CASE("Certified, a static filter's enclosure holds t − e and t + e rounded to nearest", "[certified]") {
  // detail::enclosure(t, e) must give lo ≤ t − e and hi ≥ t + e exactly, for every t and every
  // e ≥ 0 it is asked about: magnitudes from subnormal to near overflow, e from 0 (an exact t)
  // to far above u·|t|. Checked in rationals.
  std::mt19937_64 random(20261221);
  std::uniform_int_distribution<int> exponent(-1074, 1020);
  std::uniform_int_distribution<int> below(0, 60);
  std::uniform_real_distribution<double> mantissa(1, 2);
  long tight = 0;
  for (int i = 0; i < 200000; ++i) {
    const double t = std::ldexp(mantissa(random), exponent(random)) * (i % 2 ? -1 : 1);
    const double e = i % 7 == 0 ? 0.0 : std::ldexp(std::abs(t), -below(random));
    const detail::Enclosure enclosed = detail::enclosure(t, e);
    CAPTURE(t, e, enclosed.lo, enclosed.hi);
    const exact::Rational exact_t = exact::rational(t), exact_e = exact::rational(e);
    REQUIRE(exact::rational(enclosed.lo) <= exact_t - exact_e);
    REQUIRE(exact::rational(enclosed.hi) >= exact_t + exact_e);
    // And no wider than it needs: 2R plus half an ulp at each end, with R ≤ (1 + 2^-45)·(e +
    // u·|t| + 2^-1040)·(1 + 3u) and both ends at most 2|t| (half an ulp of each ≤ 2u·|t|), so
    // the width is at most 2·(1 + 2^-44)·e + 8u·|t| + 4·2^-1040 away from the subnormal range.
    if (std::abs(t) > 0x1p-1000) {
      REQUIRE(enclosed.hi - enclosed.lo <= 2 * (1 + 0x1p-44) * e + 8 * 0x1p-53 * std::abs(t) + 4 * 0x1p-1040);
      ++tight;
    }
  }
  // |t| > 2^-1000 for 2021 of the 2095 exponents drawn, about 193 000 of the 200 000: the width
  // check ran on them all.
  CHECK(tight > 190000);
}

TEST_CASE("Certified, exceeds decides b* > a* only when b − e_b > a + e_a exactly", "[certified]") {
  constexpr double k_infinity = detail::k_infinity;
  // Near ties drawn on purpose: b within a few ulps of a + e_a + e_b, at every magnitude, where
  // a test that drops a bound or compares the wrong way decides wrongly (exceeds needs no
  // safety factor: rounding is monotone, so fl(b − a) > fl(e_a + e_b) implies b − a > e_a + e_b).
  std::mt19937_64 random(20261222);
  // a's magnitude up to 2^20 either side of the bounds' (so that b − a rounds), the bounds
  // with full mantissas (so that their sum rounds).
  std::uniform_int_distribution<int> exponent(-1000, 980), shift(-20, 20), below(0, 60), nudge(-3, 3);
  std::uniform_real_distribution<double> mantissa(1, 2);
  long decided = 0;
  for (int i = 0; i < 200000; ++i) {
    const int scale = exponent(random);
    const double a = std::ldexp(mantissa(random), scale + shift(random)) * (i % 2 ? -1 : 1);
    const double e_a = std::ldexp(mantissa(random), scale - below(random)), e_b = std::ldexp(mantissa(random), scale);
    double b = a + (e_a + e_b);
    for (int k = nudge(random); k != 0; k += k > 0 ? -1 : 1) b = std::nextafter(b, k > 0 ? k_infinity : -k_infinity);
    if (!detail::exceeds(b, e_b, a, e_a)) continue;
    ++decided;
    CAPTURE(a, e_a, b, e_b);
    REQUIRE(exact::rational(b) - exact::rational(e_b) > exact::rational(a) + exact::rational(e_a));
  }
  // Nudges of +1 to +3 ulps, three in seven, put b above the line, so at least about 86 000 draws are
  // decided (91 205 with this seed, some unnudged ones too): fewer than 10 000 would mean the
  // test checks little.
  CHECK(decided > 10000);
  // No crossing on a side (±∞ with bound 0) compares as ±∞ does; ∞ − ∞ and NaN do not.
  CHECK(detail::exceeds(k_infinity, 0, 1, 1));
  CHECK(detail::exceeds(1, 1, -k_infinity, 0));
  CHECK_FALSE(detail::exceeds(k_infinity, 0, k_infinity, 0));
  CHECK_FALSE(detail::exceeds(1, 0, 0, k_infinity));
  CHECK_FALSE(detail::exceeds(std::numeric_limits<double>::quiet_NaN(), 0, 0, 0));
}

TEST_CASE("Certified, span_filter answers with a part only when the exact order of its candidates is known",
          "[certified]") {
  // Hand-made crossings with bounds, so that each case is decided or not by construction: the
  // kernel's own comparison picks an end's part (side or plane), and the answer stands only
  // when the two candidates' enclosures are apart. Rounding errors of real rays are far inside
  // their bounds, so the suites rarely reach a pair whose enclosures overlap while the filter
  // would decide; taking the kernel's part without its bounds' test passes them but fails here.
  using detail::BoundedCrossing, detail::SlabSpan, detail::SpanOutcome, detail::StaticFilter;
  const Eigen::Vector3d side_normal_value(1, 0, 0);
  const auto side_normal = [&](const Eigen::Vector3d&) { return side_normal_value; };
  const auto run = [&](BoundedCrossing side_in, BoundedCrossing side_out, BoundedCrossing plane_in,
                       BoundedCrossing plane_out, double t_min) {
    const Ray r{Eigen::Vector3d(0.5, 0, 3), Eigen::Vector3d(0, 0, -1), t_min};
    SlabSpan slab;
    slab.outcome = SpanOutcome::found;
    slab.in = plane_in;
    slab.out = plane_out;
    slab.in_height = 1;  // the ray goes down: it enters through z = 1
    return detail::span_filter(r, side_in, side_out, slab, true, side_normal);
  };
  const BoundedCrossing far_out{9, 0.01};
  // The side enters: the kernel's order (2 > 1.9), and their enclosures apart (0.1 > 0.02).
  StaticFilter f = run({2, 0.01}, {4, 0.01}, {1.9, 0.01}, far_out, 0);
  REQUIRE(f.outcome == StaticFilter::Outcome::hit);
  CHECK(f.t == 2);
  CHECK(f.error == 0.01);
  CHECK(f.normal == side_normal_value);
  // The same order, but within the bounds (0.005 < 0.02): either may be the exact entry.
  CHECK(run({2, 0.01}, {4, 0.01}, {1.995, 0.01}, far_out, 0).outcome == StaticFilter::Outcome::undecided);
  // The plane enters, apart and then within the bounds.
  f = run({1.9, 0.01}, {4, 0.01}, {2, 0.03}, far_out, 0);
  REQUIRE(f.outcome == StaticFilter::Outcome::hit);
  CHECK(f.t == 2);
  CHECK(f.error == 0.03);
  CHECK(f.normal == Eigen::Vector3d(0, 0, 1));
  CHECK(f.point == Eigen::Vector3d(0.5, 0, 1));
  CHECK(run({1.995, 0.01}, {4, 0.01}, {2, 0.01}, far_out, 0).outcome == StaticFilter::Outcome::undecided);
  // A ray from inside (t_min past the entry) answers with the exit: the side leaves first,
  // apart from the plane's exit and then within its bound.
  f = run({2, 0.01}, {4, 0.01}, {1.9, 0.01}, {5, 0.01}, 3);
  REQUIRE(f.outcome == StaticFilter::Outcome::hit);
  CHECK(f.t == 4);
  CHECK(f.normal == side_normal_value);
  CHECK(run({2, 0.01}, {4, 0.01}, {1.9, 0.01}, {4.005, 0.01}, 3).outcome == StaticFilter::Outcome::undecided);
  // The plane leaves first (z = −1, the other plane): its normal is −z.
  f = run({2, 0.01}, {5, 0.01}, {1.9, 0.01}, {4, 0.01}, 3);
  REQUIRE(f.outcome == StaticFilter::Outcome::hit);
  CHECK(f.t == 4);
  CHECK(f.normal == Eigen::Vector3d(0, 0, -1));
  // The entry past the exit by more than their bounds: a miss, whichever parts they are;
  // within their bounds: undecided.
  CHECK(run({6, 0.01}, {8, 0.01}, {1.9, 0.01}, {4, 0.01}, 0).outcome == StaticFilter::Outcome::miss);
  CHECK(run({4.01, 0.01}, {8, 0.01}, {1.9, 0.01}, {4, 0.01}, 0).outcome == StaticFilter::Outcome::undecided);
  // An entry whose part is not known still decides a miss, with the larger of its two bounds:
  // 6 − 4 > 0.02, but not > 2.51 when the plane's bound is 2.5.
  CHECK(run({6, 0.01}, {8, 0.01}, {5.995, 0.01}, {4, 0.01}, 0).outcome == StaticFilter::Outcome::miss);
  CHECK(run({6, 0.01}, {8, 0.01}, {5.995, 2.5}, {4, 0.01}, 0).outcome == StaticFilter::Outcome::undecided);
}

TEST_CASE("Certified, quotient_error and slab_bound hold for every object ray within the radii", "[certified]") {
  // quotient_error_divided and slab_bound are enclosure radii as well (the sphere's, the
  // cylinder's and the cone's filters bracket a hit by fl(t̃ − e) and fl(t̃ + e) without
  // enclosure()): those two doubles must hold every exact crossing, which is checked here too.
  // slab_bound's 4u·|t̃| cut to 2u passes the bound check below but fails this one (checked,
  // 2026-12-24); quotient_error_divided's 3u·|t̃| fails it only at 0 (its bound has a spare u).
  // (Its other use, the roots of a quadratic, takes bounds on c̃ and q̃ this test does not draw.)
  // The two bounds alone, against every exact quotient they stand for. The exact object ray is
  // any (o, v) with |o − õ| ≤ r_o and |v − ṽ| ≤ r_v, |ṽ| > 2r_v; a crossing (h − o)/v (h = ±1
  // for a slab, 0 for the plane) is monotone in o and, for each o, in v, so its extremes over
  // that rectangle are at its four corners, taken here in rationals. The radii are drawn from
  // 0 (an exact object ray: only the kernel's roundings) to 2^-2 of the values, so that r_o's
  // or r_v's term is the larger in some draws: a bound that drops either fails (checked, and
  // quotient_error without e_y). The rounding terms are each covered by the other's slack, so
  // dropping one alone does not fail here: the bound is then still a bound.
  std::mt19937_64 random(20261222);
  std::uniform_int_distribution<int> exponent(-30, 30), relative(2, 60);
  std::uniform_real_distribution<double> mantissa(1, 2);
  std::bernoulli_distribution exact_origin(0.2), exact_direction(0.2);
  const auto extreme = [](double height, double o, double ro, double v, double rv, double t) {
    exact::Rational worst = 0;
    for (const double ds : {-1, 1}) {
      for (const double dv : {-1, 1}) {
        const exact::Rational numerator = exact::rational(height) - exact::rational(o) - ds * exact::rational(ro);
        const exact::Rational crossing = numerator / (exact::rational(v) + dv * exact::rational(rv));
        worst = std::max(worst, exact::Rational(abs(crossing - exact::rational(t))));
      }
    }
    return worst;
  };
  // Whether fl(t − e) ≤ x* ≤ fl(t + e) for the crossing at every corner.
  const auto brackets = [](double height, double o, double ro, double v, double rv, double t, double e) {
    const exact::Rational lo = exact::rational(t - e), hi = exact::rational(t + e);
    for (const double ds : {-1, 1}) {
      for (const double dv : {-1, 1}) {
        const exact::Rational numerator = exact::rational(height) - exact::rational(o) - ds * exact::rational(ro);
        const exact::Rational crossing = numerator / (exact::rational(v) + dv * exact::rational(rv));
        if (crossing < lo || crossing > hi) return false;
      }
    }
    return true;
  };
  long near_the_line = 0;
  for (int i = 0; i < 20000; ++i) {
    const double o = std::ldexp(mantissa(random), exponent(random)) * (i % 2 ? -1 : 1);
    const double v = std::ldexp(mantissa(random), exponent(random)) * (i % 3 ? 1 : -1);
    const double ro = exact_origin(random) ? 0.0 : std::ldexp(std::max(std::abs(o), 1.0), -relative(random));
    const double rv = exact_direction(random) ? 0.0 : std::ldexp(std::abs(v), -relative(random));
    CAPTURE(o, v, ro, rv);
    // The plane's crossing −õ/ṽ, a quotient of exact doubles off by r_o and r_v.
    const double plane = -o / v;
    const double e_plane = detail::quotient_error(plane, ro, v, rv);
    const exact::Rational plane_worst = extreme(0, o, ro, v, rv, plane);
    REQUIRE(plane_worst <= exact::rational(e_plane));
    const double e_divided = detail::quotient_error_divided(plane, ro, v, rv);
    CAPTURE(e_divided);
    REQUIRE(brackets(0, o, ro, v, rv, plane, e_divided));
    // The slab's two crossings fl(fl(±1 − õ)/ṽ), their bounds from slab_bound's shared terms.
    const detail::SlabBound bound = detail::slab_bound(v, ro, rv);
    for (const double height : {-1.0, 1.0}) {
      const double numerator = height - o, t = numerator / v;
      const double e = bound(t);
      CAPTURE(height, t, e);
      const exact::Rational worst = extreme(height, o, ro, v, rv, t);
      REQUIRE(worst <= exact::rational(e));
      REQUIRE(brackets(height, o, ro, v, rv, t, e));
      if (worst * 8 > exact::rational(e)) ++near_the_line;
    }
  }
  // The bounds are within a factor 8 of the worst crossing in most draws (their R = 2·2^⌈·⌉/|ṽ|
  // is up to 4/|ṽ| where 1/(|ṽ| − r_v) is about 1/|ṽ|), so the test checks them where they are
  // tight, not only far above the line: 38 109 of the 40 000 slab crossings with this seed
  // (37 661 with the numerator's own term, before 2026-12-23). The slab bound's 4u·|t̃| carries
  // a margin: 2u (the numerator's rounding and the division's) suffices, the rest of the factor
  // |ṽ|/(|ṽ| − r_v) being u times the r_v term (slab_bound). Cut to 1u, the test fails; at 2u it
  // passes, as it should.
  CHECK(near_the_line > 20000);
}

TEST_CASE("Certified, the plane's and the disk's static filter: right decisions, enclosures that hold",
          "[certified][reference]") {
  for (const FilterCounts& n : {check_static_filter<Plane>(1000, 20261226),
                                check_static_filter<Disk>(1000, 20261226)}) {
    CHECK(n.decided > 4000);
    CHECK(n.benign_decided >= n.benign - 1);
  }
}

TEST_CASE("Certified, the disk's rim test carries the error of the object ray", "[certified][reference]") {
  // Rays aimed from 10² to 10⁵ away at points within 2⁻³⁰ to 2⁻⁵⁰ (relative) of the rim of a
  // rotated, scaled and moved disk. The fast kernel's object ray is then off by about
  // u·‖o‖·‖X‖, more than the rim test's own roundings, so the filter must widen its bound by
  // the object ray's radii (the input terms) to decide these rightly.
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> unit(-1, 1), degrees(0, 360);
  std::uniform_int_distribution<int> offset_exponent(30, 50);
  FilterCounts n;
  for (int i = 0; i < 20000; ++i) {
    // Every draw sequenced (cases::drawn_vector), in the order a GCC build made them.
    const Eigen::Vector3d scale = cases::drawn_vector([&] { return std::exp2(3 * unit(rng)); });
    const double about_x = degrees(rng), about_y = degrees(rng), about_z = degrees(rng);
    const Eigen::Vector3d centre = cases::drawn_vector([&] { return unit(rng); }) * 100;
    const Transform m = Transform::translate(centre) * Transform::rotate_z_degrees(about_z) *
                        Transform::rotate_y_degrees(about_y) * Transform::rotate_x_degrees(about_x) *
                        Transform::scale(scale);
    const double along_y = unit(rng);
    const Eigen::Vector2d along = Eigen::Vector2d(unit(rng), along_y).normalized();  // toward a rim point
    const int exponent = offset_exponent(rng);
    const Eigen::Vector2d rim = along * (1 + std::ldexp(unit(rng), -exponent));
    const Eigen::Vector4d target = m.world_from_object() * Eigen::Vector4d(rim.x(), rim.y(), 0, 1);
    const Eigen::Vector3d d = cases::drawn_vector([&] { return unit(rng); }).normalized();
    const double distance = std::exp2(6.6 + 10 * (unit(rng) + 1) / 2);
    const cases::Case c{nlohmann::json(i), Disk{}, m, Ray{target.head<3>() - distance * d, d}};
    CAPTURE(i, m.world_from_object(), c.ray.origin.transpose(), c.ray.direction.transpose());
    check_filter_case<Disk>(c, false, n);
  }
  // Coverage only: both outcomes reached among the decided cases.
  CHECK(n.hits > 100);
  CHECK(n.misses > 100);
}

TEST_CASE("Certified, the sphere's filter holds for every object ray within the radii", "[certified]") {
  // sphere_static_filter alone, on object lines passing 1 ± 2^-1 to 1 ± 2^-50 from the centre
  // (near tangency) or 0 to 0.9 from it, with origins 0 to 30 along the line from the point
  // nearest the centre (inside, near the surface, far), with radii r_o, r_v from 0 to 2^-10 of
  // the ray's size, over the whole line (t_min = −∞, t_max = ∞: the near root is the smaller
  // one). The filter's constants (sphere_filter_constants) take r_v as ρ_v·‖ṽ‖∞ and r_o as
  // ρ_o·‖õ‖∞ on half the rays (the relative form of a linear transform's bound), as σ_o on the
  // others. Every exact ray (o, v) with |o_i − õ_i| ≤ r_o, |v_i − ṽ_i| ≤ r_v
  // must get the decided answer, in rationals at the 64 corners of that box and 8 points drawn
  // inside it: a miss needs a − |o × v|² < 0, a hit ≥ 0 and the smaller root of f(t) = a·t² +
  // 2(o·v)·t + c inside the query's enclosure [lo, hi] = [fl(t̃ − R), fl(t̃ + R)] (lo ≤ t₁ iff
  // lo is left of the vertex with f(lo) ≥ 0; t₁ ≤ hi iff hi is right of it or f(hi) ≤ 0).
  // docs/accuracy.md lists which of the constants' terms it catches when dropped (checked by
  // breaking each).
  std::mt19937_64 random(20261224);
  std::uniform_real_distribution<double> unit(-1, 1), along(1.5, 30), near(0, 1.5), through(0, 0.9);
  std::uniform_int_distribution<int> graze_exponent(1, 50), relative(10, 55), scale(-20, 20);
  std::bernoulli_distribution exact_origin(0.2), exact_direction(0.2), grazing(0.6), above(0.5), far(0.6),
      relative_origin(0.5);
  long hits = 0, misses = 0;
  for (int i = 0; i < 6000; ++i) {
    const double dx = unit(random), dy = unit(random), dz = unit(random);
    const Eigen::Vector3d d = Eigen::Vector3d(dx, dy, dz).normalized();
    const double px = unit(random), py = unit(random), pz = unit(random);
    const Eigen::Vector3d n = (Eigen::Vector3d(px, py, pz) - Eigen::Vector3d(px, py, pz).dot(d) * d).normalized();
    const double h = grazing(random) ? 1 + (above(random) ? 1 : -1) * std::ldexp(1.0, -graze_exponent(random))
                                     : through(random);
    const double s = far(random) ? along(random) : near(random);
    const Eigen::Vector3d o = h * n - s * d;
    const Eigen::Vector3d v = std::ldexp(1.0, scale(random)) * d;
    const double ro = exact_origin(random) ? 0.0 : std::ldexp(o.cwiseAbs().maxCoeff(), -relative(random));
    const double rv = exact_direction(random) ? 0.0 : std::ldexp(v.cwiseAbs().maxCoeff(), -relative(random));
    const Ray ray{o, v, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    // r_o and r_v are powers of two times ‖õ‖∞ and ‖ṽ‖∞, so the relative forms are exact.
    const double rho_v = rv / v.cwiseAbs().maxCoeff();
    const detail::StaticFilter f =
        relative_origin(random)
            ? detail::sphere_static_filter(ray, detail::sphere_filter_constants(ro / o.cwiseAbs().maxCoeff(), 0, rho_v))
            : detail::sphere_static_filter(ray, detail::sphere_filter_constants(0, ro, rho_v));
    if (f.outcome == detail::StaticFilter::Outcome::undecided) continue;
    const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
    ++(hit ? hits : misses);
    CAPTURE(i, o.transpose(), v.transpose(), ro, rv, hit, f.t, f.error);
    // The enclosure the certified query returns, [fl(t̃ − R), fl(t̃ + R)].
    const detail::Enclosure enclosed = detail::filter_enclosure<Sphere>(f);
    const exact::Rational lo = exact::rational(enclosed.lo), hi = exact::rational(enclosed.hi);
    const auto check = [&](const exact::Rational (&eo)[3], const exact::Rational (&ev)[3]) {
      const exact::Rational a = ev[0] * ev[0] + ev[1] * ev[1] + ev[2] * ev[2];
      const exact::Rational ov = eo[0] * ev[0] + eo[1] * ev[1] + eo[2] * ev[2];
      const exact::Rational c = eo[0] * eo[0] + eo[1] * eo[1] + eo[2] * eo[2] - 1;
      const exact::Rational x = eo[1] * ev[2] - eo[2] * ev[1], y = eo[2] * ev[0] - eo[0] * ev[2],
                            z = eo[0] * ev[1] - eo[1] * ev[0];
      REQUIRE((a - (x * x + y * y + z * z) >= 0) == hit);
      if (!hit) return;
      const auto value = [&](const exact::Rational& t) { return (a * t + 2 * ov) * t + c; };
      const exact::Rational vertex = -ov / a;
      REQUIRE((lo <= vertex && value(lo) >= 0));
      REQUIRE((hi >= vertex || value(hi) <= 0));
    };
    for_exact_rays_within(o, v, ro, rv, random, check);
  }
  // 3187 hits and 791 misses decided with this seed: fewer than 500 of either would mean the
  // test checks little.
  CHECK(hits > 500);
  CHECK(misses > 500);
}

TEST_CASE("Certified, the relative form of the object-ray bound holds for the exact object ray",
          "[certified][reference]") {
  // detail::relative_ray_bound, which the sphere's filter constants are formed from: for the
  // rigid, similarity and affine transforms and the rays of every family's cases, the kernel's
  // object ray (õ, ṽ) must be within ρ_o·‖õ‖∞ + σ_o and ρ_v·‖ṽ‖∞ of the exact one
  // (exact::exact_object_ray, rationals) in every component. Fails with ‖A‖∞ dropped from
  // both ρ_o and ρ_v, or from ρ_v alone (checked), which no decision of the reference tests
  // caught (only the anisotropic test below noticed, by its constants no longer being ∞).
  long checked = 0;
  for (const std::string& family : cases::suite_names()) {
    for (const cases::Case& c : cases::suite_cases(family, "sphere", 400, 20261224)) {
      const Transform& m = c.transform;
      if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) continue;
      const ObjectRayBound bound = object_ray_bound(m);
      if (!bound.valid) continue;
      const std::optional<detail::RelativeRayBound> relative = detail::relative_ray_bound(m, bound);
      if (!relative) continue;
      const Ray r = to_object_space(m, c.ray);
      const exact::ExactRay e = exact::exact_object_ray(m, c.ray);
      const exact::Rational ro = exact::rational(relative->rho_o) * exact::rational(r.origin.cwiseAbs().maxCoeff()) +
                                 exact::rational(relative->sigma_o);
      const exact::Rational rv = exact::rational(relative->rho_v) * exact::rational(r.direction.cwiseAbs().maxCoeff());
      CAPTURE(family, c.id);
      require_within(r, e, ro, rv);
      ++checked;
    }
  }
  // Coverage: 3200 cases checked with this seed (the suites' spheres all have linear transforms).
  CAPTURE(checked);
  CHECK(checked > 1500);
}

TEST_CASE("Certified, the cylinder's relative radii hold for the exact object ray", "[certified][reference]") {
  // detail::RelativeRadii, the cylinder filter's radii under linear transforms: for the rays of
  // every family's cylinder cases, every component of the kernel's object ray (õ, ṽ) must be
  // within origin_radius(õ) = origin·(‖õ‖∞ + κ) + 2^-1070 and direction_radius(ṽ) of the exact
  // one (exact::exact_object_ray, rationals). Fails with κ dropped (checked: the translation's
  // rounding in σ_o is then missing for origins near the object's centre).
  long checked = 0;
  for (const std::string& family : cases::suite_names()) {
    for (const cases::Case& c : cases::suite_cases(family, "cylinder", 400, 20261225)) {
      const Transform& m = c.transform;
      const detail::RelativeRadii k = certify(Instance<Cylinder>{Cylinder{}, m}).filter;
      if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
        CHECK_FALSE(k.linear);  // their bounds are the filter's rounding terms
        continue;
      }
      REQUIRE(k.linear);
      if (!(k.origin < std::numeric_limits<double>::infinity())) continue;  // never decides
      const Ray r = to_object_space(m, c.ray);
      const exact::ExactRay e = exact::exact_object_ray(m, c.ray);
      const exact::Rational ro = exact::rational(k.origin_radius(r.origin));
      const exact::Rational rv = exact::rational(k.direction_radius(r.direction));
      CAPTURE(family, c.id);
      require_within(r, e, ro, rv);
      ++checked;
    }
  }
  // Coverage: 3200 cases checked with this seed.
  CAPTURE(checked);
  CHECK(checked > 1500);
}

TEST_CASE("Certified, a sphere, a cylinder and a cone too anisotropic for the relative constants: the balls and rationals decide",
          "[certified][reference]") {
  // Scales 10⁻⁸, 1 and 10⁸ (κ∞ = 10¹⁶) under a rotation: the bound's α·‖A‖∞ is far above 1/2,
  // so the sphere's filter constants and the cylinder's relative radii cannot be formed
  // (sphere_constants, relative_constants) and their filters must never decide, while the
  // query still answers every ray, right, through the balls and the rationals. The rays: from
  // points drawn around the shape toward points drawn in its bounding cube (×1.2 for the
  // sphere, on and near the ellipsoid).
  const Transform m = Transform::rotate_z(0.7) * Transform::rotate_x(0.3) * Transform::scale({1e-8, 1, 1e8});
  std::mt19937_64 random(20261224);
  const CertifiedInstance<Sphere> sphere = certify(Instance<Sphere>{Sphere{}, m});
  REQUIRE(sphere.bound.valid);
  CHECK_FALSE(sphere.filter.d_square < std::numeric_limits<double>::infinity());
  CHECK_FALSE(sphere.filter.b_dot < std::numeric_limits<double>::infinity());
  const HitCounts spheres = check_undecided_filter(sphere, 200, 1.2, random, [&](const Ray& object_ray) {
    return detail::sphere_static_filter(object_ray, sphere.filter);
  });
  // Coverage: both outcomes (109 hits and 91 misses with this seed).
  CAPTURE(spheres.hits, spheres.misses);
  CHECK(spheres.hits > 20);
  CHECK(spheres.misses > 20);
  const CertifiedInstance<Cylinder> cylinder = certify(Instance<Cylinder>{Cylinder{}, m});
  REQUIRE(cylinder.filter.linear);
  CHECK_FALSE(cylinder.filter.origin < std::numeric_limits<double>::infinity());
  const HitCounts cylinders = check_undecided_filter(cylinder, 50, 1.0, random, [&](const Ray& object_ray) {
    return detail::cylinder_static_filter(object_ray, 0, 0, 0, cylinder.filter);
  });
  // Coverage: hits, at least (all 50 hit with this seed).
  CAPTURE(cylinders.hits, cylinders.misses);
  CHECK(cylinders.hits > 10);
  // The cone's brackets take the same relative radii (relative_constants).
  const CertifiedInstance<Cone> cone = certify(Instance<Cone>{Cone{}, m});
  REQUIRE(cone.filter.linear);
  CHECK_FALSE(cone.filter.origin < std::numeric_limits<double>::infinity());
  const HitCounts cones = check_undecided_filter(cone, 50, 1.0, random, [&](const Ray& object_ray) {
    return detail::cone_bracket_filter<TransformKind::affine>(object_ray, cone.filter);
  });
  // Coverage: both outcomes (26 hits and 24 misses with this seed).
  CAPTURE(cones.hits, cones.misses);
  CHECK(cones.hits > 10);
  CHECK(cones.misses > 10);
}

TEST_CASE("Certified, the sphere's, the cylinder's and the cone's filters under translation: right for every origin within u·|õ_i|",
          "[certified][reference]") {
  // Under a translation the certified query gives the sphere's filter its translation
  // constants, the cylinder's no radii (r_o = r_v = 0, and its slab u·|õ_z|), and the cone's
  // no radii with `translated` (|õ_z|/2 in its 1-norm, and its slab u·|õ_z|): each must hold
  // for every exact origin within u·|õ_i| of the kernel's õ_i in each component, the direction
  // exact. On the object rays of every family's cases (grazing, starting on the surface, far,
  // scaled), each decision is checked against the exact answer (exact::answer, rationals) for
  // the origins at the eight corners of that box and four drawn inside it: the same hit or
  // miss, and the enclosure the query returns around the exact t. Fails with the cylinder's
  // slab given r_o = 0 instead, with the cone given r_o = 0 when it took the box's radius, and
  // with the cone's |õ_z|/2 left out of its 1-norm (checked: rays of the surface family, the
  // last one from the apex). The sphere's, the cylinder's and the cone's rounding terms' own
  // additions for the relative error (docs/accuracy.md) are not caught, being smaller than the
  // slack of the rounding bounds beside them on every ray tried.
  std::mt19937_64 random(20261224);
  std::uniform_real_distribution<double> unit(-1, 1);
  long hits = 0, misses = 0;
  const auto check = [&](const auto& shape, const Ray& r, const detail::StaticFilter& f) {
    if (f.outcome == detail::StaticFilter::Outcome::undecided) return;
    const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
    ++(hit ? hits : misses);
    // The enclosure the certified query returns for this hit.
    const detail::Enclosure enclosed = detail::filter_enclosure<std::decay_t<decltype(shape)>>(f);
    CAPTURE(r.origin.transpose(), r.direction.transpose(), r.t_min, r.t_max, hit, f.t, f.error);
    for (int point = 0; point < 12; ++point) {
      exact::ExactRay exact_ray;
      for (int k = 0; k < 3; ++k) {
        const double side = point < 8 ? ((point >> k) & 1 ? 1.0 : -1.0) : unit(random);
        exact_ray.o[k] = exact::rational(r.origin[k]) +
                         exact::rational(side) * exact::rational(std::abs(r.origin[k])) * exact::rational(0x1p-53);
        exact_ray.v[k] = exact::rational(r.direction[k]);
      }
      const exact::ExactAnswer e = exact::answer(shape, exact_ray, r);
      CAPTURE(point);
      REQUIRE(e.hit == hit);
      if (!hit) continue;
      REQUIRE(enclosed.lo <= e.t_lo);
      REQUIRE(enclosed.hi >= e.t_hi);
    }
  };
  for (const std::string& family : cases::suite_names()) {
    CAPTURE(family);
    for (const cases::Case& c : cases::suite_cases(family, "sphere", 300, 20261224)) {
      const Ray r = to_object_space(c.transform, c.ray);
      check(Sphere{}, r, detail::sphere_static_filter(r, detail::sphere_translation_constants()));
    }
    for (const cases::Case& c : cases::suite_cases(family, "cylinder", 300, 20261224)) {
      const Ray r = to_object_space(c.transform, c.ray);
      check(Cylinder{}, r, detail::cylinder_static_filter(r, 0, 0, 0x1p-53 * std::abs(r.origin.z())));
    }
    for (const cases::Case& c : cases::suite_cases(family, "cone", 300, 20261224)) {
      const Ray r = to_object_space(c.transform, c.ray);
      check(Cone{}, r, detail::cone_static_filter(r, 0, 0, true));
    }
  }
  // Coverage: both outcomes decided often (3650 hits and 2246 misses with this seed).
  CAPTURE(hits, misses);
  CHECK(hits > 1000);
  CHECK(misses > 1000);
}

TEST_CASE("Certified, the cone's filter on an exact object ray: right on every family", "[certified][reference]") {
  // The identity's path of cone_static_filter (r_o = r_v = 0): no input parts, õ_w's one
  // rounding folded into the multiples of u (26u, 5u, 6u; static_filter.hpp). The object rays
  // of every family's cone cases, taken as exact rays under the identity, each decision
  // against the exact answer in rationals: the same hit or miss, and the enclosure around the
  // exact t. Fails with E_D's multiple dropped on this path alone (checked: a grazing ray);
  // its increments over the roundings' own 24u, 4u, 4u are within the slack, as the
  // translation test says of its own.
  long hits = 0, misses = 0;
  for (const std::string& family : cases::suite_names()) {
    CAPTURE(family);
    for (const cases::Case& c : cases::suite_cases(family, "cone", 300, 20261224)) {
      const Ray r = to_object_space(c.transform, c.ray);
      const detail::StaticFilter f = detail::cone_static_filter(r, 0, 0);
      if (f.outcome == detail::StaticFilter::Outcome::undecided) continue;
      const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
      ++(hit ? hits : misses);
      CAPTURE(r.origin.transpose(), r.direction.transpose(), r.t_min, r.t_max, hit, f.t, f.error);
      require_decided_as<Cone>(f, exact::answer(Cone{}, exact_copy(r), r));
    }
  }
  // Coverage: both outcomes decided often (1185 hits and 740 misses with this seed).
  CAPTURE(hits, misses);
  CHECK(hits > 300);
  CHECK(misses > 300);
}

TEST_CASE("Certified, the cylinder's discriminant bound on exact rays grazing the side from afar",
          "[certified][reference]") {
  // cylinder_static_filter under the identity (r_o = r_v = 0), where E_D is the roundings'
  // alone, over the kernel's own |w̃| (static_filter.hpp): lines passing 1 ± 2^-1 to 1 ± 2^-52
  // from the axis at a height inside the slab, with origins 2^0 to 2^40 back along the line, so
  // that w̃ = õ_x·ṽ_y − õ_y·ṽ_x cancels by up to 2^40 and its rounding, e_w·(2|w̃| + e_w), is
  // what D̃ must be kept from; directions scaled by 2^-20 to 2^20. Each decision against the
  // exact answer in rationals: the same hit or miss, and the enclosure around the exact t.
  // Fails with E_D's 8u·|w̃|·n_o·n_v dropped (checked), which the families' rays do not catch;
  // cut to 2u it passes (random rays do not reach the roundings' worst case), as it does with
  // 3u·|w̃|², 16u²·(n_o·n_v)² or 3u of 4u·n_v² dropped.
  // The rays it leaves undecided check the certified query's second stage (below).
  std::mt19937_64 random(20261225);
  std::uniform_real_distribution<double> unit(-1, 1), height(-0.9, 0.9);
  std::uniform_int_distribution<int> graze_exponent(1, 52), back(0, 40), scale(-20, 20);
  std::bernoulli_distribution above(0.5);
  long hits = 0, misses = 0, second_stage = 0;
  for (int i = 0; i < 20000; ++i) {
    const double dx = unit(random), dy = unit(random), dz = unit(random);
    const Eigen::Vector3d d = Eigen::Vector3d(dx, dy, dz).normalized();
    const double across = std::hypot(d.x(), d.y());
    if (across < 0.05) continue;  // nearly along the axis: no side to graze
    const double h = 1 + (above(random) ? 1 : -1) * std::ldexp(1.0, -graze_exponent(random));
    const double z = height(random);
    const Eigen::Vector3d closest(-h * d.y() / across, h * d.x() / across, z);
    const Ray r{closest - std::ldexp(1.0, back(random)) * d, std::ldexp(1.0, scale(random)) * d};
    const detail::StaticFilter f = detail::cylinder_static_filter(r, 0, 0, 0);
    if (f.outcome == detail::StaticFilter::Outcome::undecided) {
      // Undecided here, the certified query goes to its cold fallback (after the brackets,
      // cylinder_unmoved_filter, for the identity), whose entry filter must answer where it
      // decides: its decision and enclosure, not the balls' or the rationals'.
      const detail::StaticFilter entry = detail::cylinder_static_filter<true>(r, 0, 0, 0);
      if (entry.outcome == detail::StaticFilter::Outcome::undecided) continue;
      const CertifiedAnswer answer =
          detail::certified_by_balls_cold(certify(Instance<Cylinder>{Cylinder{}, Transform()}), r);
      CAPTURE(i, r.origin.transpose(), r.direction.transpose());
      REQUIRE_FALSE(answer.exact_fallback);
      REQUIRE(answer.hit.has_value() == (entry.outcome == detail::StaticFilter::Outcome::hit));
      if (answer.hit) REQUIRE((answer.t_lo == entry.t - entry.error && answer.t_hi == entry.t + entry.error));
      ++second_stage;
      continue;
    }
    const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
    ++(hit ? hits : misses);
    CAPTURE(i, r.origin.transpose(), r.direction.transpose(), hit, f.t, f.error);
    require_decided_as<Cylinder>(f, exact::answer(Cylinder{}, exact_copy(r), r));
  }
  // Coverage: 5666 hits and 5749 misses decided with this seed.
  // The fallback's entry filter decided 239 of the undecided rays; without that stage in
  // certified_by_balls_cold the checks on them fail (checked).
  CAPTURE(hits, misses, second_stage);
  CHECK(second_stage > 100);
  CHECK(hits > 1000);
  CHECK(misses > 1000);
}

TEST_CASE("Certified, the cylinder's filter holds for every object ray within the radii", "[certified][reference]") {
  // cylinder_static_filter alone with radii r_o, r_v (the input parts of E_a, E_b, E_c, E_D and
  // the slab's), on lines grazing the side as above (1 ± 2^-1 to 1 ± 2^-30 from the axis,
  // origins 2^0 to 2^20 back) or passing 0 to 0.9 from it, with r_o and r_v from 0 to 2^-12 of
  // ‖õ‖∞ and ‖ṽ‖∞. Every exact ray within the radii must get the decided answer (exact::answer
  // in rationals at the 64 corners of the box |o_i − õ_i| ≤ r_o, |v_i − ṽ_i| ≤ r_v and 8 points
  // drawn inside it): the same hit or miss, and the enclosure around its t. Fails with E_D's
  // input part taken without 2|w̃|, or E_c's input part dropped (checked), which no other test
  // catches; not with E_a's dropped, E_b's halved or E_D's 5u·n_o·n_v dropped (each within the
  // slack of the terms beside it on these rays).
  std::mt19937_64 random(20261225);
  std::uniform_real_distribution<double> unit(-1, 1), height(-0.9, 0.9), through(0, 0.9);
  std::uniform_int_distribution<int> graze_exponent(1, 30), back(0, 20), relative(12, 55);
  std::bernoulli_distribution above(0.5), grazing(0.7), exact_origin(0.2), exact_direction(0.2);
  long hits = 0, misses = 0;
  for (int i = 0; i < 2500; ++i) {
    const double dx = unit(random), dy = unit(random), dz = unit(random);
    const Eigen::Vector3d d = Eigen::Vector3d(dx, dy, dz).normalized();
    const double across = std::hypot(d.x(), d.y());
    if (across < 0.05) continue;
    const double h = grazing(random) ? 1 + (above(random) ? 1 : -1) * std::ldexp(1.0, -graze_exponent(random))
                                     : through(random);
    const Eigen::Vector3d closest(-h * d.y() / across, h * d.x() / across, height(random));
    const Ray r{closest - std::ldexp(1.0, back(random)) * d, d};
    const double ro = exact_origin(random) ? 0.0 : std::ldexp(r.origin.cwiseAbs().maxCoeff(), -relative(random));
    const double rv = exact_direction(random) ? 0.0 : std::ldexp(r.direction.cwiseAbs().maxCoeff(), -relative(random));
    const detail::StaticFilter f = detail::cylinder_static_filter(r, ro, rv, ro);
    if (f.outcome == detail::StaticFilter::Outcome::undecided) continue;
    const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
    ++(hit ? hits : misses);
    const detail::Enclosure enclosed = detail::filter_enclosure<Cylinder>(f);
    CAPTURE(i, r.origin.transpose(), r.direction.transpose(), ro, rv, hit, f.t, f.error);
    const auto check = [&](const exact::Rational (&eo)[3], const exact::Rational (&ev)[3]) {
      exact::ExactRay exact_ray;
      for (int k = 0; k < 3; ++k) {
        exact_ray.o[k] = eo[k];
        exact_ray.v[k] = ev[k];
      }
      const exact::ExactAnswer e = exact::answer(Cylinder{}, exact_ray, r);
      REQUIRE(e.hit == hit);
      if (!hit) return;
      REQUIRE(enclosed.lo <= e.t_lo);
      REQUIRE(enclosed.hi >= e.t_hi);
    };
    for_exact_rays_within(r.origin, r.direction, ro, rv, random, check);
  }
  // Coverage: 1086 hits and 459 misses decided with this seed.
  CAPTURE(hits, misses);
  CHECK(hits > 300);
  CHECK(misses > 300);
}

TEST_CASE("Certified, the cylinder's and the cone's entry filters hold for every object ray within the radii",
          "[certified][reference]") {
  // The entry filter (static_filter.hpp) decides from the side's entry root and the one cap the
  // line enters through: the cone's filter runs it first, the cylinder's certified query where
  // its span filter cannot decide (cylinder_static_filter<true>, tested alone here). Lines
  // aimed at the rims and the slab's planes from 2^0 to 2^20 away: at a rim point moved 2^-1
  // to 2^-50 in or out and up or down, at a side point 2^-1 to 2^-50 from a plane, or at an
  // inner point; r_o and r_v 0 or 2^-12 to 2^-55 of ‖õ‖∞ and ‖ṽ‖∞; half the lines toward a
  // point near a plane nearly parallel to it (v_z scaled by 2^-1 to 2^-40). Every exact ray
  // within the radii (exact::answer at the 64 corners of the box and 8 points inside it) must
  // get the decided answer: the same hit or miss, and the enclosure around its t. The
  // cylinder's decisions its span filter leaves undecided are counted apart, to show the entry
  // filter's own coverage.
  std::mt19937_64 random(20261226);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.14159, 3.14159);
  std::uniform_int_distribution<int> offset(1, 50), back(0, 20), relative(12, 55), kind(0, 3), flat(1, 40);
  std::bernoulli_distribution coin(0.5), exact_origin(0.3), exact_direction(0.3);
  HitCounts cylinders, cones;
  long entry_only = 0;
  const auto run = [&](const auto& shape, HitCounts& n) {
    using Shape = std::decay_t<decltype(shape)>;
    constexpr bool cone = std::is_same_v<Shape, Cone>;
    for (int i = 0; i < 3000; ++i) {
      const double theta = angle(random), sign = coin(random) ? 1 : -1;
      const double near = sign * std::ldexp(1.0, -offset(random));
      const double up = (coin(random) ? 1 : -1) * std::ldexp(1.0, -offset(random));
      Eigen::Vector3d target;
      switch (kind(random)) {
        case 0: {  // a rim: the cylinder's at z = ±1, the cone's base rim
          const double h = cone || coin(random) ? -1.0 : 1.0;
          target = Eigen::Vector3d((1 + near) * std::cos(theta), (1 + near) * std::sin(theta), h + up);
          break;
        }
        case 2:
          target = Eigen::Vector3d(0.9 * unit(random), 0.9 * unit(random), 0.9 * unit(random));
          break;
        default: {  // (1 and 3) the side just inside a plane
          const double z = cone ? -1 + std::abs(up) : (coin(random) ? 1 : -1) * (1 - std::abs(up));
          const double radius = cone ? (1 - z) / 2 : 1.0;
          target = Eigen::Vector3d(radius * std::cos(theta), radius * std::sin(theta), z);
        }
      }
      Eigen::Vector3d d = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
      // Nearly parallel to the planes, so that the height's error is the origin's and the
      // direction's radii rather than the root's bound times v_z.
      if (std::abs(target.z()) > 0.95 && d.z() * d.z() < 0.5 && coin(random)) d.z() = std::ldexp(d.z(), -flat(random));
      const Ray r{target - std::ldexp(1.0, back(random)) * d, d};
      const double ro = exact_origin(random) ? 0.0 : std::ldexp(r.origin.cwiseAbs().maxCoeff(), -relative(random));
      const double rv =
          exact_direction(random) ? 0.0 : std::ldexp(r.direction.cwiseAbs().maxCoeff(), -relative(random));
      detail::StaticFilter f;
      if constexpr (cone) {
        f = detail::cone_static_filter(r, ro, rv);
      } else {
        f = detail::cylinder_static_filter<true>(r, ro, rv, ro, {}, ro);
        const bool spanned =
            detail::cylinder_static_filter(r, ro, rv, ro).outcome != detail::StaticFilter::Outcome::undecided;
        if (!spanned && f.outcome != detail::StaticFilter::Outcome::undecided) ++entry_only;
      }
      if (f.outcome == detail::StaticFilter::Outcome::undecided) continue;
      const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
      ++(hit ? n.hits : n.misses);
      const detail::Enclosure enclosed = detail::filter_enclosure<Shape>(f);
      CAPTURE(Shape::name, i, r.origin.transpose(), r.direction.transpose(), ro, rv, hit, f.t, f.error);
      const auto check = [&](const exact::Rational (&eo)[3], const exact::Rational (&ev)[3]) {
        exact::ExactRay exact_ray;
        for (int k = 0; k < 3; ++k) {
          exact_ray.o[k] = eo[k];
          exact_ray.v[k] = ev[k];
        }
        const exact::ExactAnswer e = exact::answer(shape, exact_ray, r);
        REQUIRE(e.hit == hit);
        if (!hit) return;
        REQUIRE(enclosed.lo <= e.t_lo);
        REQUIRE(enclosed.hi >= e.t_hi);
      };
      for_exact_rays_within(r.origin, r.direction, ro, rv, random, check);
    }
  };
  run(Cylinder{}, cylinders);
  run(Cone{}, cones);
  // Fails with E_z's e·(|ṽ_z| + r_v), r_oz or |t̃|·r_v dropped, with the cap's d_i without e_h
  // or r_oxy or its margin without the d_i, and with either cap-side miss taken without the cap
  // decided outside (checked); not with the cone's miss above the slab taken for ã < 0 too,
  // which the exact line cannot reach (z ≤ 1 on the piece [t₂, ∞)).
  // Coverage (with this seed: cylinder 1614 hits and 146 misses, 75 of them ones its span
  // filter leaves undecided; cone 941 hits and 266 misses).
  CAPTURE(cylinders.hits, cylinders.misses, entry_only, cones.hits, cones.misses);
  CHECK(cylinders.hits > 1000);
  CHECK(cylinders.misses > 100);
  CHECK(entry_only > 20);
  CHECK(cones.hits > 500);
  CHECK(cones.misses > 200);
}

TEST_CASE("Certified, the cylinder's brackets hold for the exact ray, for every origin within u·|õ_i| and for every ray within the radii",
          "[certified][reference]") {
  // cylinder_bracket_filter alone (`Alone`: undecided where the certified query would go on to
  // cylinder_static_filter), for each of its three paths: the identity on the ray itself, a
  // translation on every origin within u·|õ_i| of õ in each component (the direction exact),
  // and a linear transform on every ray within relative radii 0 or 2^-24 to 2^-55 of ‖õ‖∞
  // and ‖ṽ‖∞ (for_exact_rays_within). Lines grazing the side (1 ± 2^-1 to 1 ± 2^-56 from the
  // axis), aimed at a rim moved 2^-1 to 2^-56 in or out and up or down, at the side just
  // inside or outside a cap's plane, at a cap point near its edge, or through the solid;
  // lines grazing so that g at the bracket's ends is a few u, and rims within a few bracket
  // widths (where its thresholds' margins and the order of its tests decide); lines parallel
  // to the caps just above or below one, by less than the direction's radius moves them.
  // Origins 2^0 to 2^40 back, directions scaled by 2^-20 to 2^20, half the lines near a plane
  // made nearly parallel to it, and a third of the hits asked again with t_max or t_min 2^-30
  // to 2^-52 of t from the entry. Each decision against exact::answer in rationals: the same
  // hit or miss, the enclosure around the exact t, and the part entered through. The misses
  // are counted by why: the line off the infinite cylinder (D̃), going away from the slab,
  // leaving the cylinder before the cap's plane, or its entry at t_max or beyond.
  std::mt19937_64 random(20261227);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.14159, 3.14159), inner(-0.9, 0.9);
  std::uniform_int_distribution<int> offset(1, 56), back(0, 40), scale(-20, 20), relative(24, 55), kind(0, 7),
      flat(1, 40), near_end(30, 52), path(0, 2), within(-4, 4);
  std::bernoulli_distribution coin(0.5), exact_part(0.3), third(1.0 / 3);
  using Outcome = detail::StaticFilter::Outcome;
  long side_hits = 0, cap_hits = 0, off_line = 0, away = 0, past_side = 0, beyond = 0, per_path[3] = {0, 0, 0};
  const auto decide = [&](int p, const Ray& r, const detail::RelativeRadii& k) {
    if (p == 0) return detail::cylinder_bracket_filter<TransformKind::identity, true>(r, 0, k);
    if (p == 1) {
      return detail::cylinder_bracket_filter<TransformKind::translation, true>(r, 0x1p-53 * std::abs(r.origin.z()), k);
    }
    return detail::cylinder_bracket_filter<TransformKind::affine, true>(r, 0, k);
  };
  for (int i = 0; i < 8000; ++i) {
    const double theta = angle(random), sign = coin(random) ? 1 : -1;
    int b = back(random);
    const int shape_of = kind(random), p = path(random);
    detail::RelativeRadii k;
    if (p == 2) {
      k.linear = true;
      k.origin = exact_part(random) ? 0.0 : std::ldexp(1.0, -relative(random));
      k.direction = exact_part(random) ? 0.0 : std::ldexp(1.0, -relative(random));
    }
    // Offsets from the surface: 2^-1 to 2^-56, or (kinds 5 and 6) near what the brackets can
    // tell apart, where the thresholds' margins decide.
    double near = sign * std::ldexp(1.0, -offset(random));
    double up = (coin(random) ? 1 : -1) * std::ldexp(1.0, -offset(random));
    // The bracket's half-width is about 2^-width of the distance 2^b (2^-48 for the identity
    // and a translation, 2^-42 and more for a linear transform).
    const int width = p == 2 ? 42 : 48;
    if (shape_of == 5) {  // g at the bracket's ends ≈ ±2√(2ε)·2^(b − width): a few u
      b %= 15;
      near = sign * std::ldexp(1.0, -(2 * b + 105 - 2 * width + within(random)));
    } else if (shape_of == 6) {  // a rim within a few bracket widths
      near = sign * std::ldexp(1.0, std::min(-1, b - width + within(random)));
      up = (coin(random) ? 1 : -1) * std::ldexp(1.0, std::min(-1, b - width + within(random)));
    }
    Eigen::Vector3d d = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
    const double across = std::hypot(d.x(), d.y());
    Eigen::Vector3d target;
    switch (shape_of) {
      case 0:
      case 5:  // grazing the side: the line's closest approach to the axis 1 + near from it
        if (across < 0.05) continue;
        target = Eigen::Vector3d(-(1 + near) * d.y() / across, (1 + near) * d.x() / across, inner(random));
        break;
      case 1:
      case 6:  // a rim, moved in or out and up or down
        target = Eigen::Vector3d((1 + near) * std::cos(theta), (1 + near) * std::sin(theta), (coin(random) ? 1 : -1) + up);
        break;
      case 2:  // the side just inside or outside a cap's plane
        target = Eigen::Vector3d(std::cos(theta), std::sin(theta), (coin(random) ? 1 : -1) * (1 + up));
        break;
      case 3:  // a cap near its edge
        target = Eigen::Vector3d((1 - std::abs(near)) * std::cos(theta), (1 - std::abs(near)) * std::sin(theta),
                                 coin(random) ? 1 : -1);
        break;
      case 7: {  // parallel to the caps' planes (ṽ_z = 0: the exact v_z's sign unknown), just
                 // beyond one: from 2 away through near the axis, δ above the plane with δ
                 // between the height's bound at the side's entry (about 1.01·r_v per unit of
                 // t, the origin exact) and what v_z = ∓r_v drops over the chord (2·r_v per unit)
        d.z() = 0;
        d.normalize();
        b = 1;
        k.origin = 0;
        const double delta = k.direction * detail::RelativeRadii::largest(d) * (1.2 + 0.3 * (unit(random) + 1));
        target = Eigen::Vector3d(0.2 * unit(random), 0.2 * unit(random), (coin(random) ? 1 : -1) * (1 + delta));
        break;
      }
      default:  // through the solid
        target = Eigen::Vector3d(inner(random), inner(random), inner(random));
    }
    if (std::abs(target.z()) > 0.95 && d.z() != 0 && d.z() * d.z() < 0.5 && coin(random)) {
      d.z() = std::ldexp(d.z(), -flat(random));
    }
    const double length = std::ldexp(1.0, scale(random));
    Ray r{target - std::ldexp(1.0, b) * d, length * d};
    detail::StaticFilter f = decide(p, r, k);
    // Asked again with an end of the span near the entry.
    if (f.outcome == Outcome::hit && third(random)) {
      const double moved = f.t * (1 + (coin(random) ? 1 : -1) * std::ldexp(1.0, -near_end(random)));
      (coin(random) ? r.t_max : r.t_min) = moved;
      f = decide(p, r, k);
    }
    if (f.outcome == Outcome::undecided) continue;
    const bool hit = f.outcome == Outcome::hit;
    ++per_path[p];
    CAPTURE(i, p, r.origin.transpose(), r.direction.transpose(), r.t_min, r.t_max, k.origin, k.direction, hit, f.t,
            f.error);
    require_bracket_decision(Cylinder{}, p, r, k, f, random, cylinder_part);
    if (hit) {
      ++(f.normal.z() == 0 ? side_hits : cap_hits);
      continue;
    }
    // Why it missed, from the kernel's doubles.
    const double a = r.direction.x() * r.direction.x() + r.direction.y() * r.direction.y();
    const double cross = r.origin.x() * r.direction.y() - r.origin.y() * r.direction.x();
    Ray unbounded = r;
    unbounded.t_max = std::numeric_limits<double>::infinity();
    if (a - cross * cross < 0) {
      ++off_line;
    } else if (decide(p, unbounded, k).outcome == Outcome::hit) {
      ++beyond;
    } else {
      const double dot = r.origin.x() * r.direction.x() + r.origin.y() * r.direction.y();
      const double t = (-dot - std::sqrt(a - cross * cross)) / a, z = r.origin.z() + t * r.direction.z();
      ++(z * r.direction.z() >= 0 ? away : past_side);
    }
  }
  // Fails with the S̃ thresholds' y dropped (translation or linear), the linear m dropped or
  // its E without |t|·r_v, y = 1.0·E, t̃ against t_min or t_max in place of the bracket's
  // ends, the side's height tested at one end or the disk at the cap's t_lo in place of its
  // t_hi (the part entered through), or ṽ_z ≥ −r_v taken for a line going away (each
  // checked; the 16u margins taken as 0, the next test). Not with the translation's m
  // dropped, nor the 4u of I and O (the thresholds' own roundings, within m's slack), nor
  // `cap.lo >= side.hi` dropped, which the other conditions imply but for brackets that
  // overlap by about ρ² of t.
  // Coverage with this seed: 1526 side and 670 cap hits; misses: 521 off the infinite
  // cylinder, 273 going away, 205 past the side, 155 at t_max or beyond; decided on the
  // identity's path 1419 times, the translation's 1381, the linear one's 550.
  CAPTURE(side_hits, cap_hits, off_line, away, past_side, beyond, per_path[0], per_path[1], per_path[2]);
  CHECK(side_hits > 1000);
  CHECK(cap_hits > 300);
  CHECK(off_line > 200);
  CHECK(away > 150);
  CHECK(past_side > 100);
  CHECK(beyond > 50);
  for (const long n : per_path) CHECK(n > 500);
}

TEST_CASE("Certified, the cylinder's brackets at their thresholds' margins", "[certified][reference]") {
  // cylinder_bracket_filter<identity> alone on exact rays made so that the signs at a
  // bracket's ends are within a few u of deciding: lines grazing the side 1 − ε from the axis
  // with ε ≈ 2^-(2b + 9) for origins 2^b back, where g at the ends (≈ 2√(2ε)·2^(b − 48)) is a
  // few u, and lines through a rim moved 2^-48 to 2^-56 in or out and up or down with v_z
  // flattened (2^-(5 + b) and below) so that z̃ at both ends is within a few u of ±1. Each
  // decision against exact::answer: the same hit or miss, the enclosure around the exact t,
  // and the part entered through.
  std::mt19937_64 random(20261228);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.14159, 3.14159), inner(-0.9, 0.9);
  std::uniform_int_distribution<int> back(0, 14), within(-4, 12), tiny(48, 56), flat(0, 12);
  std::bernoulli_distribution coin(0.5);
  long decided = 0, hits = 0;
  for (int i = 0; i < 200000; ++i) {
    const int b = back(random);
    Eigen::Vector3d d = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
    Eigen::Vector3d target;
    if (i % 2 == 0) {
      const double across = std::hypot(d.x(), d.y());
      if (across < 0.05) continue;
      const double near = (coin(random) ? 1 : -1) * std::ldexp(1.0, -(2 * b + 9 + within(random)));
      target = Eigen::Vector3d(-(1 + near) * d.y() / across, (1 + near) * d.x() / across, inner(random));
    } else {
      const double theta = angle(random), near = (coin(random) ? 1 : -1) * std::ldexp(1.0, -tiny(random));
      const double up = (coin(random) ? 1 : -1) * std::ldexp(1.0, -tiny(random));
      target = Eigen::Vector3d((1 + near) * std::cos(theta), (1 + near) * std::sin(theta), (coin(random) ? 1 : -1) + up);
      d.z() = std::ldexp(d.z(), -(5 + b + flat(random)));
    }
    const Ray r{target - std::ldexp(1.0, b) * d, d};
    const detail::StaticFilter f = detail::cylinder_bracket_filter<TransformKind::identity, true>(r, 0, {});
    if (f.outcome == detail::StaticFilter::Outcome::undecided) continue;
    const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
    ++decided;
    hits += hit;
    CAPTURE(i, r.origin.transpose(), r.direction.transpose(), hit, f.t, f.error);
    const exact::ExactAnswer e = exact::answer(Cylinder{}, exact_copy(r), r);
    require_decided_as<Cylinder>(f, e);
    if (hit) REQUIRE(e.part == cylinder_part(f));  // the part entered through
  }
  // Fails with the S̃ thresholds' 16u margins taken as 0 and with the side's height tested at
  // one end only (checked). Coverage with this seed:
  // 89440 decided, 39414 of them hits.
  CAPTURE(decided, hits);
  CHECK(decided > 60000);
  CHECK(hits > 25000);
}

TEST_CASE("Certified, the cone's brackets hold for the exact ray, for every origin within u·|õ_i| and for every ray within the radii",
          "[certified][reference]") {
  // cone_bracket_filter, which leaves to cone_static_filter (the caller's) what it cannot
  // decide, on each of its three paths: the identity on the ray itself, a translation on every
  // origin within u·|õ_i| of õ in each component (the direction exact), a linear transform on
  // every ray within relative radii 0 or 2^-24 to 2^-55 of ‖õ‖∞ and ‖ṽ‖∞
  // (for_exact_rays_within). Lines grazing the side at a height inside the slab (moved 2^-1 to
  // 2^-56 off it along its normal, in the tangent plane's directions), aimed at the base's rim
  // moved in or out and up or down, at the infinite cone just above or below the base's
  // plane, at the base near its edge, near the apex, through the other nappe, steep enough
  // for a < 0 (|v_xy| < |v_z|/2) through the base or the apex's region, through the solid,
  // and horizontal from near the apex, just off the double cone or just into it (where the
  // linear path's E_D rests on its terms in n_v alone); and lines grazing or at a rim within
  // a few bracket widths, where the thresholds'
  // margins decide. Origins 2^0 to 2^40 back, directions scaled by 2^-20 to 2^20, a third of
  // the hits asked again with t_max or t_min 2^-30 to 2^-52 of t from the entry. Each decision
  // against exact::answer in rationals: the same hit or miss, the enclosure around the exact
  // t, and the part entered through. The misses are counted by why (from the kernel's
  // doubles): off the infinite double cone (D̃ < 0), the entry at t_max or beyond, and the
  // rest (the other nappe, going away below the base, leaving the cone before the base).
  std::mt19937_64 random(20261225);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.14159, 3.14159), height(-0.9, 0.9),
      upper(1.05, 3.0);
  std::uniform_int_distribution<int> offset(1, 56), back(0, 40), scale(-20, 20), relative(24, 55), kind(0, 12),
      near_end(30, 52), path(0, 2), within(-4, 4), flat(1, 40);
  std::bernoulli_distribution coin(0.5), exact_part(0.3), third(1.0 / 3);
  using Outcome = detail::StaticFilter::Outcome;
  long side_hits = 0, base_hits = 0, off_line = 0, beyond = 0, other_misses = 0, per_path[3] = {0, 0, 0};
  long off_near_apex = 0;  // off_line's lines from near the apex (case 12) on the linear path
  const auto decide = [&](int p, const Ray& r, const detail::ConeRadii& k) {
    if (p == 0) return detail::cone_bracket_filter<TransformKind::identity>(r, k);
    if (p == 1) return detail::cone_bracket_filter<TransformKind::translation>(r, k);
    return detail::cone_bracket_filter<TransformKind::affine>(r, k);
  };
  for (int i = 0; i < 8000; ++i) {
    const double theta = angle(random), sign = coin(random) ? 1 : -1;
    int b = back(random);
    const int shape_of = kind(random), p = path(random);
    detail::RelativeRadii radii;
    if (p == 2) {
      radii.linear = true;
      radii.origin = exact_part(random) ? 0.0 : std::ldexp(1.0, -relative(random));
      radii.direction = exact_part(random) ? 0.0 : std::ldexp(1.0, -relative(random));
    }
    detail::ConeRadii k = detail::cone_radii(radii);  // with the discriminant's constants
    double near = sign * std::ldexp(1.0, -offset(random));
    double up = (coin(random) ? 1 : -1) * std::ldexp(1.0, -offset(random));
    // About the brackets' half-width relative to the distance 2^b (2^-48 for the identity and a
    // translation, 2^-42 and more for a linear transform).
    const int width = p == 2 ? 42 : 48;
    if (shape_of == 8) {  // grazing so that g at the bracket's ends is a few u
      near = sign * std::ldexp(1.0, -(2 * (b % 15) + 105 - 2 * width + within(random)));
    } else if (shape_of == 9) {  // a rim within a few bracket widths
      near = sign * std::ldexp(1.0, std::min(-1, b - width + within(random)));
      up = (coin(random) ? 1 : -1) * std::ldexp(1.0, std::min(-1, b - width + within(random)));
    }
    Eigen::Vector3d d = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
    Eigen::Vector3d target;
    switch (shape_of) {
      case 0:
      case 8: {  // grazing the side: through a side point moved `near` along its normal, in its tangent plane
        const double z = height(random), w = (1 - z) / 2;
        const Eigen::Vector3d on(w * std::cos(theta), w * std::sin(theta), z);
        const Eigen::Vector3d normal = Eigen::Vector3d(2 * on.x(), 2 * on.y(), w).normalized();
        target = on + near * normal;
        d = (d - d.dot(normal) * normal).normalized();
        break;
      }
      case 1:
      case 9:  // the base's rim, moved in or out and up or down
        target = Eigen::Vector3d((1 + near) * std::cos(theta), (1 + near) * std::sin(theta), -1 + up);
        break;
      case 2:  // the infinite cone just above or below the base's plane
        target = Eigen::Vector3d((1 - up / 2) * std::cos(theta), (1 - up / 2) * std::sin(theta), -1 + up);
        break;
      case 3:  // the base near its edge
        target = Eigen::Vector3d((1 - std::abs(near)) * std::cos(theta), (1 - std::abs(near)) * std::sin(theta), -1);
        break;
      case 4:  // near the apex
        target = Eigen::Vector3d(near * std::cos(theta), near * std::sin(theta), 1 - std::abs(up));
        break;
      case 5: {  // through the other nappe, inside or outside it
        const double z = upper(random), w = (z - 1) / 2 * (1 + 0.5 * unit(random));
        target = Eigen::Vector3d(w * std::cos(theta), w * std::sin(theta), z);
        break;
      }
      case 6: {  // steep (a < 0) through the base or near the apex, rising or falling
        d = Eigen::Vector3d(0.4 * unit(random), 0.4 * unit(random), coin(random) ? 1 : -1).normalized();
        const double r_xy = coin(random) ? 1 + near : 0.5 * (unit(random) + 1);
        target = Eigen::Vector3d(r_xy * std::cos(theta), r_xy * std::sin(theta), coin(random) ? -1.0 : 0.9);
        break;
      }
      case 10: {  // parallel to the base's plane (ṽ_z = 0: the exact v_z's sign unknown) just
                  // below it, from 2 away through near the axis, δ below with δ between the
                  // bound on w at the side's entry (about 2.06·r_v per unit of t, the origin
                  // exact) and what v_z = r_v raises over the disk's chord (2.2 to 2.8 units)
        d.z() = 0;
        d.normalize();
        b = 1;
        radii.origin = 0;
        k = detail::cone_radii(radii);
        const double delta = k.direction * detail::RelativeRadii::largest(d) * (2.2 + 0.3 * (unit(random) + 1));
        target = Eigen::Vector3d(0.2 * unit(random), 0.2 * unit(random), -1 - delta);
        break;
      }
      case 12: {  // horizontal, just off the double cone or just into it near the apex, from
                  // near the apex (n_o small, where E_D's terms in n_v alone decide)
        const int e = 4 + b % 12;
        const double w0 = std::ldexp(1.0, -e), out = 1 + sign * std::ldexp(1.0, -offset(random));
        target = Eigen::Vector3d(w0 * out * std::cos(theta), w0 * out * std::sin(theta), 1 - 2 * w0);
        d = Eigen::Vector3d(-std::sin(theta), std::cos(theta), 0);
        b = -e - 2;
        break;
      }
      default: {  // through the solid
        const double z = height(random), w = (1 - z) / 2 * 0.9 * (unit(random) + 1) / 2;
        target = Eigen::Vector3d(w * std::cos(theta), w * std::sin(theta), z);
      }
    }
    // Half the lines near the base's plane or the apex made nearly parallel to the plane.
    if (std::abs(target.z()) > 0.95 && d.z() != 0 && d.z() * d.z() < 0.5 && coin(random)) {
      d.z() = std::ldexp(d.z(), -flat(random));
    }
    const double length = std::ldexp(1.0, scale(random));
    Ray r{target - std::ldexp(1.0, b) * d, length * d};
    detail::StaticFilter f = decide(p, r, k);
    // Asked again with an end of the span near the entry.
    if (f.outcome == Outcome::hit && third(random)) {
      const double moved = f.t * (1 + (coin(random) ? 1 : -1) * std::ldexp(1.0, -near_end(random)));
      (coin(random) ? r.t_max : r.t_min) = moved;
      f = decide(p, r, k);
    }
    if (f.outcome == Outcome::undecided) continue;
    const bool hit = f.outcome == Outcome::hit;
    ++per_path[p];
    CAPTURE(i, shape_of, p, r.origin.transpose(), r.direction.transpose(), r.t_min, r.t_max, k.origin, k.direction,
            hit, f.t, f.error);
    require_bracket_decision(Cone{}, p, r, k, f, random, cone_part);
    if (hit) {
      ++(cone_part(f) == 5 ? base_hits : side_hits);
      continue;
    }
    // Why it missed, from the kernel's doubles.
    const double ow = (1 - r.origin.z()) / 2, vw = -r.direction.z() / 2;
    const double m_xw = r.origin.x() * vw - ow * r.direction.x(), m_yw = r.origin.y() * vw - ow * r.direction.y();
    const double m_xy = r.origin.x() * r.direction.y() - r.origin.y() * r.direction.x();
    Ray unbounded = r;
    unbounded.t_max = std::numeric_limits<double>::infinity();
    if (m_xw * m_xw + m_yw * m_yw - m_xy * m_xy < 0) {
      ++off_line;
      if (shape_of == 12 && p == 2) ++off_near_apex;
    } else if (decide(p, unbounded, k).outcome == Outcome::hit) {
      ++beyond;
    } else {
      ++other_misses;
    }
  }
  // Fails with the identity's e_w = u·|õ_w| dropped, a translation's ζ dropped, a linear
  // transform's m without its r_v or its r_o part or with C = 1.0·m, the slab's w tested at one
  // end only, the thresholds of w against 1 without their margins (either side), ṽ_z ≤ r_v
  // taken for a line going away, the base's disk tested at one end, its miss taken without
  // t_lo ≥ the side's t_hi, the other nappe's miss for any a, the a < 0 miss without the exit
  // below the base, the side's entry without g's signs or with one of them, t̃ against t_min or
  // t_max in place of the bracket's ends, D̃ < 0 a miss without E_D or with the identity's E_D
  // under a linear transform, ConeRadii's bound with the radius part of K₂ dropped or its
  // terms in n_v alone (K₁, K₀) dropped, or the retry's enclosure at the first width (each
  // checked; the margins of g's thresholds, the next test). Not with: a translation's u·|õ_z|/2 dropped
  // from e_w or w > 0 tested against 0 for m (terms below what the rays' roundings reach);
  // the base's w tested at t_hi only, its miss without the side's sign change, the other
  // nappe's miss for a > −E_a, or the a < 0 miss without the exit's sign change (the kernel's
  // roots and crossings are far more accurate than the brackets are wide, so those checks
  // are what proves the decision, not what the suites' rays need); nor the base's test taken
  // for every ṽ_z (its bracket proves v_z > 0 itself); nor ConeRadii's constants halved, or
  // K₁ a sixth of itself (the slack of ‖õ‖∞ ≤ 1 + 2(1 + 2u)·n_o for these origins).
  // Coverage with this seed: 1787 side and 533 base hits; misses: 438 off the double cone (43
  // of them from near the apex on the linear path, case 12), 159 at t_max or beyond, 904
  // otherwise; decided on the identity's path 1527 times, the translation's 1454, the linear
  // one's 840.
  CAPTURE(side_hits, base_hits, off_line, off_near_apex, beyond, other_misses, per_path[0], per_path[1], per_path[2]);
  CHECK(side_hits > 1000);
  CHECK(base_hits > 300);
  CHECK(off_line > 200);
  CHECK(off_near_apex > 20);
  CHECK(beyond > 50);
  CHECK(other_misses > 300);
  for (const long n : per_path) CHECK(n > 500);
}

TEST_CASE("Certified, ConeRadii's discriminant constants are never-deciding where B_v's premise fails",
          "[certified]") {
  // B_v = 2^-1073 covers ρ_v·2^-1074 + 2^-1075 only for ρ_v < 1 (static_filter.hpp): at ρ_v = 1
  // the constants are ∞, and a line off the double cone is then left undecided; below it they
  // are finite and that line is a decided miss.
  detail::RelativeRadii radii;
  radii.linear = true;
  radii.origin = 0x1p-40;
  radii.direction = 1;
  const detail::ConeRadii refused = detail::cone_radii(radii);
  CHECK_FALSE(refused.d_square < std::numeric_limits<double>::infinity());
  CHECK_FALSE(refused.d_linear < std::numeric_limits<double>::infinity());
  CHECK_FALSE(refused.d_one < std::numeric_limits<double>::infinity());
  radii.direction = 0x1p-40;
  const detail::ConeRadii kept = detail::cone_radii(radii);
  // With ρ = ρ_v = 2^-40: P ≈ 8·2^-40 and Q ≈ 2^-39, so K₂ ≈ 6P ≈ 4.4e-11 and K₀ = 3Q² ≈ 1e-23.
  CHECK(kept.d_square < 1e-10);
  CHECK(kept.d_one < 1e-20);
  // From (3, 0, 0) along y, in the plane w = 1/2: m_yw = −1/2, m_xy = 3, D̃ = 1/4 − 9 < 0, off
  // the double cone by far more than the finite bound.
  const Ray off{Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0, 1, 0)};
  CHECK(detail::cone_bracket_filter<TransformKind::affine>(off, refused).outcome ==
        detail::StaticFilter::Outcome::undecided);
  CHECK(detail::cone_bracket_filter<TransformKind::affine>(off, kept).outcome == detail::StaticFilter::Outcome::miss);
}

TEST_CASE("Certified, the cone's brackets at their thresholds' margins", "[certified][reference]") {
  // cone_bracket_filter<identity> on exact rays made so that the signs at a bracket's ends
  // are within a few u of deciding: lines in the side's tangent plane at a height inside the
  // slab, moved ε ≈ 2^-(2b + 9) along the normal for origins 2^b back (g at the ends then a
  // few u of W²), and lines through the base's rim moved 2^-48 to 2^-56 in or out and up or
  // down with v_z flattened (2^-(5 + b) and below) so that w̃ at both ends is within a few u
  // of 1, and lines across the side just below the apex (w = 2^-48 to 2^-56), flattened
  // too. Each decision against exact::answer: the same hit or miss, the enclosure around the
  // exact t, and the part entered through.
  std::mt19937_64 random(20261226);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.14159, 3.14159), height(-0.9, 0.9);
  std::uniform_int_distribution<int> back(0, 14), within(-4, 12), tiny(48, 56), flat(0, 12);
  std::bernoulli_distribution coin(0.5);
  long decided = 0, hits = 0;
  for (int i = 0; i < 200000; ++i) {
    const int b = back(random);
    const double theta = angle(random);
    Eigen::Vector3d d = Eigen::Vector3d(unit(random), unit(random), unit(random)).normalized();
    Eigen::Vector3d target;
    if (i % 3 == 0) {
      const double z = height(random), w = (1 - z) / 2;
      const Eigen::Vector3d on(w * std::cos(theta), w * std::sin(theta), z);
      const Eigen::Vector3d normal = Eigen::Vector3d(2 * on.x(), 2 * on.y(), w).normalized();
      const double near = (coin(random) ? 1 : -1) * std::ldexp(1.0, -(2 * b + 9 + within(random)));
      target = on + near * normal;
      d = (d - d.dot(normal) * normal).normalized();
    } else if (i % 3 == 1) {
      const double near = (coin(random) ? 1 : -1) * std::ldexp(1.0, -tiny(random));
      const double up = (coin(random) ? 1 : -1) * std::ldexp(1.0, -tiny(random));
      target = Eigen::Vector3d((1 + near) * std::cos(theta), (1 + near) * std::sin(theta), -1 + up);
      d.z() = std::ldexp(d.z(), -(5 + b + flat(random)));
    } else {  // just below the apex, w = 2^-48 to 2^-56, across the side there
      const double w = std::ldexp(1.0, -tiny(random)), across = 1.5 * (unit(random) + 1) / 2;
      target = Eigen::Vector3d(across * w * std::cos(theta), across * w * std::sin(theta), 1 - 2 * w);
      d.z() = std::ldexp(d.z(), -(5 + b + flat(random)));
    }
    const Ray r{target - std::ldexp(1.0, b) * d, d};
    const detail::StaticFilter f = detail::cone_bracket_filter<TransformKind::identity>(r, {});
    if (f.outcome == detail::StaticFilter::Outcome::undecided) continue;
    const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
    ++decided;
    hits += hit;
    CAPTURE(i, r.origin.transpose(), r.direction.transpose(), hit, f.t, f.error);
    const exact::ExactAnswer e = exact::answer(Cone{}, exact_copy(r), r);
    require_decided_as<Cone>(f, e);
    if (hit) REQUIRE(e.part == cone_part(f));  // the part entered through
  }
  // Fails with P's 6u margin taken as 0 (checked); not with M's, which the random roundings do
  // not reach. Coverage with this seed: 59151 decided, 38570 of them hits.
  CAPTURE(decided, hits);
  CHECK(decided > 40000);
  CHECK(hits > 25000);
}

TEST_CASE("Certified, the disk's rim decision holds for every object ray within the radii", "[certified]") {
  // planar_crossing_filter<Disk> alone, on object rays through points within 2^-4 to 2^-50 of
  // the rim, with radii r_o, r_v from 0 to 2^-10 of the ray's size, over the whole line (t_min
  // = −∞, t_max = ∞, so only the rim decides). Every exact ray (o, v) with |o_i − õ_i| ≤ r_o and
  // |v_i − ṽ_i| ≤ r_v must get the decided answer: m_x² + m_y² ≤ v_z² (m_i = o_i·v_z − o_z·v_i)
  // for a hit, > for a miss, and a hit's −o_z/v_z inside [t̃ − E, t̃ + E]. Checked in rationals
  // at the 64 corners of that box and 8 points drawn inside it (the side is a quartic in the
  // perturbations, so its extremes need not be at corners: the corners are where a dropped
  // input term shows). Dropping E_i's r_o terms, or its r_v terms, or the bound's
  // (2|ṽ_z| + r_v)·r_v, or t's radii fails this test (checked); the second-order 2r_o·r_v
  // alone does not.
  std::mt19937_64 random(20261223);
  std::uniform_real_distribution<double> unit(-1, 1), angle(0, 6.283185307179586), along(1, 30);
  std::uniform_int_distribution<int> rim_exponent(4, 50), relative(10, 55), scale(-20, 20);
  std::bernoulli_distribution exact_origin(0.2), exact_direction(0.2), outside(0.5);
  long hits = 0, misses = 0;
  for (int i = 0; i < 6000; ++i) {
    const double theta = angle(random);
    const double radius = 1 + (outside(random) ? 1 : -1) * std::ldexp(1.0, -rim_exponent(random));
    const Eigen::Vector3d rim(radius * std::cos(theta), radius * std::sin(theta), 0);
    const double vx = unit(random), vy = unit(random), vz = unit(random);
    const Eigen::Vector3d v = std::ldexp(1.0, scale(random)) * Eigen::Vector3d(vx, vy, vz);
    if (!(std::abs(v.z()) > 0.01 * v.norm())) continue;
    const Eigen::Vector3d o = rim - along(random) * v;
    const double ro = exact_origin(random) ? 0.0 : std::ldexp(o.cwiseAbs().maxCoeff(), -relative(random));
    const double rv = exact_direction(random) ? 0.0 : std::ldexp(v.cwiseAbs().maxCoeff(), -relative(random));
    const Ray ray{o, v, -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    const detail::FilterCrossing f = detail::planar_crossing_filter<true>(ray, ro, rv);
    if (f.outcome == detail::StaticFilter::Outcome::undecided) continue;
    const bool hit = f.outcome == detail::StaticFilter::Outcome::hit;
    ++(hit ? hits : misses);
    CAPTURE(i, o.transpose(), v.transpose(), ro, rv, hit, f.t, f.error);
    const exact::Rational lo = exact::rational(f.t) - exact::rational(f.error);
    const exact::Rational hi = exact::rational(f.t) + exact::rational(f.error);
    const auto check = [&](const exact::Rational (&eo)[3], const exact::Rational (&ev)[3]) {
      const exact::Rational mx = eo[0] * ev[2] - eo[2] * ev[0], my = eo[1] * ev[2] - eo[2] * ev[1];
      REQUIRE((mx * mx + my * my <= ev[2] * ev[2]) == hit);
      if (!hit) return;
      const exact::Rational t = -eo[2] / ev[2];
      REQUIRE(lo <= t);
      REQUIRE(t <= hi);
    };
    for_exact_rays_within(o, v, ro, rv, random, check);
  }
  // 1075 hits and 1067 misses decided with this seed (the rest are within the radii of the
  // rim, undecided, or have a direction nearly parallel to the disk): fewer than 500 of either
  // would mean the test checks little.
  CHECK(hits > 500);
  CHECK(misses > 500);
}

TEST_CASE("Certified, the plane's and the disk's identity and translation path: right decisions near t_min, t_max and the rim",
          "[certified][reference]") {
  // detail::certified_axis_crossing alone, on rays built to land within a few ulps of what it
  // must decide: t* within 2^-52·k (|k| ≤ 4) of t_min or t_max, origins from 2^-60 to 2^16
  // from the surface, points within 2^-30 to 2^-52 (relative) of the disk's rim, under the
  // identity and under translations of mixed magnitude (up to 10⁶, so that o − c rounds).
  // What it decides must be the reference's, its enclosure must hold, and a decided hit must
  // be the fast kernel's (t, object point, normal).
  std::mt19937_64 rng(20261221);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> near_ulps(-4, 4), rim_exponent(30, 52), pick(0, 2);
  for (const bool disk : {false, true}) {
    long cases = 0, decided = 0, hits = 0, misses = 0, translated_hits = 0;
    for (int i = 0; i < 12000; ++i) {
      const bool translated = i % 2 == 1;
      const Eigen::Vector3d centre =
          translated ? cases::drawn_vector([&] { return unit(rng) * std::exp2(20 * unit(rng)); }) : Eigen::Vector3d::Zero();
      const Transform m = translated ? Transform::translate(centre) : Transform();
      Eigen::Vector2d on;
      if (disk && i % 3 != 0) {
        const double along_y = unit(rng);
        on = Eigen::Vector2d(unit(rng), along_y).normalized() * (1 + std::ldexp(unit(rng), -rim_exponent(rng)));
      } else {
        const double y = unit(rng);
        on = Eigen::Vector2d(unit(rng), y) * 1.5;
      }
      const Eigen::Vector3d target = (m.world_from_object() * Eigen::Vector4d(on.x(), on.y(), 0, 1)).head<3>();
      const Eigen::Vector3d d = cases::drawn_vector([&] { return unit(rng); }).normalized();
      const double distance = std::exp2(-60 + 76 * (unit(rng) + 1) / 2);
      Ray ray{target - distance * d, d};
      const int bound = pick(rng);
      if (bound == 1) ray.t_max = distance * (1 + near_ulps(rng) * 0x1p-52);
      if (bound == 2) ray.t_min = distance * (1 + near_ulps(rng) * 0x1p-52);
      const cases::Case c{nlohmann::json(i), disk ? cases::AnyShape(Disk{}) : cases::AnyShape(Plane{}), m, ray};
      CAPTURE(disk, i, centre.transpose(), ray.origin.transpose(), ray.direction.transpose(), ray.t_min, ray.t_max);
      ++cases;
      CertifiedAnswer a;
      const bool done = disk ? detail::certified_axis_crossing<true>(m, ray, a) : detail::certified_axis_crossing<false>(m, ray, a);
      if (!done) continue;
      ++decided;
      if (!(disk ? check_decided_answer<Disk>(c, a) : check_decided_answer<Plane>(c, a))) {
        ++misses;
        continue;
      }
      ++hits;
      if (translated) ++translated_hits;
    }
    // Coverage: most cases decided here, both outcomes, hits under translation; and some left
    // to the static filter (a bound that decided everything would be suspect on these rays).
    // Measured: 10 269 of 12 000 plane and 9270 of 12 000 disk rays decided, 6672 and 2556 hits,
    // 3306 and 1358 of them translated (10 408, 9716, 6724, 2729, 3358 and 1420 before the one
    // radius of certified_axis_crossing, 3u·|t̃| rather than place()'s 2u·|t̃| under translation;
    // the disk's 9577, 2710 and 1401 before its rim margin from the origin alone, 2026-12-24,
    // and 9272, 2558 and 1360 before its inside test against fl(1 − 2w)).
    CAPTURE(disk, cases, decided, hits, misses, translated_hits);
    CHECK(decided > cases / 2);
    CHECK(decided < cases);
    CHECK(hits > 1000);
    CHECK(misses > 1000);
    CHECK(translated_hits > 500);
  }
}

namespace {

/// How many of a test's disk rays certified_axis_crossing decided, and how.
struct AxisCounts {
  long cases = 0, decided = 0, hits = 0, misses = 0;
};

/// One disk ray under `m` through detail::certified_axis_crossing alone: when it decides, the
/// decision must be the reference's and its enclosure hold (check_decided_answer).
void check_axis_disk_ray(int id, const Transform& m, const Ray& ray, AxisCounts& n) {
  ++n.cases;
  CertifiedAnswer a;
  if (!detail::certified_axis_crossing<true>(m, ray, a)) return;
  ++n.decided;
  const cases::Case c{nlohmann::json(id), cases::AnyShape(Disk{}), m, ray};
  if (check_decided_answer<Disk>(c, a)) {
    ++n.hits;
  } else {
    ++n.misses;
  }
}

}  // namespace

TEST_CASE("Certified, the disk's identity and translation path: rims reached from the axis", "[certified][reference]") {
  // Origins on the disk's axis (the rim bound's origin term u·max|õ_i| is then zero) at
  // heights from 2^-4 to 2^30, rays aimed within 64 ulps of the rim, so that what decides is
  // t̃'s error carried along v into the point and the squares' roundings. Every decision must
  // be the reference's and every enclosure hold (check_decided_answer). Checked by breaking
  // the code: with the rim margin's constant term zeroed, decisions here go wrong. Most of
  // that term guards a worst case of aligned roundings that random rays do not reach: cut
  // from 19u to u, no decision here went wrong.
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> rim_ulps(-64, 64);
  AxisCounts n;
  for (int i = 0; i < 8000; ++i) {
    const bool translated = i % 2 == 1;
    // Translations by small integers, so that the object origin o − c stays on the axis exactly.
    const Eigen::Vector3d centre = translated ? Eigen::Vector3d(std::round(8 * unit(rng)), std::round(8 * unit(rng)),
                                                                std::round(8 * unit(rng)))
                                              : Eigen::Vector3d::Zero();
    const Transform m = translated ? Transform::translate(centre) : Transform();
    const double angle = 3.141592653589793 * unit(rng);
    const double radius = 1 + rim_ulps(rng) * 0x1p-53;
    const double height = (unit(rng) < 0 ? -1 : 1) * std::exp2(-4 + 34 * (unit(rng) + 1) / 2);
    const Eigen::Vector3d origin = centre + Eigen::Vector3d(0, 0, height);
    const Eigen::Vector3d target = centre + Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), 0);
    // Scaled, so that t̃ = fl(−õ_z/v_z) rounds (t = 1 exactly would carry no error into the point).
    const Ray ray{origin, (target - origin) * (1.75 + unit(rng))};
    CAPTURE(i, centre.transpose(), ray.origin.transpose(), ray.direction.transpose());
    check_axis_disk_ray(i, m, ray, n);
  }
  // Coverage: both outcomes decided, and many left undecided (the rays are within the bound's
  // reach of the rim by construction). Measured: 5687 of 8000 decided, 2883 hits (7084 and
  // 3600 before the rim margin from the origin alone, 2026-12-24, which is looser here).
  CAPTURE(n.cases, n.decided, n.hits, n.misses);
  CHECK(n.hits > 1000);
  CHECK(n.misses > 1000);
  CHECK(n.decided < n.cases);
}

TEST_CASE("Certified, the disk's identity and translation path: a subnormal t and a direction near the largest double",
          "[certified][reference]") {
  // t̃ = fl(õ_z/|v_z|) below 2^-1022, where its rounding is absolute (up to 2^-1075), times
  // v_x, v_y near 2^1023: the point then carries up to 2^-51 of that error, which the rim
  // margin's a + 1 holds (certified.hpp). Rays aimed within 2^-40 to 2^-52 of the rim, under
  // the identity and integer translations (exact, so õ = o − c). Every decision must be the
  // reference's and every enclosure hold. The random rays here do not reach that worst case:
  // with the + 1 left out of the margin (19u → 11u), none of these decisions went wrong.
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> rim_exponent(40, 52);
  AxisCounts n;
  for (int i = 0; i < 4000; ++i) {
    const bool translated = i % 2 == 1;
    // In the plane only: a z shift would swallow the origin's height.
    const Eigen::Vector3d centre =
        translated ? Eigen::Vector3d(std::round(8 * unit(rng)), std::round(8 * unit(rng)), 0) : Eigen::Vector3d::Zero();
    const Transform m = translated ? Transform::translate(centre) : Transform();
    const double angle = 3.141592653589793 * unit(rng);
    const double radius = 1 + unit(rng) * std::ldexp(1.0, -rim_exponent(rng));
    const Eigen::Vector2d target(radius * std::cos(angle), radius * std::sin(angle));
    // The direction's in-plane part near 2^1023, its z part small: t* = o_z/|v_z| ≈ 2^-1023.
    const double height = std::ldexp(1 + (unit(rng) + 1) / 2, -1022);  // o_z, a normal double
    const double vz = -(3 + unit(rng));
    const Eigen::Vector2d along = std::ldexp(1.0, 1023) * Eigen::Vector2d(unit(rng), unit(rng));
    const Eigen::Vector2d start = target - height / -vz * along;
    const Ray ray{centre + Eigen::Vector3d(start.x(), start.y(), height), Eigen::Vector3d(along.x(), along.y(), vz)};
    const double t = (0.0 - (ray.origin.z() + m.object_from_world()(2, 3))) / vz;  // the kernel's t̃
    REQUIRE(t > 0);
    REQUIRE(t < 0x1p-1022);  // the premise: subnormal
    CAPTURE(i, centre.transpose(), ray.origin.transpose(), ray.direction.transpose());
    check_axis_disk_ray(i, m, ray, n);
  }
  // Coverage: both outcomes decided, some left undecided. Measured: 2186 of 4000 decided,
  // 1110 hits (2190 and 1114 before the inside test against fl(1 − 2w), whose threshold
  // rounded to nearest can fall on the very s̃ of a ray aimed at the rim).
  CAPTURE(n.cases, n.decided, n.hits, n.misses);
  CHECK(n.hits > 500);
  CHECK(n.misses > 500);
  CHECK(n.decided < n.cases);
}

TEST_CASE("Certified, the box under identity and translation: the filter's own radius, right decisions",
          "[certified][reference]") {
  // detail::certified_unrotated alone, whose radius is u·‖õ‖∞ from the kernel's own object
  // origin rather than the prepared bound's. The object-space rays of every family's box cases
  // (grazing edges and corners, starting on faces, far, axis-aligned), placed in the world by
  // translations of mixed magnitude (up to 2^20, so that o − c rounds) or the identity, with
  // t_min or t_max within a few ulps of the fast t on a third of them. What it decides must be
  // the reference's, its enclosure must hold, a decided hit must be the fast kernel's.
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> near_ulps(-3, 3), pick(0, 2);
  long cases = 0, decided = 0, hits = 0, misses = 0, translated_decided = 0;
  for (const std::string& family : cases::suite_names()) {
    int i = 0;
    for (const cases::Case& source : cases::suite_cases(family, "box", 1500, 20261222)) {
      const Ray object_ray = to_object_space(source.transform, source.ray);
      const bool translated = i++ % 2 == 1;
      const Eigen::Vector3d centre =
          translated ? cases::drawn_vector([&] { return unit(rng) * std::exp2(20 * unit(rng)); }) : Eigen::Vector3d::Zero();
      const Transform m = translated ? Transform::translate(centre) : Transform();
      Ray ray{object_ray.origin + centre, object_ray.direction, object_ray.t_min, object_ray.t_max};
      const std::optional<double> t = intersect_t(Instance{Box{}, m}, ray);
      const int bound = pick(rng);
      if (t && bound == 1) ray.t_max = *t * (1 + near_ulps(rng) * 0x1p-52);
      if (t && bound == 2) ray.t_min = *t * (1 + near_ulps(rng) * 0x1p-52);
      const cases::Case c{source.id, Box{}, m, ray};
      CAPTURE(family, c.id, centre.transpose(), ray.origin.transpose(), ray.direction.transpose(), ray.t_min, ray.t_max);
      ++cases;
      CertifiedAnswer a;
      if (!detail::certified_unrotated(Instance{Box{}, m}, ray, a)) continue;
      ++decided;
      if (translated) ++translated_decided;
      if (check_decided_answer<Box>(c, a)) {
        ++hits;
      } else {
        ++misses;
      }
    }
  }
  // Coverage: most decided, both outcomes, translated cases among them, and some left over.
  // Measured: 6621 of 12 000 decided, 2874 hits and 3747 misses, 3985 of them translated.
  CAPTURE(cases, decided, hits, misses, translated_decided);
  CHECK(decided > cases / 2);
  CHECK(decided < cases);
  CHECK(hits > 1000);
  CHECK(misses > 1000);
  CHECK(translated_decided > cases / 4);
}

TEST_CASE("Certified, the box's, cylinder's and cone's static filters: right decisions, enclosures that hold",
          "[certified][reference]") {
  // The counts only check coverage (decided on 8 families x 1000 cases: box 5627, cylinder
  // 5643, cone 5578 when last measured): both outcomes reached, every benign case decided.
  for (const FilterCounts& n : {check_static_filter<Box>(1000, 20261212),
                                check_static_filter<Cylinder>(1000, 20261212),
                                check_static_filter<Cone>(1000, 20261212)}) {
    CHECK(n.decided > 5000);
    CHECK(n.hits > 1000);
    CHECK(n.misses > 1000);
    CHECK(n.benign_decided >= n.benign - 1);
  }
}

TEST_CASE("Certified, the mesh's static filter: right decisions, enclosures that hold, the fast kernel's face",
          "[certified][reference]") {
  // The counts only check coverage: both outcomes reached, every benign case decided.
  const FilterCounts n = check_static_filter<Mesh>(1000, 20261213);
  CHECK(n.decided > 5000);
  CHECK(n.hits > 1000);
  CHECK(n.misses > 1000);
  CHECK(n.benign_decided >= n.benign - 1);
}
