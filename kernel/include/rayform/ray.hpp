// A world- or object-space ray r(t) = origin + t·direction with its open parameter interval.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace rayform {

template <class T>
using Vector3 = Eigen::Matrix<T, 3, 1>;

/// Whether every component of v is zero (a NaN is not), as v.isZero(0) says. GCC 12 kept
/// Eigen's isZero out of line in the accurate mode's hit paths (41 calls in the bench's code),
/// and a call there makes the caller store and reload every live floating-point register.
inline bool is_zero_vector(const Vector3<double>& v) { return v.x() == 0 && v.y() == 0 && v.z() == 0; }

/// r(t) = origin + t·direction for t in the open interval (t_min, t_max). The direction may have
/// any non-zero length: it is never normalised, so t means the same in world and object space.
template <class T = double>
struct BasicRay {
  Vector3<T> origin = Vector3<T>::Zero();
  Vector3<T> direction = Vector3<T>::UnitZ();
  T t_min = T(0);
  T t_max = std::numeric_limits<T>::infinity();
};

using Ray = BasicRay<double>;

/// Why a ray cannot be intersected, or nothing when it can: the precondition of every query.
/// The kernel's queries themselves do not check (NaN input simply misses); callers that take
/// rays from outside check once here.
template <class T>
std::optional<std::string> ray_error(const BasicRay<T>& ray) {
  if (!ray.origin.allFinite()) return "ray origin is not finite";
  if (!ray.direction.allFinite()) return "ray direction is not finite";
  if (ray.direction.isZero(T(0))) return "ray direction is zero";
  if (std::isnan(ray.t_min) || std::isnan(ray.t_max)) return "t_min or t_max is NaN";
  if (!(ray.t_min < ray.t_max)) return "t_min must be less than t_max";
  if (ray.t_min == std::numeric_limits<T>::infinity()) return "t_min is +infinity";
  // (0, 2^-1074) holds no double: a hit there has no t to report (fuzz_kernel found the
  // certified mode's t falling onto a bound).
  if (std::nextafter(ray.t_min, ray.t_max) == ray.t_max) return "no double lies between t_min and t_max";
  return std::nullopt;
}

}  // namespace rayform
