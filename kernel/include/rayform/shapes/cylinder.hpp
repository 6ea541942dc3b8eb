// The capped cylinder x² + y² = 1, |z| ≤ 1 in object space.
#pragma once

#include <optional>

#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/quadratic.hpp"

namespace rayform {

/// The closed unit cylinder: the side x² + y² = 1 for |z| ≤ 1 and the two caps z = ±1,
/// x² + y² ≤ 1. Outward normals: (x, y, 0) on the side (−v where a computed point cancelled
/// onto the axis, nonzero_normal), ±z on the caps. On a rim, where side and cap meet, the
/// side's normal is reported when both give the same t.
struct Cylinder {
  static constexpr const char* name = "cylinder";

  template <class T>
  std::optional<ObjectHit<T>> intersect(const BasicRay<T>& ray) const {
    NearestHit<T> nearest;
    const Vector3<T>& o = ray.origin;
    const Vector3<T>& v = ray.direction;
    // Side: the unit circle's quadratic in x, y (a = |v_xy|², b = o_xy·v_xy, c = |o_xy|² − 1)
    // with the perpendicular-distance discriminant a − (o_xy × v_xy)², as for the sphere.
    const T a = v.x() * v.x() + v.y() * v.y();
    const T cross = o.x() * v.y() - o.y() * v.x();
    const T discriminant = a - cross * cross;
    if (a > T(0) && discriminant >= T(0)) {
      const T b = o.x() * v.x() + o.y() * v.y();
      const T c = o.x() * o.x() + o.y() * o.y() - T(1);
      const auto roots = quadratic_roots(a, b, c, discriminant);
      for (const T t : {roots.near, roots.far}) {
        if (!nearest.accepts(ray, t)) continue;
        const Vector3<T> p = at(ray, t);
        using std::abs;
        if (abs(p.z()) <= T(1)) {
          nearest.keep(t, p, nonzero_normal(Vector3<T>(p.x(), p.y(), T(0)), v));
          break;  // the near root, if it counts, is nearer than the far one
        }
      }
    }
    for (const T height : {T(-1), T(1)}) {
      const T t = plane_crossing(ray, height);
      if (!nearest.accepts(ray, t)) continue;
      const Vector3<T> p = point_on_plane(ray, t, height);
      if (in_unit_disk(p)) nearest.keep(t, p, Vector3<T>(T(0), T(0), height));
    }
    return nearest.hit;
  }

  template <class T>
  bool occluded(const BasicRay<T>& ray) const {
    return intersect(ray).has_value();
  }
};

}  // namespace rayform
