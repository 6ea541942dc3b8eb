// Stable roots of the quadrics a·t² + 2b·t + c = 0 of the curved primitives.
#pragma once

#include <cmath>

#include "rayform/config.hpp"

namespace rayform {

/// The two roots of a·t² + 2b·t + c = 0, `near` ≤ `far`, from a discriminant D = b² − a·c ≥ 0
/// the caller formed without cancellation. q = −(b + sign(b)·√D) and the roots q/a, c/q never
/// subtract nearly equal numbers (Press et al., Numerical Recipes §5.6). a = 0 (a line meeting
/// a cone's nappe once) gives c/q = −c/2b and an infinite q/a, which no open interval holds;
/// q = 0 (b = D = 0) gives NaN, which no interval test accepts: callers then have a = 0 or a
/// double root at t = 0 (c = 0) and handle it themselves if it matters.
template <class T>
struct QuadraticRoots {
  T near;
  T far;
};

template <class T>
RAYFORM_INLINE QuadraticRoots<T> quadratic_roots(T a, T b, T c, T discriminant) {
  using std::copysign;
  using std::sqrt;
  const T q = -(b + copysign(sqrt(discriminant), b));
  const T r0 = q / a, r1 = c / q;
  return r0 < r1 ? QuadraticRoots<T>{r0, r1} : QuadraticRoots<T>{r1, r0};
}

}  // namespace rayform
