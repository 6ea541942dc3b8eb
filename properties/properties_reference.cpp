// Property suite: the fast kernel agrees with the exact reference within the derived bounds.
#include <catch2/catch.hpp>
#include <cstring>
#include <rapidcheck/catch.h>
#include <tuple>

#include "check.hpp"
#include "generators.hpp"
#include "rayform/certified.hpp"
#include "rayform_testing/fast_bounds.hpp"

using namespace rayform;
using namespace rayform::properties;

TEST_CASE("Properties, the fast kernel agrees with the exact reference", "[properties][reference]") {
  rc::prop("hit/miss where separated from tangency, t within the first-order bound", [] {
    const auto b = *seed_order_transform();
    const Ray ray = *aimed_ray(b.transform);
    const auto exact = reference::intersect(Sphere{}, b.transform, ray);
    const auto fast = intersect(Instance{Sphere{}, b.transform}, ray);
    const auto bounds = testing::fast_bounds(b.transform, ray, exact);
    RC_PRE(std::abs(*exact.tangency_margin) > bounds.tangency);
    RC_ASSERT(fast.has_value() == exact.hit.has_value());
    if (!exact.hit) return;
    const double t = exact.hit->rounded.t;
    RC_ASSERT(std::abs(fast->t - t) <= bounds.t + 0.5 * (std::nextafter(t, INFINITY) - t));
  });
}

namespace {

/// The reference's answer and the fast kernel's for a shape case.
std::pair<reference::Answer, std::optional<Hit>> both(const cases::AnyShape& shape, const Transform& m, const Ray& ray) {
  return std::visit(
      [&](const auto& s) { return std::make_pair(reference::intersect(s, m, ray), intersect(Instance{s, m}, ray)); },
      shape);
}

double t_bound(const cases::AnyShape& shape, const Transform& m, const Ray& ray, const reference::Answer& a) {
  const double t = a.hit->rounded.t;
  return std::visit([&](const auto& s) { return testing::fast_t_bound(s, m, ray, a); }, shape) +
         0.5 * (std::nextafter(std::abs(t), INFINITY) - std::abs(t));
}

/// Whether the object-space line's error stays below half the construction margin of 0.1
/// over the stretch that decides the answer (t up to 40/|v'|: origins at most 33 from the centre;
/// far origins are scaled to stay there in units of |v'|).
bool within_margin(const Transform& m, const Ray& ray) {
  const auto [d_o, d_v] = testing::object_ray_errors(m, ray.origin, ray.direction);
  const Ray r = to_object_space(m, ray);
  const double reach = (r.origin.norm() + 3) / r.direction.norm();
  return d_o + reach * d_v < 0.05;
}

}  // namespace

TEST_CASE("Properties, every primitive agrees with the exact reference", "[properties][reference]") {
  rc::prop("hit/miss where decided by construction, t within the derived bound", [] {
    const auto c = *shape_case(seed_order_transform());
    RC_TAG(c.shape_name, to_string(c.kind));
    const auto [exact, fast] = both(c.shape, c.built.transform, c.ray);
    if (decided(c.kind) && within_margin(c.built.transform, c.ray)) {
      RC_ASSERT(exact.hit.has_value() == (c.kind != RayKind::missing));
      RC_ASSERT(fast.has_value() == exact.hit.has_value());
    }
    if (!exact.hit || !fast || !decided(c.kind)) return;
    RC_ASSERT(std::abs(fast->t - exact.hit->rounded.t) <= t_bound(c.shape, c.built.transform, c.ray, exact));
  });
}

TEST_CASE("Properties, moving the origin back along v by s shifts t by s", "[properties][reference]") {
  rc::prop("t(o − s·v, t_min = s) = t(o) + s, on exactly representable rays", [] {
    const auto c = *shape_case(seed_order_transform());
    RC_PRE(decided(c.kind));
    // Origin and direction on the grid 2^-20 (|o| < 2^30, |v| < 2^20 here), s a small integer:
    // o − s·v is then exact, so both rays lie on the same exact line and t_min = s cuts it
    // at the same point as t_min = 0 did; the exact answers differ by s exactly.
    const auto grid = [](const Eigen::Vector3d& x) { return x.unaryExpr([](double e) { return std::ldexp(std::round(std::ldexp(e, 20)), -20); }); };
    const Ray ray{grid(c.ray.origin), grid(c.ray.direction)};
    RC_PRE(!ray.direction.isZero(0.0) && ray.origin.cwiseAbs().maxCoeff() < 0x1p30 &&
           ray.direction.cwiseAbs().maxCoeff() < 0x1p20);
    const double s = *rc::gen::inRange(1, 9);
    const Ray moved{ray.origin - s * ray.direction, ray.direction, s};
    const auto [exact, fast] = both(c.shape, c.built.transform, ray);
    const auto [exact_moved, fast_moved] = both(c.shape, c.built.transform, moved);
    RC_ASSERT(exact.hit.has_value() == exact_moved.hit.has_value());
    if (!exact.hit) return;
    RC_PRE(fast.has_value() && fast_moved.has_value());
    const double allowed = t_bound(c.shape, c.built.transform, ray, exact) +
                           t_bound(c.shape, c.built.transform, moved, exact_moved) +
                           0.5 * (std::nextafter(fast->t + s, INFINITY) - (fast->t + s));
    RC_ASSERT(std::abs(fast_moved->t - (fast->t + s)) <= allowed);
  });
}

TEST_CASE("Properties, certified decisions equal the reference's and its enclosure holds", "[properties][reference]") {
  rc::prop("every primitive, every ray kind, including grazing and boundary rays", [] {
    const auto c = *shape_case(arbitrary_order_transform());
    RC_TAG(c.shape_name, to_string(c.kind));
    std::visit(
        [&](const auto& shape) {
          const auto exact = reference::intersect(shape, c.built.transform, c.ray);
          const CertifiedAnswer answer = intersect_certified(Instance{shape, c.built.transform}, c.ray);
          RC_ASSERT(answer.hit.has_value() == exact.hit.has_value());
          if (!exact.hit) return;
          RC_ASSERT(answer.t_lo <= exact.hit->t_floor);  // t_lo ≤ t exactly
          RC_ASSERT(answer.t_hi >= exact.hit->t_ceil);   // t_hi ≥ t exactly
          RC_ASSERT(answer.t_lo <= answer.hit->t && answer.hit->t <= answer.t_hi);
          RC_ASSERT(!cases::compare(answer.hit, exact).wrong_root);
        },
        c.shape);
  });
}

TEST_CASE("Properties, the accurate mode is faithful where the case is decided", "[properties][reference]") {
  // Transforms of every kind the accurate mode has its own path for: the seed order (rigid,
  // similarity or affine: the refined object point, the faces' world-space planes, and the
  // sphere's world-space quadric under rigid and similarity transforms), a
  // translation alone and the identity (the pairs, and the faces' division with its
  // remainder). Each case also through a prepared instance, which must answer alike, bit for bit.
  const auto transforms = rc::gen::oneOf(
      seed_order_transform(),
      rc::gen::map(rc::gen::tuple(uniform(-1e6, 1e6), uniform(-1e6, 1e6), uniform(-1e6, 1e6)),
                   [](const std::tuple<double, double, double>& v) {
                     return build({{4, {std::get<0>(v), std::get<1>(v), std::get<2>(v)}}});
                   }),
      rc::gen::just(build({})));
  rc::prop("hit/miss as the reference's, t within one ulp of the exact t", [transforms] {
    const auto c = *shape_case(transforms);
    RC_TAG(c.shape_name, to_string(c.built.transform.kind()));
    // The mode's promise covers well-conditioned cases: answers known by construction, with the
    // object-space line's error below half the margin.
    RC_PRE(decided(c.kind) && within_margin(c.built.transform, c.ray));
    const auto [exact, accurate, prepared] = std::visit(
        [&](const auto& s) {
          const Instance instance{s, c.built.transform};
          return std::make_tuple(reference::intersect(s, c.built.transform, c.ray), intersect_accurate(instance, c.ray),
                                 intersect_accurate(prepare_accurate(instance), c.ray));
        },
        c.shape);
    RC_LOG() << c.shape_name << " " << to_string(c.kind) << " " << to_string(c.built.transform.kind()) << "\n"
             << c.built.transform.world_from_object() << "\norigin " << c.ray.origin.transpose() << " direction "
             << c.ray.direction.transpose() << "\n";
    RC_ASSERT(accurate.has_value() == exact.hit.has_value());
    // A prepared instance (the face planes formed once) answers as the unprepared one.
    RC_ASSERT(prepared.has_value() == accurate.has_value());
    if (!exact.hit) return;
    RC_LOG() << "t " << accurate->t << " exact " << exact.hit->rounded.t << " prepared " << prepared->t << "\n";
    RC_ASSERT(ulp_distance(accurate->t, exact.hit->rounded.t) <= 1U);
    RC_ASSERT(std::memcmp(&prepared->t, &accurate->t, sizeof(double)) == 0);
    RC_ASSERT(std::memcmp(prepared->point.data(), accurate->point.data(), 3 * sizeof(double)) == 0);
    RC_ASSERT(std::memcmp(prepared->normal.data(), accurate->normal.data(), 3 * sizeof(double)) == 0);
    RC_ASSERT(std::memcmp(prepared->object_point.data(), accurate->object_point.data(), 3 * sizeof(double)) == 0);
  });
}
