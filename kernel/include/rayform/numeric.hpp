// Floating-point helpers of the kernel: rounding-error bounds, FMA-based products, ulp arithmetic.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace rayform {

/// Unit roundoff u of T: half the machine epsilon (2^-53 for double).
template <class T = double>
constexpr T unit_roundoff = std::numeric_limits<T>::epsilon() / 2;

/// gamma(n) = n·u / (1 − n·u): the relative error bound of n successive roundings
/// (Higham, "Accuracy and Stability of Numerical Algorithms", §3.1; pbrt-v4 uses the same).
template <class T = double>
constexpr T gamma(int n) {
  return static_cast<T>(n) * unit_roundoff<T> / (T(1) - static_cast<T>(n) * unit_roundoff<T>);
}

/// a·b + c, fused into one rounding where the CPU has FMA, two roundings elsewhere (a software
/// fma would be correct but far slower than the accuracy it buys on this path).
template <class T>
inline T fast_mul_add(T a, T b, T c) {
#if defined(__FMA__) || defined(__aarch64__)
  if constexpr (std::is_floating_point_v<T>) {
    return std::fma(a, b, c);
  } else {
    return fma(a, b, c);  // other scalar types (intervals) by argument-dependent lookup
  }
#else
  return a * b + c;
#endif
}

/// a·b − c·d with an error of at most 1.5 ulp, even when the two products nearly cancel
/// (Kahan's algorithm; Jeannerod, Louvet & Muller 2013 prove the bound).
template <class T>
T difference_of_products(T a, T b, T c, T d) {
  const T cd = c * d;
  const T error = std::fma(-c, d, cd);
  const T ab_minus_cd = std::fma(a, b, -cd);
  return ab_minus_cd + error;
}

/// Maps a finite double to an integer so that consecutive doubles map to consecutive integers
/// (and −0, +0 both to 0): the ulp distance of two doubles is the difference of their images.
inline std::int64_t ordered_bits(double x) {
  std::int64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  return bits < 0 ? std::numeric_limits<std::int64_t>::min() - bits : bits;
}

/// Number of doubles between a and b (0 when equal, 1 for neighbours); both must be finite.
inline std::uint64_t ulp_distance(double a, double b) {
  const std::int64_t ia = ordered_bits(a);
  const std::int64_t ib = ordered_bits(b);
  return ia > ib ? static_cast<std::uint64_t>(ia) - static_cast<std::uint64_t>(ib)
                 : static_cast<std::uint64_t>(ib) - static_cast<std::uint64_t>(ia);
}

}  // namespace rayform
