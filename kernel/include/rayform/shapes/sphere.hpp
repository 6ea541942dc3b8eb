// The unit sphere |p| = 1 in object space: roots by the perpendicular-distance discriminant.
#pragma once

#include <cmath>
#include <optional>

#include "rayform/object_hit.hpp"

namespace rayform {

/// The two parameters where a line meets a quadric, `near` ≤ `far` (equal for a tangent line).
template <class T>
struct RootPair {
  T near;
  T far;
};

/// Roots of |o + t·v|² = 1 for an object-space line, or nothing when the line misses.
/// Uses the perpendicular-distance discriminant b² − a·c = a·(1 − |l|²), where l = o − (o·v/a)·v
/// is the line's closest approach to the centre: it does not cancel catastrophically for far
/// origins the way b² − 4ac does, and the stable pair t₀ = c/q, t₁ = q/a with q = b + sign(b)√(b²−ac)
/// avoids subtracting nearly equal numbers (Press et al., Numerical Recipes §5.6; Haines et al.,
/// "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems ch. 7).
/// A NaN anywhere gives nothing: every test is written so that NaN fails it.
template <class T>
std::optional<RootPair<T>> unit_sphere_roots(const Vector3<T>& o, const Vector3<T>& v) {
  const T a = v.dot(v);
  const T b = -o.dot(v);
  const Vector3<T> l = o + (b / a) * v;
  const T discriminant = T(1) - l.squaredNorm();
  if (!(discriminant >= T(0))) return std::nullopt;
  const T c = o.dot(o) - T(1);
  const T q = b + std::copysign(std::sqrt(a * discriminant), b);
  if (q == T(0)) return RootPair<T>{T(0), T(0)};  // tangent at t = 0: c = 0 too
  const T t0 = c / q;
  const T t1 = q / a;
  return t0 <= t1 ? RootPair<T>{t0, t1} : RootPair<T>{t1, t0};
}

/// The nearest of a root pair inside the open interval (t_min, t_max), if any.
template <class T>
std::optional<T> nearest_in_interval(const RootPair<T>& roots, T t_min, T t_max) {
  if (roots.near > t_min && roots.near < t_max) return roots.near;
  if (roots.far > t_min && roots.far < t_max) return roots.far;
  return std::nullopt;
}

/// The canonical unit sphere |p| = 1, centred at the origin of object space.
struct Sphere {
  static constexpr const char* name = "sphere";

  /// Object space: the nearest hit in (t_min, t_max); the normal is the point itself (outward,
  /// unnormalised).
  template <class T>
  std::optional<ObjectHit<T>> intersect(const BasicRay<T>& ray) const {
    const auto roots = unit_sphere_roots(ray.origin, ray.direction);
    if (!roots) return std::nullopt;
    const auto t = nearest_in_interval(*roots, ray.t_min, ray.t_max);
    if (!t) return std::nullopt;
    const Vector3<T> point = at(ray, *t);
    return ObjectHit<T>{*t, point, point};
  }

  /// Object space: whether any hit lies in (t_min, t_max). Computes no point and no normal.
  template <class T>
  bool occluded(const BasicRay<T>& ray) const {
    const auto roots = unit_sphere_roots(ray.origin, ray.direction);
    return roots && nearest_in_interval(*roots, ray.t_min, ray.t_max);
  }
};

}  // namespace rayform
