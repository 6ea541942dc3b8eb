// Closed intervals of doubles with outward rounding, and comparisons that refuse to guess.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "rayform/config.hpp"

namespace rayform {

/// Thrown by a comparison of intervals that overlap where the comparison changes: the double
/// evaluation cannot decide, and the caller must (CGAL's filtered predicates do the same with
/// Uncertain_conversion_exception). Never thrown on decided cases, so it costs nothing there.
class Undecided : public std::runtime_error {
 public:
  Undecided() : std::runtime_error("interval comparison undecided") {}
};

/// A closed interval [lo, hi] of doubles that contains the exact value of what it stands for.
/// Every operation rounds to nearest and then moves each bound outward by more than the
/// rounding error: for a finite bound x, x ∓ (|x|·2^-51 + 2^-1074) ≥ 2 ulp(x) away, then
/// rounded, stays beyond x ± ulp(x)/2, which contains the exact result (one rounding to
/// nearest errs by at most half an ulp). Infinite bounds stay as they are.
struct Interval {
  double lo = 0, hi = 0;

  Interval() = default;
  Interval(double x) : lo(x), hi(x) {}  // implicit: a double is an exact point interval
  Interval(int x) : lo(x), hi(x) {}     // implicit: Eigen builds 0 and 1 from int
  Interval(double l, double h) : lo(l), hi(h) {}

  /// Whether the interval is a single double.
  bool is_point() const { return lo == hi; }
  double mid() const { return lo == hi ? lo : 0.5 * lo + 0.5 * hi; }
};

namespace detail {
/// x moved outward by 4u·|x| + 2^-1074 (at least the rounding error of the operation that gave
/// x). The step is capped at the largest double so that ±∞ stay themselves (∞ − ∞ would be
/// NaN); NaN stays NaN (std::min returns its first argument, |x|·2^-51 + …, when it is NaN).
/// A minimum costs less than testing isfinite (measured: 2 ns of a 41 ns certified cylinder).
RAYFORM_INLINE double outward_step(double x) {
  return std::min(std::abs(x) * 0x1p-51 + 0x1p-1074, std::numeric_limits<double>::max());
}
RAYFORM_INLINE double down(double x) { return x - outward_step(x); }
RAYFORM_INLINE double up(double x) { return x + outward_step(x); }
/// The interval of four candidate bounds, rounded outward (NaN anywhere: undecidable).
RAYFORM_INLINE Interval hull(double a, double b, double c, double d) {
  const double lo = std::min(std::min(a, b), std::min(c, d)), hi = std::max(std::max(a, b), std::max(c, d));
  if (std::isnan(a) || std::isnan(b) || std::isnan(c) || std::isnan(d)) throw Undecided();
  return {down(lo), up(hi)};
}
}  // namespace detail

RAYFORM_INLINE Interval operator+(const Interval& a, const Interval& b) {
  if (a.is_point() && b.is_point() && (a.lo == 0 || b.lo == 0)) return Interval(a.lo + b.lo);  // exact
  return {detail::down(a.lo + b.lo), detail::up(a.hi + b.hi)};
}
RAYFORM_INLINE Interval operator-(const Interval& a) { return {-a.hi, -a.lo}; }
RAYFORM_INLINE Interval operator-(const Interval& a, const Interval& b) { return a + (-b); }
RAYFORM_INLINE Interval operator*(const Interval& a, const Interval& b) {
  if (a.is_point() && b.is_point() && (a.lo == 0 || b.lo == 0 || std::abs(a.lo) == 1 || std::abs(b.lo) == 1)) {
    return Interval(a.lo * b.lo);  // exact: by 0 or ±1
  }
  return detail::hull(a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi);
}
RAYFORM_INLINE Interval operator/(const Interval& a, const Interval& b) {
  if (!(b.lo > 0 || b.hi < 0)) throw Undecided();  // the divisor may be zero
  return detail::hull(a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi);
}
RAYFORM_INLINE Interval& operator+=(Interval& a, const Interval& b) { return a = a + b; }
RAYFORM_INLINE Interval& operator-=(Interval& a, const Interval& b) { return a = a - b; }
RAYFORM_INLINE Interval& operator*=(Interval& a, const Interval& b) { return a = a * b; }
RAYFORM_INLINE Interval& operator/=(Interval& a, const Interval& b) { return a = a / b; }

/// Comparisons: true or false when every pair of values agrees, Undecided otherwise. A NaN
/// interval (only ever made on purpose, as "no crossing") compares false, as a NaN double does.
RAYFORM_INLINE bool is_nan(const Interval& a) { return std::isnan(a.lo) || std::isnan(a.hi); }
RAYFORM_INLINE bool operator<(const Interval& a, const Interval& b) {
  if (is_nan(a) || is_nan(b)) return false;
  if (a.hi < b.lo) return true;
  if (a.lo >= b.hi) return false;
  throw Undecided();
}
RAYFORM_INLINE bool operator>(const Interval& a, const Interval& b) { return b < a; }
RAYFORM_INLINE bool operator<=(const Interval& a, const Interval& b) {
  if (is_nan(a) || is_nan(b)) return false;
  if (a.hi <= b.lo) return true;
  if (a.lo > b.hi) return false;
  throw Undecided();
}
RAYFORM_INLINE bool operator>=(const Interval& a, const Interval& b) { return b <= a; }
RAYFORM_INLINE bool operator==(const Interval& a, const Interval& b) {
  if (is_nan(a) || is_nan(b)) return false;
  if (a.is_point() && b.is_point()) return a.lo == b.lo;
  if (a.hi < b.lo || b.hi < a.lo) return false;
  throw Undecided();
}
RAYFORM_INLINE bool operator!=(const Interval& a, const Interval& b) { return !(a == b); }

RAYFORM_INLINE Interval abs(const Interval& a) {
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return -a;
  return {0, std::max(-a.lo, a.hi)};
}
RAYFORM_INLINE Interval sqrt(const Interval& a) {
  if (a.lo < 0) throw Undecided();  // callers take square roots of values proved ≥ 0
  return {std::max(0.0, detail::down(std::sqrt(a.lo))), detail::up(std::sqrt(a.hi))};
}
RAYFORM_INLINE Interval copysign(const Interval& magnitude, const Interval& sign) {
  const Interval m = abs(magnitude);
  if (sign.lo > 0 || (sign.is_point() && !std::signbit(sign.lo))) return m;
  if (sign.hi < 0 || (sign.is_point() && std::signbit(sign.lo))) return -m;
  throw Undecided();
}
RAYFORM_INLINE Interval fma(const Interval& a, const Interval& b, const Interval& c) { return a * b + c; }

}  // namespace rayform

namespace std {
/// The two limits the kernel asks of its scalar type.
template <>
class numeric_limits<rayform::Interval> {
 public:
  static constexpr bool is_specialized = true;
  static rayform::Interval infinity() { return rayform::Interval(numeric_limits<double>::infinity()); }
  static rayform::Interval quiet_NaN() { return rayform::Interval(numeric_limits<double>::quiet_NaN()); }
};
}  // namespace std

namespace Eigen {
/// Lets Eigen's fixed-size vectors hold intervals (the kernel's shapes are templates on T).
template <>
struct NumTraits<rayform::Interval> : NumTraits<double> {
  using Real = rayform::Interval;
  using NonInteger = rayform::Interval;
  using Nested = rayform::Interval;
  using Literal = rayform::Interval;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 2, AddCost = 4, MulCost = 8 };
};
}  // namespace Eigen
