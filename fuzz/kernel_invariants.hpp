// The invariants both kernel fuzz targets check on one accepted instance and ray (see
// fuzz_kernel.cpp's and fuzz_suites.cpp's opening comments).
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <type_traits>

#include "rayform/certified.hpp"
#include "rayform/rayform.hpp"

namespace rayform::fuzzing {

/// The next sizeof(T) bytes from the front as a T (zeros past the end). FuzzedDataProvider's
/// ConsumeIntegral takes its bytes from the back, which would not keep a layout read in order.
template <class T>
T take(FuzzedDataProvider& input) {
  T x{};
  const auto bytes = input.ConsumeBytes<std::uint8_t>(sizeof x);
  if (!bytes.empty()) std::memcpy(&x, bytes.data(), bytes.size());
  return x;
}

[[noreturn]] inline void fail(const char* shape, const char* what, const Ray& ray) {
  std::fprintf(stderr, "kernel fuzz invariant broken, %s: %s\nray origin %.17g %.17g %.17g direction %.17g %.17g %.17g (%.17g, %.17g)\n",
               shape, what, ray.origin.x(), ray.origin.y(), ray.origin.z(), ray.direction.x(), ray.direction.y(),
               ray.direction.z(), ray.t_min, ray.t_max);
  std::abort();
}

inline void check_hit(const char* shape, const std::optional<Hit>& hit, const Ray& ray) {
  if (!hit) return;
  if (!std::isfinite(hit->t)) fail(shape, "t is not finite", ray);
  if (!(hit->t > ray.t_min && hit->t < ray.t_max)) fail(shape, "t outside (t_min, t_max)", ray);
  // A unit vector rounded: |‖n‖ − 1| within a few u.
  if (!(std::abs(hit->normal.norm() - 1) <= 8 * unit_roundoff<double>)) fail(shape, "the normal is not unit", ray);
  // The object point may overflow to ±∞ (a plane crossed at t = 2^982 along an object
  // direction whose other component is 2^105: the exact point is beyond the doubles), but a
  // finite t on a finite ray gives no NaN: a NaN is an ∞ − ∞ inside the computation.
  if (hit->object_point.hasNaN()) fail(shape, "the object point is NaN", ray);
}

/// Every mode on one instance and ray: for the fast and accurate modes inside their range
/// (range_error), a hit's t finite and inside (t_min, t_max), its normal unit, and occluded
/// equal to intersect; for the certified mode, t_lo ≤ t ≤ t_hi inside (t_min, t_max), and when
/// its filter decided, the rationals' hit or miss, their exact t inside the enclosure, and for
/// a hit the fast kernel's t (or, for the cylinder and the cone, a fast t outside the
/// enclosure, which the fast kernel's rounding took). Aborts, naming the shape and the ray, on the first broken one.
template <class Shape>
void check(const Shape& shape, const Transform& m, const Ray& ray) {
  const Instance<Shape> instance{shape, m};
  const std::optional<Hit> fast = intersect(instance, ray);
  const bool blocked = occluded(instance, ray);
  if (!range_error(m, ray)) {
    check_hit(Shape::name, fast, ray);
    if (blocked != fast.has_value()) fail(Shape::name, "occluded differs from intersect", ray);
    check_hit(Shape::name, intersect_accurate(instance, ray), ray);
  }
  const CertifiedAnswer certified = intersect_certified(certify(instance), ray);
  if (certified.hit) {
    const double t = certified.hit->t;
    if (!(certified.t_lo <= t && t <= certified.t_hi)) fail(Shape::name, "certified t outside its enclosure", ray);
    if (!(t > ray.t_min && t < ray.t_max)) {
      std::fprintf(stderr, "%s: t %.17g in [%.17g, %.17g], fallback %d\n", Shape::name, t, certified.t_lo,
                   certified.t_hi, int(certified.exact_fallback));
      fail(Shape::name, "certified t outside (t_min, t_max)", ray);
    }
  }
  if (!certified.exact_fallback) {
    // The filter decided: the rationals (the exact fallback itself) must agree on hit/miss and
    // the enclosure must hold their bracket of the exact t. A decided hit is also the fast
    // kernel's hit (docs/accuracy.md); a decided miss may meet a fast hit, the fast kernel's
    // rounding (fuzz/corpus/kernel/cone-apex-decided-miss: a point 2e-72 above a cone's apex
    // plane rounds onto it).
    const CertifiedAnswer exact = detail::certified_by_exact(instance, ray);
    if (certified.hit.has_value() != exact.hit.has_value()) fail(Shape::name, "certified decided otherwise than the rationals", ray);
    if (certified.hit) {
      if (!(certified.t_lo <= exact.t_lo && exact.t_hi <= certified.t_hi)) {
        std::fprintf(stderr, "%s: enclosure [%.17g, %.17g], exact in [%.17g, %.17g]\n", Shape::name, certified.t_lo,
                     certified.t_hi, exact.t_lo, exact.t_hi);
        fail(Shape::name, "certified enclosure misses the exact t", ray);
      }
      if (!fast) fail(Shape::name, "certified decided a hit the fast kernel misses", ray);
      // A decided hit other than fast's only for the cylinder and the cone, whose filters decide
      // by t-spans rather than the kernel's point tests, and only where fast's t is outside the
      // enclosure, so not the exact crossing's (fuzz/corpus/kernel/cone-apex-decided-root: a
      // root 2e-77 above the cone's apex plane that the fast kernel's point rounds onto it).
      constexpr bool spans = std::is_same_v<Shape, Cylinder> || std::is_same_v<Shape, Cone>;
      const bool fast_outside = fast->t < certified.t_lo || fast->t > certified.t_hi;
      if (!(certified.hit->t == fast->t) && !(spans && fast_outside)) {
        fail(Shape::name, "certified's decided t is not fast's", ray);
      }
    }
  }
}

}  // namespace rayform::fuzzing
