// A canonical primitive placed in the world by a Transform, and the transformed queries on it.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>

#include "rayform/config.hpp"
#include "rayform/hit.hpp"
#include "rayform/object_hit.hpp"
#include "rayform/shapes/sphere.hpp"
#include "rayform/transform.hpp"

namespace rayform {

/// A primitive in canonical form (object space) and the transform that places it in the world.
template <class Shape>
struct Instance {
  Shape shape;
  Transform world_from_object;
};
template <class Shape>
Instance(Shape, Transform) -> Instance<Shape>;

/// The linear part of an affine matrix (the top left 3x3 of any matrix type with at least
/// three rows and columns) applied to v in a fixed order, m_i2·v2 + (m_i1·v1 + m_i0·v0)
/// with each addition fused into the product before it (fast_mul_add: one FMA each where the
/// CPU has them): Eigen's matrix product may reassociate and fuse differently per build, and
/// the batch version of the kernel must round exactly as this one does.
template <class M>
RAYFORM_INLINE double linear_row(const M& m, int i, const Eigen::Vector3d& v) {
  return fast_mul_add(m(i, 2), v.z(), fast_mul_add(m(i, 1), v.y(), m(i, 0) * v.x()));
}
template <class M>
RAYFORM_INLINE Eigen::Vector3d apply_linear(const M& m, const Eigen::Vector3d& v) {
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) r[i] = linear_row(m, i, v);
  return r;
}
/// The affine map of the matrix (any type with at least three rows and four columns) applied to
/// the point p: apply_linear's sum in its order, then the translation m_i3 added, per component,
/// as apply_linear(m, p) + (m_03, m_13, m_23) rounds. Written per component: from that Eigen sum,
/// GCC 12 stored the three sums as scalars and added the translation with a 16-byte load of two
/// of them, a load no store can forward, at the head of transformed queries (the certified
/// cylinder's rigid query in a scratch loop 43 → 28 ns, the bench's certified cone 45 → 34:
/// docs/performance.md).
template <class M>
RAYFORM_INLINE Eigen::Vector3d apply_affine(const M& m, const Eigen::Vector3d& p) {
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) r[i] = linear_row(m, i, p) + m(i, 3);
  return r;
}
/// The transposed linear part applied to v, in the same order: m_2i·v2 + (m_1i·v1 + m_0i·v0).
RAYFORM_INLINE Eigen::Vector3d apply_linear_transposed(const Eigen::Matrix4d& m, const Eigen::Vector3d& v) {
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) r[i] = fast_mul_add(m(2, i), v.z(), fast_mul_add(m(1, i), v.y(), m(0, i) * v.x()));
  return r;
}

/// The world ray taken to object space with M⁻¹ (`inverse`, any matrix type with at least three
/// rows and four columns, of a transform of kind `kind`): the origin as a point, the direction
/// as a vector, neither normalised, so t keeps its meaning. Identity costs nothing, translation
/// an addition: the general path's doubles, as it adds exact zeros, except that it turns a −0
/// coordinate into +0 (0·x + (−0) = +0), which the sphere's b = −o·v can carry into its sign.
template <class M>
RAYFORM_INLINE Ray to_object_space(TransformKind kind, const M& inverse, const Ray& ray) {
  const auto translation = [&] { return Eigen::Vector3d(inverse(0, 3), inverse(1, 3), inverse(2, 3)); };
  switch (kind) {
    case TransformKind::identity:
      return ray;
    case TransformKind::translation:
      return {ray.origin + translation(), ray.direction, ray.t_min, ray.t_max};
    default:
      return {apply_affine(inverse, ray.origin), apply_linear(inverse, ray.direction), ray.t_min,
              ray.t_max};
  }
}
inline Ray to_object_space(const Transform& transform, const Ray& ray) {
  return to_object_space(transform.kind(), transform.object_from_world(), ray);
}

namespace detail {
/// unit_vector's rare path, out of line: n scaled by a power of two first (exact), so that
/// |n|² neither overflows nor underflows. 0 or NaN components give NaN.
[[gnu::noinline, gnu::cold]] inline Eigen::Vector3d unit_vector_rescaled(const Eigen::Vector3d& n) {
  const double squared = n.x() * n.x() + n.y() * n.y() + n.z() * n.z();
  const double largest = n.cwiseAbs().maxCoeff();
  if (!(largest > 0) || !std::isfinite(largest)) return n / std::sqrt(squared);  // 0 or NaN: NaN
  // ldexp on each component: 2^-ilogb itself overflows for a subnormal largest component.
  const int exponent = std::ilogb(largest);
  const Eigen::Vector3d scaled = n.unaryExpr([exponent](double x) { return std::ldexp(x, -exponent); });
  return scaled / scaled.norm();
}
}  // namespace detail

/// n/|n|, also when |n|² would overflow or underflow: outside [2^-1000, 2^1000] the vector is
/// first scaled by a power of two (exact), so huge and tiny normals still come out unit.
RAYFORM_INLINE Eigen::Vector3d unit_vector(const Eigen::Vector3d& n) {
  const double squared = n.x() * n.x() + n.y() * n.y() + n.z() * n.z();
  if (squared > 0x1p-1000 && squared < 0x1p1000) {
    // Component by component: Eigen's n / s is an expression whose materialisation GCC
    // sometimes keeps out of line (a call in the caller's loop); the same three divisions.
    const double length = std::sqrt(squared);
    return {n.x() / length, n.y() / length, n.z() / length};
  }
  return detail::unit_vector_rescaled(n);
}

namespace detail {
/// normal_to_world's rare path, out of line: the matrix A it applies (M's linear part, or the
/// inverse's transposed) times the object normal n gave w with |w|² outside unit_vector's fast
/// range: w overflowed (∞ or NaN), underflowed (to subnormals or to zero) or is merely huge or
/// tiny. A·n is formed again with every product A_ij·n_j scaled by the same power of two,
/// 2^-E, E the largest exponent sum of the nonzero factor pairs (frexp): each scaled product,
/// its mantissas' product times 2^(its exponents' sum − E), is at most 1 and is lost only where
/// it is below 2^-1074 of the largest, so the sums are A·n's up to that scale and its
/// roundings, and unit_vector normalises them. The fuzz target's cases: a cone hit 10⁶⁸ object
/// units out, where the computed point had cancelled to an object normal of 5·10³⁸, under an
/// inverse with entries 10³⁰⁰ (overflow to NaN); and a hit on the cone's apex, its computed
/// point off it by a subnormal, an object normal of 10⁻³²³ under entries 10⁻¹⁵ (zero).
[[gnu::noinline, gnu::cold]] inline Eigen::Vector3d normal_to_world_rescaled(const Transform& transform,
                                                                              const Eigen::Vector3d& n) {
  Eigen::Matrix3d a;
  if (transform.kind() == TransformKind::affine) {
    a = transform.object_from_world().topLeftCorner<3, 3>().transpose();
  } else {
    a = transform.world_from_object().topLeftCorner<3, 3>();
  }
  double a_mantissa[3][3], n_mantissa[3];
  int a_exponent[3][3], n_exponent[3];
  int largest = std::numeric_limits<int>::min();
  for (int j = 0; j < 3; ++j) n_mantissa[j] = std::frexp(n[j], &n_exponent[j]);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      a_mantissa[i][j] = std::frexp(a(i, j), &a_exponent[i][j]);
      if (a(i, j) != 0 && n[j] != 0) largest = std::max(largest, a_exponent[i][j] + n_exponent[j]);
    }
  }
  if (largest == std::numeric_limits<int>::min()) {  // n = 0 (no nonzero product): no direction
    return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  Eigen::Vector3d scaled = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      scaled[i] += std::ldexp(a_mantissa[i][j] * n_mantissa[j], a_exponent[i][j] + n_exponent[j] - largest);
    }
  }
  return unit_vector(scaled);
}

/// unit_vector for normal_to_world: w = A·n, with n and the transform kept for the rare path.
RAYFORM_INLINE Eigen::Vector3d unit_world_normal(const Transform& transform, const Eigen::Vector3d& w,
                                                 const Eigen::Vector3d& n) {
  const double squared = w.x() * w.x() + w.y() * w.y() + w.z() * w.z();
  if (squared > 0x1p-1000 && squared < 0x1p1000) {
    const double length = std::sqrt(squared);
    return {w.x() / length, w.y() / length, w.z() / length};  // as unit_vector
  }
  return normal_to_world_rescaled(transform, n);
}

/// normal_to_world's computation, forced inline: the accurate mode's hit path uses it (out of
/// line there it cost 29.0 → 30.9 ns per rigid sphere query in a scratch loop). The fast
/// kernel keeps the call: forcing it inline there made the planes' and the textbook
/// baseline's loops slower (GCC's inlining budget moves).
RAYFORM_INLINE Eigen::Vector3d normal_to_world_inline(const Transform& transform, const Eigen::Vector3d& normal) {
  switch (transform.kind()) {
    case TransformKind::identity:
    case TransformKind::translation:
      return unit_vector(normal);
    case TransformKind::rigid:
    case TransformKind::similarity:
      return unit_world_normal(transform, apply_linear(transform.world_from_object(), normal), normal);
    case TransformKind::affine:
      break;
  }
  return unit_world_normal(transform, apply_linear_transposed(transform.object_from_world(), normal), normal);
}

/// normal_to_world's body, which GCC may keep out of line: the normal comes in three registers.
/// Passed as a reference, it went through the caller's stack, where GCC had merged it into a
/// 32-byte store (for the plane, with the hit point's z: four constants) that the call read with a
/// 16-byte load across the store's two halves. The Intel Xeon this was measured on (family 6,
/// model 207) does not forward a store to such a load (7.7–8.8 ns against 3.1–3.5 per store and
/// reload, in a scratch loop), so the call waited for the store to reach the cache:
/// `rayform bench`'s fast plane query took 19.4 ns under the identity there, 8.1 ns with the
/// components passed by value.
inline Eigen::Vector3d normal_to_world_components(const Transform& transform, double x, double y, double z) {
  return normal_to_world_inline(transform, Eigen::Vector3d(x, y, z));
}
}  // namespace detail

/// An object-space normal taken to world space and normalised. The general rule is the inverse
/// transpose (M⁻¹)ᵀ·n; when M's linear part is s·Q with Q orthogonal, (M⁻¹)ᵀ = Q/s points the
/// same way as M = s·Q, so M's own linear part serves and no transpose is read.
RAYFORM_INLINE Eigen::Vector3d normal_to_world(const Transform& transform, const Eigen::Vector3d& normal) {
  return detail::normal_to_world_components(transform, normal.x(), normal.y(), normal.z());
}

/// The fast and accurate modes' range, in object space: every component of the object-space
/// origin and direction at most 2^240 in magnitude, and the direction's largest at least
/// 2^-240. Inside it no intermediate of any primitive's algorithm overflows (the largest, a
/// squared cross product, stays below 12·2^960), and underflow only drops terms below u times
/// a term kept. World coordinates and matrix entries may be anything finite (a sphere of
/// radius 10^300 seen from 10^300 away is inside the range: its object-space ray is not large).
inline constexpr double k_max_object_coordinate = 0x1p240;
inline constexpr double k_min_object_direction = 0x1p-240;

/// Why the fast and accurate modes cannot answer `ray` against an object placed by
/// `transform` (see k_max_object_coordinate), or nothing. The certified mode answers every ray
/// that ray_error accepts: where doubles overflow its filter cannot decide and rationals do.
inline std::optional<std::string> range_error(const Transform& transform, const Ray& ray) {
  const Ray r = to_object_space(transform, ray);
  const double origin = r.origin.cwiseAbs().maxCoeff(), direction = r.direction.cwiseAbs().maxCoeff();
  if (!(origin <= k_max_object_coordinate) || !(direction <= k_max_object_coordinate)) {
    return "the object-space ray has a coordinate beyond 2^240 (the fast and accurate modes' range; "
           "the certified mode answers it)";
  }
  if (!(direction >= k_min_object_direction)) {
    return "the object-space direction is below 2^-240 in every component (the fast and accurate "
           "modes' range; the certified mode answers it)";
  }
  return std::nullopt;
}

/// World space: the closest hit of `ray` with the instance in (t_min, t_max), with its unit
/// world normal by the inverse transpose. Precondition: `ray_error(ray)` is empty (a NaN ray
/// misses; it does not crash).
template <class Shape>
std::optional<Hit> intersect(const Instance<Shape>& instance, const Ray& ray) {
  const Ray object_ray = to_object_space(instance.world_from_object, ray);
  const std::optional<ObjectHit<double>> found = instance.shape.intersect(object_ray);
  if (!found) return std::nullopt;
  return Hit{found->t, at(ray, found->t), normal_to_world(instance.world_from_object, found->normal),
             found->point};
}
/// The sphere, the same computation written without the ObjectHit in between (whose normal is
/// nonzero_normal of its point): the same answer bit for bit. Forced inline, with the object ray made inline
/// too: out of line, the call and the Ray and Hit passed through memory cost about 20% of
/// the query (measured in `rayform bench`, 8.4 → 7.1 ns identity, 13.6 → 10.8 ns rigid).
RAYFORM_INLINE std::optional<Hit> intersect(const Instance<Sphere>& instance, const Ray& ray) {
  const Transform& m = instance.world_from_object;
  const Ray r = to_object_space(m.kind(), m.object_from_world(), ray);
  const std::optional<double> t = unit_sphere_nearest_root(r.origin, r.direction, r.t_min, r.t_max);
  if (!t) return std::nullopt;
  const Eigen::Vector3d point = at(r, *t);
  return Hit{*t, at(ray, *t), normal_to_world(instance.world_from_object, nonzero_normal(point, r.direction)),
             point};
}

namespace detail {

/// The t of the nearest hit of `ray` with `shape` placed by a transform of kind `kind` and
/// inverse `inverse`, without its point or normal: the computation of intersect(instance, ray)
/// up to its t, so the same t bit for bit.
template <class Shape, class M>
RAYFORM_INLINE std::optional<double> nearest_t(const Shape& shape, TransformKind kind, const M& inverse,
                                               const Ray& ray) {
  const Ray r = to_object_space(kind, inverse, ray);
  if constexpr (std::is_same_v<Shape, Sphere>) {
    return unit_sphere_nearest_root(r.origin, r.direction, r.t_min, r.t_max);
  } else {
    const auto found = shape.intersect(r);
    return found ? std::optional<double>(found->t) : std::nullopt;
  }
}

}  // namespace detail

/// World space: the t of the closest hit in (t_min, t_max), or nothing; no world point and no
/// normal (for the sphere no object point either; for the other shapes the compiler drops the
/// object point and normal their intersect computes where it inlines it). The same t as
/// intersect(instance, ray), bit for bit: the same computation up to t.
template <class Shape>
RAYFORM_INLINE std::optional<double> intersect_t(const Instance<Shape>& instance, const Ray& ray) {
  const Transform& m = instance.world_from_object;
  return detail::nearest_t(instance.shape, m.kind(), m.object_from_world(), ray);
}

/// World space: whether any hit lies in (t_min, t_max). No point, no normal.
template <class Shape>
bool occluded(const Instance<Shape>& instance, const Ray& ray) {
  return instance.shape.occluded(to_object_space(instance.world_from_object, ray));
}

}  // namespace rayform
