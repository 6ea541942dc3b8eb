// The unit disk z = 0, x² + y² ≤ 1 in object space, normal +z.
#pragma once

#include <optional>

#include "rayform/shapes/plane.hpp"

namespace rayform {

/// Whether a point of a plane z = const lies in the closed unit disk about the z axis.
template <class T>
RAYFORM_INLINE bool in_unit_disk(const Vector3<T>& p) {
  return p.x() * p.x() + p.y() * p.y() <= T(1);
}

/// The closed unit disk z = 0, x² + y² ≤ 1 (boundary included), normal +z, one-sided like the
/// plane it lies in: a ray parallel to it misses.
struct Disk {
  static constexpr const char* name = "disk";

  template <class T>
  std::optional<ObjectHit<T>> intersect(const BasicRay<T>& ray) const {
    const T t = plane_crossing(ray, T(0));
    if (!in_interval(ray, t)) return std::nullopt;
    const Vector3<T> point = point_on_plane(ray, t, T(0));
    if (!in_unit_disk(point)) return std::nullopt;
    return ObjectHit<T>{t, point, Vector3<T>::UnitZ()};
  }

  template <class T>
  bool occluded(const BasicRay<T>& ray) const {
    const T t = plane_crossing(ray, T(0));
    return in_interval(ray, t) && in_unit_disk(point_on_plane(ray, t, T(0)));
  }
};

}  // namespace rayform
