// The exact reference for the transformed unit sphere.
#include <cmath>

#include "crossings.hpp"

namespace rayform::reference {

using namespace exact;

Answer intersect(const Sphere&, const Transform& transform, const Ray& ray) {
  const Problem p = object_space_problem(transform, ray);
  // |o + t·v|² = 1  ⇔  a·t² + 2b·t + c = 0.
  const Rational a = dot(p.direction, p.direction);
  const Rational b = dot(p.origin, p.direction);
  const Rational origin_squared = dot(p.origin, p.origin);
  const Rational c = origin_squared - 1;
  const Rational discriminant = b * b - a * c;

  std::vector<Crossing> crossings;  // the sphere's normal at a point p is p itself
  for (const Root& t : quadratic_roots(a, b, c)) crossings.push_back({t, object_point(p, t)});
  Answer answer = resolve(p, std::move(crossings));
  answer.tangency_margin = to_double(discriminant / (a * (1 + origin_squared)));
  if (!CGAL::is_negative(discriminant)) answer.sqrt_discriminant = std::sqrt(to_double(discriminant));
  return answer;
}

}  // namespace rayform::reference
