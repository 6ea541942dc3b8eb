// The plane z = 0 in object space, normal +z.
#pragma once

#include <optional>

#include "rayform/object_hit.hpp"

namespace rayform {

/// The parameter where o + t·v crosses the plane z = h, or NaN when the ray is parallel to it
/// (including a ray lying in it, v_z = ±0). (h − o_z)/v_z: two roundings, relative error
/// ≤ gamma(2).
template <class T>
RAYFORM_INLINE T plane_crossing(const BasicRay<T>& ray, T height) {
  if (ray.direction.z() == T(0)) return std::numeric_limits<T>::quiet_NaN();
  return (height - ray.origin.z()) / ray.direction.z();
}

/// The point of the ray at t on the plane z = h: x and y from the ray, z exactly h.
template <class T>
RAYFORM_INLINE Vector3<T> point_on_plane(const BasicRay<T>& ray, T t, T height) {
  return {fast_mul_add(t, ray.direction.x(), ray.origin.x()),
          fast_mul_add(t, ray.direction.y(), ray.origin.y()), height};
}

/// The infinite plane z = 0 with normal +z (right-hand rule: not flipped toward the ray). A
/// ray parallel to the plane, or lying in it, misses.
struct Plane {
  static constexpr const char* name = "plane";

  template <class T>
  std::optional<ObjectHit<T>> intersect(const BasicRay<T>& ray) const {
    const T t = plane_crossing(ray, T(0));
    if (!in_interval(ray, t)) return std::nullopt;
    return ObjectHit<T>{t, point_on_plane(ray, t, T(0)), Vector3<T>::UnitZ()};
  }

  template <class T>
  bool occluded(const BasicRay<T>& ray) const {
    return in_interval(ray, plane_crossing(ray, T(0)));
  }
};

}  // namespace rayform
