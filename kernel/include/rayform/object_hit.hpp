// What a canonical primitive reports in its own object space, before the transform back.
#pragma once

#include <optional>
#include <type_traits>

#include "rayform/config.hpp"
#include "rayform/numeric.hpp"
#include "rayform/ray.hpp"

namespace rayform {

/// An object-space hit: parameter, point and outward (unnormalised) object-space normal.
template <class T>
struct ObjectHit {
  T t;
  Vector3<T> point;
  Vector3<T> normal;
};

/// The point origin + t·direction, each component with one rounding where the CPU has FMA.
template <class T>
RAYFORM_INLINE Vector3<T> at(const BasicRay<T>& ray, T t) {
  return {fast_mul_add(t, ray.direction.x(), ray.origin.x()),
          fast_mul_add(t, ray.direction.y(), ray.origin.y()),
          fast_mul_add(t, ray.direction.z(), ray.origin.z())};
}

/// A hit's object normal n, or −v (v the object ray's direction) where n is exactly zero. No
/// point of the sphere or of the cylinder's side has a zero normal, but a computed hit point
/// can: o + t·v cancels onto the centre or the axis when the object-space origin is beyond
/// about 2^53 object units (the fuzz target found a sphere hit 10⁶⁸ radii away), and n/|n| was
/// NaN there. The point then carries no digits about the surface; −v faces the ray, as an
/// entering hit's normal does. A select, not a branch. For doubles only: the ball and interval
/// types keep n.
template <class T>
RAYFORM_INLINE Vector3<T> nonzero_normal(const Vector3<T>& n, const Vector3<T>& v) {
  if constexpr (std::is_same_v<T, double>) {
    const bool zero = n.x() == 0 && n.y() == 0 && n.z() == 0;
    return zero ? Vector3<T>(-v.x(), -v.y(), -v.z()) : n;
  } else {
    return n;
  }
}

/// Whether t lies in the open interval (t_min, t_max) of `ray`; false for NaN.
template <class T>
RAYFORM_INLINE bool in_interval(const BasicRay<T>& ray, T t) {
  return t > ray.t_min && t < ray.t_max;
}

/// The nearest of several candidate hits of one ray (the faces, caps or triangles of a shape).
/// A caller asks `accepts(t)` before it computes a candidate's point, and `keep`s it only then:
/// a candidate counts only when strictly nearer than the kept one, so among exactly equal t
/// the first one kept wins (a rim reports the part tested first).
template <class T>
struct NearestHit {
  std::optional<ObjectHit<T>> hit;

  /// Whether t lies in (t_min, t_max) and is nearer than the hit kept so far; false for NaN.
  bool accepts(const BasicRay<T>& ray, T t) const { return t > ray.t_min && t < (hit ? hit->t : ray.t_max); }

  /// Keeps a candidate that `accepts` said yes to.
  void keep(T t, const Vector3<T>& point, const Vector3<T>& normal) { hit = ObjectHit<T>{t, point, normal}; }
};

}  // namespace rayform
