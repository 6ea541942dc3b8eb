// The closed cube [-1, 1]³ in object space, by a slab test robust to zero directions.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "rayform/object_hit.hpp"

namespace rayform {

/// Where a ray is inside the closed cube: t in [entry, exit], and the axes whose slabs bound
/// that interval (−1 when a bound is ±∞ because every slab is crossed at infinity).
template <class T>
struct SlabInterval {
  T entry = -std::numeric_limits<T>::infinity();
  T exit = std::numeric_limits<T>::infinity();
  int entry_axis = -1;
  int exit_axis = -1;
};

/// The slab test for the closed cube [-1, 1]³, or nothing when the line misses it. For a zero
/// direction component (+0 or −0) the slab is all of t when |o_i| ≤ 1, boundary included, and
/// empty otherwise: decided by comparison, so no 0·∞ or 0/0 arises, which is the NaN that
/// robust slab tests must avoid (Williams et al., JGT 2005; Ize, JCGT 2013). Elsewhere the
/// crossings (±1 − o_i)/v_i carry two roundings each (gamma(2)) and are compared as they are:
/// at an edge or a corner two slabs tie, and the axis tested first is kept.
template <class T>
RAYFORM_INLINE std::optional<SlabInterval<T>> unit_cube_slabs(const BasicRay<T>& ray) {
  SlabInterval<T> s;
  for (int i = 0; i < 3; ++i) {
    const T o = ray.origin[i], v = ray.direction[i];
    if (v == T(0)) {
      using std::abs;
      if (!(abs(o) <= T(1))) return std::nullopt;
      continue;
    }
    const T low = (T(-1) - o) / v, high = (T(1) - o) / v;
    const T enter = v > T(0) ? low : high, leave = v > T(0) ? high : low;
    if (enter > s.entry) s = {enter, s.exit, i, s.exit_axis};
    if (leave < s.exit) s = {s.entry, leave, s.entry_axis, i};
  }
  if (!(s.entry <= s.exit)) return std::nullopt;  // also refuses NaN input
  return s;
}

/// The closed cube [-1, 1]³ with outward face normals. A hit on an edge or a corner reports
/// the normal of one of the faces meeting there (the slab that decided the hit parameter); its
/// point has that face's coordinate exactly ±1 and the others clamped into [-1, 1].
struct Box {
  static constexpr const char* name = "box";

  template <class T>
  std::optional<ObjectHit<T>> intersect(const BasicRay<T>& ray) const {
    const auto s = unit_cube_slabs(ray);
    if (!s) return std::nullopt;
    // Entering: the face faces against the ray; leaving (a ray from inside): along it.
    if (in_interval(ray, s->entry)) return face_hit(ray, s->entry, s->entry_axis, T(-1));
    if (in_interval(ray, s->exit)) return face_hit(ray, s->exit, s->exit_axis, T(1));
    return std::nullopt;
  }

  template <class T>
  bool occluded(const BasicRay<T>& ray) const {
    const auto s = unit_cube_slabs(ray);
    return s && (in_interval(ray, s->entry) || in_interval(ray, s->exit));
  }

  /// The hit at parameter t on the face of slab `axis` that the ray enters (side −1) or leaves
  /// (side +1) there. A finite entry or exit t always has its axis (an infinite one is outside
  /// every interval).
  template <class T>
  static ObjectHit<T> face_hit(const BasicRay<T>& ray, T t, int axis, T side) {
    using std::copysign;
    const T sign = copysign(T(1), ray.direction[axis]) * side;
    Vector3<T> point = at(ray, t), normal = Vector3<T>::Zero();
    const int j = (axis + 1) % 3, k = (axis + 2) % 3;  // the face's own coordinate is set, not clamped
    point[j] = std::clamp(point[j], T(-1), T(1));
    point[k] = std::clamp(point[k], T(-1), T(1));
    point[axis] = sign;
    normal[axis] = sign;
    return {t, point, normal};
  }
};

}  // namespace rayform
