// The certified mode: exact hit/miss and root decisions, and an enclosure of the exact t.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <type_traits>

#include "rayform/accurate.hpp"
#include "rayform/ball.hpp"
#include "rayform/certified_exact.hpp"
#include "rayform/interval.hpp"
#include "rayform/static_filter.hpp"

namespace rayform {

/// A certified answer: the hit (its t inside the enclosure), or a miss, both decided exactly
/// for the exact object M·(primitive) and the exact ray; for a hit, t_lo ≤ t_exact ≤ t_hi.
struct CertifiedAnswer {
  std::optional<Hit> hit;
  double t_lo = 0, t_hi = 0;
  bool exact_fallback = false;  ///< the ball filter could not decide; rationals did
};

/// Per transform, what the certified mode needs to enclose the exact object-space ray around
/// the fast kernel's rounded one: radius(origin) = origin_scale·‖o‖∞ + origin_offset and
/// radius(direction) = direction_scale·‖v‖∞ in every component, for the world ray (o, v).
/// Computed once per transform (`certify`), so a query pays two norms and two multiply-adds.
struct ObjectRayBound {
  double origin_scale = 0, origin_offset = 0, direction_scale = 0;
  bool valid = true;  ///< false when ‖I − A·X‖∞ < 1 cannot be shown or a bound overflows: every query goes exact
  /// Whether the origin's radius, the direction's, is zero (the scales are): then the query
  /// takes no norm of the world ray. Flags rather than the doubles' tests, which cost a
  /// certified identity sphere query 16 instructions of its 232 (callgrind, scratch loop).
  bool origin_exact = true, direction_exact = true;
};

/// The bound for a transform with linear part A, translation c and the kernel's inverse
/// (X, x_c), derived in docs/accuracy.md ("certified mode"):
/// - the fast kernel computes fl(X·o + x_c), within gamma(4)·(‖X‖∞·‖o‖∞ + ‖x_c‖∞) of X·o + x_c
///   in any summation order, FMA or not (Higham §3.1), and fl(X·v) within gamma(3)·‖X‖∞·‖v‖∞;
/// - the exact object ray is A⁻¹(o − c) and A⁻¹v; with the right residual E = I − A·X,
///   A⁻¹ − X = A⁻¹·E and A⁻¹ = X·(I − E)⁻¹ give η = ‖X‖∞·‖E‖∞/(1 − ‖E‖∞) ≥ ‖X − A⁻¹‖∞ (an
///   a-posteriori residual bound: the error of the kernel's own M⁻¹), and
///   |x_c + A⁻¹c| ≤ |x_c + X·c| + η·‖c‖∞.
/// Every quantity is evaluated in outward-rounded intervals; gamma(n) is replaced by the
/// larger (n + 1)·u. Identity is exact; a translation rounds one addition. Where the intervals
/// cannot carry a step out (‖X‖∞ overflows for an inverse with entries near 10³⁰⁸, and its
/// product with ‖E‖∞'s interval [0, e] is NaN: found by the fuzz target) or a bound comes out
/// infinite, the bound is invalid and every query goes exact (object_ray_bound, below).
namespace detail {
/// ‖x‖∞ of a vector, and ‖A‖∞ (the largest row sum of |a_ij|) of a 3x3 matrix, as intervals
/// whose upper ends bound them.
inline Interval inf_norm(const Eigen::Vector3d& x) { return Interval(x.cwiseAbs().maxCoeff()); }
inline Interval inf_norm(const Eigen::Matrix3d& a) {
  Interval norm(0);
  for (int i = 0; i < 3; ++i) {
    Interval row(0);
    for (int j = 0; j < 3; ++j) row += Interval(std::abs(a(i, j)));
    norm = Interval(0, std::max(norm.hi, row.hi));
  }
  return norm;
}
inline ObjectRayBound object_ray_bound_in_intervals(const Transform& m) {
  ObjectRayBound bound;
  const Eigen::Matrix4d& f = m.world_from_object();
  const Eigen::Matrix4d& g = m.object_from_world();
  const Interval u(0x1p-53);
  const Interval x_c = inf_norm(Eigen::Vector3d(g.topRightCorner<3, 1>()));
  if (m.kind() == TransformKind::identity) return bound;
  if (m.kind() == TransformKind::translation) {
    Interval gap(0);  // |x_c + c|: zero when the inverse holds −c exactly
    for (int i = 0; i < 3; ++i) gap = Interval(0, std::max(gap.hi, abs(Interval(g(i, 3)) + Interval(f(i, 3))).hi));
    bound.origin_scale = (Interval(2) * u).hi;
    bound.origin_offset = (Interval(2) * u * x_c + gap).hi;
    return bound;
  }
  const Interval x_norm = inf_norm(Eigen::Matrix3d(g.topLeftCorner<3, 3>()));
  Interval e_norm(0), offset(0);
  for (int i = 0; i < 3; ++i) {
    Interval e_row(0), residual(g(i, 3));
    for (int k = 0; k < 3; ++k) {
      Interval e(i == k ? 1.0 : 0.0);
      for (int j = 0; j < 3; ++j) e -= Interval(f(i, j)) * Interval(g(j, k));
      e_row += abs(e);
      residual += Interval(g(i, k)) * Interval(f(k, 3));
    }
    e_norm = Interval(0, std::max(e_norm.hi, e_row.hi));
    offset = Interval(0, std::max(offset.hi, abs(residual).hi));
  }
  if (!(e_norm.hi < 1)) {
    bound.valid = false;
    return bound;
  }
  const Interval eta = e_norm * x_norm / (Interval(1) - Interval(e_norm.hi));
  bound.origin_scale = (Interval(5) * u * x_norm + eta).hi;
  const Interval c_norm = inf_norm(Eigen::Vector3d(f.topRightCorner<3, 1>()));
  bound.origin_offset = (Interval(5) * u * x_c + offset + eta * c_norm).hi;
  bound.direction_scale = (Interval(4) * u * x_norm + eta).hi;
  return bound;
}
}  // namespace detail

/// The bound above for `m`, or an invalid one where it cannot be formed.
inline ObjectRayBound object_ray_bound(const Transform& m) {
  ObjectRayBound bound;
  try {
    bound = detail::object_ray_bound_in_intervals(m);
  } catch (const Undecided&) {
    bound.valid = false;
  }
  if (!(std::isfinite(bound.origin_scale) && std::isfinite(bound.origin_offset) && std::isfinite(bound.direction_scale))) {
    bound.valid = false;
  }
  bound.origin_exact = bound.origin_scale == 0 && bound.origin_offset == 0;
  bound.direction_exact = bound.direction_scale == 0;
  return bound;
}

namespace detail {

/// How far each component of the fast kernel's object ray may be from the exact object ray's:
/// origin, then direction.
struct ObjectRayRadii {
  double origin = 0, direction = 0;
};
RAYFORM_INLINE ObjectRayRadii radii(const Ray& world_ray, const ObjectRayBound& bound) {
  // The norms only where a scale needs them (an identity's bound is all zeros: measured 1 ns
  // of a 13 ns certified sphere query when they were taken anyway).
  const auto norm = [](const Eigen::Vector3d& x) { return x.cwiseAbs().maxCoeff(); };
  ObjectRayRadii r;
  if (!bound.origin_exact) r.origin = widen(bound.origin_scale * norm(world_ray.origin) + bound.origin_offset);
  if (!bound.direction_exact) r.direction = widen(bound.direction_scale * norm(world_ray.direction));
  return r;
}

/// The ball ray: the fast kernel's object ray as midpoints, the bound as radii. The radii
/// bound roundings, not overflow: an object-ray component that overflowed to ±∞ (or became
/// NaN) has an exact value the radius does not reach, so the balls do not decide it (the fuzz
/// target's plane scaled 1.7e-305 in z under a direction of 4.4e14: v_z = −∞ with radius
/// 2.6e304, and the balls decided a hit at t = 0, the exact t being 6.3e-321).
inline BasicRay<Ball> enclose(const Ray& object_ray, const ObjectRayRadii& radii) {
  if (!object_ray.origin.allFinite() || !object_ray.direction.allFinite()) throw Undecided();
  const double ro = radii.origin, rv = radii.direction;
  BasicRay<Ball> r;
  for (int i = 0; i < 3; ++i) {
    r.origin[i] = Ball(object_ray.origin[i], ro);
    r.direction[i] = Ball(object_ray.direction[i], rv);
  }
  r.t_min = Ball(object_ray.t_min);
  r.t_max = Ball(object_ray.t_max);
  return r;
}

/// The shapes' own algorithms on balls: the fast kernel's hit in the midpoints, or a decided miss.
template <class Shape>
RAYFORM_INLINE std::optional<ObjectHit<Ball>> ball_intersect(const Shape& shape, const BasicRay<Ball>& r) {
  return shape.intersect(r);
}
/// The mesh's scan (Mesh::nearest_face) on balls, with the forward axis the fast kernel picks.
inline std::optional<ObjectHit<Ball>> ball_intersect(const Mesh& mesh, const BasicRay<Ball>& r) {
  const Eigen::Vector3d mid(r.direction[0].m, r.direction[1].m, r.direction[2].m);
  const ShearedRay<Ball> sheared(r, ShearedRay<double>::largest_axis(mid));
  const auto ball = [](const Eigen::Vector3d& p) { return Vector3<Ball>(Ball(p.x()), Ball(p.y()), Ball(p.z())); };
  NearestHit<Ball> nearest;
  const auto& v = mesh.vertices();
  for (std::size_t f = 0; f < mesh.faces().size(); ++f) {
    const Mesh::Face& face = mesh.faces()[f];
    const auto crossing = cross_triangle(sheared, ball(v[face[0]]), ball(v[face[1]]), ball(v[face[2]]));
    if (crossing && nearest.accepts(r, crossing->t)) nearest.keep(crossing->t, at(r, crossing->t), ball(mesh.face_normals()[f]));
  }
  return nearest.hit;
}

inline Eigen::Vector3d mids(const Vector3<Ball>& v) { return {v[0].m, v[1].m, v[2].m}; }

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
    return is_zero_vector(g) ? Eigen::Vector3d::UnitZ() : g;
  }
  if constexpr (std::is_same_v<Shape, Plane> || std::is_same_v<Shape, Disk>) return Eigen::Vector3d::UnitZ();
  return p;  // the sphere
}
}  // namespace detail

/// An instance prepared for certified queries: the object-ray bound of its transform is
/// computed once, here, rather than per ray, and so are the world normals of the faces of a
/// plane, a disk, a box and the cylinder's caps (`face_normal`:
/// detail::normal_to_world_inline(M, e_i) for the plane's, the disk's and the cylinder's e_z
/// and the box's e_x, e_y, e_z, the normal of every face hit a static filter decides, the
/// same bits as forming it on each hit; −e_i's is the negation, bit for bit, the product by
/// the inverse transpose and the normalisation being odd; an empty struct for other shapes).
/// Make one with `certify`: its members are derived from the instance and must agree with it.
struct NoFaceNormal {};
template <class Shape>
inline constexpr bool k_planar = std::is_same_v<Shape, Plane> || std::is_same_v<Shape, Disk>;
/// The shapes with one prepared face normal, +z's: the plane, the disk, and the cylinder's
/// caps.
template <class Shape>
inline constexpr bool k_axial_face = k_planar<Shape> || std::is_same_v<Shape, Cylinder>;
template <class Shape>
using FaceNormals =
    std::conditional_t<k_axial_face<Shape>, Eigen::Vector3d,
                       std::conditional_t<std::is_same_v<Shape, Box>, std::array<Eigen::Vector3d, 3>, NoFaceNormal>>;
/// The sphere's static-filter constants (detail::SphereFilterConstants), the cylinder's
/// relative radii (detail::RelativeRadii) and the cone's, with its discriminant's constants
/// (detail::ConeRadii); nothing for other shapes.
struct NoFilterConstants {};
template <class Shape>
using FilterConstants = std::conditional_t<
    std::is_same_v<Shape, Sphere>, detail::SphereFilterConstants,
    std::conditional_t<std::is_same_v<Shape, Cylinder>, detail::RelativeRadii,
                       std::conditional_t<std::is_same_v<Shape, Cone>, detail::ConeRadii, NoFilterConstants>>>;
template <class Shape>
struct CertifiedInstance {
  Instance<Shape> instance;
  ObjectRayBound bound;
  FaceNormals<Shape> face_normal{};
  FilterConstants<Shape> filter{};
};

namespace detail {
/// The sphere filter's constants for a transform and its object-ray bound: the identity's are
/// the roundings' alone, a translation's carry its one rounded addition, and the others the
/// bound's radii in relative form. The world origin o = A·o* + c gives ‖o‖∞ ≤ ‖A‖∞·(‖õ‖∞ + r_o) +
/// ‖c‖∞, so r_o = α·‖o‖∞ + β ≤ ρ_o·‖õ‖∞ + σ_o with ρ_o = α‖A‖/(1 − α‖A‖) and σ_o = (α‖c‖ + β)/(1 −
/// α‖A‖), and likewise r_v ≤ ρ_v·‖ṽ‖∞, ρ_v = α_v‖A‖/(1 − α_v‖A‖) (α, β, α_v the bound's scales and
/// offset, evaluated in outward-rounded intervals); where α‖A‖ or α_v‖A‖ is not below 1/2, or
/// the intervals meet a NaN, the constants never decide and the balls do.
/// relative_ray_bound gives ρ_o, σ_o, ρ_v for a linear transform (nothing where α‖A‖ or α_v‖A‖
/// is not below 1/2; it may throw Undecided), sphere_relative_constants the constants from them.
struct RelativeRayBound {
  double rho_o = 0, sigma_o = 0, rho_v = 0;
};
inline std::optional<RelativeRayBound> relative_ray_bound(const Transform& m, const ObjectRayBound& bound) {
  const Eigen::Matrix4d& f = m.world_from_object();
  const Interval norm_a = inf_norm(Eigen::Matrix3d(f.topLeftCorner<3, 3>()));
  const Interval norm_c = inf_norm(Eigen::Vector3d(f.topRightCorner<3, 1>()));
  const Interval gamma_o = Interval(bound.origin_scale) * norm_a, gamma_v = Interval(bound.direction_scale) * norm_a;
  if (!(gamma_o.hi < 0.5 && gamma_v.hi < 0.5)) return std::nullopt;
  const Interval rest_o = Interval(1) - Interval(gamma_o.hi), rest_v = Interval(1) - Interval(gamma_v.hi);
  RelativeRayBound r;
  r.rho_o = (gamma_o / rest_o).hi;
  r.sigma_o = ((Interval(bound.origin_scale) * norm_c + Interval(bound.origin_offset)) / rest_o).hi;
  r.rho_v = (gamma_v / rest_v).hi;
  return r;
}
inline SphereFilterConstants sphere_relative_constants(const Transform& m, const ObjectRayBound& bound) {
  const std::optional<RelativeRayBound> r = relative_ray_bound(m, bound);
  return r ? sphere_filter_constants(r->rho_o, r->sigma_o, r->rho_v) : sphere_undecided_constants();
}

/// The cylinder's and the cone's radius constants: none for the identity and a translation
/// (their bounds are folded into the filters' rounding terms), the relative form's for the
/// others, radii of ∞ (never deciding) where it cannot be formed.
inline RelativeRadii relative_constants(const Transform& m, const ObjectRayBound& bound) {
  if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) return {};
  const RelativeRadii undecided = relative_radius_constants(0, 0, 0);
  if (!bound.valid) return undecided;  // the query goes to the fallback anyway
  try {
    const std::optional<RelativeRayBound> r = relative_ray_bound(m, bound);
    return r ? relative_radius_constants(r->rho_o, r->sigma_o, r->rho_v) : undecided;
  } catch (const Undecided&) {
    return undecided;  // a NaN in the intervals (an overflowed norm)
  }
}

inline SphereFilterConstants sphere_constants(const Transform& m, const ObjectRayBound& bound) {
  if (m.kind() == TransformKind::identity) return {};
  if (m.kind() == TransformKind::translation) return sphere_translation_constants();
  if (!bound.valid) return sphere_undecided_constants();  // the query goes to the fallback anyway
  try {
    return sphere_relative_constants(m, bound);
  } catch (const Undecided&) {
    return sphere_undecided_constants();  // a NaN in the intervals (an overflowed norm)
  }
}
}  // namespace detail
template <class Shape>
CertifiedInstance<Shape> certify(const Instance<Shape>& instance) {
  const Transform& m = instance.world_from_object;
  CertifiedInstance<Shape> prepared{instance, object_ray_bound(m)};
  if constexpr (k_axial_face<Shape>) {
    prepared.face_normal = detail::normal_to_world_inline(m, Eigen::Vector3d::UnitZ());
  } else if constexpr (std::is_same_v<Shape, Box>) {
    for (int i = 0; i < 3; ++i) {
      prepared.face_normal[static_cast<std::size_t>(i)] = detail::normal_to_world_inline(m, Eigen::Vector3d::Unit(i));
    }
  } else if constexpr (std::is_same_v<Shape, Sphere>) {
    prepared.filter = detail::sphere_constants(m, prepared.bound);
  }
  if constexpr (std::is_same_v<Shape, Cylinder>) {
    prepared.filter = detail::relative_constants(m, prepared.bound);
  } else if constexpr (std::is_same_v<Shape, Cone>) {
    prepared.filter = detail::cone_radii(detail::relative_constants(m, prepared.bound));
  }
  return prepared;
}

namespace detail {
/// The exact fallback: rationals decide hit/miss and the part and bracket t between adjacent
/// doubles; t is then the correctly rounded one, and the normal is the part's at the point
/// of the refined object ray. Kept out of line: it runs on few rays.
template <class Shape>
[[gnu::noinline]] CertifiedAnswer certified_by_exact(const Instance<Shape>& instance, const Ray& ray) {
  const Transform& m = instance.world_from_object;
  CertifiedAnswer answer;
  answer.exact_fallback = true;
  const exact::ExactAnswer e = exact::answer(instance.shape, exact::exact_object_ray(m, ray), ray);
  if (!e.hit) return answer;
  answer.t_lo = e.t_lo;
  answer.t_hi = e.t_hi;
  // The correctly rounded t, unless it rounds onto t_min or t_max (an exact t within half an
  // ulp of either, e.g. below the smallest subnormal above t_min = 0): then the nearest double
  // inside the open interval, which the bracket [t_lo, t_hi] also holds.
  double t = e.t_nearest;
  if (!(t > ray.t_min)) t = std::nextafter(ray.t_min, ray.t_max);
  if (!(t < ray.t_max)) t = std::nextafter(ray.t_max, ray.t_min);
  const ObjectRayPair r = object_ray_pair(m, ray);
  const Eigen::Vector3d p = (r.origin.hi + r.origin.lo) + t * (r.direction.hi + r.direction.lo);
  answer.hit = Hit{t, at(ray, t), normal_to_world(m, nonzero_normal(part_normal(instance.shape, e.part, p), r.direction.hi)), p};
  return answer;
}
}  // namespace detail

namespace detail {
/// The balls and, when they cannot decide, the rationals. Out of line: it runs only on the
/// rays the static filter leaves.
template <class Shape>
[[gnu::noinline]] CertifiedAnswer certified_by_balls(const CertifiedInstance<Shape>& prepared, const Ray& ray) {
  const Transform& m = prepared.instance.world_from_object;
  try {
    if (!prepared.bound.valid) throw Undecided();
    const Ray object_ray = to_object_space(m.kind(), m.object_from_world(), ray);
    const auto h = ball_intersect(prepared.instance.shape, enclose(object_ray, radii(ray, prepared.bound)));
    CertifiedAnswer answer;
    if (!h) return answer;
    const double t = h->t.m;
    answer.t_lo = h->t.lo();
    answer.t_hi = h->t.hi();
    answer.hit = Hit{t, at(ray, t), normal_to_world(m, nonzero_normal(mids(h->normal), object_ray.direction)), mids(h->point)};
    return answer;
  } catch (const Undecided&) {
    return certified_by_exact(prepared.instance, ray);
  }
}

/// The shapes whose static filter's bound on a hit is its enclosure's radius already
/// (quotient_error_divided, slab_bound): the hit's enclosure is [fl(t̃ − e), fl(t̃ + e)], with
/// no second radius (enclosure()). The others' take enclosure().
template <class Shape>
inline constexpr bool k_filter_radius =
    std::is_same_v<Shape, Sphere> || std::is_same_v<Shape, Cylinder> || std::is_same_v<Shape, Cone>;
/// The enclosure of a static filter's decided hit, as the certified query returns it.
template <class Shape>
RAYFORM_INLINE Enclosure filter_enclosure(const StaticFilter& f) {
  if constexpr (k_filter_radius<Shape>) {
    return {f.t - f.error, f.t + f.error};
  } else {
    return enclosure(f.t, f.error);
  }
}

/// A decided cylinder filter hit as the certified answer: the kernel's hit, its bound as the
/// enclosure radius, a cap's world normal the prepared one (negated for −e_z, the same bits), a
/// side's through normal_to_world: the answer of intersect_certified and of its cold fallback.
RAYFORM_INLINE CertifiedAnswer cylinder_filter_answer(const CertifiedInstance<Cylinder>& prepared, const Ray& ray,
                                                      const StaticFilter& f) {
  CertifiedAnswer answer;
  answer.t_lo = f.t - f.error;
  answer.t_hi = f.t + f.error;
  const bool axial = f.normal.x() == 0 && f.normal.y() == 0 && std::abs(f.normal.z()) == 1;
  answer.hit = Hit{f.t, at(ray, f.t), axial ? Eigen::Vector3d(f.normal.z() * prepared.face_normal)
                                            : normal_to_world(prepared.instance.world_from_object, f.normal), f.point};
  return answer;
}

/// certified_by_balls behind a call GCC is told is cold, for every shape. A cold callee makes
/// GCC treat the static filter's undecided branch as unlikely in the inlined query, and lay
/// out and allocate the query around that. Measured on 2026-12-20 in three `rayform bench
/// --primitive P --seconds 1` runs per build, alternating with the build without it
/// (certified/fast in each run): the cylinder's rigid query 2.06–2.41 → 1.77–1.83, its affine
/// one 2.03–2.34 → 1.73–1.76, the sphere's rigid one 1.64–1.87 → 1.59–1.60, the other rows
/// within their runs' spread. The cone kept the plain call until its brackets (its queries
/// were 55–60 ns through the cold call, against 40–43): with them as its first stage and its
/// static filter moved behind the cold call, its identity row went from 1.63 to 1.40 and its
/// translation row from 1.68 to 1.48 (`--primitive cone`, three rounds interleaved with the
/// brackets before the static filter inline; docs/performance.md).
/// For the cylinder, the entry filter first (cylinder_entry_filter: the rays its span filter
/// leaves undecided, near a rim, from afar or grazing, many of which it decides), then the
/// balls; for the cone, its static filter (the entry filter, then the span filter) on the
/// bound's radii, then the balls. Here, behind the cold call, the query's own code is what it
/// was without it: called from the query on an undecided filter, the same code made the
/// benign rows 0.04–0.06× slower in a scratch loop (GCC's allocation around a call site the
/// benign rays never take).
template <class Shape>
[[gnu::noinline, gnu::cold]] CertifiedAnswer certified_by_balls_cold(const CertifiedInstance<Shape>& prepared,
                                                                     const Ray& ray) {
  if constexpr (std::is_same_v<Shape, Cylinder>) {
    const Transform& m = prepared.instance.world_from_object;
    if (prepared.bound.valid) {
      const Ray object_ray = to_object_space(m.kind(), m.object_from_world(), ray);
      const StaticFilter f =
          cylinder_entry_filter(object_ray, m.kind() == TransformKind::translation, prepared.filter);
      if (f.outcome == StaticFilter::Outcome::miss) return {};
      if (f.outcome == StaticFilter::Outcome::hit) return cylinder_filter_answer(prepared, ray, f);
    }
  } else if constexpr (std::is_same_v<Shape, Cone>) {
    const Transform& m = prepared.instance.world_from_object;
    if (prepared.bound.valid) {
      const Ray object_ray = to_object_space(m.kind(), m.object_from_world(), ray);
      const bool translated = m.kind() == TransformKind::translation;
      // Under a translation no radii, as the cylinder's: the filter's bounds for a translated
      // origin (static_filter.hpp). Until 2026-12-24 the box's radius u·‖õ‖∞, whose input
      // parts cost the translation row 0.9–1.4 ns in rayform bench.
      const ObjectRayRadii radii = translated ? ObjectRayRadii{} : detail::radii(ray, prepared.bound);
      const StaticFilter f = cone_static_filter(object_ray, radii.origin, radii.direction, translated);
      if (f.outcome == StaticFilter::Outcome::miss) return {};
      if (f.outcome == StaticFilter::Outcome::hit) {
        CertifiedAnswer answer;
        const Enclosure enclosed = filter_enclosure<Cone>(f);
        answer.t_lo = enclosed.lo;
        answer.t_hi = enclosed.hi;
        answer.hit = Hit{f.t, at(ray, f.t), normal_to_world(m, f.normal), f.point};
        return answer;
      }
    }
  }
  return certified_by_balls(prepared, ray);
}
/// The axis path's hit into the answer, its fields written in place (optional::emplace, then
/// each member). `answer.hit = Hit{...}` built the Hit in a temporary on the stack and copied
/// it into the optional, and GCC 12 kept both sets of stores on the hit's path. Four rounds of
/// `rayform bench --primitive P --seconds 1`, interleaved with the build before,
/// certified/fast: disk identity 1.34–1.39 → 1.10–1.25, translation 1.32–1.40 → 1.10–1.27,
/// plane identity 1.26–1.27 → 1.05–1.14, translation 1.22–1.24 → 1.09–1.13. On the other
/// paths it was slower (the same bench, three rounds: the sphere's linear rows 1.30–1.31 →
/// 1.42–1.47, the disk's through certified_planar_crossing 1.07–1.08 → 1.16–1.17), so they
/// keep the assignment (docs/performance.md).
RAYFORM_INLINE void set_hit(CertifiedAnswer& answer, double t, const Eigen::Vector3d& point,
                            const Eigen::Vector3d& normal, const Eigen::Vector3d& object_point) {
  Hit& hit = answer.hit.emplace();
  hit.t = t;
  hit.point = point;
  hit.normal = normal;
  hit.object_point = object_point;
}

/// The plane and the disk under an identity or translation transform, decided on the fast
/// kernel's own arithmetic with a few bounds, before the static filter (which would first
/// form the object ray's radii from the prepared bound, and return its result through
/// memory: rayform bench, see the CHANGELOG). The exact object ray is (o* = o − c, v), v the
/// world direction, exactly the kernel's; the kernel's origin õ = fl(o + x) with x = −c
/// exactly (Transform's invariant for these kinds) is within u·|õ_i|/(1 − u) of o*_i in each
/// component (0 under the identity). With u = 2^-53 and the static filters' `tiny` and
/// `safety` (static_filter.hpp):
/// - t: the exact t* = N/v_z with N = c_z − o_z, and õ_z = −N_hi, N_hi = fl(N), so the kernel's
///   t̃ = fl(N_hi/v_z) is within u·|N_hi/v_z| (or 2^-1075) of N_hi/v_z, and |N − N_hi| ≤
///   u·|N_hi|: |t̃ − t*| ≤ E = safety·(2u·|t̃| + tiny); under the identity N = −õ_z exactly,
///   so E = u·|t̃|·(1 + 2u) + 2^-1075. One radius, R = k·u·(1 + 2^-40)·|t̃| + 2^-1038 with k = 2
///   (identity) or 3 (translation), serves both the placement and the enclosure: computed (one
///   fused multiply-add where the CPU has FMA, else a product and a sum, each rounding by at
///   most u), R·(1 − u) ≥ E + u·|t̃| + 2^-1075 with room,
///   so fl(t̃ − R) ≤ t̃ − E and fl(t̃ + R) ≥ t̃ + E (enclosure()'s argument). Then lo = fl(t̃ − R) >
///   t_min and hi = fl(t̃ + R) < t_max place t* inside, hi ≤ t_min or lo ≥ t_max outside (rounding
///   is monotone, and t_min, t_max are doubles), and [lo, hi] is the enclosure: as wide as
///   enclosure(t̃, E) under translation, narrower under the identity, for a product and a few
///   roundings fewer than place() and enclosure() take (measured below). Placement is a little
///   less decisive under translation (3u·|t̃| where place() had 2u·|t̃|: test_certified's rays
///   within 4 ulps of t_min or t_max, 1–2% fewer decided). A t̃ that is ∞ or NaN makes lo or hi
///   NaN (the other ∞ or NaN): neither placed inside nor outside, so undecided. v_z = 0 is the
///   kernel's miss (parallel, or in the plane), as in the static filter: its t̃ = ±∞ or NaN (an
///   IEEE division by zero) is not placed, and the test of v_z runs there, off the hit's path
///   (before the division, it cost the plane's identity row 0.04–0.05 of fast's time).
/// - the disk's rim: the kernel's point p̃_i = fl(õ_i + t̃·v_i) (one rounding or two) is within
///   u·|p̃_i| + u·|t̃·v_i| + 2^-1075 of õ_i + t̃·v_i, and p*_i = o*_i + t*·v_i is within r_i +
///   |t* − t̃|·|v_i| of that. t̃ = fl(N_hi/v_z) rounds by at most u·|t̃| + 2^-1075 (the second
///   where it is subnormal) and N_hi by u·|N_hi|/(1 − u), so |t* − t̃|·|v_i| ≤
///   2u(1 + 2u)·|t̃·v_i| + 4u(1 + 2u): the absolute part times |v_i| < 2^1024 is below 2^-51.
///   With |t̃·v_i| ≤ (|õ_i| + |p̃_i|)(1 + 3u) + 2^-1074 (from p̃_i's rounding), every
///   component's E_i = |p̃_i − p*_i| ≤ κ·(|p̃_i| + a + 1), κ = 4u(1 + 4u), a = max(|õ_x|, |õ_y|).
///   Then |Σ p*_i² − Σ p̃_i²| ≤ Σ E_i·(2|p̃_i| + E_i) ≤ (2κ + 2κ²)·s + 2κ(a + 1)(|p̃_x| + |p̃_y|)
///   + 4κ²(a + 1)², s = p̃_x² + p̃_y² (using (x + y)² ≤ 2x² + 2y²), and |p̃_x| + |p̃_y| ≤
///   √(2s) ≤ (s + 1)/√2. The squares', the sum's and the difference's roundings add
///   3u(1 + 2u)·(s̃ + 1), s̃ the computed sum (s ≤ s̃·(1 + 3.1u) + 2^-1074). So with
///   w = α·(a + 1) + β, α = 2κ and β = 2κ + 2κ² + 3u(1 + 2u) (with room: ≤ 8u·(1 + 2^-40)
///   and 11u·(1 + 2^-40)), the computed side s̃ − 1 is within w·(s̃ + 1) + w² of the exact
///   p*_x² + p*_y² − 1; w = fl(8u(1 + 2^-39)·a + 19u(1 + 2^-39)) and the margin's two FMAs,
///   each rounding down by at most a factor 1 − u (two roundings, (1 − u)², without FMA),
///   stay above it. The exact point is outside the closed disk when the computed side is
///   above the margin. It is inside when s̃ < fl(1 − 2w): for a double s̃, s̃ < fl(x) gives
///   s̃ < x (rounding to nearest), the bound holds for s̃ − 1 itself (one rounding fewer than
///   the computed side), and then p*_x² + p*_y² ≤ s̃ + w·(s̃ + 1) + w² < 1 − 2w + w·(2 − 2w)
///   + w² = 1 − w². That test is the first, on the hit's path, and waits for nothing after
///   the squares (it is less decisive than the side below minus the margin, whose threshold
///   is (1 − w − w²)/(1 + w) = 1 − 2w + w² + O(w³), by about w², a fraction w of the margin
///   itself). NaN or ∞ anywhere makes the margin, the threshold or the side NaN or ∞:
///   undecided. This margin waits for nothing but the origin's components; near the rim it
///   is about 2·(8u·a + 19u). Until 2026-12-24 the margin was built from t̃'s and the
///   direction's magnitudes and each |p̃_i| (about 2·(u·a + 4u·|t̃|·b)·(|p̃_x| + |p̃_y|) + 6u
///   ≈ 14u·a + 17u near the rim, and about eleven more operations): measured below and in
///   docs/performance.md. The margin is formed as w·s̃ + (w + w²), its second term before
///   the squares are, so one FMA follows them.
/// `rayform bench --primitive P --seconds 1`, two rounds interleaved with the build before
/// (certified ns; fast 2.4–2.9 for the plane, 3.5–4.2 for the disk): plane identity 4.2 →
/// 4.0–4.5, translation 4.9 → 4.3–4.6, disk identity 7.7 → 6.7–6.9, translation 9.4 → 7.5.
/// Then without the Ray copy, R's constant set with the translation and R by one FMA (two
/// whole-suite runs, certified/fast): plane identity 1.60 → 1.31–1.32, translation 1.51 →
/// 1.28–1.30, disk identity 1.87–1.89 → 1.73–1.78, translation 1.84–1.85 → 1.64–1.69; and
/// with v_z's test off the hit's path (four more): plane identity 1.27–1.30, translation
/// 1.21–1.25; with the rim margin from the origin alone (two more): disk identity 1.80 →
/// 1.37, translation 1.73 → 1.34; with the hit written in place (set_hit, four rounds of
/// `--primitive P`): disk identity 1.34–1.39 → 1.10–1.25, translation 1.32–1.40 → 1.10–1.27;
/// and the rim's inside test first (five more): disk identity 1.24–1.26 → 1.22–1.23,
/// translation 1.19–1.26 → 1.16–1.34, noisy (each step's own numbers in docs/performance.md).
/// NaN, ∞, and a t̃ or rim too close to call go on to the static filter: false.
template <bool Disk>
RAYFORM_INLINE bool certified_axis_crossing(const Transform& m, const Ray& ray, CertifiedAnswer& answer) {
  constexpr double u = k_filter_u;
  const bool identity = m.kind() == TransformKind::identity;
  // The kernel's object ray (to_object_space's, the same doubles) as three origin components
  // beside the world direction, not a Ray: the copy that to_object_space returns went through
  // the stack, four stores and their loads on every ray (docs/performance.md has the cost).
  const Eigen::Vector3d& v = ray.direction;
  double ox = ray.origin.x(), oy = ray.origin.y(), oz = ray.origin.z();
  double k = 2 * u * (1 + 0x1p-40);  // R's k·u(1 + 2^-40), below
  if (!identity) {
    const Eigen::Matrix4d& x = m.object_from_world();
    ox += x(0, 3);
    oy += x(1, 3);
    oz += x(2, 3);
    k = 3 * u * (1 + 0x1p-40);
  }
  const double t = (0.0 - oz) / v.z();  // plane_crossing's where v_z ≠ 0
  const double magnitude = std::abs(t);
  const double radius = fast_mul_add(k, magnitude, 0x1p-1038);
  const double lo = t - radius, hi = t + radius;
  // v_z = 0 (t̃ = ±∞ or NaN: never placed inside, never outside) is the kernel's miss.
  if (!(lo > ray.t_min && hi < ray.t_max)) return hi <= ray.t_min || lo >= ray.t_max || v.z() == 0;
  const Eigen::Vector3d p(fast_mul_add(t, v.x(), ox), fast_mul_add(t, v.y(), oy), 0.0);  // point_on_plane's
  if constexpr (Disk) {
    // The rim margin w·(s̃ + 1) + w² with w = α·(a + 1) + β, a = max(|õ_x|, |õ_y|) (derived
    // above): from the origin's magnitude alone, not t̃'s or the direction's.
    const double a = std::max(std::abs(ox), std::abs(oy));
    const double w = fast_mul_add(8 * u * (1 + 0x1p-39), a, 19 * u * (1 + 0x1p-39));
    const double squares = p.x() * p.x() + p.y() * p.y();
    // Inside first, against fl(1 − 2w), which waits for nothing after the squares.
    if (!(squares < 1 - 2 * w)) {
      const double side = squares - 1;
      const double w_plus = fast_mul_add(w, w, w);  // w + w², not waiting for the point
      const double e_side = fast_mul_add(w, squares, w_plus);
      return side > e_side;  // outside the rim: a miss; else undecided
    }
  }
  answer.t_lo = lo;
  answer.t_hi = hi;
  set_hit(answer, t, at(ray, t), Eigen::Vector3d::UnitZ(), p);
  return true;
}

/// The plane and the disk under a rigid, similarity or affine transform: the general path's
/// static filter (planar_crossing_filter, on the prepared bound's radii), its hit's object
/// point formed here rather than carried in a StaticFilter, so the same answer bit for bit,
/// and its normal the prepared world normal of +z (`face_normal`, formed by certify: until
/// 2026-12-23 on each hit, by the same function). `rayform bench --primitive P`, alternating with the build without it: plane
/// rigid 23.5–25.3 → 20.3–22.2 ns, disk rigid 36.4–36.8 → 31.7–32.7 (docs/performance.md).
/// False: undecided, and then the general static filter would repeat the same computation, so
/// the caller goes to the balls. Called before the identity and translation block (placed after
/// it, the plane's identity query was 0.3–0.9 ns slower).
template <class Shape>
RAYFORM_INLINE bool certified_planar_crossing(const Transform& m, const ObjectRayBound& bound,
                                              const Eigen::Vector3d& face_normal, const Ray& ray,
                                              CertifiedAnswer& answer) {
  constexpr bool disk = std::is_same_v<Shape, Disk>;
  const Ray r = to_object_space(m.kind(), m.object_from_world(), ray);
  const ObjectRayRadii rr = radii(ray, bound);
  const FilterCrossing crossing = planar_crossing_filter<disk>(r, rr.origin, rr.direction);
  if (crossing.outcome == StaticFilter::Outcome::miss) return true;
  if (crossing.outcome != StaticFilter::Outcome::hit) return false;
  const Enclosure enclosed = enclosure(crossing.t, crossing.error);
  answer.t_lo = enclosed.lo;
  answer.t_hi = enclosed.hi;
  answer.hit = Hit{crossing.t, at(ray, crossing.t), face_normal, point_on_plane(r, crossing.t, 0.0)};
  return true;
}

/// The static filter under an identity or translation transform, with radii of its own rather
/// than the prepared bound's: the exact object ray is (o − c, v), v the world direction and the
/// kernel's own (r_v = 0), and the kernel's origin õ = fl(o + x), x = −c exactly (Transform's
/// invariant), is within u·|õ_i|/(1 − u) ≤ r_o = safety·u·‖õ‖∞ of o − c in every component
/// (r_o = 0 under the identity). So no norm of the world ray, and a decided box hit's normal
/// is its object normal ±e_i, already the world's unit normal. False: undecided.
template <class Shape>
RAYFORM_INLINE bool certified_unrotated(const Instance<Shape>& instance, const Ray& ray, CertifiedAnswer& answer) {
  const Transform& m = instance.world_from_object;
  const Ray r = to_object_space(m.kind(), m.object_from_world(), ray);
  const double ro = m.kind() == TransformKind::identity ? 0.0 : translated_origin_radius(r);
  StaticFilter f;
  f = static_filter(instance.shape, r, ro, 0.0);
  if (f.outcome == StaticFilter::Outcome::miss) return true;
  if (f.outcome != StaticFilter::Outcome::hit) return false;
  const Enclosure enclosed = enclosure(f.t, f.error);
  answer.t_lo = enclosed.lo;
  answer.t_hi = enclosed.hi;
  if constexpr (std::is_same_v<Shape, Box>) {
    answer.hit = Hit{f.t, at(ray, f.t), f.normal, f.point};
  } else {
    answer.hit = Hit{f.t, at(ray, f.t), normal_to_world(m, f.normal), f.point};
  }
  return true;
}
/// The shapes that take certified_unrotated: the box alone. Measured with `rayform bench
/// --primitive P`, pinned, two rounds on each vCPU (which ran at different speeds),
/// certified/fast: the box's identity row 1.71–1.72 → 1.57 and 2.06–2.11 → 1.81–1.85,
/// translation 1.78–1.82 → 1.68–1.72 and 2.10–2.11 → 1.87–1.90, its other rows within noise;
/// taken by the sphere as well, its rows did not move; by the cylinder, its rigid row went
/// from 1.73–1.79 to 2.45–2.50, and by the cone, all five from 2.10–2.38 to 2.77–3.10 (GCC's
/// inlining of the larger query, not traced further).
template <class Shape>
inline constexpr bool k_certified_unrotated = std::is_same_v<Shape, Box>;
}  // namespace detail

/// Certified mode, world space. First, for every primitive, a static filter
/// (static_filter.hpp): the fast kernel's doubles and a derived bound on each quantity a
/// decision needs; when it decides, the answer is the fast kernel's hit with that bound as
/// the enclosure (or, where the fast kernel's rounding took a root the exact line does not
/// have on the surface, which the cylinder's and the cone's t-spans do not share, the exact
/// one's: docs/accuracy.md). Otherwise the fast kernel's own computation is run on balls: the
/// midpoints are the fast kernel's doubles, bit for bit, and the radii enclose the exact
/// object-space ray (the error of the kernel's double M⁻¹ included) and every rounding after
/// it. When every comparison is decided for every value in the balls — the exact inputs among
/// them — the exact computation takes the same branches, so hit/miss and the root are the
/// exact ones and the ball of t holds the exact t: the answer is the fast kernel's hit (t,
/// point, normal) with that enclosure. When a comparison is undecided the case goes to exact
/// rational arithmetic (certified_exact.hpp), which decides, brackets t between adjacent
/// doubles and reports the correctly rounded t.
template <class Shape>
RAYFORM_INLINE CertifiedAnswer intersect_certified(const CertifiedInstance<Shape>& prepared, const Ray& ray) {
  // First the static filter: the fast kernel's doubles and a bound; balls only when it
  // cannot decide. Inline, like the fast kernel's query, since most rays end here.
  const Transform& m = prepared.instance.world_from_object;
  // The plane and the disk under linear transforms: their filter's own path, then the balls.
  // Identity and translation: the plane's and the disk's own path, the box's filter with its
  // own radius (each falls through to the general path when it cannot decide).
  constexpr bool planar = k_planar<Shape>;
  if constexpr (planar) {
    if (m.kind() != TransformKind::identity && m.kind() != TransformKind::translation) {
      if (prepared.bound.valid) {
        CertifiedAnswer answer;
        if (detail::certified_planar_crossing<Shape>(m, prepared.bound, prepared.face_normal, ray, answer)) {
          return answer;
        }
      }
      return detail::certified_by_balls_cold(prepared, ray);
    }
  }
  if constexpr (planar || detail::k_certified_unrotated<Shape>) {
    if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
      CertifiedAnswer answer;
      bool decided = false;
      if constexpr (planar) {
        decided = detail::certified_axis_crossing<std::is_same_v<Shape, Disk>>(m, ray, answer);
      } else {
        decided = detail::certified_unrotated(prepared.instance, ray, answer);
      }
      if (decided) return answer;
    }
  }
  if (prepared.bound.valid) {
    const Ray object_ray = to_object_space(m.kind(), m.object_from_world(), ray);
    // Assigned, not initialised: GCC 12 then keeps the filter's result in registers (measured,
    // rayform bench: the identity sphere's certified query 14.8 ns initialised, 12.5 assigned).
    detail::StaticFilter f;
    if constexpr (std::is_same_v<Shape, Sphere>) {
      f = detail::sphere_static_filter(object_ray, prepared.filter);
    } else if constexpr (std::is_same_v<Shape, Cylinder>) {
      // The brackets first (cylinder_bracket_filter: the kernel's entry proved by signs at
      // two doubles either side of it), the span filter where they cannot decide. No radii
      // under the identity or a translation: the thresholds and the span filter's rounding
      // terms also cover an exact origin within u·|õ_i| of the kernel's õ = fl(o + x), with x
      // = −c exactly and the direction exact, and its slab takes u·|õ_z|; under a linear
      // transform the instance's relative radii (RelativeRadii, docs/accuracy.md).
      const bool translated = m.kind() == TransformKind::translation;
      const double slab_ro = translated ? detail::k_filter_u * std::abs(object_ray.origin.z()) : 0.0;
      if (m.kind() == TransformKind::identity) {
        f = detail::cylinder_bracket_filter<TransformKind::identity>(object_ray, slab_ro, prepared.filter);
      } else if (translated) {
        f = detail::cylinder_bracket_filter<TransformKind::translation>(object_ray, slab_ro, prepared.filter);
      } else {
        f = detail::cylinder_bracket_filter<TransformKind::affine>(object_ray, slab_ro, prepared.filter);
      }
    } else if constexpr (std::is_same_v<Shape, Cone>) {
      // The brackets (cone_bracket_filter), with the instance's relative radii under a linear
      // transform; its static filter where they cannot decide, behind the cold call.
      const bool translated = m.kind() == TransformKind::translation;
      if (m.kind() == TransformKind::identity) {
        f = detail::cone_bracket_filter<TransformKind::identity>(object_ray, prepared.filter);
      } else if (translated) {
        f = detail::cone_bracket_filter<TransformKind::translation>(object_ray, prepared.filter);
      } else {
        f = detail::cone_bracket_filter<TransformKind::affine>(object_ray, prepared.filter);
      }
    } else {
      const detail::ObjectRayRadii radii = detail::radii(ray, prepared.bound);
      f = detail::static_filter(prepared.instance.shape, object_ray, radii.origin, radii.direction);
    }
    CertifiedAnswer answer;
    if (f.outcome == detail::StaticFilter::Outcome::miss) return answer;
    if (f.outcome == detail::StaticFilter::Outcome::hit) {
      const detail::Enclosure enclosed = detail::filter_enclosure<Shape>(f);
      answer.t_lo = enclosed.lo;
      answer.t_hi = enclosed.hi;
      // A face's world normal is the prepared one (certify): +z's for the plane and the disk,
      // ±1 times e_axis's for the box, whose object normal is ±e_axis exactly. Other shapes
      // call normal_to_world: forced inline for every shape, the cone's rigid query went from
      // 43 to 60 ns (GCC's inlining budget moves) and the sphere's did not change. (Out of line
      // for the cone, 45 → 33 ns on 2026-12-23, until apply_affine removed the stall that made
      // the inline one slow: then inline was 0.2–1 ns faster on every cone row.)
      if constexpr (k_planar<Shape>) {
        answer.hit = Hit{f.t, at(ray, f.t), prepared.face_normal, f.point};
      } else if constexpr (std::is_same_v<Shape, Box>) {
        // The face's axis by arithmetic, not a branch per axis (random across benign hits):
        // box rigid certified/fast 1.26–1.27 → 1.24 in rayform bench.
        const bool x_zero = f.normal.x() == 0, y_zero = f.normal.y() == 0;
        const int axis = int(x_zero) + int(x_zero & y_zero);
        answer.hit =
            Hit{f.t, at(ray, f.t), f.normal[axis] * prepared.face_normal[static_cast<std::size_t>(axis)], f.point};
      } else if constexpr (k_axial_face<Shape>) {
        // The cylinder's: an object normal of exactly ±e_z (a cap) takes the prepared one,
        // negated for −e_z (the same bits); a side's goes through normal_to_world. Every
        // cylinder row 0.5–0.9 ns faster in rayform bench (three rounds interleaved with the
        // build before); the cone's, for its base and apex, was 0.5–1.5 ns slower (GCC's
        // layout of its larger query, not traced further), so it keeps normal_to_world.
        answer = detail::cylinder_filter_answer(prepared, ray, f);
      } else {
        answer.hit = Hit{f.t, at(ray, f.t), normal_to_world(m, f.normal), f.point};
      }
      return answer;
    }
  }
  return detail::certified_by_balls_cold(prepared, ray);
}

/// Certified mode for a one-off query: prepares the instance (about as costly as the query
/// itself) and asks it. Prepare once with `certify` when a transform serves many rays.
template <class Shape>
CertifiedAnswer intersect_certified(const Instance<Shape>& instance, const Ray& ray) {
  return intersect_certified(certify(instance), ray);
}

}  // namespace rayform
