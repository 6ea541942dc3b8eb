// What a canonical primitive reports in its own object space, before the transform back.
#pragma once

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
