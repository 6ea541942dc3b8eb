// The exact reference for the transformed unit sphere.
#include <cmath>

#include "exact.hpp"
#include "rayform/reference/reference.hpp"

namespace rayform::reference {
namespace {

using exact::Rational;
using exact::Root;

struct ExactRay {
  std::array<Rational, 3> origin, direction;
};

std::array<Rational, 3> components(const Eigen::Vector3d& v) {
  return {Rational(v.x()), Rational(v.y()), Rational(v.z())};
}

Rational dot(const std::array<Rational, 3>& a, const std::array<Rational, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double to_double(const Rational& q) { return CGAL::to_double(q); }

/// The object-space ray: the world ray through the exact rational inverse of M.
ExactRay to_object_space(const exact::Affine& inverse, const Ray& ray) {
  ExactRay r;
  for (int i = 0; i < 3; ++i) {
    const auto row = [&](const std::array<Rational, 3>& x) {
      return inverse.m(i, 0) * x[0] + inverse.m(i, 1) * x[1] + inverse.m(i, 2) * x[2];
    };
    r.origin[static_cast<std::size_t>(i)] = row(components(ray.origin)) + inverse.m(i, 3);
    r.direction[static_cast<std::size_t>(i)] = row(components(ray.direction));
  }
  return r;
}

double condition_number(const Eigen::Matrix4d& m, const exact::Affine& inverse) {
  double norm = 0, inverse_norm = 0;
  for (int i = 0; i < 3; ++i) {
    double row = 0, inverse_row = 0;
    for (int j = 0; j < 3; ++j) {
      row += std::abs(m(i, j));
      inverse_row += std::abs(to_double(inverse.m(i, j)));
    }
    norm = std::max(norm, row);
    inverse_norm = std::max(inverse_norm, inverse_row);
  }
  return norm * inverse_norm;
}

Eigen::Vector3d round(const std::array<Root, 3>& v) {
  return {exact::round_to_nearest(v[0]), exact::round_to_nearest(v[1]),
          exact::round_to_nearest(v[2])};
}

}  // namespace

Answer intersect(const Sphere&, const Transform& transform, const Ray& ray) {
  const exact::Affine inverse = exact::exact_object_from_world(transform.world_from_object());
  const ExactRay object = to_object_space(inverse, ray);
  // |o + t·v|² = 1  ⇔  a·t² + 2b·t + c = 0.
  const Rational a = dot(object.direction, object.direction);
  const Rational b = dot(object.origin, object.direction);
  const Rational c = dot(object.origin, object.origin) - 1;
  const Rational discriminant = b * b - a * c;

  Answer answer;
  const Rational origin_squared = dot(object.origin, object.origin);
  answer.tangency_margin = to_double(discriminant / (a * (1 + origin_squared)));
  answer.object_origin_norm = std::sqrt(to_double(origin_squared));
  answer.object_direction_norm = std::sqrt(to_double(a));
  answer.condition_number = condition_number(transform.world_from_object(), inverse);
  if (CGAL::is_negative(discriminant)) return answer;
  answer.sqrt_discriminant = std::sqrt(to_double(discriminant));

  // Roots (−b ∓ √D)/a, a > 0, so the minus sign gives the nearer one.
  const Rational centre = -b / a;
  const std::array<Root, 2> roots =
      CGAL::is_zero(discriminant)
          ? std::array<Root, 2>{Root(centre), Root(centre)}
          : std::array<Root, 2>{Root(centre, -1 / a, discriminant), Root(centre, 1 / a, discriminant)};
  answer.line_meets = true;
  answer.line_roots = {exact::round_to_nearest(roots[0]), exact::round_to_nearest(roots[1])};

  const Rational t_min(ray.t_min);
  const bool bounded = std::isfinite(ray.t_max);
  const Rational t_max(bounded ? ray.t_max : 0.0);
  for (int k = 0; k < 2; ++k) {
    const Root& t = roots[static_cast<std::size_t>(k)];
    if (t.compare(t_min) != CGAL::LARGER || (bounded && t.compare(t_max) != CGAL::SMALLER)) continue;

    std::array<Root, 3> world_point, object_point, gradient;
    const auto world_origin = components(ray.origin), world_direction = components(ray.direction);
    for (std::size_t i = 0; i < 3; ++i) {
      world_point[i] = t * world_direction[i] + world_origin[i];
      object_point[i] = t * object.direction[i] + object.origin[i];
    }
    // World normal ∝ (M⁻¹)ᵀ·p' with the exact inverse: the gradient of |M⁻¹x|² − 1.
    for (std::size_t i = 0; i < 3; ++i) {
      const int column = static_cast<int>(i);
      gradient[i] = object_point[0] * inverse.m(0, column) + object_point[1] * inverse.m(1, column) +
                    object_point[2] * inverse.m(2, column);
    }
    const Root length_squared =
        gradient[0] * gradient[0] + gradient[1] * gradient[1] + gradient[2] * gradient[2];

    ExactHit hit;
    hit.root = k;
    hit.rounded.t = exact::round_to_nearest(t);
    hit.t_decimal = exact::decimal(t, 40);
    hit.rounded.point = round(world_point);
    hit.rounded.object_point = round(object_point);
    for (std::size_t i = 0; i < 3; ++i) {
      hit.rounded.normal[static_cast<Eigen::Index>(i)] =
          exact::round_quotient_by_sqrt(gradient[i], length_squared);
    }
    answer.hit = hit;
    break;
  }
  return answer;
}

}  // namespace rayform::reference
