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

/// A transform from `transforms`, a ray aimed at the sphere it places, and the kernel's hit.
struct AimedHit {
  BuiltTransform built;
  Ray ray;
  Hit hit;
};

AimedHit aimed_hit(const rc::Gen<BuiltTransform>& transforms) {
  const auto built = *transforms;
  const Ray ray = *aimed_ray(built.transform);
  const auto hit = intersect(Instance{Sphere{}, built.transform}, ray);
  RC_ASSERT(hit.has_value());  // aimed rays pass through the object's inside: they must hit
  return {built, ray, *hit};
}

/// testing::world_gap at a kernel hit: the object point taken to the world against the world
/// point, both from the same t.
double world_gap(const Transform& m, const Ray& ray, const Hit& hit) {
  return testing::world_gap(m, ray.origin, ray.direction, hit.t, hit.object_point, hit.point);
}

/// Bound on the angle between the kernel's normal, ∝ fl(X_kᵀ·p') with the kernel's inverse
/// X_k, and the exact gradient direction A⁻ᵀ·y at the kernel's world point, y = A⁻¹(x − c).
/// The direction of B·w moves by at most κ₂(B) times a relative change of w or of B, and
/// κ₂ ≤ 3·κ∞ for 3x3 matrices. Relative changes: |y − p'|/|p'| ≤ ‖A⁻¹‖₂·world_gap/|p'|; X_k
/// against A⁻¹ (inverse_relative_error); the product and normalisation, gamma(3); the two LU
/// solves of implicit_gradient, backward stable with a small growth factor, gamma(16) each.
/// Doubled for second-order terms.
double normal_angle_bound(const Transform& m, const AimedHit& h) {
  const double kappa = 3 * testing::condition_number(m);
  const double norm_inverse =
      testing::k_root3 * testing::infinity_norm(m.object_from_world().topLeftCorner<3, 3>()) *
      (1 + testing::inverse_relative_error(m));
  const double moved = norm_inverse * world_gap(m, h.ray, h.hit) / h.hit.object_point.norm();
  return 2 * kappa * (moved + testing::inverse_relative_error(m) + gamma(3) + 2 * gamma(16));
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

TEST_CASE("Properties, from_matrix: M·M⁻¹ and M⁻¹·M are the identity within the adjugate bound", "[properties]") {
  rc::prop("random matrices with κ∞ up to about 10^6", [] {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 4; ++j) m(i, j) = *uniform(-1, 1) * (j == 3 ? 1e3 : *log_uniform(-3, 3));
    }
    Transform t;
    try {
      t = Transform::from_matrix(m);
    } catch (const InvalidTransform&) {
      RC_DISCARD("refused as singular or numerically singular");
    }
    const double kappa = testing::condition_number(t);
    RC_PRE(kappa <= 1e6);
    RC_LOG() << "M =\n" << m << "\nkappa " << kappa << "\n";
    // The adjugate inverse X's residuals A·X − I and X·A − I are both within gamma(12)·κ∞
    // (Higham §14.1; A·adj(A) = adj(A)·A = det·I makes the bound two-sided). The inverse's
    // translation −fl(X·t) rounds by gamma(3)·|X||t|, which either product multiplies by |A|
    // or |X|: for that column the chained magnitudes |X||t| and |A||X||t| stand in. Measuring a
    // product in double rounds by gamma(5) of the magnitudes (four products and sums, and −1),
    // doubled for the translation column's chain. A left residual that grows as κ²u (what a
    // residual-refinement step in double gives) breaks this.
    const Eigen::Matrix4d& f = t.world_from_object();
    const Eigen::Matrix4d& g = t.object_from_world();
    const double r0 = gamma(12) * kappa;
    Eigen::Matrix4d g_chain = g.cwiseAbs();
    g_chain.topRightCorner<3, 1>() = g.topLeftCorner<3, 3>().cwiseAbs() * f.topRightCorner<3, 1>().cwiseAbs();
    Eigen::Matrix4d forward_bound = (2 * gamma(5) * (f.cwiseAbs() * g_chain).array() + r0).matrix();
    forward_bound.row(3).setZero();  // the bottom rows are exact: [0,0,0,1] both
    // A·(−X·t) + t = −(A·X − I)·t: the right residual, times |t|.
    forward_bound.topRightCorner<3, 1>().array() += r0 * f.topRightCorner<3, 1>().cwiseAbs().sum();
    Eigen::Matrix4d inverse_bound = (2 * gamma(5) * (g_chain * f.cwiseAbs()).array() + r0).matrix();
    inverse_bound.row(3).setZero();
    inverse_bound.topRightCorner<3, 1>() += 2 * gamma(5) * g.topLeftCorner<3, 3>().cwiseAbs() * f.topRightCorner<3, 1>().cwiseAbs();
    RC_ASSERT(((f * g - Eigen::Matrix4d::Identity()).cwiseAbs().array() <= forward_bound.array()).all());
    RC_ASSERT(((g * f - Eigen::Matrix4d::Identity()).cwiseAbs().array() <= inverse_bound.array()).all());
  });
}

TEST_CASE("Properties, t is the same in world and object space", "[properties]") {
  rc::prop("o + t·v equals M·(o' + t·v')", [] {
    const AimedHit h = aimed_hit(seed_order_transform());
    const Eigen::Matrix4d& f = h.built.transform.world_from_object();
    const Eigen::Vector3d mapped = f.topLeftCorner<3, 3>() * h.hit.object_point + f.topRightCorner<3, 1>();
    RC_ASSERT((mapped - h.hit.point).norm() <= world_gap(h.built.transform, h.ray, h.hit));
  });
}

TEST_CASE("Properties, world normals are unit and perpendicular to the world surface", "[properties]") {
  rc::prop("unit length", [] {
    const AimedHit h = aimed_hit(arbitrary_order_transform());
    // n/|n|: |n| has relative error ≤ gamma(3) (squares, sums, sqrt), the division one more u;
    // measuring |n̂| here adds gamma(3) more.
    RC_ASSERT(std::abs(h.hit.normal.norm() - 1) <= gamma(7));
  });
  rc::prop("perpendicular to M·(object tangents)", [] {
    const AimedHit h = aimed_hit(seed_order_transform());
    const Eigen::Vector3d p = h.hit.object_point.normalized();
    const Eigen::Vector3d t1 = p.unitOrthogonal(), t2 = p.cross(t1);
    const Eigen::Matrix3d a = h.built.transform.world_from_object().topLeftCorner<3, 3>();
    // |cos| of the angle between n and a world tangent is at most the angle between n and the
    // exact normal (normal_angle_bound) plus the rounding of the tangent's direction, gamma(8).
    const double bound = normal_angle_bound(h.built.transform, h) + gamma(8);
    for (const Eigen::Vector3d& tangent : {Eigen::Vector3d(a * t1), Eigen::Vector3d(a * t2)}) {
      RC_ASSERT(std::abs(h.hit.normal.dot(tangent.normalized())) <= bound);
    }
  });
}

TEST_CASE("Properties, non-uniform scale: the normal is the implicit gradient, and seed is not",
          "[properties]") {
  rc::prop("kernel normal equals the normalised world gradient", [] {
    const AimedHit h = aimed_hit(seed_order_transform());
    RC_ASSERT(angle(h.hit.normal, implicit_gradient(h.built.transform, h.hit.point)) <=
              normal_angle_bound(h.built.transform, h));
  });
  // The same property run against the seed baseline (normal through M) must be refuted by
  // RapidCheck whenever the scale is non-uniform: the property has teeth. Moderate scales and
  // translations keep the bound far below the seed's error (tenths of a radian).
  const auto non_uniform = rc::gen::suchThat(seed_order_transform(1, 10), [](const BuiltTransform& b) {
    const Eigen::Vector3d s = b.steps.front().value;
    return s.maxCoeff() > 2 * s.minCoeff();
  });
  const bool seed_passes = rc::check("seed baseline normal equals the gradient", [&] {
    AimedHit h = aimed_hit(non_uniform);
    h.hit = *baseline::intersect_seed(Instance{Sphere{}, h.built.transform}, h.ray);
    RC_ASSERT(angle(h.hit.normal, implicit_gradient(h.built.transform, h.hit.point)) <=
              normal_angle_bound(h.built.transform, h));
  });
  CHECK_FALSE(seed_passes);
}

TEST_CASE("Properties, scaling the direction by 2^k divides t by 2^k exactly", "[properties]") {
  rc::prop("t(2^k·v) = t(v)/2^k", [] {
    const AimedHit h = aimed_hit(seed_order_transform());
    const int k = *rc::gen::inRange(-20, 21);
    const Ray scaled_ray{h.ray.origin, std::ldexp(1.0, k) * h.ray.direction};
    const auto scaled = intersect(Instance{Sphere{}, h.built.transform}, scaled_ray);
    RC_ASSERT(scaled.has_value());
    // Every intermediate (v', a, b, the cross product, q, the roots) scales by a power of two,
    // which is exact unless something under- or overflows. The generators keep |v| within
    // [10^-6, 10^14] and scales within 10^±3, so a = |v'|² stays within about [10^-54, 10^40],
    // far from both ends of double, for |k| ≤ 20.
    RC_ASSERT(scaled->t == std::ldexp(h.hit.t, -k));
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
    // Either way two 4-term products stand between the exact A·B·p and the result: each side
    // is within gamma(8)·|A||B||p| of it (Higham §3.5; gamma(4) + gamma(4)(1 + gamma(4)) ≤
    // gamma(8)), so the two are within 2·gamma(8) of each other.
    const Eigen::Vector4d bound = 2 * gamma(8) * (a.transform.world_from_object().cwiseAbs() *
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
    // Any direction (z nudged off zero so it is never the zero vector), any t_min, with and
    // without a t_max: misses, hits from outside and inside, roots cut off by the interval.
    const Ray any{aimed.origin, Eigen::Vector3d(*uniform(-1, 1), *uniform(-1, 1), *uniform(-1, 1) + 1e-3),
                  *uniform(0, 10), *rc::gen::element(INFINITY, 50.0)};
    for (const Ray& ray : {aimed, any}) {
      const Instance<Sphere> sphere{Sphere{}, b.transform};
      RC_ASSERT(occluded(sphere, ray) == intersect(sphere, ray).has_value());
    }
  });
}
