// First-order error bounds of the fast sphere kernel against the exact reference's answer.
#pragma once

#include <cmath>

#include "rayform/reference/reference.hpp"
#include "rayform_testing/error_bounds.hpp"

namespace rayform::testing {

struct FastBounds {
  double tangency;  ///< |margin| above this: the fast kernel must decide hit/miss right
  double t;         ///< |t_fast − t_exact| below this, when both hit
};

/// First-order bounds for the fast sphere (perturbation analysis of a·t² + 2b·t + c = 0 at a
/// root, where ∂t/∂(o', v') = −p·(δo + t·δv)/(p·v') and |p·v'| = √D), doubled for the
/// second-order terms. δo, δv: the object-space ray's error (object_space_error, ×√3 to go from
/// ∞- to 2-norms). The kernel's own roundings: a, b, c within gamma(3) of their magnitudes
/// a, |o||v|, |o|² + 1; the cross-product discriminant within gamma(8)·a·(1 + |o|²); q and the
/// final division within gamma(3)·|t|.
inline FastBounds fast_bounds(const Transform& m, const Ray& ray, const reference::Answer& a) {
  const double o = a.object_origin_norm, v = a.object_direction_norm, root_d = a.sqrt_discriminant;
  const auto [d_o, d_v] = object_ray_errors(m, ray.origin, ray.direction);
  FastBounds bounds;
  // ∂D from δo, δv relative to a·(1 + |o|²): ≤ 4·δv/|v| + δo (2|o|/(1 + |o|²) ≤ 1).
  bounds.tangency = 2 * (4 * d_v / v + d_o + gamma(8));
  if (!a.hit) return bounds;
  const double t = std::abs(a.hit->rounded.t);
  const double input = (d_o + t * d_v) / root_d;
  const double discriminant = gamma(8) * (1 + o * o) / (2 * root_d);
  const double b_term = gamma(3) * o * v * (1 + o * v / root_d) / (v * v);
  const double c_term = gamma(3) * (o * o + 1) / (2 * root_d);
  const double a_term = gamma(3) * ((o * o + 1) / (2 * root_d) + t);
  bounds.t = 2 * (input + discriminant + b_term + c_term + a_term + gamma(3) * t);
  return bounds;
}

}  // namespace rayform::testing
