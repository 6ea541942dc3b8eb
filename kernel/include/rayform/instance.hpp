// A canonical primitive placed in the world by a Transform, and the transformed queries on it.
#pragma once

#include <optional>

#include "rayform/hit.hpp"
#include "rayform/object_hit.hpp"
#include "rayform/transform.hpp"

namespace rayform {

/// A primitive in canonical form (object space) and the transform that places it in the world.
template <class Shape>
struct Instance {
  Shape shape;
  Transform world_from_object;
};
template <class Shape>
Instance(Shape, Transform) -> Instance<Shape>;

/// The world ray taken to object space with M⁻¹: the origin as a point, the direction as a
/// vector, neither normalised, so t keeps its meaning. Identity costs nothing, translation an
/// addition (bit-identical to the general path: the general path adds exact zeros).
inline Ray to_object_space(const Transform& transform, const Ray& ray) {
  const Transform::Matrix& inverse = transform.object_from_world();
  switch (transform.kind()) {
    case TransformKind::identity:
      return ray;
    case TransformKind::translation:
      return {ray.origin + inverse.topRightCorner<3, 1>(), ray.direction, ray.t_min, ray.t_max};
    default:
      return {inverse.topLeftCorner<3, 3>() * ray.origin + inverse.topRightCorner<3, 1>(),
              inverse.topLeftCorner<3, 3>() * ray.direction, ray.t_min, ray.t_max};
  }
}

/// An object-space normal taken to world space and normalised. The general rule is the inverse
/// transpose (M⁻¹)ᵀ·n; when M's linear part is s·Q with Q orthogonal, (M⁻¹)ᵀ = Q/s points the
/// same way as M = s·Q, so M's own linear part serves and no transpose is read.
inline Eigen::Vector3d normal_to_world(const Transform& transform, const Eigen::Vector3d& normal) {
  switch (transform.kind()) {
    case TransformKind::identity:
    case TransformKind::translation:
      return normal.normalized();
    case TransformKind::rigid:
    case TransformKind::similarity:
      return (transform.world_from_object().topLeftCorner<3, 3>() * normal).normalized();
    case TransformKind::affine:
      break;
  }
  return (transform.object_from_world().topLeftCorner<3, 3>().transpose() * normal).normalized();
}

/// World space: the closest hit of `ray` with the instance in (t_min, t_max), with its unit
/// world normal by the inverse transpose. Precondition: `ray_error(ray)` is empty (a NaN ray
/// misses; it does not crash).
template <class Shape>
std::optional<Hit> intersect(const Instance<Shape>& instance, const Ray& ray) {
  const Ray object_ray = to_object_space(instance.world_from_object, ray);
  const std::optional<ObjectHit<double>> found = instance.shape.intersect(object_ray);
  if (!found) return std::nullopt;
  return Hit{found->t, at(ray, found->t), normal_to_world(instance.world_from_object, found->normal),
             found->point};
}

/// World space: whether any hit lies in (t_min, t_max). No point, no normal.
template <class Shape>
bool occluded(const Instance<Shape>& instance, const Ray& ray) {
  return instance.shape.occluded(to_object_space(instance.world_from_object, ray));
}

}  // namespace rayform
