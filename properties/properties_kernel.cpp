// Property suites of the kernel: invariants of transforms and of the transformed sphere.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include "generators.hpp"
#include "rayform/baselines.hpp"
#include "rayform_testing/error_bounds.hpp"

using namespace rayform;
using namespace rayform::properties;

namespace {

/// Elementwise magnitudes of a transform's factor chain, |Fk|·…·|F1| and |F1⁻¹|·…·|Fk⁻¹|,
/// multiplied in the order given: what the rounding error of fl(M)·fl(M⁻¹) (forward_first) or
/// fl(M⁻¹)·fl(M) is proportional to.
Eigen::Matrix4d chain_magnitude(const BuiltTransform& b, bool forward_first) {
  Eigen::Matrix4d forward = Eigen::Matrix4d::Identity(), inverse = Eigen::Matrix4d::Identity();
  for (const Step& s : b.steps) {
    const Transform t = step_transform(s);
    forward = t.world_from_object().cwiseAbs() * forward;
    inverse = inverse * t.object_from_world().cwiseAbs();
  }
  return forward_first ? Eigen::Matrix4d(forward * inverse) : Eigen::Matrix4d(inverse * forward);
}

/// Angle between two vectors, accurate for small angles.
double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

/// Bound on the angle between the kernel's normal and the normalised gradient computed
/// independently at the kernel's own world point. The object point p' and the world point
/// x = o + t·v are consistent to |M|(δo + |t|δv) + gamma(4)(|o| + |t||v|) (world units);
/// through M⁻¹ that is at most κ(A) times as much relative to |p'| ≈ 1 once divided by |A|.
/// The gradient direction A⁻ᵀ·y moves by at most κ(A) times the relative change of y, and the
/// LU solve and normalisations add gamma(16)·κ(A). Doubled for second-order terms.
double normal_angle_bound(const Transform& m, const Ray& ray, double t) {
  const auto [d_o, d_v] = testing::object_ray_errors(m, ray.origin, ray.direction);
  const double kappa = testing::condition_number(m);
  const Eigen::Matrix3d a = m.world_from_object().topLeftCorner<3, 3>();
  const Eigen::Matrix3d x = m.object_from_world().topLeftCorner<3, 3>();
  const double norm_x = x.cwiseAbs().rowwise().sum().maxCoeff() * 1.7320508075688772;
  const double world_gap = a.cwiseAbs().rowwise().sum().maxCoeff() * 1.7320508075688772 * (d_o + std::abs(t) * d_v) +
                           gamma(4) * (ray.origin.norm() + std::abs(t) * ray.direction.norm() +
                                       m.world_from_object().topRightCorner<3, 1>().norm());
  const double relative = norm_x * world_gap + d_o + std::abs(t) * d_v + gamma(4);
  return 2 * kappa * (relative + gamma(16));
}

/// The normal of the world implicit F(x) = |M⁻¹(x − c)|² − 1 at x, with M⁻¹ applied by
/// solving with M itself (LU), so it shares no arithmetic with the kernel's inverse.
Eigen::Vector3d implicit_gradient(const Transform& m, const Eigen::Vector3d& x) {
  const Eigen::Matrix3d a = m.world_from_object().topLeftCorner<3, 3>();
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(a);
  const Eigen::Vector3d y = lu.solve(x - m.world_from_object().topRightCorner<3, 1>());
  return Eigen::PartialPivLU<Eigen::Matrix3d>(a.transpose()).solve(y).normalized();
}

}  // namespace

TEST_CASE("Properties, M·M⁻¹ and M⁻¹·M are the identity within the chain bound", "[properties]") {
  const auto check = [](const BuiltTransform& b) {
    const Eigen::Matrix4d& f = b.transform.world_from_object();
    const Eigen::Matrix4d& g = b.transform.object_from_world();
    // k steps give 2k factors, each entry within 2u of exact (cos, sin, 1/x), multiplied by
    // 4-term dot products: Higham Lemma 3.5 over the chain gives gamma(6·2k)·chain magnitude.
    const int k = static_cast<int>(b.steps.size());
    const Eigen::Matrix4d forward_bound = gamma(12 * k) * chain_magnitude(b, true);
    const Eigen::Matrix4d inverse_bound = gamma(12 * k) * chain_magnitude(b, false);
    RC_ASSERT(((f * g - Eigen::Matrix4d::Identity()).cwiseAbs().array() <= forward_bound.array()).all());
    RC_ASSERT(((g * f - Eigen::Matrix4d::Identity()).cwiseAbs().array() <= inverse_bound.array()).all());
  };
  rc::prop("seed order", [&] { check(*seed_order_transform()); });
  rc::prop("arbitrary order", [&] { check(*arbitrary_order_transform()); });
}

TEST_CASE("Properties, t is the same in world and object space", "[properties]") {
  rc::prop("o + t·v equals M·(o' + t·v')", [] {
    const auto b = *seed_order_transform();
    const Ray ray = *aimed_ray(b.transform);
    const auto hit = intersect(Instance{Sphere{}, b.transform}, ray);
    RC_ASSERT(hit.has_value());
    const Eigen::Matrix4d& f = b.transform.world_from_object();
    const Eigen::Vector3d mapped = f.topLeftCorner<3, 3>() * hit->object_point + f.topRightCorner<3, 1>();
    // Both are images of the same t: they differ by M applied to the object ray's error
    // (|A|·(δo + |t|δv)), the rounding of M·p' (gamma(4)·(|A||p'| + |c|)) and of o + t·v
    // (gamma(2)·(|o| + |t||v|)); doubled for second-order terms.
    const auto [d_o, d_v] = testing::object_ray_errors(b.transform, ray.origin, ray.direction);
    const double norm_a = f.topLeftCorner<3, 3>().cwiseAbs().rowwise().sum().maxCoeff() * 1.7320508075688772;
    const double t = std::abs(hit->t);
    const double bound = 2 * (norm_a * (d_o + t * d_v + gamma(2) * (hit->object_point.norm() + 1)) +
                              gamma(4) * (norm_a * hit->object_point.norm() + f.topRightCorner<3, 1>().norm()) +
                              gamma(2) * (ray.origin.norm() + t * ray.direction.norm()));
    RC_ASSERT((mapped - hit->point).norm() <= bound);
  });
}

TEST_CASE("Properties, world normals are unit and perpendicular to the world surface", "[properties]") {
  rc::prop("unit length", [] {
    const auto b = *arbitrary_order_transform();
    const Ray ray = *aimed_ray(b.transform);
    const auto hit = intersect(Instance{Sphere{}, b.transform}, ray);
    RC_ASSERT(hit.has_value());
    // n/|n|: |n| has relative error ≤ gamma(3) (squares, sums, sqrt), the division one more u.
    RC_ASSERT(std::abs(hit->normal.norm() - 1) <= gamma(4));
  });
  rc::prop("perpendicular to M·(object tangents)", [] {
    const auto b = *seed_order_transform();
    const Ray ray = *aimed_ray(b.transform);
    const auto hit = intersect(Instance{Sphere{}, b.transform}, ray);
    RC_ASSERT(hit.has_value());
    const Eigen::Vector3d p = hit->object_point.normalized();
    const Eigen::Vector3d t1 = p.unitOrthogonal(), t2 = p.cross(t1);
    const Eigen::Matrix3d a = b.transform.world_from_object().topLeftCorner<3, 3>();
    const double bound = normal_angle_bound(b.transform, ray, hit->t);
    for (const Eigen::Vector3d& tangent : {Eigen::Vector3d(a * t1), Eigen::Vector3d(a * t2)}) {
      RC_ASSERT(std::abs(hit->normal.dot(tangent.normalized())) <= bound);
    }
  });
}

TEST_CASE("Properties, non-uniform scale: the normal is the implicit gradient, and seed is not",
          "[properties]") {
  rc::prop("kernel normal equals the normalised world gradient", [] {
    const auto b = *seed_order_transform();
    const Ray ray = *aimed_ray(b.transform);
    const auto hit = intersect(Instance{Sphere{}, b.transform}, ray);
    RC_ASSERT(hit.has_value());
    RC_ASSERT(angle(hit->normal, implicit_gradient(b.transform, hit->point)) <=
              normal_angle_bound(b.transform, ray, hit->t));
  });
  // The same property run against the seed baseline (normal through M) must be refuted by
  // RapidCheck whenever the scale is non-uniform: the property has teeth. Moderate scales and
  // translations keep the bound far below the seed's error (tenths of a radian).
  const auto non_uniform = rc::gen::suchThat(seed_order_transform(1, 10), [](const BuiltTransform& b) {
    const Eigen::Vector3d s = b.steps.front().value;
    return s.maxCoeff() > 2 * s.minCoeff();
  });
  const bool seed_passes = rc::check("seed baseline normal equals the gradient", [&] {
    const auto b = *non_uniform;
    const Ray ray = *aimed_ray(b.transform);
    const auto hit = baseline::intersect_seed(Instance{Sphere{}, b.transform}, ray);
    RC_ASSERT(hit.has_value());
    RC_ASSERT(angle(hit->normal, implicit_gradient(b.transform, hit->point)) <=
              normal_angle_bound(b.transform, ray, hit->t));
  });
  CHECK_FALSE(seed_passes);
}

TEST_CASE("Properties, scaling the direction by 2^k divides t by 2^k exactly", "[properties]") {
  rc::prop("t(2^k·v) = t(v)/2^k", [] {
    const auto b = *seed_order_transform();
    const Ray ray = *aimed_ray(b.transform);
    const int k = *rc::gen::inRange(-20, 21);
    const auto base = intersect(Instance{Sphere{}, b.transform}, ray);
    const auto scaled = intersect(Instance{Sphere{}, b.transform}, Ray{ray.origin, std::ldexp(1.0, k) * ray.direction});
    RC_ASSERT(base.has_value());
    RC_ASSERT(scaled.has_value());
    // Every intermediate scales by a power of two: exact barring underflow, which the ranges
    // of the generators (|v| ≥ 10^-3·10^-3, k ≥ −20) keep far away.
    RC_ASSERT(scaled->t == std::ldexp(base->t, -k));
  });
}

TEST_CASE("Properties, composition and inversion", "[properties]") {
  rc::prop("(A·B) applied to a point equals A applied after B", [] {
    const auto a = *arbitrary_order_transform();
    const auto b = *arbitrary_order_transform();
    const Eigen::Vector4d p(*uniform(-10, 10), *uniform(-10, 10), *uniform(-10, 10), 1);
    const Transform ab = a.transform * b.transform;
    const Eigen::Vector4d direct = ab.world_from_object() * p;
    const Eigen::Vector4d staged = a.transform.world_from_object() * (b.transform.world_from_object() * p);
    // Two 4-term products either way, plus the product forming A·B: gamma(12) of the magnitudes.
    const Eigen::Vector4d bound = gamma(12) * (a.transform.world_from_object().cwiseAbs() *
                                               (b.transform.world_from_object().cwiseAbs() * p.cwiseAbs()));
    RC_ASSERT(((direct - staged).cwiseAbs().array() <= bound.array()).all());
  });
  rc::prop("(A·B)⁻¹ = B⁻¹·A⁻¹ and inverse() twice is the identity", [] {
    const auto a = *arbitrary_order_transform();
    const auto b = *arbitrary_order_transform();
    const Transform ab = a.transform * b.transform;
    RC_ASSERT(ab.inverse().world_from_object() ==
              Eigen::Matrix4d(b.transform.object_from_world() * a.transform.object_from_world()));
    RC_ASSERT(ab.inverse().inverse().world_from_object() == ab.world_from_object());
    RC_ASSERT(ab.inverse().inverse().object_from_world() == ab.object_from_world());
  });
}

TEST_CASE("Properties, occluded agrees with intersect", "[properties]") {
  rc::prop("aimed rays and arbitrary rays", [] {
    const auto b = *arbitrary_order_transform();
    const Ray aimed = *aimed_ray(b.transform);
    const Ray any{aimed.origin, Eigen::Vector3d(*uniform(-1, 1), *uniform(-1, 1), *uniform(-1, 1) + 1e-3),
                  *uniform(0, 10), *rc::gen::element(INFINITY, 50.0)};
    for (const Ray& ray : {aimed, any}) {
      const Instance<Sphere> sphere{Sphere{}, b.transform};
      RC_ASSERT(occluded(sphere, ray) == intersect(sphere, ray).has_value());
    }
  });
}
