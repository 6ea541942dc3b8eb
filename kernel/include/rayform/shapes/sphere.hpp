// The unit sphere |p| = 1 in object space: roots by the perpendicular-distance discriminant.
#pragma once

#include <cmath>
#include <optional>

#include "rayform/config.hpp"
#include "rayform/object_hit.hpp"

namespace rayform {

/// The perpendicular-distance discriminant of |o + t·v|² = 1: b² − a·c = a − |o × v|², where
/// a = v·v, b = −o·v, c = o·o − 1 and |o × v|²/a is the squared distance of the centre from the
/// line (Lagrange's identity; Hearn & Baker's form, Ray Tracing Gems ch. 7). Near tangency
/// (|o × v| ≈ |v|) its rounding error is about 2u·|o|·a, where b² − a·c's is about u·|o|²·a: for
/// an origin k radii away the textbook form loses k times more. It needs no division, so a
/// miss is known early.
/// x·y summed left to right, for every scalar type alike: Eigen's dot may reassociate for
/// doubles (SIMD), and the certified mode relies on its ball midpoints rounding exactly as the
/// double computation does.
template <class T>
RAYFORM_INLINE T dot3(const Vector3<T>& x, const Vector3<T>& y) {
  return x.x() * y.x() + x.y() * y.y() + x.z() * y.z();
}

template <class T>
RAYFORM_INLINE T unit_sphere_discriminant(const Vector3<T>& o, const Vector3<T>& v) {
  const T x = o.y() * v.z() - o.z() * v.y();
  const T y = o.z() * v.x() - o.x() * v.z();
  const T z = o.x() * v.y() - o.y() * v.x();
  return dot3(v, v) - (x * x + y * y + z * z);
}

/// The nearest root of |o + t·v|² = 1 in the open interval (t_min, t_max), for an object-space
/// line, or nothing. The stable pair t₀ = c/q, t₁ = q/a with q = b + sign(b)·√(b² − ac) never
/// subtracts nearly equal numbers (Press et al., Numerical Recipes §5.6). |q| ≥ |b|, so q/a is
/// the root of larger magnitude and the sign of q says which root is nearer: the far root's
/// division is done only when the near one is outside the interval. A NaN anywhere gives
/// nothing: every test fails on NaN.
template <class T>
RAYFORM_INLINE std::optional<T> unit_sphere_nearest_root(const Vector3<T>& o, const Vector3<T>& v,
                                                         T t_min, T t_max) {
  const T discriminant = unit_sphere_discriminant(o, v);
  if (!(discriminant >= T(0))) return std::nullopt;
  const T a = dot3(v, v);
  const T b = -dot3(o, v);
  const T c = dot3(o, o) - T(1);
  using std::copysign;
  using std::sqrt;
  const T q = b + copysign(sqrt(discriminant), b);
  const auto inside = [&](T t) { return t > t_min && t < t_max; };
  if (q > T(0)) {
    if (const T near = c / q; inside(near)) return near;
    if (const T far = q / a; inside(far)) return far;
  } else if (q < T(0)) {
    if (const T near = q / a; inside(near)) return near;
    if (const T far = c / q; inside(far)) return far;
  } else if (q == T(0) && inside(T(0))) {
    return T(0);  // b = 0 and a tangent line: the double root is at t = 0 (c = 0 too)
  }
  return std::nullopt;
}

/// The canonical unit sphere |p| = 1, centred at the origin of object space.
struct Sphere {
  static constexpr const char* name = "sphere";

  /// Object space: the nearest hit in (t_min, t_max); the normal is the point itself (outward,
  /// unnormalised; −v where it cancelled to zero, nonzero_normal).
  template <class T>
  std::optional<ObjectHit<T>> intersect(const BasicRay<T>& ray) const {
    const auto t = unit_sphere_nearest_root(ray.origin, ray.direction, ray.t_min, ray.t_max);
    if (!t) return std::nullopt;
    const Vector3<T> point = at(ray, *t);
    return ObjectHit<T>{*t, point, nonzero_normal(point, ray.direction)};
  }

  /// Object space: whether any hit lies in (t_min, t_max). Computes no point and no normal.
  template <class T>
  bool occluded(const BasicRay<T>& ray) const {
    return unit_sphere_nearest_root(ray.origin, ray.direction, ray.t_min, ray.t_max).has_value();
  }
};

}  // namespace rayform
