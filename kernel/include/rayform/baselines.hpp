// Baselines kept only to be measured against: the textbook quadratic and the course notes' normal.
#pragma once

#include <cmath>
#include <optional>
#include <utility>

#include "rayform/instance.hpp"
#include "rayform/shapes/sphere.hpp"

namespace rayform::baseline {

/// The two roots of a quadratic, `near` ≤ `far` (equal for a tangent line).
template <class T>
struct RootPair {
  T near;
  T far;
};

/// The nearest of a root pair inside the open interval (t_min, t_max), if any.
template <class T>
std::optional<T> nearest_in_interval(const RootPair<T>& roots, T t_min, T t_max) {
  if (roots.near > t_min && roots.near < t_max) return roots.near;
  if (roots.far > t_min && roots.far < t_max) return roots.far;
  return std::nullopt;
}

/// BASELINE, not for use: roots of the unit sphere from the textbook b² − 4ac and
/// (−b ± √Δ)/2a, which loses digits to cancellation for far origins and near tangency.
template <class T>
std::optional<RootPair<T>> textbook_sphere_roots(const Vector3<T>& o, const Vector3<T>& v) {
  const T a = v.dot(v);
  const T b = T(2) * o.dot(v);
  const T c = o.dot(o) - T(1);
  const T discriminant = b * b - T(4) * a * c;
  if (!(discriminant >= T(0))) return std::nullopt;
  const T root = std::sqrt(discriminant);
  return RootPair<T>{(-b - root) / (T(2) * a), (-b + root) / (T(2) * a)};
}

/// BASELINE: transformed sphere by the textbook quadratic; the normal is right (inverse transpose).
inline std::optional<Hit> intersect_textbook(const Instance<Sphere>& instance, const Ray& ray) {
  const Ray object_ray = to_object_space(instance.world_from_object, ray);
  const auto roots = textbook_sphere_roots(object_ray.origin, object_ray.direction);
  if (!roots) return std::nullopt;
  const auto t = nearest_in_interval(*roots, ray.t_min, ray.t_max);
  if (!t) return std::nullopt;
  const Eigen::Vector3d object_point = at(object_ray, *t);
  return Hit{*t, at(ray, *t), normal_to_world(instance.world_from_object, object_point),
             object_point};
}

/// BASELINE, wrong by design: the course notes' method, which takes the normal to world space
/// with M itself instead of the inverse transpose. Right only when M's linear part is a scaled
/// rotation; 18.43° off on the architecture's worked example.
template <class Shape>
std::optional<Hit> intersect_seed(const Instance<Shape>& instance, const Ray& ray) {
  const Ray object_ray = to_object_space(instance.world_from_object, ray);
  const std::optional<ObjectHit<double>> found = instance.shape.intersect(object_ray);
  if (!found) return std::nullopt;
  const Transform::Matrix& forward = instance.world_from_object.world_from_object();
  const Eigen::Vector3d normal = (forward.topLeftCorner<3, 3>() * found->normal).normalized();
  return Hit{found->t, at(ray, found->t), normal, found->point};
}

/// BASELINE: the fast algorithm in single precision throughout — the inverse matrix, the
/// object-space ray, the primitive and the normal in float, as a float ray tracer would run
/// it. Kept to measure what double buys. Not for meshes (their intersector is double only).
template <class Shape>
struct FloatInstance {
  Shape shape;
  Eigen::Matrix4f object_from_world;

  FloatInstance(Shape s, const Transform& m) : shape(std::move(s)), object_from_world(m.object_from_world().cast<float>()) {}

  BasicRay<float> object_ray(const Ray& ray) const {
    const Eigen::Vector3f origin = ray.origin.cast<float>(), direction = ray.direction.cast<float>();
    return {object_from_world.topLeftCorner<3, 3>() * origin + object_from_world.topRightCorner<3, 1>(),
            object_from_world.topLeftCorner<3, 3>() * direction, static_cast<float>(ray.t_min),
            static_cast<float>(ray.t_max)};
  }
};
template <class Shape>
FloatInstance(Shape, Transform) -> FloatInstance<Shape>;

/// BASELINE: closest hit in single precision; the normal through the float inverse transpose.
template <class Shape>
std::optional<BasicHit<float>> intersect_float(const FloatInstance<Shape>& instance, const Ray& ray) {
  const BasicRay<float> object = instance.object_ray(ray);
  const std::optional<ObjectHit<float>> found = instance.shape.intersect(object);
  if (!found) return std::nullopt;
  const Eigen::Vector3f origin = ray.origin.cast<float>(), direction = ray.direction.cast<float>();
  const Eigen::Vector3f normal =
      (instance.object_from_world.template topLeftCorner<3, 3>().transpose() * found->normal).normalized();
  return BasicHit<float>{found->t, origin + found->t * direction, normal, found->point};
}

/// BASELINE: any hit in single precision.
template <class Shape>
bool occluded_float(const FloatInstance<Shape>& instance, const Ray& ray) {
  return instance.shape.occluded(instance.object_ray(ray));
}

}  // namespace rayform::baseline
