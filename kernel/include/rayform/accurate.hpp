// The accurate mode: the fast kernel's decisions, then t refined to about one ulp and the normal
// taken from the refined point.
#pragma once

#include <cmath>
#include <optional>

#include "rayform/double_double.hpp"
#include "rayform/instance.hpp"
#include "rayform/shapes/box.hpp"
#include "rayform/shapes/cone.hpp"
#include "rayform/shapes/cylinder.hpp"
#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/mesh.hpp"
#include "rayform/shapes/plane.hpp"
#include "rayform/shapes/sphere.hpp"

namespace rayform {

/// A ray in object space with origin and direction as hi + lo pairs.
struct ObjectRayPair {
  Vector3Pair origin, direction;
};

/// One smooth part of a primitive's surface as the zero set of a diagonal quadric
/// f(p) = Σ q_i·p_i² + 2·Σ b_i·p_i + c, with ∇f = 2(q_i·p_i + b_i) pointing outward (or along
/// the right-hand normal of an open shape). Every part of every primitive is one: the sphere
/// (q = 1, c = −1), a face or cap x_i = ±h (q = 0, b_i = ±1/2, c = −h), the cylinder's side
/// (q = (1, 1, 0), c = −1), the cone's side x² + y² − ((1 − z)/2)² (q = (1, 1, −1/4),
/// b_z = 1/4, c = −1/4) and a triangle's plane (q = 0, b = n/2, c = −n·a with n and c as
/// pairs, so the plane passes through all three vertices to about u²). The q_i are 0 or
/// powers of two, so multiplying by them is exact.
struct QuadricPart {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Vector3Pair b;
  DoubleDouble c;
};

namespace detail {

/// y = A⁻¹·d for a pair d, by the kernel's inverse X and one step of residual refinement
/// against A itself: y₀ = fl(X·d_hi); r = d − A·y₀ formed as if in twice the working
/// precision (Dot2 of Ogita, Rump & Oishi 2005: every product by TwoProd, the partial sums by
/// TwoSum, the errors gathered); y = y₀ + X·r, returned as the pair TwoSum(y₀, X·r). X's
/// relative error ρ (about κ·u) leaves y with a relative error of about ρ² + κ·u² (Higham,
/// "Accuracy and Stability of Numerical Algorithms", §12.1): the error of the double M⁻¹
/// does not reach t.
///
/// `a` and `x` are any matrices whose top left 3x3 blocks are A and X (the transform's 4x4
/// matrices, or their transposes for the normal), read in place: copying the blocks into
/// Matrix3d and Eigen's vector expressions went through out-of-line loops that cost more than
/// the arithmetic. Products are summed left to right, ((m_i0·w0 + m_i1·w1) + m_i2·w2).
template <class A, class X>
RAYFORM_INLINE Vector3Pair solve_refined(const A& a, const X& x, const Vector3Pair& d) {
  const auto times = [&x](const Eigen::Vector3d& w) RAYFORM_INLINE_LAMBDA {
    Eigen::Vector3d r;
    for (int i = 0; i < 3; ++i) r[i] = (x(i, 0) * w[0] + x(i, 1) * w[1]) + x(i, 2) * w[2];
    return r;
  };
  const Eigen::Vector3d y0 = times(d.hi);
  Eigen::Vector3d sum = d.hi, error = d.lo;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const DoubleDouble product = two_product(-y0[j], a(i, j));
      const DoubleDouble partial = two_sum(sum[i], product.hi);
      sum[i] = partial.hi;
      error[i] += partial.lo + product.lo;
    }
  }
  Eigen::Vector3d residual;
  for (int i = 0; i < 3; ++i) residual[i] = sum[i] + error[i];
  return two_sum(y0, times(residual));
}

/// f(p) for p = p.hi + p.lo, by Dot2: each product as TwoProd, the hi parts summed by TwoSum,
/// every error and the first-order terms in p.lo gathered in one double. The result is within
/// about u·|f| + 2u²·Σ|terms| of f(p): near the surface, where f ≈ 0, an absolute error of
/// order u² against the terms' size, which is what the Newton step needs.
inline double evaluate(const QuadricPart& part, const Vector3Pair& p) {
  double sum = part.c.hi, error = part.c.lo;
  for (int i = 0; i < 3; ++i) {
    const double ph = p.hi[i], pl = p.lo[i];
    if (part.q[i] != 0) {
      const DoubleDouble square = two_product(ph, ph);
      const DoubleDouble partial = two_sum(sum, part.q[i] * square.hi);
      sum = partial.hi;
      error += partial.lo + part.q[i] * (square.lo + 2 * ph * pl);
    }
    if (part.b.hi[i] != 0) {
      const DoubleDouble product = two_product(part.b.hi[i], ph);
      const DoubleDouble partial = two_sum(sum, 2 * product.hi);
      sum = partial.hi;
      error += partial.lo + 2 * (product.lo + part.b.hi[i] * pl + part.b.lo[i] * ph);
    }
  }
  return sum + error;
}

inline Eigen::Vector3d gradient(const QuadricPart& part, const Eigen::Vector3d& p) {
  return 2 * (part.q.cwiseProduct(p) + part.b.hi);
}

inline QuadricPart face(int axis, double side, double height) {
  QuadricPart part;
  part.b.hi[axis] = side / 2;
  part.c.hi = -height;
  return part;
}

/// The nearest fast hit of a canonical shape on an object-space ray, and the part it lies on,
/// read off the fast hit's object normal.
struct PartHit {
  ObjectHit<double> hit;
  QuadricPart part;
};

inline std::optional<PartHit> part_hit(const Sphere& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  QuadricPart part;
  part.q = {1, 1, 1};
  part.c.hi = -1;
  return PartHit{*h, part};
}
inline std::optional<PartHit> part_hit(const Plane& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  return PartHit{*h, face(2, 1, 0)};
}
inline std::optional<PartHit> part_hit(const Disk& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  return PartHit{*h, face(2, 1, 0)};
}
inline std::optional<PartHit> part_hit(const Box& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  int axis = 0;
  h->normal.cwiseAbs().maxCoeff(&axis);  // a face normal is ±e_axis exactly
  return PartHit{*h, face(axis, h->normal[axis], 1)};
}
inline std::optional<PartHit> part_hit(const Cylinder& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  if (h->normal.z() != 0) return PartHit{*h, face(2, h->normal.z(), 1)};  // a cap: (0, 0, ±1)
  QuadricPart side;
  side.q = {1, 1, 0};
  side.c.hi = -1;
  return PartHit{*h, side};
}
inline std::optional<PartHit> part_hit(const Cone& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  if (h->normal == Eigen::Vector3d(0, 0, -1)) return PartHit{*h, face(2, -1, 1)};  // the base
  QuadricPart side;
  side.q = {1, 1, -0.25};
  side.b.hi.z() = 0.25;
  side.c.hi = -0.25;
  return PartHit{*h, side};
}
inline std::optional<PartHit> part_hit(const Mesh& s, const Ray& r) {
  const auto h = s.nearest_face(r);
  if (!h) return std::nullopt;
  const Mesh::Face& f = s.faces()[h->face];
  const Eigen::Vector3d& a = s.vertices()[f[0]];
  // Edges as exact pairs, then n = e1 × e2 and n·a by Dot2.
  const Vector3Pair e1 = two_sum(s.vertices()[f[1]], -a), e2 = two_sum(s.vertices()[f[2]], -a);
  QuadricPart plane;
  double c_sum = 0, c_error = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const DoubleDouble plus = two_product(e1.hi[j], e2.hi[k]), minus = two_product(-e1.hi[k], e2.hi[j]);
    const DoubleDouble partial = two_sum(plus.hi, minus.hi);
    const double rest = partial.lo + plus.lo + minus.lo + e1.hi[j] * e2.lo[k] + e1.lo[j] * e2.hi[k] -
                        e1.hi[k] * e2.lo[j] - e1.lo[k] * e2.hi[j];
    const DoubleDouble n = two_sum(partial.hi, rest);
    plane.b.hi[i] = n.hi / 2;
    plane.b.lo[i] = n.lo / 2;
    const DoubleDouble term = two_product(n.hi, a[i]);
    const DoubleDouble c_partial = two_sum(c_sum, term.hi);
    c_sum = c_partial.hi;
    c_error += c_partial.lo + term.lo + n.lo * a[i];
  }
  const DoubleDouble c = two_sum(c_sum, c_error);
  plane.c = {-c.hi, -c.lo};
  return PartHit{h->hit, plane};
}

}  // namespace detail

/// The world ray in object space as pairs: the origin's offset from M's translation is exact
/// (TwoSum), then origin and direction are solved against M's linear part with residual
/// refinement. Identity and translation transforms need no solve.
inline ObjectRayPair object_ray_pair(const Transform& m, const Ray& ray) {
  const Eigen::Matrix4d& f = m.world_from_object();
  const Vector3Pair offset = two_sum(ray.origin, Eigen::Vector3d(-f.topRightCorner<3, 1>()));
  if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
    return {offset, {ray.direction, Eigen::Vector3d::Zero()}};
  }
  const Eigen::Matrix4d& x = m.object_from_world();
  return {detail::solve_refined(f, x, offset), detail::solve_refined(f, x, {ray.direction, Eigen::Vector3d::Zero()})};
}

/// Object-space distance beyond which the accurate mode recentres the ray before deciding.
/// Nearer than that the refined double ray decides as well as the fast kernel does for any
/// origin (its relative error is u, so its absolute error is at most 1024u in object units,
/// against the fast kernel's κ·u·|o'|), and the Newton step, which works on the pairs, does
/// not need it: recentring would only cost time.
inline constexpr double k_recentring_distance = 1024;

/// Accurate mode, world space: the closest hit with t within about one ulp of the exact t and
/// the normal from the refined point, on well-conditioned cases (not near tangency, not
/// starting on the surface). Hit/miss and the surface part are the fast kernel's, decided on
/// the refined object-space ray, recentred to its closest approach to the object's centre
/// when the origin is more than k_recentring_distance object units away (so far origins keep
/// the digits the decisions need, as Mitsuba 3 does for spheres). Then a Newton step on the part's implicit function,
/// evaluated by Dot2 along the line kept as pairs (a second when the first moved t by more
/// than 2^-26 of it), and t = shift + s rounded once. The normal goes to the world by the
/// inverse transpose refined against M. Should the refined t leave (t_min, t_max) (a hit
/// within rounding of a bound), the fast answer is returned instead.
template <class Shape>
std::optional<Hit> intersect_accurate(const Instance<Shape>& instance, const Ray& ray) {
  const Transform& m = instance.world_from_object;
  const ObjectRayPair r = object_ray_pair(m, ray);
  const Eigen::Vector3d& v = r.direction.hi;
  double shift = 0;
  if (r.origin.hi.squaredNorm() > k_recentring_distance * k_recentring_distance) {
    shift = -r.origin.hi.dot(v) / v.dot(v);
    if (!std::isfinite(shift)) shift = 0;
  }
  const Vector3Pair origin = shift == 0 ? r.origin : renormalised(add_scaled(r.origin, shift, r.direction));
  const Ray local{origin.hi, v, ray.t_min - shift, ray.t_max - shift};
  const std::optional<detail::PartHit> found = detail::part_hit(instance.shape, local);
  if (!found) return std::nullopt;

  const double s0 = found->hit.t;
  Vector3Pair p = add_scaled(origin, s0, r.direction);
  double correction = 0;  // s = s0 − correction, kept unevaluated
  for (int step = 0; step < 2; ++step) {
    const double slope = detail::gradient(found->part, p.hi).dot(v);
    const double delta = detail::evaluate(found->part, p) / slope;
    if (!std::isfinite(delta)) break;  // a tangent line or the cone's apex: keep s
    correction += delta;
    p = add_scaled(p, -delta, r.direction);
    // A second step only when the first moved s by more than 2^-26 of it: the fast root was
    // then poor enough that the first step's quadratic error could still show.
    if (!(std::abs(delta) > 0x1p-26 * std::abs(s0))) break;
  }
  const DoubleDouble sum = two_sum(shift, s0);
  const double t = sum.hi + (sum.lo - correction);
  if (!in_interval(ray, t)) return intersect(instance, ray);

  const Eigen::Vector3d object_point = p.hi + p.lo;
  Eigen::Vector3d g = detail::gradient(found->part, object_point);
  if (g.isZero(0.0)) g = found->hit.normal;  // the cone's apex: the kernel's defined normal
  Eigen::Vector3d normal;
  if (m.kind() == TransformKind::affine) {
    // n ∝ A⁻ᵀ·g, solved with the kernel's Xᵀ and refined against Aᵀ.
    const Vector3Pair n = detail::solve_refined(m.world_from_object().transpose(), m.object_from_world().transpose(),
                                                {g, Eigen::Vector3d::Zero()});
    normal = unit_vector(n.hi + n.lo);
  } else {
    normal = normal_to_world(m, g);
  }
  return Hit{t, at(ray, t), normal, object_point};
}

}  // namespace rayform
