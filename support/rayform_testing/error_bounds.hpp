// Derived bounds on the kernel's rounding errors, shared by the tests and the property suites.
#pragma once

#include <Eigen/Core>

#include "rayform/numeric.hpp"
#include "rayform/transform.hpp"

namespace rayform::testing {

/// ∞-norm bound on |fl(M⁻¹·x) − X·x|, X the exact inverse of the double M, x homogeneous.
/// With R = M·M⁻¹ − I, M⁻¹ = X(I + R), so X·x − M⁻¹·x = −M⁻¹(I + R)⁻¹·R·x; R's bottom row is
/// zero, so only the linear block A⁻¹ of M⁻¹ and the linear block R_A of R take part:
/// ‖·‖ ≤ ‖A⁻¹‖·‖R·x‖/(1 − ‖R_A‖). R computed in double carries gamma(5)·|M||M⁻¹| (a 4-term
/// product and the subtraction of I); the product M⁻¹·x itself rounds by gamma(4)·|M⁻¹||x|
/// (Higham §3.5).
inline double object_space_error(const Transform& m, const Eigen::Vector4d& x) {
  const Eigen::Matrix4d& f = m.world_from_object();
  const Eigen::Matrix4d& g = m.object_from_world();
  const Eigen::Matrix4d r_bound = (f * g - Eigen::Matrix4d::Identity()).cwiseAbs() +
                                  gamma(5) * (f.cwiseAbs() * g.cwiseAbs());
  const auto norm = [](const Eigen::Matrix3d& a) { return a.cwiseAbs().rowwise().sum().maxCoeff(); };
  const double rho = norm(r_bound.topLeftCorner<3, 3>());
  const double r_x = (r_bound * x.cwiseAbs()).head<3>().maxCoeff();
  return norm(g.topLeftCorner<3, 3>()) * r_x / (1 - rho) +
         gamma(4) * (g.cwiseAbs() * x.cwiseAbs()).maxCoeff();
}

/// The object-space ray's error bounds in the 2-norm (√3 times the ∞-norm bound) for origin
/// and direction.
inline std::pair<double, double> object_ray_errors(const Transform& m, const Eigen::Vector3d& origin,
                                                   const Eigen::Vector3d& direction) {
  const double root3 = 1.7320508075688772;
  return {root3 * object_space_error(m, Eigen::Vector4d(origin.x(), origin.y(), origin.z(), 1)),
          root3 * object_space_error(m, Eigen::Vector4d(direction.x(), direction.y(), direction.z(), 0))};
}

/// κ∞ of the linear part of M, from M and the kernel's M⁻¹.
inline double condition_number(const Transform& m) {
  const auto norm = [](const Eigen::Matrix3d& a) { return a.cwiseAbs().rowwise().sum().maxCoeff(); };
  return norm(m.world_from_object().topLeftCorner<3, 3>()) * norm(m.object_from_world().topLeftCorner<3, 3>());
}

}  // namespace rayform::testing
