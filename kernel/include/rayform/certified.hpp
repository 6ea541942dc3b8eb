// The certified mode: exact hit/miss and root decisions, and an enclosure of the exact t.
#pragma once

#include <algorithm>
#include <optional>

#include "rayform/accurate.hpp"
#include "rayform/certified_exact.hpp"
#include "rayform/interval.hpp"

namespace rayform {

/// A certified answer: the hit (its t inside the enclosure), or a miss, both decided exactly
/// for the exact object M·(primitive) and the exact ray; for a hit, t_lo ≤ t_exact ≤ t_hi.
struct CertifiedAnswer {
  std::optional<Hit> hit;
  double t_lo = 0, t_hi = 0;
  bool exact_fallback = false;  ///< the interval filter could not decide; rationals did
};

namespace detail {

/// An interval enclosing A⁻¹·d exactly, around the refined y: with the residual r = d − A·y
/// and E = I − X·A both enclosed in interval arithmetic, A⁻¹ = (I − E)⁻¹·X gives
/// |A⁻¹·d − y| = |A⁻¹·r| ≤ ‖X‖∞·‖r‖∞ / (1 − ‖E‖∞) (an a-posteriori residual bound: it includes
/// the error of the kernel's own M⁻¹). Undecided when ‖E‖∞ is not certainly below 1.
inline Vector3<Interval> enclose_solution(const Eigen::Matrix3d& a, const Eigen::Matrix3d& x, const Vector3Pair& d,
                                          const Interval& inverse_norm) {
  const Vector3Pair y = solve_refined(a, x, d);
  Interval residual_norm(0);
  for (int i = 0; i < 3; ++i) {
    Interval r = Interval(d.hi[i]) + Interval(d.lo[i]);
    for (int j = 0; j < 3; ++j) r -= Interval(a(i, j)) * Interval(y.hi[j]);
    residual_norm = Interval(0, std::max(residual_norm.hi, abs(r).hi));
  }
  const double radius = (residual_norm * inverse_norm).hi;
  Vector3<Interval> enclosure;
  for (int i = 0; i < 3; ++i) enclosure[i] = Interval(y.hi[i]) + Interval(-radius, radius);
  return enclosure;
}

/// An upper bound on ‖A⁻¹‖∞ from the kernel's X: ‖X‖∞ / (1 − ‖I − X·A‖∞), all in intervals.
inline Interval inverse_norm_bound(const Eigen::Matrix3d& a, const Eigen::Matrix3d& x) {
  double e_norm = 0, x_norm = 0;
  for (int i = 0; i < 3; ++i) {
    Interval e_row(0), x_row(0);
    for (int k = 0; k < 3; ++k) {
      Interval e(i == k ? 1.0 : 0.0);
      for (int j = 0; j < 3; ++j) e -= Interval(x(i, j)) * Interval(a(j, k));
      e_row += abs(e);
      x_row += Interval(std::abs(x(i, k)));
    }
    e_norm = std::max(e_norm, e_row.hi);
    x_norm = std::max(x_norm, x_row.hi);
  }
  if (!(e_norm < 1)) throw Undecided();
  return Interval(0, (Interval(x_norm) / (Interval(1) - Interval(e_norm))).hi);
}

/// The exact object-space ray, enclosed: exact points for identity, one subtraction for a
/// translation, the residual bound otherwise.
inline BasicRay<Interval> enclose_object_ray(const Transform& m, const Ray& ray) {
  const Eigen::Matrix4d& f = m.world_from_object();
  BasicRay<Interval> r;
  r.t_min = Interval(ray.t_min);
  r.t_max = Interval(ray.t_max);
  if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
    for (int i = 0; i < 3; ++i) {
      r.origin[i] = Interval(ray.origin[i]) - Interval(f(i, 3));
      r.direction[i] = Interval(ray.direction[i]);
    }
    return r;
  }
  const Eigen::Matrix3d a = f.topLeftCorner<3, 3>();
  const Eigen::Matrix3d x = m.object_from_world().topLeftCorner<3, 3>();
  const Interval inverse_norm = inverse_norm_bound(a, x);
  r.origin = enclose_solution(a, x, two_sum(ray.origin, Eigen::Vector3d(-f.topRightCorner<3, 1>())), inverse_norm);
  r.direction = enclose_solution(a, x, {ray.direction, Eigen::Vector3d::Zero()}, inverse_norm);
  return r;
}

/// The shapes' own algorithms in interval arithmetic: t enclosed, or a decided miss.
template <class Shape>
std::optional<Interval> interval_t(const Shape& shape, const BasicRay<Interval>& r) {
  const auto h = shape.intersect(r);
  if (!h) return std::nullopt;
  return h->t;
}
inline std::optional<Interval> interval_t(const Mesh& mesh, const BasicRay<Interval>& r) {
  // The forward axis from the midpoints (any non-zero axis gives the same exact test).
  const Eigen::Vector3d mid(r.direction[0].mid(), r.direction[1].mid(), r.direction[2].mid());
  const ShearedRay<Interval> sheared(r, ShearedRay<double>::largest_axis(mid));
  std::optional<Interval> nearest;
  const auto& v = mesh.vertices();
  const auto point = [](const Eigen::Vector3d& p) { return Vector3<Interval>(Interval(p.x()), Interval(p.y()), Interval(p.z())); };
  for (const Mesh::Face& f : mesh.faces()) {
    const auto crossing = cross_triangle(sheared, point(v[f[0]]), point(v[f[1]]), point(v[f[2]]));
    if (crossing && crossing->t > r.t_min && crossing->t < (nearest ? *nearest : r.t_max)) nearest = crossing->t;
  }
  return nearest;
}

template <class Shape>
Eigen::Vector3d shape_face_normal(const Shape&, std::size_t) {
  return Eigen::Vector3d::UnitZ();
}
inline Eigen::Vector3d shape_face_normal(const Mesh& mesh, std::size_t face) { return mesh.face_normals()[face]; }

/// The object normal of an exact part (certified_exact's numbering) at an object point.
template <class Shape>
Eigen::Vector3d part_normal(const Shape& shape, int part, const Eigen::Vector3d& p) {
  if (part == exact::k_apex) return Eigen::Vector3d::UnitZ();
  if (part >= 7) return shape_face_normal(shape, static_cast<std::size_t>(part - 7));
  if (part >= 1) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[(part - 1) / 2] = (part - 1) % 2 == 0 ? -1 : 1;
    return n;
  }
  if constexpr (std::is_same_v<Shape, Cylinder>) return {p.x(), p.y(), 0};
  if constexpr (std::is_same_v<Shape, Cone>) {
    const Eigen::Vector3d g(2 * p.x(), 2 * p.y(), (1 - p.z()) / 2);
    return g.isZero(0.0) ? Eigen::Vector3d::UnitZ() : g;
  }
  if constexpr (std::is_same_v<Shape, Plane> || std::is_same_v<Shape, Disk>) return Eigen::Vector3d::UnitZ();
  return p;  // the sphere
}
}  // namespace detail

/// Certified mode, world space. The object-space ray is enclosed rigorously (including the
/// error of the kernel's double M⁻¹) and the primitive's own algorithm runs on it in interval
/// arithmetic: when every comparison is decided for every value in the enclosures — the exact
/// inputs among them — the exact computation takes the same branches, so hit/miss and the root
/// are the exact ones and the t interval holds the exact t. When a comparison is undecided the
/// case goes to exact rational arithmetic (certified_exact.hpp), which decides and brackets t
/// between adjacent doubles. The reported t is then the correctly rounded one, and otherwise
/// the accurate mode's when it lies in the enclosure (it almost always does), else the
/// enclosure's nearest end; point and normal come from the accurate mode, or from the part
/// the exact arithmetic named when the two differ.
template <class Shape>
CertifiedAnswer intersect_certified(const Instance<Shape>& instance, const Ray& ray) {
  const Transform& m = instance.world_from_object;
  CertifiedAnswer answer;
  std::optional<int> exact_part;
  double exact_nearest = 0;
  try {
    const std::optional<Interval> t = detail::interval_t(instance.shape, detail::enclose_object_ray(m, ray));
    if (!t) return answer;
    answer.t_lo = t->lo;
    answer.t_hi = t->hi;
  } catch (const Undecided&) {
    answer.exact_fallback = true;
    const exact::ExactAnswer e = exact::answer(instance.shape, exact::exact_object_ray(m, ray), ray);
    if (!e.hit) return answer;
    answer.t_lo = e.t_lo;
    answer.t_hi = e.t_hi;
    exact_part = e.part;
    exact_nearest = e.t_nearest;
  }
  std::optional<Hit> hit = intersect_accurate(instance, ray);
  if (exact_part) {
    // After the fallback: the correctly rounded t, and the normal of the part the exact
    // arithmetic named (near an edge or rim the fast kernel may have seen the other one).
    const double t = exact_nearest;
    const ObjectRayPair r = object_ray_pair(m, ray);
    const Eigen::Vector3d p = hit && hit->t == t ? hit->object_point
                                                 : Eigen::Vector3d((r.origin.hi + r.origin.lo) + t * (r.direction.hi + r.direction.lo));
    hit = Hit{t, at(ray, t), normal_to_world(m, detail::part_normal(instance.shape, *exact_part, p)), p};
  } else if (!hit || hit->t < answer.t_lo || hit->t > answer.t_hi) {
    // The accurate mode decided otherwise, or its t fell just outside the enclosure: the
    // enclosure's nearest end, with the fast kernel's part when it saw one.
    const double t = hit ? std::clamp(hit->t, answer.t_lo, answer.t_hi) : answer.t_lo;
    const ObjectRayPair r = object_ray_pair(m, ray);
    const Eigen::Vector3d p = (r.origin.hi + r.origin.lo) + t * (r.direction.hi + r.direction.lo);
    const Eigen::Vector3d n = hit ? Eigen::Vector3d(m.world_from_object().topLeftCorner<3, 3>().transpose() * hit->normal) : p;
    hit = Hit{t, at(ray, t), normal_to_world(m, n), p};
  }
  answer.hit = hit;
  return answer;
}

}  // namespace rayform
