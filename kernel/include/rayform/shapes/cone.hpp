// The capped cone with apex (0, 0, 1) and base radius 1 at z = −1, in object space.
#pragma once

#include <optional>
#include <type_traits>

#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/quadratic.hpp"

namespace rayform {

/// The closed cone x² + y² = w² with w = (1 − z)/2 ∈ [0, 1] (apex (0, 0, 1), radius 1 at the
/// base z = −1), closed by the base disk. Outward normals: the gradient (2x, 2y, w) of
/// x² + y² − w² on the side, −z on the base. At the apex the side has no tangent plane; the
/// normal reported there is +z, the cone's axis (the mean of the side normals around it).
struct Cone {
  static constexpr const char* name = "cone";

  template <class T>
  std::optional<ObjectHit<T>> intersect(const BasicRay<T>& ray) const {
    NearestHit<T> nearest;
    const Vector3<T>& o = ray.origin;
    const Vector3<T>& v = ray.direction;
    // Side: in (x, y, w) coordinates the cone is ⟨p, p⟩ = 0 for the Lorentz form
    // ⟨p, q⟩ = p_x q_x + p_y q_y − p_w q_w, with o_w = (1 − o_z)/2, v_w = −v_z/2. Then
    // a = ⟨v, v⟩, b = ⟨o, v⟩, c = ⟨o, o⟩, and Lagrange's identity for that form gives the
    // discriminant as a signed sum of squared 2x2 minors, with no b² − a·c cancellation:
    // D = (o_x v_w − o_w v_x)² + (o_y v_w − o_w v_y)² − (o_x v_y − o_y v_x)².
    const T ow = (T(1) - o.z()) / T(2), vw = -v.z() / T(2);
    const T m_xw = o.x() * vw - ow * v.x();
    const T m_yw = o.y() * vw - ow * v.y();
    const T m_xy = o.x() * v.y() - o.y() * v.x();
    const T discriminant = m_xw * m_xw + m_yw * m_yw - m_xy * m_xy;
    if (discriminant >= T(0)) {
      const T a = v.x() * v.x() + v.y() * v.y() - vw * vw;
      const T b = o.x() * v.x() + o.y() * v.y() - ow * vw;
      const T c = o.x() * o.x() + o.y() * o.y() - ow * ow;
      const auto roots = quadratic_roots(a, b, c, discriminant);
      for (const T t : {roots.near, roots.far}) {
        if (!nearest.accepts(ray, t)) continue;
        const Vector3<T> p = at(ray, t);
        if (p.z() >= T(-1) && p.z() <= T(1)) {  // the lower nappe, w in [0, 1]
          nearest.keep(t, p, side_normal(p));
          break;
        }
      }
    }
    const T t = plane_crossing(ray, T(-1));
    if (nearest.accepts(ray, t)) {
      const Vector3<T> p = point_on_plane(ray, t, T(-1));
      if (in_unit_disk(p)) nearest.keep(t, p, Vector3<T>(T(0), T(0), T(-1)));
    }
    return nearest.hit;
  }

  template <class T>
  bool occluded(const BasicRay<T>& ray) const {
    return intersect(ray).has_value();
  }

  /// The side's outward normal at p, as intersect reports it (+z at the apex).
  template <class T>
  static Vector3<T> side_normal(const Vector3<T>& p) {
    const Vector3<T> gradient(T(2) * p.x(), T(2) * p.y(), (T(1) - p.z()) / T(2));
    bool zero = false;
    if constexpr (std::is_same_v<T, double>) {
      zero = is_zero_vector(gradient);  // inline, not Eigen's isZero call (is_zero_vector)
    } else {
      zero = gradient.isZero(T(0));
    }
    return zero ? Vector3<T>::UnitZ() : gradient;
  }
};

}  // namespace rayform
