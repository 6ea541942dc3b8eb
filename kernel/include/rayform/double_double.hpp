// Error-free transformations and unevaluated sums hi + lo of doubles, scalar and 3-vector.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "rayform/config.hpp"

namespace rayform {

/// hi + lo, an unevaluated sum of two doubles: about 106 bits when |lo| ≤ ulp(hi)/2. The
/// error-free transformations are Knuth's TwoSum and the FMA-based TwoProd (Ogita, Rump &
/// Oishi, "Accurate sum and dot product", SIAM J. Sci. Comput. 2005).
struct DoubleDouble {
  double hi = 0;
  double lo = 0;
};

/// a + b = hi + lo exactly (Knuth's TwoSum; no condition on the magnitudes).
RAYFORM_INLINE DoubleDouble two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

/// a·b = hi + lo exactly (barring underflow), by one FMA.
RAYFORM_INLINE DoubleDouble two_product(double a, double b) {
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}

/// A 3-vector as hi + lo, componentwise. Kept as two plain vectors (not three pairs) so that
/// the arithmetic stays in registers and vectorises without packing pairs.
struct Vector3Pair {
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
};

// The vector forms are written component by component: as Eigen expressions GCC kept their
// evaluation loops out of line, and the accurate mode spent most of its time in those calls.

/// a + b = hi + lo exactly, componentwise (TwoSum).
RAYFORM_INLINE Vector3Pair two_sum(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Vector3Pair r;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble d = two_sum(a[i], b[i]);
    r.hi[i] = d.hi;
    r.lo[i] = d.lo;
  }
  return r;
}

/// k·v = hi + lo exactly, componentwise (TwoProd).
RAYFORM_INLINE Vector3Pair two_product(double k, const Eigen::Vector3d& v) {
  Vector3Pair r;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble d = two_product(k, v[i]);
    r.hi[i] = d.hi;
    r.lo[i] = d.lo;
  }
  return r;
}

/// x + k·y for pairs x, y and a double k: hi = fl(x.hi + fl(k·y.hi)), lo = everything the two
/// roundings dropped plus x.lo + k·y.lo. The error is about u²·(|x| + |k·y|) absolute — not
/// relative under cancellation, which is what a point on a line needs: its error against the
/// object's size. hi alone may be off by |lo|, up to u·(|x| + |k·y|): `renormalised` makes it
/// the double nearest the pair where hi is used on its own.
RAYFORM_INLINE Vector3Pair add_scaled(const Vector3Pair& x, double k, const Vector3Pair& y) {
  Vector3Pair r;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble p = two_product(k, y.hi[i]);
    const DoubleDouble s = two_sum(x.hi[i], p.hi);
    r.hi[i] = s.hi;
    r.lo[i] = s.lo + (p.lo + (x.lo[i] + k * y.lo[i]));
  }
  return r;
}

/// x + k·y for a pair x and doubles k, y: the same operations without y's zero lo part.
RAYFORM_INLINE Vector3Pair add_scaled(const Vector3Pair& x, double k, const Eigen::Vector3d& y) {
  Vector3Pair r;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble p = two_product(k, y[i]);
    const DoubleDouble s = two_sum(x.hi[i], p.hi);
    r.hi[i] = s.hi;
    r.lo[i] = s.lo + (p.lo + x.lo[i]);
  }
  return r;
}

/// x + k·y for doubles x, k, y: exact up to the rounding of the two error terms' sum.
RAYFORM_INLINE Vector3Pair add_scaled(const Eigen::Vector3d& x, double k, const Eigen::Vector3d& y) {
  Vector3Pair r;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble p = two_product(k, y[i]);
    const DoubleDouble s = two_sum(x[i], p.hi);
    r.hi[i] = s.hi;
    r.lo[i] = s.lo + p.lo;
  }
  return r;
}

/// The same pair with hi the double nearest hi + lo (TwoSum of the two).
RAYFORM_INLINE Vector3Pair renormalised(const Vector3Pair& x) { return two_sum(x.hi, x.lo); }

}  // namespace rayform
