// Derived bounds on the kernel's rounding errors, shared by the tests and the property suites.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "rayform/numeric.hpp"
#include "rayform/transform.hpp"

namespace rayform::testing {

/// √3: ‖x‖₂ ≤ √3·‖x‖∞ for 3-vectors, and ‖A‖₂ ≤ √3·‖A‖∞ for 3x3 matrices.
inline constexpr double k_root3 = 1.7320508075688772;

/// ‖A‖∞, the largest absolute row sum.
template <class Matrix>
double infinity_norm(const Matrix& a) {
  return a.cwiseAbs().rowwise().sum().maxCoeff();
}

/// Elementwise bound on |R|, R = M·M⁻¹ − I exactly (M and the kernel's M⁻¹ as doubles): the
/// computed residual plus its own rounding, gamma(5)·|M||M⁻¹| (a 4-term product and the
/// subtraction of I; Higham §3.5).
inline Eigen::Matrix4d residual_bound(const Transform& m) {
  const Eigen::Matrix4d& f = m.world_from_object();
  const Eigen::Matrix4d& g = m.object_from_world();
  return (f * g - Eigen::Matrix4d::Identity()).cwiseAbs() + gamma(5) * (f.cwiseAbs() * g.cwiseAbs());
}

/// Bound on ‖A⁻¹_kernel − A⁻¹_exact‖∞ / ‖A⁻¹_kernel‖∞ for the linear part: with M⁻¹ = X(I + R),
/// X − M⁻¹ = −M⁻¹·R(I + R)⁻¹, so the relative error is at most ‖R_A‖/(1 − ‖R_A‖).
inline double inverse_relative_error(const Transform& m) {
  const double rho = infinity_norm(residual_bound(m).topLeftCorner<3, 3>());
  return rho / (1 - rho);
}

/// ∞-norm bound on |fl(M⁻¹·x) − X·x|, X the exact inverse of the double M, x homogeneous.
/// With R = M·M⁻¹ − I, M⁻¹ = X(I + R), so X·x − M⁻¹·x = −M⁻¹(I + R)⁻¹·R·x; R's bottom row is
/// zero, so only the linear block A⁻¹ of M⁻¹ and the linear block R_A of R take part:
/// ‖·‖ ≤ ‖A⁻¹‖·‖R·x‖/(1 − ‖R_A‖) with |R| from residual_bound; the product M⁻¹·x itself
/// rounds by gamma(4)·|M⁻¹||x| (Higham §3.5).
inline double object_space_error(const Transform& m, const Eigen::Vector4d& x) {
  const Eigen::Matrix4d& g = m.object_from_world();
  const Eigen::Matrix4d r_bound = residual_bound(m);
  const double rho = infinity_norm(r_bound.topLeftCorner<3, 3>());
  const double r_x = (r_bound * x.cwiseAbs()).head<3>().maxCoeff();
  return infinity_norm(g.topLeftCorner<3, 3>()) * r_x / (1 - rho) +
         gamma(4) * (g.cwiseAbs() * x.cwiseAbs()).maxCoeff();
}

/// The object-space ray's error bounds in the 2-norm (√3 times the ∞-norm bound) for origin
/// and direction.
inline std::pair<double, double> object_ray_errors(const Transform& m, const Eigen::Vector3d& origin,
                                                   const Eigen::Vector3d& direction) {
  return {k_root3 * object_space_error(m, Eigen::Vector4d(origin.x(), origin.y(), origin.z(), 1)),
          k_root3 * object_space_error(m, Eigen::Vector4d(direction.x(), direction.y(), direction.z(), 0))};
}

/// Bound on |M·p' − x|₂ where p' = fl(o' + t·v') is the kernel's object point and x = fl(o + t·v)
/// its world point at the same t: o', v' are within δo, δv of the exact object ray and A·X = I
/// for the exact inverse X, so M·p' − (o + t·v) = A·(δo + t·δv + ε_p), ε_p the FMA rounding
/// u|p'|. Mapping back rounds by gamma(3)·(|A||p'| + |c|), the world point by u|x|;
/// ‖A‖₂ ≤ √3‖A‖∞. Doubled for second-order terms.
inline double world_gap(const Transform& m, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                        double t, const Eigen::Vector3d& p, const Eigen::Vector3d& x) {
  const auto [d_o, d_v] = object_ray_errors(m, origin, direction);
  const Eigen::Matrix4d& f = m.world_from_object();
  const double norm_a = k_root3 * infinity_norm(f.topLeftCorner<3, 3>());
  const double u = unit_roundoff<double>;
  t = std::abs(t);
  return 2 * (norm_a * (d_o + t * d_v + u * p.norm()) + gamma(3) * (norm_a * p.norm() + f.topRightCorner<3, 1>().norm()) +
              u * x.norm());
}

/// κ∞ of the linear part of M, from M and the kernel's M⁻¹.
inline double condition_number(const Transform& m) {
  return infinity_norm(m.world_from_object().topLeftCorner<3, 3>()) *
         infinity_norm(m.object_from_world().topLeftCorner<3, 3>());
}

}  // namespace rayform::testing
