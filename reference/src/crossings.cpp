// Choosing the nearest exact crossing in the interval and rounding it.
#include "crossings.hpp"

#include <algorithm>
#include <cmath>

namespace rayform::reference::exact {
namespace {

Rationals components(const Eigen::Vector3d& v) {
  return {Rational(v.x()), Rational(v.y()), Rational(v.z())};
}

double condition_number(const Eigen::Matrix4d& m, const Affine& inverse) {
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

Eigen::Vector3d round(const Roots& v) {
  return {round_to_nearest(v[0]), round_to_nearest(v[1]), round_to_nearest(v[2])};
}

/// Exact comparison of two crossings' parameters, which may lie in different extensions.
bool less(const Root& a, const Root& b) { return a.compare(b, false) == CGAL::SMALLER; }
bool equal(const Root& a, const Root& b) { return a.compare(b, false) == CGAL::EQUAL; }

/// The unit world normal of an exact object normal n: (M⁻¹)ᵀ·n / |(M⁻¹)ᵀ·n|, each component
/// correctly rounded.
Eigen::Vector3d world_normal(const Affine& inverse, const Roots& n) {
  Roots g;
  for (std::size_t i = 0; i < 3; ++i) {
    const int column = static_cast<int>(i);
    g[i] = n[0] * inverse.m(0, column) + n[1] * inverse.m(1, column) + n[2] * inverse.m(2, column);
  }
  const Root length_squared = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  Eigen::Vector3d rounded;
  for (std::size_t i = 0; i < 3; ++i) {
    rounded[static_cast<Eigen::Index>(i)] = round_quotient_by_sqrt(g[i], length_squared);
  }
  return rounded;
}

/// |n·v'| / |n| in double, for error bounds (not part of any exact decision).
double crossing_rate(const Roots& n, const Rationals& v) {
  double dot = 0, norm = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double ni = approximate(n[i]);
    dot += ni * to_double(v[i]);
    norm += ni * ni;
  }
  return norm > 0 ? std::abs(dot) / std::sqrt(norm) : 0;
}

}  // namespace

Rational dot(const Rationals& a, const Rationals& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Problem object_space_problem(const Transform& transform, const Ray& ray) {
  Problem p{transform, ray, exact_object_from_world(transform.world_from_object()), {}, {}};
  const Rationals o = components(ray.origin), v = components(ray.direction);
  for (int i = 0; i < 3; ++i) {
    const auto row = [&](const Rationals& x) {
      return p.inverse.m(i, 0) * x[0] + p.inverse.m(i, 1) * x[1] + p.inverse.m(i, 2) * x[2];
    };
    p.origin[static_cast<std::size_t>(i)] = row(o) + p.inverse.m(i, 3);
    p.direction[static_cast<std::size_t>(i)] = row(v);
  }
  return p;
}

std::vector<Root> quadratic_roots(const Rational& a, const Rational& b, const Rational& c) {
  if (CGAL::is_zero(a)) {
    if (CGAL::is_zero(b)) return {};
    return {Root(-c / (2 * b))};
  }
  const Rational discriminant = b * b - a * c;
  if (CGAL::is_negative(discriminant)) return {};
  const Rational centre = -b / a;
  if (CGAL::is_zero(discriminant)) return {Root(centre)};
  return {Root(centre, -1 / a, discriminant), Root(centre, 1 / a, discriminant)};
}

Roots object_point(const Problem& p, const Root& t) {
  return {t * p.direction[0] + p.origin[0], t * p.direction[1] + p.origin[1],
          t * p.direction[2] + p.origin[2]};
}

Answer resolve(const Problem& p, std::vector<Crossing> crossings, const OtherNormals& others) {
  Answer answer;
  answer.object_origin_norm = std::sqrt(to_double(dot(p.origin, p.origin)));
  answer.object_direction_norm = std::sqrt(to_double(dot(p.direction, p.direction)));
  answer.condition_number = condition_number(p.transform.world_from_object(), p.inverse);

  std::stable_sort(crossings.begin(), crossings.end(),
                   [](const Crossing& a, const Crossing& b) { return less(a.t, b.t); });
  std::vector<std::size_t> first_of_t;  // index of the first crossing of each distinct t
  for (std::size_t i = 0; i < crossings.size(); ++i) {
    if (i == 0 || !equal(crossings[i].t, crossings[i - 1].t)) {
      first_of_t.push_back(i);
      answer.line_hits.push_back(round_to_nearest(crossings[i].t));
    }
  }

  const Rational t_min(p.ray.t_min);
  const bool bounded = std::isfinite(p.ray.t_max);
  const Rational t_max(bounded ? p.ray.t_max : 0.0);
  for (std::size_t k = 0; k < first_of_t.size(); ++k) {
    const Crossing& c = crossings[first_of_t[k]];
    if (c.t.compare(t_min) != CGAL::LARGER || (bounded && c.t.compare(t_max) != CGAL::SMALLER)) continue;

    const Roots object = object_point(p, c.t);
    Roots world;
    const Rationals o = components(p.ray.origin), v = components(p.ray.direction);
    for (std::size_t i = 0; i < 3; ++i) world[i] = c.t * v[i] + o[i];

    ExactHit hit;
    hit.root = static_cast<int>(k);
    hit.rounded.t = answer.line_hits[k];
    hit.t_decimal = decimal(c.t, 40);
    const CGAL::Comparison_result side = c.t.compare(Rational(hit.rounded.t));
    hit.t_floor = side == CGAL::SMALLER ? std::nextafter(hit.rounded.t, -INFINITY) : hit.rounded.t;
    hit.t_ceil = side == CGAL::LARGER ? std::nextafter(hit.rounded.t, INFINITY) : hit.rounded.t;
    hit.rounded.point = round(world);
    hit.rounded.object_point = round(object);
    hit.rounded.normal = world_normal(p.inverse, c.normal);
    hit.crossing_rate = crossing_rate(c.normal, p.direction);
    const auto add_other = [&](const Roots& n) {
      const Eigen::Vector3d w = world_normal(p.inverse, n);
      const bool known = w == hit.rounded.normal ||
                         std::find(hit.other_normals.begin(), hit.other_normals.end(), w) !=
                             hit.other_normals.end();
      if (!known) hit.other_normals.push_back(w);
    };
    for (std::size_t j = first_of_t[k] + 1; j < crossings.size() && equal(crossings[j].t, c.t); ++j) {
      add_other(crossings[j].normal);
    }
    if (others) {
      for (const Roots& n : others(object)) add_other(n);
    }
    answer.hit = std::move(hit);
    break;
  }
  return answer;
}

}  // namespace rayform::reference::exact
