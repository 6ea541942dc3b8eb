// A bound on the angle between a kernel's unit world normal and the exact one, given how far
// its object point can be from the exact hit point.
#pragma once

#include <cmath>
#include <type_traits>
#include <variant>

#include "rayform/rayform.hpp"
#include "rayform_testing/error_bounds.hpp"

namespace rayform::testing {

/// |∇f| at an object point p of the part hit, or ∞ for a flat part (whose gradient does not
/// depend on the point): the sphere 2|p|, the cylinder's side 2·|(x, y)|, the cone's side
/// √5·(1 − z)/2; planes, disks, box faces, caps, the cone's base and mesh faces are flat.
template <class Shape>
double gradient_norm(const Shape&, const Eigen::Vector3d& p) {
  if constexpr (std::is_same_v<Shape, Sphere>) return 2 * p.norm();
  if constexpr (std::is_same_v<Shape, Cylinder>) return std::abs(p.z()) != 1 ? 2 * std::hypot(p.x(), p.y()) : INFINITY;
  if constexpr (std::is_same_v<Shape, Cone>) return p.z() != -1 ? std::sqrt(5.0) * (1 - p.z()) / 2 : INFINITY;
  return INFINITY;
}

/// The angle bound for a hit whose object point is within `point_error` (2-norm) of the exact
/// one. The object gradient g is linear in p with coefficients at most 2, so its direction
/// moves by at most point_error/|g| (plus u for the rounding of g, folded into point_error by
/// the caller). A⁻ᵀ amplifies a change of direction by at most κ₂ ≤ 3κ∞. The kernel's inverse
/// transpose is within u + ρ² of the exact one (ρ its relative error); the rigid and
/// similarity path uses A itself, off by A's departure from orthogonality; the accurate
/// mode's affine normal adds 15u of its own; normalising adds gamma(3). Doubled for
/// second-order terms.
template <class AnyShape>
double normal_angle_bound(const Transform& m, const Hit& hit, const AnyShape& shape, double point_error) {
  const Eigen::Vector3d& p = hit.object_point;
  const double g = std::visit([&](const auto& s) { return gradient_norm(s, p); }, shape);
  const double kappa = 3 * condition_number(m);
  const double rho = inverse_relative_error(m);
  double transform = unit_roundoff<double> + rho * rho;
  if (m.kind() == TransformKind::rigid || m.kind() == TransformKind::similarity) {
    const Eigen::Matrix3d a = m.world_from_object().topLeftCorner<3, 3>();
    const Eigen::Matrix3d ata = a.transpose() * a;
    transform = infinity_norm(Eigen::Matrix3d(ata / ata(0, 0) - Eigen::Matrix3d::Identity())) + gamma(4);
  }
  // The accurate mode's affine normal, through detail::inverse_transpose where A's columns are
  // orthogonal, is within √3·8u + u ≈ 15u of A⁻ᵀ·g's direction whatever κ: not amplified.
  const double direct = m.kind() == TransformKind::affine ? 15 * unit_roundoff<double> : 0;
  const double point = std::isinf(g) ? 0 : point_error / g;
  return 2 * (kappa * (point + transform) + direct + gamma(3));
}

}  // namespace rayform::testing
