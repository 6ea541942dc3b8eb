// The exact reference: decides every hit exactly and rounds t, point and normal correctly.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "rayform/hit.hpp"
#include "rayform/ray.hpp"
#include "rayform/shapes/sphere.hpp"
#include "rayform/transform.hpp"

namespace rayform::reference {

/// An exact hit, every number of it rounded once, to nearest, from its exact value.
struct ExactHit {
  Hit rounded;    ///< t, world point, unit world normal, object point: each correctly rounded
  int root = 0;   ///< which root of the line was taken: 0 the nearer, 1 the farther
  std::string t_decimal;  ///< the exact t to 40 significant digits (MPFR), for checks finer than double
};

/// The reference's answer to one query, with what a comparison needs to judge the kernel.
struct Answer {
  std::optional<ExactHit> hit;
  /// Whether the line meets the surface at all (ignoring t_min, t_max), and if so both of its
  /// roots, correctly rounded (equal for a tangent line).
  bool line_meets = false;
  std::array<double, 2> line_roots{};
  /// How far the exact line is from tangency: D / (a·(1 + |o'|²)), rounded, for the object-space
  /// quadratic a·t² + 2b·t + c = 0 (a = |v'|², b = o'·v', c = |o'|² − 1, D = b² − a·c). Negative
  /// for a miss, 0 for a tangent line. a·(1 + |o'|²) is the size of the terms a double
  /// discriminant is formed from, so a kernel whose discriminant has relative error ε against
  /// them can get hit/miss wrong only where |margin| ≤ ε.
  double tangency_margin = 0;
  /// Magnitudes of the exact object-space ray and √D, rounded: inputs to error bounds.
  double object_origin_norm = 0;
  double object_direction_norm = 0;
  double sqrt_discriminant = 0;
  /// κ∞ of M's linear part, computed from the exact inverse and rounded.
  double condition_number = 0;
};

/// The exact answer for the sphere placed by `transform` (its doubles taken as exact rationals,
/// inverted exactly), for `ray` with t in the open interval (t_min, t_max).
/// Precondition: `ray_error(ray)` is empty.
Answer intersect(const Sphere& sphere, const Transform& transform, const Ray& ray);

}  // namespace rayform::reference
