// What a canonical primitive reports in its own object space, before the transform back.
#pragma once

#include <optional>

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
Vector3<T> at(const BasicRay<T>& ray, T t) {
  return {fast_mul_add(t, ray.direction.x(), ray.origin.x()),
          fast_mul_add(t, ray.direction.y(), ray.origin.y()),
          fast_mul_add(t, ray.direction.z(), ray.origin.z())};
}

}  // namespace rayform

namespace rayform {

/// Whether t lies in the open interval (t_min, t_max) of `ray`; false for NaN.
template <class T>
RAYFORM_INLINE bool in_interval(const BasicRay<T>& ray, T t) {
  return t > ray.t_min && t < ray.t_max;
}

/// The nearest of several candidate hits of one ray (the faces, caps or triangles of a shape):
/// a candidate replaces the kept one only when strictly nearer, so among exactly equal t the
/// first offered wins (an edge of a box reports the face tested first).
template <class T>
struct NearestHit {
  std::optional<ObjectHit<T>> hit;

  /// The interval a new candidate must fall in to matter: (t_min, min(t_max, kept t)).
  T limit(const BasicRay<T>& ray) const { return hit ? hit->t : ray.t_max; }

  void offer(const BasicRay<T>& ray, T t, const Vector3<T>& point, const Vector3<T>& normal) {
    if (t > ray.t_min && t < limit(ray)) hit = ObjectHit<T>{t, point, normal};
  }
};

}  // namespace rayform
