// Midpoint-radius numbers ("balls") whose midpoints are exactly the double computation.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "rayform/interval.hpp"

namespace rayform {

/// A double m and a radius r ≥ 0 standing for a value in [m − r, m + r]. Each operation
/// rounds its midpoint exactly as the same operation on doubles does, so a shape's algorithm
/// run on balls computes, in the midpoints, bit for bit what it computes on doubles — the fast
/// kernel's answer — and in the radii a rigorous bound on how far the exact value can be
/// (midpoint-radius arithmetic in rounding to nearest; Rump, BIT 39(3), 1999). Comparisons
/// decide when every value of both balls agrees and throw Undecided otherwise, like Interval.
/// A radius costs a few multiplications per operation; an interval's four products and
/// min/max cost more, and its midpoint is not the double result.
struct Ball {
  double m = 0, r = 0;

  Ball() = default;
  Ball(double x) : m(x) {}  // implicit: a double is exact
  Ball(int x) : m(x) {}     // implicit: Eigen builds 0 and 1 from int
  Ball(double mid, double radius) : m(mid), r(radius) {}

  double mid() const { return m; }
  /// Rigorous bounds of the ball: below every value, above every value.
  double lo() const { return r == 0 ? m : detail::down(m - r); }
  double hi() const { return r == 0 ? m : detail::up(m + r); }
};

namespace detail {
/// A rigorous upper bound of a non-negative quantity s computed from exact non-negative inputs
/// with at most five roundings to nearest (each ≥ the exact value·(1 − u), or off by at most
/// 2^-1075 in the subnormal range): (1 − u)^7·(1 + 2^-50) > 1 covers the five and the two of
/// this function, and 2^-1070 covers up to 32 subnormal roundings.
RAYFORM_INLINE double widen(double s) { return s * (1 + 0x1p-50) + 0x1p-1070; }
constexpr double k_u = 0x1p-53;
/// A deliberate NaN (a "no crossing" marker, made with radius 0) compares false, like a NaN
/// double; a NaN that arises from arithmetic has a NaN radius and decides nothing.
RAYFORM_INLINE bool is_nan_point(const Ball& a) { return a.r == 0 && std::isnan(a.m); }
}  // namespace detail

// Each midpoint carries one rounding: |exact − fl(exact)| ≤ u·|fl(exact)| (Higham, Thm 2.3),
// plus the propagated radii of the operands.
RAYFORM_INLINE Ball operator+(const Ball& a, const Ball& b) {
  const double m = a.m + b.m;
  if (a.r == 0 && b.r == 0 && (a.m == 0 || b.m == 0)) return Ball(m);  // exact
  return {m, detail::widen(a.r + b.r + detail::k_u * std::abs(m))};
}
RAYFORM_INLINE Ball operator-(const Ball& a) { return {-a.m, a.r}; }
RAYFORM_INLINE Ball operator-(const Ball& a, const Ball& b) { return a + (-b); }
RAYFORM_INLINE Ball operator*(const Ball& a, const Ball& b) {
  const double m = a.m * b.m;
  if (a.r == 0 && b.r == 0 &&
      (a.m == 0 || b.m == 0 || std::abs(a.m) == 1 || std::abs(b.m) == 1)) {
    return Ball(m);  // exact: by 0 or ±1
  }
  // |a'·b' − a·b| ≤ |a|·r_b + |b|·r_a + r_a·r_b for |a' − a| ≤ r_a, |b' − b| ≤ r_b.
  return {m, detail::widen(std::abs(a.m) * b.r + std::abs(b.m) * a.r + a.r * b.r + detail::k_u * std::abs(m))};
}
RAYFORM_INLINE Ball operator/(const Ball& a, const Ball& b) {
  // |a'/b' − a/b| ≤ (r_a + |a/b|·r_b) / (|b| − r_b), with |a/b| ≤ |m|·(1 + 2u).
  const double gap = b.r == 0 ? std::abs(b.m) : detail::down(std::abs(b.m) - b.r);
  if (!(gap > 0)) throw Undecided();  // the divisor may be zero
  const double m = a.m / b.m;
  if (a.r == 0 && b.r == 0 && std::abs(b.m) == 1) return Ball(m);  // exact
  return {m, detail::widen((a.r + std::abs(m) * (1 + 2 * detail::k_u) * b.r) / gap + detail::k_u * std::abs(m))};
}
RAYFORM_INLINE Ball& operator+=(Ball& a, const Ball& b) { return a = a + b; }
RAYFORM_INLINE Ball& operator-=(Ball& a, const Ball& b) { return a = a - b; }
RAYFORM_INLINE Ball& operator*=(Ball& a, const Ball& b) { return a = a * b; }
RAYFORM_INLINE Ball& operator/=(Ball& a, const Ball& b) { return a = a / b; }

/// a·b + c with one rounding of the midpoint, as fast_mul_add does on doubles with FMA.
RAYFORM_INLINE Ball fma(const Ball& a, const Ball& b, const Ball& c) {
  const double m = std::fma(a.m, b.m, c.m);
  return {m, detail::widen(std::abs(a.m) * b.r + std::abs(b.m) * a.r + a.r * b.r + c.r + detail::k_u * std::abs(m))};
}

/// Comparisons: decided when the balls' rigorous bounds are apart; two exact balls compare
/// as doubles (infinities and signed zeros included).
RAYFORM_INLINE bool operator<(const Ball& a, const Ball& b) {
  if (a.r == 0 && b.r == 0) return a.m < b.m;
  if (detail::is_nan_point(a) || detail::is_nan_point(b)) return false;
  if (a.hi() < b.lo()) return true;
  if (a.lo() >= b.hi()) return false;
  throw Undecided();
}
RAYFORM_INLINE bool operator>(const Ball& a, const Ball& b) { return b < a; }
RAYFORM_INLINE bool operator<=(const Ball& a, const Ball& b) {
  if (a.r == 0 && b.r == 0) return a.m <= b.m;
  if (detail::is_nan_point(a) || detail::is_nan_point(b)) return false;
  if (a.hi() <= b.lo()) return true;
  if (a.lo() > b.hi()) return false;
  throw Undecided();
}
RAYFORM_INLINE bool operator>=(const Ball& a, const Ball& b) { return b <= a; }
RAYFORM_INLINE bool operator==(const Ball& a, const Ball& b) {
  if (a.r == 0 && b.r == 0) return a.m == b.m;
  if (detail::is_nan_point(a) || detail::is_nan_point(b)) return false;
  if (a.hi() < b.lo() || b.hi() < a.lo()) return false;
  throw Undecided();
}
RAYFORM_INLINE bool operator!=(const Ball& a, const Ball& b) { return !(a == b); }

RAYFORM_INLINE Ball abs(const Ball& a) { return {std::abs(a.m), a.r}; }  // ||a'| − |a|| ≤ |a' − a|
RAYFORM_INLINE Ball sqrt(const Ball& a) {
  if (a.r != 0 && !(a.lo() >= 0)) throw Undecided();  // callers take roots of values proved ≥ 0
  const double m = std::sqrt(a.m);
  if (a.r == 0) return {m, detail::widen(detail::k_u * m)};
  // |√a' − √a| ≤ r / √a with √a ≥ m/(1 + u); at m = 0, |√a'| ≤ √r.
  if (m == 0) return {m, detail::widen(std::sqrt(a.r))};
  return {m, detail::widen(a.r / m * (1 + 2 * detail::k_u) + detail::k_u * m)};
}
/// |magnitude| with the sign of `sign`, which must be decided (a signed zero decides).
RAYFORM_INLINE Ball copysign(const Ball& magnitude, const Ball& sign) {
  if (sign.r != 0 && !(sign.lo() > 0 || sign.hi() < 0)) throw Undecided();
  return {std::copysign(magnitude.m, sign.m), magnitude.r};
}

}  // namespace rayform

namespace std {
/// The two limits the kernel asks of its scalar type.
template <>
class numeric_limits<rayform::Ball> {
 public:
  static constexpr bool is_specialized = true;
  static rayform::Ball infinity() { return rayform::Ball(numeric_limits<double>::infinity()); }
  static rayform::Ball quiet_NaN() { return rayform::Ball(numeric_limits<double>::quiet_NaN()); }
};
}  // namespace std

namespace Eigen {
/// Lets Eigen's fixed-size vectors hold balls (the kernel's shapes are templates on T).
template <>
struct NumTraits<rayform::Ball> : NumTraits<double> {
  using Real = rayform::Ball;
  using NonInteger = rayform::Ball;
  using Nested = rayform::Ball;
  using Literal = rayform::Ball;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 2, AddCost = 3, MulCost = 6 };
};
}  // namespace Eigen
