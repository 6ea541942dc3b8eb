// The answer of a closest-hit query: where the ray meets the surface, in both spaces.
#pragma once

#include "rayform/ray.hpp"

namespace rayform {

/// A hit of a world ray with a transformed primitive.
/// `t` is the same in both spaces; `normal` is the unit world normal (outward for closed shapes,
/// right-hand rule for open ones, never flipped toward the ray).
template <class T = double>
struct BasicHit {
  T t{};
  Vector3<T> point;         ///< world point origin + t·direction
  Vector3<T> normal;        ///< unit world normal
  Vector3<T> object_point;  ///< the hit point in the primitive's object space
};

using Hit = BasicHit<double>;

}  // namespace rayform
