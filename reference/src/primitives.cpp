// The exact references of the plane, disk, box, cylinder, cone and triangle mesh.
#include <cmath>

#include "crossings.hpp"

namespace rayform::reference {

using namespace exact;

namespace {

Roots axis(int i, int sign) {
  Roots n{Root(0), Root(0), Root(0)};
  n[static_cast<std::size_t>(i)] = Root(sign);
  return n;
}

/// Where the line crosses the plane x_i = h, or nothing when it is parallel to it.
std::optional<Rational> plane_crossing(const Problem& p, std::size_t i, const Rational& h) {
  if (CGAL::is_zero(p.direction[i])) return std::nullopt;
  return (h - p.origin[i]) / p.direction[i];
}

bool in_unit_disk(const Roots& q) { return !CGAL::is_positive(q[0] * q[0] + q[1] * q[1] - 1); }
bool within_one(const Root& x) { return x.compare(Rational(1)) != CGAL::LARGER && x.compare(Rational(-1)) != CGAL::SMALLER; }

/// Crossings of the cap z = h (x² + y² ≤ 1) with normal sign·z.
void add_cap(const Problem& p, const Rational& h, int sign, std::vector<Crossing>& out) {
  if (const auto t = plane_crossing(p, 2, h)) {
    if (in_unit_disk(object_point(p, Root(*t)))) out.push_back({Root(*t), axis(2, sign)});
  }
}

}  // namespace

Answer intersect(const Plane&, const Transform& transform, const Ray& ray) {
  const Problem p = object_space_problem(transform, ray);
  std::vector<Crossing> crossings;
  if (const auto t = plane_crossing(p, 2, Rational(0))) crossings.push_back({Root(*t), axis(2, 1)});
  return resolve(p, std::move(crossings));
}

Answer intersect(const Disk&, const Transform& transform, const Ray& ray) {
  const Problem p = object_space_problem(transform, ray);
  std::vector<Crossing> crossings;
  add_cap(p, Rational(0), 1, crossings);
  return resolve(p, std::move(crossings));
}

Answer intersect(const Box&, const Transform& transform, const Ray& ray) {
  const Problem p = object_space_problem(transform, ray);
  std::vector<Crossing> crossings;
  for (std::size_t i = 0; i < 3; ++i) {
    for (const int side : {-1, 1}) {
      const auto t = plane_crossing(p, i, Rational(side));
      if (!t) continue;
      const Roots q = object_point(p, Root(*t));
      if (within_one(q[(i + 1) % 3]) && within_one(q[(i + 2) % 3])) {
        crossings.push_back({Root(*t), axis(static_cast<int>(i), side)});
      }
    }
  }
  // Faces through the point: all i with |q_i| = 1 (an edge has two, a corner three).
  const OtherNormals faces = [](const Roots& q) {
    std::vector<Roots> normals;
    for (int i = 0; i < 3; ++i) {
      for (const int side : {-1, 1}) {
        if (q[static_cast<std::size_t>(i)].compare(Rational(side)) == CGAL::EQUAL) normals.push_back(axis(i, side));
      }
    }
    return normals;
  };
  return resolve(p, std::move(crossings), faces);
}

Answer intersect(const Cylinder&, const Transform& transform, const Ray& ray) {
  const Problem p = object_space_problem(transform, ray);
  const Rationals& o = p.origin;
  const Rationals& v = p.direction;
  std::vector<Crossing> crossings;
  const Rational a = v[0] * v[0] + v[1] * v[1];
  if (!CGAL::is_zero(a)) {  // a vertical line meets the side in a segment or not at all
    for (const Root& t : quadratic_roots(a, o[0] * v[0] + o[1] * v[1], o[0] * o[0] + o[1] * o[1] - 1)) {
      const Roots q = object_point(p, t);
      if (within_one(q[2])) crossings.push_back({t, Roots{q[0], q[1], Root(0)}});
    }
  }
  add_cap(p, Rational(-1), -1, crossings);
  add_cap(p, Rational(1), 1, crossings);
  // At a rim the side and a cap meet.
  const OtherNormals rim = [](const Roots& q) {
    std::vector<Roots> normals;
    const bool on_side = CGAL::is_zero(q[0] * q[0] + q[1] * q[1] - 1) && within_one(q[2]);
    const int cap = q[2].compare(Rational(1)) == CGAL::EQUAL ? 1 : q[2].compare(Rational(-1)) == CGAL::EQUAL ? -1 : 0;
    if (on_side) normals.push_back({q[0], q[1], Root(0)});
    if (cap != 0 && in_unit_disk(q)) normals.push_back(axis(2, cap));
    return normals;
  };
  return resolve(p, std::move(crossings), rim);
}

Answer intersect(const Cone&, const Transform& transform, const Ray& ray) {
  const Problem p = object_space_problem(transform, ray);
  const Rationals& o = p.origin;
  const Rationals& v = p.direction;
  // x² + y² = w², w = (1 − z)/2: a = ⟨v, v⟩, b = ⟨o, v⟩, c = ⟨o, o⟩ in the Lorentz form.
  const Rational ow = (1 - o[2]) / 2, vw = -v[2] / 2;
  const Rational a = v[0] * v[0] + v[1] * v[1] - vw * vw;
  const Rational b = o[0] * v[0] + o[1] * v[1] - ow * vw;
  const Rational c = o[0] * o[0] + o[1] * o[1] - ow * ow;
  std::vector<Crossing> crossings;
  const auto side_normal = [](const Roots& q) {
    const Root w = (1 - q[2]) / 2;
    // The apex, where x = y = 0 and w = 0: the axis +z, as the kernel defines it.
    if (CGAL::is_zero(q[0]) && CGAL::is_zero(q[1]) && CGAL::is_zero(w)) return axis(2, 1);
    return Roots{2 * q[0], 2 * q[1], w};
  };
  // A generator of the cone (a = b = c = 0) gives no roots: it lies in the surface.
  for (const Root& t : quadratic_roots(a, b, c)) {
    const Roots q = object_point(p, t);
    if (within_one(q[2])) crossings.push_back({t, side_normal(q)});
  }
  add_cap(p, Rational(-1), -1, crossings);
  const OtherNormals rim = [side_normal](const Roots& q) {
    std::vector<Roots> normals;
    if (q[2].compare(Rational(-1)) == CGAL::EQUAL && CGAL::is_zero(q[0] * q[0] + q[1] * q[1] - 1)) {
      normals.push_back(side_normal(q));
      normals.push_back(axis(2, -1));
    }
    return normals;
  };
  return resolve(p, std::move(crossings), rim);
}

Answer intersect(const Mesh& mesh, const Transform& transform, const Ray& ray) {
  const Problem p = object_space_problem(transform, ray);
  const auto rational = [](const Eigen::Vector3d& x) { return Rationals{Rational(x.x()), Rational(x.y()), Rational(x.z())}; };
  const auto minus = [](const Rationals& x, const Rationals& y) { return Rationals{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
  const auto cross = [](const Rationals& x, const Rationals& y) {
    return Rationals{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  };
  std::vector<Crossing> crossings;
  for (const Mesh::Face& face : mesh.faces()) {
    const Rationals a = rational(mesh.vertices()[face[0]]), b = rational(mesh.vertices()[face[1]]),
                    c = rational(mesh.vertices()[face[2]]);
    const Rationals n = cross(minus(b, a), minus(c, a));
    const Rational rate = dot(n, p.direction);
    if (CGAL::is_zero(rate)) continue;  // parallel to, or in, the triangle's plane
    const Rational t = dot(n, minus(a, p.origin)) / rate;
    const Rationals q{p.origin[0] + t * p.direction[0], p.origin[1] + t * p.direction[1],
                      p.origin[2] + t * p.direction[2]};
    // Inside the closed triangle: q on the inner side of (or on) each edge.
    const bool inside = !CGAL::is_negative(dot(cross(minus(b, a), minus(q, a)), n)) &&
                        !CGAL::is_negative(dot(cross(minus(c, b), minus(q, b)), n)) &&
                        !CGAL::is_negative(dot(cross(minus(a, c), minus(q, c)), n));
    if (inside) crossings.push_back({Root(t), Roots{Root(n[0]), Root(n[1]), Root(n[2])}});
  }
  return resolve(p, std::move(crossings));
}

}  // namespace rayform::reference
