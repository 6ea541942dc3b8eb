// The accurate mode: the fast kernel's decisions, then t refined to about one ulp and the normal
// taken from the refined point.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>

#include "rayform/double_double.hpp"
#include "rayform/instance.hpp"
#include "rayform/shapes/box.hpp"
#include "rayform/shapes/cone.hpp"
#include "rayform/shapes/cylinder.hpp"
#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/mesh.hpp"
#include "rayform/shapes/plane.hpp"
#include "rayform/shapes/sphere.hpp"

namespace rayform {

/// A ray in object space with origin and direction as hi + lo pairs.
struct ObjectRayPair {
  Vector3Pair origin, direction;
};

/// One smooth part of a primitive's surface as the zero set of a diagonal quadric
/// f(p) = Σ q_i·p_i² + 2·Σ b_i·p_i + c, with ∇f = 2(q_i·p_i + b_i) pointing outward (or along
/// the right-hand normal of an open shape). Every part of every primitive is one: the sphere
/// (q = 1, c = −1), a face or cap x_i = ±h (q = 0, b_i = ±1/2, c = −h), the cylinder's side
/// (q = (1, 1, 0), c = −1), the cone's side x² + y² − ((1 − z)/2)² (q = (1, 1, −1/4),
/// b_z = 1/4, c = −1/4) and a triangle's plane (q = 0, b = n/2, c = −n·a with n and c as
/// pairs, so the plane passes through all three vertices to about u²). The q_i are 0 or
/// powers of two, so multiplying by them is exact.
struct QuadricPart {
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Vector3Pair b;
  DoubleDouble c;
};

namespace detail {

/// y = A⁻¹·d for a pair d, by the kernel's inverse X and one step of residual refinement
/// against A itself: y₀ = fl(X·d_hi); r = d − A·y₀ formed as if in twice the working
/// precision (Dot2 of Ogita, Rump & Oishi 2005: every product by TwoProd, the partial sums by
/// TwoSum, pairwise, the errors gathered); y = y₀ + X·r, returned as the unevaluated pair
/// (y₀, X·r), not renormalised (|X·r| is about ρ·|y₀|: `renormalised` makes hi the nearest
/// double). X's relative error ρ (about κ·u) leaves y with a relative error of about
/// ρ² + κ·u² (Higham, "Accuracy and Stability of Numerical Algorithms", §12.1): the error of
/// the double M⁻¹ does not reach t.
///
/// `a` and `x` are any matrices whose top left 3x3 blocks are A and X (the transform's 4x4
/// matrices, or their transposes for the normal), read in place: copying the blocks into
/// Matrix3d and Eigen's vector expressions went through out-of-line loops that cost more than
/// the arithmetic. Products are summed left to right, ((m_i0·w0 + m_i1·w1) + m_i2·w2).
template <class A, class X>
RAYFORM_INLINE Vector3Pair solve_refined(const A& a, const X& x, const Vector3Pair& d) {
  const auto times = [&x](const Eigen::Vector3d& w) RAYFORM_INLINE_LAMBDA {
    Eigen::Vector3d r;
    for (int i = 0; i < 3; ++i) r[i] = (x(i, 0) * w[0] + x(i, 1) * w[1]) + x(i, 2) * w[2];
    return r;
  };
  const Eigen::Vector3d y0 = times(d.hi);
  Eigen::Vector3d residual;
  for (int i = 0; i < 3; ++i) {
    // d_i − Σ_j a_ij·y0_j: the products by TwoProd, the hi parts summed pairwise by TwoSum.
    const DoubleDouble p0 = two_product(-y0[0], a(i, 0)), p1 = two_product(-y0[1], a(i, 1)),
                       p2 = two_product(-y0[2], a(i, 2));
    const DoubleDouble first = two_sum(d.hi[i], p0.hi), rest = two_sum(p1.hi, p2.hi);
    const DoubleDouble sum = two_sum(first.hi, rest.hi);
    residual[i] = sum.hi + (((d.lo[i] + p0.lo) + (first.lo + rest.lo)) + ((p1.lo + p2.lo) + sum.lo));
  }
  return {y0, times(residual)};
}

/// f(p) for p = p.hi + p.lo, by Dot2: each product as TwoProd, the hi parts summed by TwoSum,
/// every error and the first-order terms in p.lo gathered in one double. The result is within
/// about u·|f| + 2u²·Σ|terms| of f(p): near the surface, where f ≈ 0, an absolute error of
/// order u² against the terms' size, which is what the Newton step needs.
RAYFORM_INLINE double evaluate(const QuadricPart& part, const Vector3Pair& p) {
  double sum = part.c.hi, error = part.c.lo;
  for (int i = 0; i < 3; ++i) {
    const double ph = p.hi[i], pl = p.lo[i];
    if (part.q[i] != 0) {
      const DoubleDouble square = two_product(ph, ph);
      const DoubleDouble partial = two_sum(sum, part.q[i] * square.hi);
      sum = partial.hi;
      error += partial.lo + part.q[i] * (square.lo + 2 * ph * pl);
    }
    if (part.b.hi[i] != 0) {
      const DoubleDouble product = two_product(part.b.hi[i], ph);
      const DoubleDouble partial = two_sum(sum, 2 * product.hi);
      sum = partial.hi;
      error += partial.lo + 2 * (product.lo + part.b.hi[i] * pl + part.b.lo[i] * ph);
    }
  }
  return sum + error;
}

RAYFORM_INLINE Eigen::Vector3d gradient(const QuadricPart& part, const Eigen::Vector3d& p) {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) g[i] = 2 * (part.q[i] * p[i] + part.b.hi[i]);
  return g;
}

/// Which kind of part a fast hit lies on. The accurate mode's Newton step evaluates the
/// sphere, the faces and caps and the sides of the cylinder and the cone by their own short
/// forms, and a triangle's plane as a QuadricPart (general_part).
enum class PartKind : unsigned char { sphere, face, cylinder_side, cone_side, triangle };

/// The nearest fast hit of a canonical shape on an object-space ray, and the part it lies on,
/// read off the fast hit's object normal: a face or cap is side·p_axis = height (side = ±1), a
/// triangle is the mesh's face `face`. Small on purpose: it is built on every hit.
struct PartHit {
  ObjectHit<double> hit;
  PartKind kind = PartKind::sphere;
  int axis = 2;
  double side = 1, height = 0;
  std::size_t face = 0;
};

inline PartHit part_of(const ObjectHit<double>& h, PartKind kind) {
  PartHit found;
  found.hit = h;
  found.kind = kind;
  return found;
}
inline PartHit face_hit(const ObjectHit<double>& h, int axis, double side, double height) {
  PartHit found = part_of(h, PartKind::face);
  found.axis = axis;
  found.side = side;
  found.height = height;
  return found;
}

/// Σ_{i<N} p_i² − 1 for p = p.hi + p.lo, by Dot2: the operations of `evaluate` on q = 1,
/// b = 0, c = −1, but for the last sum of hi parts, which is rounded rather than split by
/// TwoSum, and the terms in p_lo, summed apart and last; SecondOrder adds the terms p_lo², for a p that is not
/// renormalised (object_point_pair's lo may be 10⁻⁷ of hi). The sphere (N = 3) and the
/// cylinder's side (N = 2).
///
/// The last sum of a residual, rounded: a residual is a sum whose value f is small against its
/// terms (here f ≈ 0 near the surface), and a sum's rounding is relative to its result, not to
/// its operands: fl(a + b) is within u·|a + b| of a + b, and a + b = f − (the gathered errors),
/// within u·|f| + about u²·Σ|terms| of f's size. So dropping the last TwoSum's error part adds
/// at most that to Dot2's u·|f| + 2u²·Σ|terms| (`evaluate`): about 2u·|f| + 3u²·Σ|terms|, a
/// relative error of 2u in the Newton step δ = f/slope (itself below 2^-10 of s, refined_hit),
/// against the 5 operations of a TwoSum on every hit. The same holds for the other residuals
/// summed so: cone_side_residual, world_sphere_hit's F(w) and object_point_pair's
/// (o − c) + t·d − A·y₀.
template <int N, bool SecondOrder>
RAYFORM_INLINE double sum_of_squares_minus_one(const Vector3Pair& p) {
  // The terms in p_lo gathered apart and last, a tree rather than a chain: p_lo (X·r) is the
  // last input to arrive, so the sum of hi parts and its errors are formed while it is awaited.
  double sum = -1, error = 0, lower[N];
  for (int i = 0; i < N; ++i) {
    const double ph = p.hi[i], pl = p.lo[i];
    const DoubleDouble square = two_product(ph, ph);
    lower[i] = SecondOrder ? (2 * ph + pl) * pl : 2 * ph * pl;
    if (i + 1 < N) {
      const DoubleDouble partial = two_sum(sum, square.hi);
      sum = partial.hi;
      error += partial.lo + square.lo;
    } else {
      sum += square.hi;  // the last sum rounded, not split: see above
      error += square.lo;
    }
  }
  const double lower_sum = N == 3 ? (lower[0] + lower[1]) + lower[N - 1] : lower[0] + lower[N - 1];
  return sum + (error + lower_sum);
}

/// The cone's side x² + y² − w² with w = (1 − z)/2 for p = p.hi + p.lo, by Dot2: 1 − z_hi
/// exactly by TwoSum, so w = w_hi + w_lo with w_hi exact and w_lo rounded once from a term of
/// about u·|w| (or u of p_lo.z); the three squares by TwoProd, their hi parts summed by TwoSum,
/// every error and the first-order terms in the lo parts (SecondOrder: the second-order ones
/// too, as for sum_of_squares_minus_one), gathered. Within the bound of `evaluate`
/// (the general quadric's form of the same function took one more TwoProd and TwoSum, for
/// b_z·z).
template <bool SecondOrder>
RAYFORM_INLINE double cone_side_residual(const Vector3Pair& p) {
  const DoubleDouble rest = two_sum(1.0, -p.hi.z());
  const double w = rest.hi / 2, w_lo = (rest.lo - p.lo.z()) / 2;
  const DoubleDouble xx = two_product(p.hi.x(), p.hi.x()), yy = two_product(p.hi.y(), p.hi.y()),
                     ww = two_product(w, w);
  const DoubleDouble first = two_sum(xx.hi, yy.hi);
  const double sum = first.hi - ww.hi;  // the last sum rounded, not split (sum_of_squares_minus_one)
  const double lower =
      SecondOrder ? ((2 * p.hi.x() + p.lo.x()) * p.lo.x() + (2 * p.hi.y() + p.lo.y()) * p.lo.y()) - (2 * w + w_lo) * w_lo
                  : 2 * ((p.hi.x() * p.lo.x() + p.hi.y() * p.lo.y()) - w * w_lo);
  const double error = first.lo + ((xx.lo + yy.lo) - ww.lo) + lower;
  return sum + error;
}

/// The plane of a mesh's face through its three vertices: the edges as exact pairs, then
/// n = e1 × e2 and n·a by Dot2, so it passes through all three vertices to about u².
inline QuadricPart triangle_plane(const Mesh& s, std::size_t face) {
  const Mesh::Face& f = s.faces()[face];
  const Eigen::Vector3d& a = s.vertices()[f[0]];
  const Vector3Pair e1 = two_sum(s.vertices()[f[1]], -a), e2 = two_sum(s.vertices()[f[2]], -a);
  QuadricPart plane;
  double c_sum = 0, c_error = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const DoubleDouble plus = two_product(e1.hi[j], e2.hi[k]), minus = two_product(-e1.hi[k], e2.hi[j]);
    const DoubleDouble partial = two_sum(plus.hi, minus.hi);
    const double rest = partial.lo + plus.lo + minus.lo + e1.hi[j] * e2.lo[k] + e1.lo[j] * e2.hi[k] -
                        e1.hi[k] * e2.lo[j] - e1.lo[k] * e2.hi[j];
    const DoubleDouble n = two_sum(partial.hi, rest);
    plane.b.hi[i] = n.hi / 2;
    plane.b.lo[i] = n.lo / 2;
    const DoubleDouble term = two_product(n.hi, a[i]);
    const DoubleDouble c_partial = two_sum(c_sum, term.hi);
    c_sum = c_partial.hi;
    c_error += c_partial.lo + term.lo + n.lo * a[i];
  }
  const DoubleDouble c = two_sum(c_sum, c_error);
  plane.c = {-c.hi, -c.lo};
  return plane;
}

/// The general quadric of the hits on a shape's other parts, built once per hit: the plane of
/// the mesh's face hit. The other shapes have none (an empty struct).
struct NoGeneralPart {};
template <class Shape>
RAYFORM_INLINE auto general_part(const Shape& shape, const PartHit& h) {
  if constexpr (std::is_same_v<Shape, Mesh>) {
    return triangle_plane(shape, h.face);
  } else {
    return NoGeneralPart{};
  }
}

/// The hit part's implicit function at p (pairs), by Dot2, within the bound of `evaluate`. A
/// face's side·p_axis − height is one exact TwoSum (side = ±1 makes the product exact).
/// SecondOrder: with the terms in p_lo², for a p not renormalised (|p_lo| up to about 10⁻⁷ of
/// |p_hi|; a face's and a triangle's functions are linear and have none).
template <bool SecondOrder, class General>
RAYFORM_INLINE double residual(const General& general, const PartHit& h, const Vector3Pair& p) {
  switch (h.kind) {
    case PartKind::sphere: return sum_of_squares_minus_one<3, SecondOrder>(p);
    case PartKind::cylinder_side: return sum_of_squares_minus_one<2, SecondOrder>(p);
    case PartKind::cone_side: return cone_side_residual<SecondOrder>(p);
    case PartKind::face: {
      const DoubleDouble d = two_sum(h.side * p.hi[h.axis], -h.height);
      return d.hi + (d.lo + h.side * p.lo[h.axis]);
    }
    case PartKind::triangle: break;
  }
  if constexpr (std::is_same_v<General, QuadricPart>) return evaluate(general, p);
  return std::numeric_limits<double>::quiet_NaN();  // unreachable: no such part on this shape
}

/// The gradient of the hit part's implicit function at p (outward).
template <class General>
RAYFORM_INLINE Eigen::Vector3d part_gradient(const General& general, const PartHit& h, const Eigen::Vector3d& p) {
  switch (h.kind) {
    case PartKind::sphere: return {2 * p.x(), 2 * p.y(), 2 * p.z()};
    case PartKind::cylinder_side: return {2 * p.x(), 2 * p.y(), 0};
    case PartKind::cone_side: return {2 * p.x(), 2 * p.y(), (1 - p.z()) / 2};
    case PartKind::face: {
      Eigen::Vector3d g(0, 0, 0);
      g[h.axis] = h.side;
      return g;
    }
    case PartKind::triangle: break;
  }
  if constexpr (std::is_same_v<General, QuadricPart>) return gradient(general, p);
  return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // unreachable
}

/// The linear part J·x of the hit part's gradient: part_gradient(p + x) = part_gradient(p) +
/// J·x, every part's gradient being affine in p.
template <class General>
RAYFORM_INLINE Eigen::Vector3d part_gradient_linear(const General& general, const PartHit& h, const Eigen::Vector3d& x) {
  switch (h.kind) {
    case PartKind::sphere: return {2 * x.x(), 2 * x.y(), 2 * x.z()};
    case PartKind::cylinder_side: return {2 * x.x(), 2 * x.y(), 0};
    case PartKind::cone_side: return {2 * x.x(), 2 * x.y(), -x.z() / 2};
    case PartKind::face: return Eigen::Vector3d::Zero();
    case PartKind::triangle: break;
  }
  if constexpr (std::is_same_v<General, QuadricPart>) {
    return {2 * general.q.x() * x.x(), 2 * general.q.y() * x.y(), 2 * general.q.z() * x.z()};
  }
  return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());  // unreachable
}

inline std::optional<PartHit> part_hit(const Sphere& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  return part_of(*h, PartKind::sphere);
}
inline std::optional<PartHit> part_hit(const Plane& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  return face_hit(*h, 2, 1, 0);
}
inline std::optional<PartHit> part_hit(const Disk& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  return face_hit(*h, 2, 1, 0);
}
inline std::optional<PartHit> part_hit(const Box& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  int axis = 0;
  h->normal.cwiseAbs().maxCoeff(&axis);  // a face normal is ±e_axis exactly
  return face_hit(*h, axis, h->normal[axis], 1);
}
inline std::optional<PartHit> part_hit(const Cylinder& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  if (h->normal.z() != 0) return face_hit(*h, 2, h->normal.z(), 1);  // a cap: (0, 0, ±1)
  return part_of(*h, PartKind::cylinder_side);
}
/// The cone's, with Cone::intersect inlined into it (flatten) and itself into the accurate
/// query: GCC 12 otherwise kept it one out-of-line call per query, the hit returned through
/// memory and the query's live values spilled around the call (callgrind, a scratch loop of
/// rigid cones: 450 → 407 instructions per query). Cone::intersect itself is left as it was:
/// forced inline everywhere, it made the fast cone's loop slower (docs/performance.md).
[[gnu::flatten]] RAYFORM_INLINE std::optional<PartHit> part_hit(const Cone& s, const Ray& r) {
  const auto h = s.intersect(r);
  if (!h) return std::nullopt;
  if (h->normal == Eigen::Vector3d(0, 0, -1)) return face_hit(*h, 2, -1, 1);  // the base
  return part_of(*h, PartKind::cone_side);
}
inline std::optional<PartHit> part_hit(const Mesh& s, const Ray& r) {
  const auto h = s.nearest_face(r);
  if (!h) return std::nullopt;
  PartHit found = part_of(h->hit, PartKind::triangle);
  found.face = h->face;
  return found;
}

}  // namespace detail

/// The world ray in object space as pairs: the origin's offset from M's translation is exact
/// (TwoSum), then origin and direction are solved against M's linear part with residual
/// refinement. Identity and translation transforms need no solve.
inline ObjectRayPair object_ray_pair(const Transform& m, const Ray& ray) {
  const Eigen::Matrix4d& f = m.world_from_object();
  const Vector3Pair offset = two_sum(ray.origin, Eigen::Vector3d(-f.topRightCorner<3, 1>()));
  if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
    return {offset, {ray.direction, Eigen::Vector3d::Zero()}};
  }
  const Eigen::Matrix4d& x = m.object_from_world();
  return {renormalised(detail::solve_refined(f, x, offset)),
          renormalised(detail::solve_refined(f, x, {ray.direction, Eigen::Vector3d::Zero()}))};
}

/// Object-space distance beyond which the accurate mode decides on a recentred ray. Nearer
/// than that the fast kernel's own object ray decides: its error, about κ·u·|o'| in object
/// units, stays below 1024·κ·u, and what its decisions could gain from a better ray is
/// confined to near-tangent cases, which are outside the mode's promise. Farther, the fast
/// ray's error grows with |o'| and the decisions (and the fast root the Newton step starts
/// from) lose digits, so the ray is refined and recentred first.
inline constexpr double k_recentring_distance = 1024;

/// κ∞(A) = ‖A‖∞·‖X‖∞ beyond which the accurate mode refines the object ray before deciding,
/// wherever the origin is, as it does for a far origin (intersect_accurate_far). The fast
/// object ray is off by about κ·u·|o'| (|o'| ≤ k_recentring_distance), so the fast t where
/// Newton's steps start is off by a relative ε of up to about κ·2^-43 (for a ray not near
/// tangency), and the steps move along the fast direction, itself off by about κ·u. From ε
/// the first step leaves about C·ε² + κu·ε (C ≤ 512, refined_hit), the second the square of
/// that times C plus the κu·ε by which the fast direction moved the point off the line: at
/// κ = 2^20, ε ≤ 2^-23, about 2^-56, within an ulp. Past it, rays aimed at an ellipsoid under
/// a matrix R·diag(10⁶, 1, 10⁻⁶) (κ about 10¹²) had fast t's 10⁻⁴–10⁻³ off, and the two steps
/// left 10⁸–10¹¹ ulps. The bench's transforms (scales from 0.1 to 10) stay on the near path,
/// and so do the suites' but the flattest 2% of the flat family's (scale ratios to 10⁶).
inline constexpr double k_refined_ray_condition = 0x1p20;

namespace detail {

/// The fast kernel's answer, where a refined t left (t_min, t_max). Out of line and cold.
template <class Shape>
[[gnu::noinline, gnu::cold]] std::optional<Hit> fast_answer(const Instance<Shape>& instance, const Ray& ray) {
  return intersect(instance, ray);
}

/// A⁻ᵀ for an affine A whose columns are orthogonal to within 2^-40 (every M = Tr·R·Sc, whose
/// columns are R's scaled by Sc's factors), formed from A alone so that neither the kernel's
/// inverse nor a solve is needed for a normal, column by column to a few u of its column's
/// size 1/|a_j| whatever κ(A) is. With G = AᵀA = D(I + E)D, D² = diag G and E zero on its
/// diagonal (|E_ij| ≤ 2^-40 checked), A⁻ᵀ = A·G⁻¹ and G⁻¹ = D⁻¹(I − E + E²(I + E)⁻¹)D⁻¹; the
/// dropped E² term is below 2^-77 of D⁻¹, so with c_j = 1/G_jj and e_ij = c_i·G_ij (about E_ij
/// times |a_j|/|a_i|)
///   N_kj = c_j·(a_kj − Σ_{i≠j} a_ki·e_ij).
/// G's entries come by Dot2 (TwoProd, TwoSum), rounded once: the off-diagonal ones are about
/// u of |a_i||a_j| and would have no correct digit in doubles. The rounding of c_j (2u), of
/// the two fused sums (2u of a_j's size, the e terms being about 2^-40 of it) and of the product
/// (u) leave column j within 5u·|a_j|·c_j = 5u/|a_j| of its exact value; the normal N·g then
/// adds gamma(3) of Σ_j |N_:j|·|g_j|, and both sums are at most √3·|D⁻¹g|, while the exact
/// A⁻ᵀg = Q(I + E)⁻¹D⁻¹g (Q = A·D⁻¹, orthonormal to within E) is at least (1 − 2^-38)·|D⁻¹g|
/// long. The normal's direction is therefore within √3·(5u + 3u) ≈ 14u of A⁻ᵀg's, plus u for
/// normalising: a bound independent of κ, where the kernel's inverse from `from_matrix` is
/// within about κ·u of A⁻¹ and a solve refined against it within about (κ·u)².
/// `usable` is false for other kinds, where the check fails, where a G_jj is outside
/// [2^-900, 2^900] (so that no square or TwoProd error leaves double's range) or N is not
/// finite; the normal is then solved with refinement (refined_hit).
struct InverseTranspose {
  Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
  bool usable = false;
};
inline InverseTranspose inverse_transpose(const Transform& m) {
  InverseTranspose it;
  if (m.kind() != TransformKind::affine) return it;
  const Eigen::Matrix4d& f = m.world_from_object();
  const auto gram = [&f](int i, int j) {  // (AᵀA)_ij = Σ_k a_ki·a_kj by Dot2, rounded once
    const DoubleDouble p0 = two_product(f(0, i), f(0, j)), p1 = two_product(f(1, i), f(1, j)),
                       p2 = two_product(f(2, i), f(2, j));
    const DoubleDouble first = two_sum(p0.hi, p1.hi), sum = two_sum(first.hi, p2.hi);
    return sum.hi + ((first.lo + sum.lo) + ((p0.lo + p1.lo) + p2.lo));
  };
  double c[3];
  for (int j = 0; j < 3; ++j) {
    const double g = gram(j, j);
    if (!(g >= 0x1p-900 && g <= 0x1p900)) return it;
    c[j] = 1 / g;
  }
  double e[3][3] = {};
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double g = gram(i, j);
      e[i][j] = c[i] * g;
      e[j][i] = c[j] * g;
      if (!(e[i][j] * e[j][i] <= 0x1p-80)) return it;  // E_ij² = G_ij²/(G_ii·G_jj)
    }
  }
  for (int j = 0; j < 3; ++j) {
    const int i0 = (j + 1) % 3, i1 = (j + 2) % 3;
    for (int k = 0; k < 3; ++k) {
      it.n(k, j) = c[j] * ((f(k, j) - f(k, i0) * e[i0][j]) - f(k, i1) * e[i1][j]);
    }
  }
  it.usable = it.n.allFinite();
  return it;
}
/// N·g for inverse_transpose's N, in one fixed order, (n_i0·g_0 + n_i1·g_1) + n_i2·g_2 (no
/// fused multiply-add, unlike apply_linear): the affine world normal before normalising, formed
/// at the fast point for affine_normal_rho and at the refined one for the hit.
RAYFORM_INLINE Eigen::Vector3d inverse_transpose_times(const Eigen::Matrix3d& n, const Eigen::Vector3d& g) {
  Eigen::Vector3d w;
  for (int i = 0; i < 3; ++i) w[i] = (n(i, 0) * g[0] + n(i, 1) * g[1]) + n(i, 2) * g[2];
  return w;
}

/// ρ rounded toward zero to 26 significant bits (its low 27 mantissa bits cleared), for a
/// positive normal ρ: then ρ·ρ has at most 52 significant bits and is computed exactly.
inline double short_mantissa(double rho) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &rho, sizeof bits);
  bits &= ~((std::uint64_t(1) << 27) - 1);
  std::memcpy(&rho, &bits, sizeof rho);
  return rho;
}

/// g/|g| for a g whose length is known to be near 1/ρ (ρ² = `rho_squared` exactly), without a
/// square root or a division: with e = |g|²·ρ² − 1, 1/|g| = ρ·(1 + e)^(-1/2) = ρ·(1 − e/2 +
/// 3e²/8 − 5e³/16 + …), so k = ρ + ρ·e·(3e/8 − 1/2) is 1/|g| to within (5/16)·|e|³ relative,
/// below 2^-61 for |e| ≤ 2^-20. Roundings (u = 2^-53): |g|² by two FMAs and a product of
/// positive terms, within 3u of it, so e is within 3u·(1 + e) (its own FMA rounds u·|e|) and k
/// within 1.5u of ρ·(1 + e)^(-1/2) from that, u more from its final FMA (the correction's own
/// roundings are u·|e| of it); each component's product rounds once more. So each n_i is
/// within 3.5u·|ĝ_i| + 2^-61·|ĝ_i| of ĝ = g/|g|, the same 3.5u as unit_vector's root of a sum
/// within 3u (1.5u) rounded (u), then divided (u). Outside |e| ≤ 2^-20 (or NaN), unit_vector,
/// out of line and cold: inline, its root and divisions stayed in the hot path's code and the
/// sphere's rigid accurate query kept its cost (rayform bench, see docs/performance.md). For
/// world_sphere_hit, whose normal's length is √r to within its point's distance from the
/// surface. (Also tried on refined_hit's identity and translation sphere normals, |g| = 2,
/// where its shortcut does not apply: their rows did not move.)
[[gnu::noinline, gnu::cold]] inline Eigen::Vector3d unit_vector_cold(double x, double y, double z) {
  return unit_vector({x, y, z});
}
/// unit_normal_near's k, or NaN where |e| ≤ 2^-20 fails.
RAYFORM_INLINE double reciprocal_length_near(const Eigen::Vector3d& g, double rho, double rho_squared) {
  const double squared = std::fma(g[0], g[0], std::fma(g[1], g[1], g[2] * g[2]));
  const double e = std::fma(squared, rho_squared, -1.0);
  if (!(std::abs(e) <= 0x1p-20)) return std::numeric_limits<double>::quiet_NaN();
  return std::fma(rho * e, std::fma(0.375, e, -0.5), rho);
}
RAYFORM_INLINE Eigen::Vector3d unit_normal_near(const Eigen::Vector3d& g, double rho, double rho_squared) {
  const double k = reciprocal_length_near(g, rho, rho_squared);
  if (std::isnan(k)) return unit_vector_cold(g[0], g[1], g[2]);
  return {g[0] * k, g[1] * k, g[2] * k};
}

/// The cylinder's and the cone's side normals under identity, translation, rigid and
/// similarity transforms, normalised by unit_normal_near's series rather than a square root
/// and three divisions, from a length known in advance. The world normal is w = A·g (g itself
/// under identity and translation; A ∝ an orthogonal matrix, so A⁻ᵀ·g points the same way) for
/// the part's gradient g at the refined object point p, and |A·g| = s·|g| with s² = (AᵀA)₀₀
/// (1 for rigid, identity and translation: A is orthogonal to within 16u) to within about 16u.
/// On the side, where the part's function F is about 0:
/// - the cylinder's g = (2x, 2y, 0) has |g|² = 4(x² + y²) = 4 + 4F, so ρ = ρ_s/2;
/// - the cone's g = (2x, 2y, w), w = (1 − z)/2, has |g|² = 4(x² + y²) + w² = 5w² + 4F, so
///   ρ = ρ_s/(√5·|w|), one division, rounded to 26 bits (short_mantissa);
/// with ρ_s = 1/s to 26 bits (side_scale). Whatever ρ is, the answer is right: unit_normal_near's
/// bound holds for any g and any ρ with ρ² exact, and a ρ that misses (|e| > 2^-20: a point
/// off the surface, the cone's apex, where g is the fast kernel's normal) gives the previous
/// normalisation, out of line. ρ is kept within [2^-460, 2^460], so that |g|² within 2^-20 of
/// 1/ρ² neither overflows nor leaves the normal range, where unit_normal_near's 3u for |g|²
/// would not hold; outside it, the previous normalisation. Measured in docs/performance.md.
inline double side_scale(const Transform& m) {
  if (m.kind() != TransformKind::similarity) return m.kind() == TransformKind::affine ? 0.0 : 1.0;
  const Eigen::Matrix4d& f = m.world_from_object();
  const double squared = std::fma(f(0, 0), f(0, 0), std::fma(f(1, 0), f(1, 0), f(2, 0) * f(2, 0)));
  return squared >= 0x1p-900 && squared <= 0x1p900 ? short_mantissa(1 / std::sqrt(squared)) : 0.0;
}
template <class Shape>
RAYFORM_INLINE double side_rho(const Eigen::Vector3d& g, double scale) {
  if constexpr (std::is_same_v<Shape, Cone>) {
    return short_mantissa(scale * 0.44721359549995793928 / std::abs(g[2]));  // 1/√5 rounded
  } else {
    return scale / 2;
  }
}
[[gnu::noinline, gnu::cold]] inline Eigen::Vector3d normal_to_world_cold(const Transform& m, double x, double y,
                                                                          double z) {
  return normal_to_world_inline(m, Eigen::Vector3d(x, y, z));
}
template <class Shape>
RAYFORM_INLINE Eigen::Vector3d side_normal(const Transform& m, const Eigen::Vector3d& g, double scale) {
  const double rho = side_rho<Shape>(g, scale);
  if (rho >= 0x1p-460 && rho <= 0x1p460) {
    const Eigen::Vector3d w = m.kind() == TransformKind::identity || m.kind() == TransformKind::translation
                                  ? g
                                  : apply_linear(m.world_from_object(), g);
    const double k = reciprocal_length_near(w, rho, rho * rho);
    if (!std::isnan(k)) return {w[0] * k, w[1] * k, w[2] * k};
  }
  return normal_to_world_cold(m, g[0], g[1], g[2]);
}

/// The ρ for an affine hit's world normal w = N·g (N = inverse_transpose's A⁻ᵀ), taken from
/// the fast point's gradient g₀ before the Newton steps: ρ = 1/|N·g₀| rounded to 26 bits
/// (short_mantissa), so ρ² is exact, or NaN outside [2^-460, 2^460] (as side_normal's). The
/// refined point is off y₀ by the fast object ray's error and the Newton step, about κ·u
/// times the object-space coordinates (about 10⁻¹² of the object's size or less on the benign
/// rays: κ ≤ 100, coordinates below 200), so |N·g|·ρ is 1 to within about 2^-25, and
/// unit_normal_near's series normalises w to its 3.5u per component, the bound of the root
/// and three divisions it replaces, whose latency no longer ends the hit's chain: the root and
/// the division of ρ run beside the refinement. Where the refined g moved more (|e| > 2^-20:
/// an ill-conditioned A, a point off the surface), the root and divisions, as before.
RAYFORM_INLINE double affine_normal_rho(const Eigen::Matrix3d& n, const Eigen::Vector3d& g0) {
  const Eigen::Vector3d w = inverse_transpose_times(n, g0);
  const double rho = 1 / std::sqrt(dot3(w, w));
  return rho >= 0x1p-460 && rho <= 0x1p460 ? short_mantissa(rho) : std::numeric_limits<double>::quiet_NaN();
}

/// At most this many Newton steps (refined_hit): each past the first runs only while the last
/// moved s by more than 2^-32 of it, and from a fast t off by e the errors go as e_{k+1} =
/// C·e_k² (relative, C ≤ 512: see refined_hit), so four take e = 10⁻⁵ to below 2^-55.
inline constexpr int k_newton_steps = 4;

/// The Newton steps and the answer, for a fast hit `found` at object point `p` (pairs) on a
/// line of object direction `direction`, at line parameter s0 = found.hit.t measured from a
/// point `shift` (a pair) along the world ray. One Newton step on the part's implicit
/// function, by Dot2 along the line, and more (up to k_newton_steps) while the last moved s by
/// more than 2^-32 of it; then t = shift + s rounded once. Unnormalised: p is a pair whose lo
/// may be far from u of hi (object_point_pair's under linear transforms; see slope_off). The
/// normal is the part's gradient at the refined point, taken to the world by the inverse
/// transpose (inverse_transpose, or a solve against Aᵀ with refinement for sheared affine
/// transforms), normalised; the cylinder's and the cone's sides under the other kinds by their
/// known length (side_normal, with `prepared_scale` from prepare_accurate, or −1 to form it
/// here: the same value), and every part under an affine transform with a usable N by the
/// length at the fast point (affine_normal_rho). Should the refined t leave (t_min, t_max) (a hit within rounding of a bound),
/// the fast answer is returned instead.
template <bool Unnormalised, class Shape>
RAYFORM_INLINE std::optional<Hit> refined_hit(const Instance<Shape>& instance, const Ray& ray, const PartHit& found,
                                              Vector3Pair p, const Vector3Pair& direction, DoubleDouble shift,
                                              const InverseTranspose* prepared_inverse = nullptr,
                                              double prepared_scale = -1) {
  const Transform& m = instance.world_from_object;
  const Eigen::Vector3d& v = direction.hi;
  const double s0 = found.hit.t;
  const auto general = general_part(instance.shape, found);
  // Affine: N (prepared, or formed here by the same function, so the answers agree bit for
  // bit) and, from the fast point's gradient, the ρ that normalises the normal at the end
  // (affine_normal_rho), off the Newton steps' chain.
  InverseTranspose formed;
  const InverseTranspose* inverse = prepared_inverse;
  double rho = std::numeric_limits<double>::quiet_NaN();
  if (m.kind() == TransformKind::affine) {
    if (!inverse) {
      formed = inverse_transpose(m);
      inverse = &formed;
    }
    if (inverse->usable) rho = affine_normal_rho(inverse->n, part_gradient(general, found, p.hi));
  }
  double slope = 0;
  const auto newton_step = [&]() RAYFORM_INLINE_LAMBDA {
    // The reciprocal of the slope first: it does not wait for the residual's longer chain,
    // and the product's extra rounding is u of a step of a few ulps.
    slope = dot3(part_gradient(general, found, p.hi), v);
    const double reciprocal = 1 / slope;
    const double value = residual<Unnormalised>(general, found, p);
    const double delta = value * reciprocal;
    return std::isfinite(delta) ? delta : 0.0;  // a tangent line or the cone's apex: keep s
  };
  double delta = newton_step();
  // An Unnormalised p (object_point_pair's, under linear transforms) had its slope taken at
  // p_hi, which may be off by p_lo (10⁻⁷ of the object's size when the fast object ray
  // cancelled): when that moves the slope by more than 2^-26 of it, a second step from the
  // renormalised point, as for a large step. Otherwise δ's relative error from it is below
  // 2^-26, so the error left by a step below 2^-32·|s0| is below 2^-58·|s0|. The slope moves
  // by (J·p_lo)·v, J the gradient's linear part (part_gradient_linear): taken so, not as the
  // slope at p_hi + p_lo less the slope at p_hi (three additions and a subtraction fewer).
  const bool slope_off = Unnormalised && !(std::abs(dot3(part_gradient_linear(general, found, p.lo), v)) <=
                                           0x1p-26 * std::abs(slope));
  double correction = delta;  // s = s0 − correction, kept unevaluated
  // Along the line the part's function is a quadratic F(s), so after a step δ the error left
  // is about C·(δ/s0)²·|s0| with C = |s0·F''/(2F')| (for the sphere, the object-space distance
  // to the hit over 2·cos θ; 0 for faces and triangles). Unless δ exceeds 2^-32·|s0| that is
  // below 2^-55·|s0|, a quarter of t's ulp, for every C ≤ 512; otherwise a second step. (The
  // previous 2^-26 let 2–6 ulp errors through when the fast object ray had cancelled, a 10⁻³
  // object 10⁶ from the world origin: properties_reference.cpp's accurate property.)
  // Near tangency the two roots are m ± h with h small, and a fast s0 = m + αh between them
  // (0 < α < 1) has a nearly zero slope: Newton's first step overshoots to m + h(1 + α²)/(2α),
  // the second comes back toward m + h, and |δ₂/δ₁| = (1 − α²)/(2(1 + α²)). After both steps s
  // is h(1 − α)⁴/(4α(1 + α²)) from that root, nearer than s0's h(1 − α) only for α above about
  // 0.15, where |δ₂/δ₁| is below 0.478. So a second step against the first by more than 0.45
  // of it gives the fast answer (grazing-cylinder-7 of a GCC build's `rayform generate grazing
  // --cases 7000 --seed 5`: α near 0, a first step of 0.32, 10% of t, a second of −0.16, and t 3.6·10¹⁴ ulps off where
  // the fast t is 4.5·10⁷). From outside both roots the steps go the same way, and near a
  // root |δ₂| ≈ C·δ₁²/|s0| is far below 0.45·|δ₁|: neither is affected.
  if (std::abs(delta) > 0x1p-32 * std::abs(s0) || slope_off) {
    // The further steps nested, so that the common path keeps its one test (written as one
    // loop from the first step, the sphere's accurate rows were 2–12% slower: rayform bench).
    for (int step = 1; step < k_newton_steps; ++step) {
      const double first = delta;
      p = add_scaled(p, -delta, direction);
      if constexpr (Unnormalised) p = renormalised(p);
      delta = newton_step();
      if (delta * first < 0 && std::abs(delta) > 0.45 * std::abs(first)) return fast_answer(instance, ray);
      correction += delta;
      if (!(std::abs(delta) > 0x1p-32 * std::abs(s0))) break;
    }
    // Steps that moved the object point by more than 2^-10 of the larger of its distance along
    // the line (|s0|·|v|) and from the object's origin (|p|) left the fast root's basin (a fast
    // t is off by 10⁻⁵ of it at most where this mode promises anything): the fast answer. The
    // fuzz target's cone hit at its apex, an object direction of 10⁶⁹, had a slope of 4·10⁻²⁸¹
    // there and stepped t from 2^-230 to 2^818, with a NaN normal (a NaN correction fails the
    // test too). The |p| term is for a ray from the surface, whose fast s0 of about 10⁻¹⁶ is
    // mostly rounding: measured against |s0| alone, its steps to the exact root (8.4·10⁻¹⁶ to
    // 1.7·10⁻¹⁶, the point moving by 10⁻¹⁶ of the unit sphere) gave the fast answer, and the
    // surface family's accurate sphere went from a t p99 of 112 ulps to 2·10¹⁶ (docs/report.md).
    // Tested once, after the steps: tested in each step it cost the sphere's affine query
    // about 0.2 ns (rayform bench, 25.4 against 25.2 ns). A point that is not finite fails it
    // too (size, NaN-propagating, must be finite): object_point_pair's residual can overflow
    // (TwoProds of a 2^792 matrix entry by a 2^236 object direction, whose infinities cancel
    // to NaN), and a NaN lo makes slope_off, so it comes here with a NaN point, where it used
    // to reach the normal (fuzz/corpus/kernel/sphere-affine-overflowed-residual). A mesh's
    // triangle comes here too, though its gradient is constant: its linear part is q·lo with
    // q = 0 at run time, and 0·NaN is NaN (test_extreme's case counts the mesh). A face, whose
    // part_gradient_linear is the constant zero, is refused before, in face_hit_in_world.
    // Tested here, on the rare path, not where the pair is formed: there, on every
    // transformed hit, it took the sphere's affine query from 25.1 to 26.1 ns (rayform bench,
    // interleaved).
    const double speed = v.cwiseAbs().maxCoeff();
    const double size = std::max(p.hi.cwiseAbs().maxCoeff<Eigen::PropagateNaN>(), std::abs(s0) * speed);
    if (!(std::abs(correction) * speed <= 0x1p-10 * size && size < std::numeric_limits<double>::infinity())) {
      return fast_answer(instance, ray);
    }
  }
  double t = s0 - correction;
  if (shift.hi != 0) {
    const DoubleDouble sum = two_sum(shift.hi, s0);
    t = sum.hi + ((sum.lo + shift.lo) - correction);
  }
  if (!in_interval(ray, t)) return fast_answer(instance, ray);

  // The point moved by the last step in doubles: its error, about u·|p|, is what the normal
  // needs (the pairs were for the residual).
  Eigen::Vector3d object_point;
  for (int i = 0; i < 3; ++i) object_point[i] = (p.hi[i] - delta * v[i]) + p.lo[i];
  // The sphere's unit-normal test (below) in its refined_hit<false>, the identity's and the
  // translation's (and the far path's), before the gradient and its zero test, which a point
  // that passes it (nonzero) passes unchanged: the accurate sphere's identity and translation
  // rows 0.5–0.8 ns faster (rayform bench). Only there: in refined_hit<true> too, whose
  // queries (the linear kinds') keep the test's code, the affine row was 0.6–1.3 ns slower.
  constexpr bool sphere_first = std::is_same_v<Shape, Sphere> && !Unnormalised;
  if constexpr (sphere_first) {
    if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
      const double squared = dot3(object_point, object_point);
      if (std::abs(squared - 1) <= 0x1p-52) return Hit{t, at(ray, t), object_point, object_point};
    }
  }
  Eigen::Vector3d g = part_gradient(general, found, object_point);
  // The cone's apex, or a sphere or cylinder point that cancelled onto the centre or the axis
  // (an origin beyond about 2^53 object units, nonzero_normal): the kernel's normal.
  const bool zero = is_zero_vector(g);
  if (zero) g = found.hit.normal;
  if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
    if (found.kind == PartKind::face) return Hit{t, at(ray, t), g, object_point};  // ±e_axis: unit
    if (!sphere_first && found.kind == PartKind::sphere) {
      // The refined point of the unit sphere is its unit normal already when the computed
      // |p|² (within 3u of |p|²) is within 2u of 1: then ||p| − 1| ≤ 2.5u, as close as
      // n/|n| rounded comes, and the square root and division are saved. Since the early test
      // above, no query runs this one (the sphere's refined_hit<true> serves the linear kinds
      // alone, and no other shape has a sphere part), but the instantiations that compile it
      // do not know that: without it the other shapes' accurate queries compiled differently,
      // the cylinder's identity and translation rows 0.4–0.7 ns slower and the mesh's affine
      // row 2 ns (rayform bench, a4eaaf1), so it stays.
      const double squared = dot3(object_point, object_point);
      if (std::abs(squared - 1) <= 0x1p-52) return Hit{t, at(ray, t), object_point, object_point};
    }
  }
  if constexpr (std::is_same_v<Shape, Cylinder> || std::is_same_v<Shape, Cone>) {
    if (m.kind() != TransformKind::affine && found.kind != PartKind::face) {
      const double scale = m.kind() != TransformKind::similarity ? 1.0
                           : prepared_scale >= 0                    ? prepared_scale
                                                                    : side_scale(m);
      if (scale != 0) return Hit{t, at(ray, t), side_normal<Shape>(m, g, scale), object_point};
    }
  }
  if (m.kind() != TransformKind::affine) return Hit{t, at(ray, t), normal_to_world_inline(m, g), object_point};
  Eigen::Vector3d w;
  if (inverse->usable) {
    if (std::is_same_v<Shape, Sphere> && !zero) {
      // The sphere's w = N·2(p − δ·v) as N·2p − δ·N·2v: neither product waits for the step δ,
      // so one FMA rather than the point, the gradient and N·g follows it on the hit's chain
      // (the normal's, the longest). Taken so for the sphere alone: the cylinder's and the
      // cone's affine rows were slower with it (rayform bench).
      const Eigen::Vector3d at_point = inverse_transpose_times(
          inverse->n, {2 * (p.hi[0] + p.lo[0]), 2 * (p.hi[1] + p.lo[1]), 2 * (p.hi[2] + p.lo[2])});
      const Eigen::Vector3d along = inverse_transpose_times(inverse->n, {2 * v[0], 2 * v[1], 2 * v[2]});
      for (int i = 0; i < 3; ++i) w[i] = std::fma(-delta, along[i], at_point[i]);
    } else {
      w = inverse_transpose_times(inverse->n, g);
    }
    const double k = reciprocal_length_near(w, rho, rho * rho);
    if (!std::isnan(k)) return Hit{t, at(ray, t), {w[0] * k, w[1] * k, w[2] * k}, object_point};
  } else {
    // Columns not orthogonal (a shear): n ∝ A⁻ᵀ·g, solved with the kernel's Xᵀ and refined
    // against Aᵀ, summed component by component (Eigen's n.hi + n.lo was materialised by an
    // out-of-line call).
    const Vector3Pair n = solve_refined(m.world_from_object().transpose(), m.object_from_world().transpose(),
                                        {g, Eigen::Vector3d::Zero()});
    w = {n.hi.x() + n.lo.x(), n.hi.y() + n.lo.y(), n.hi.z() + n.lo.z()};
  }
  // An overflowed w (a huge g under a huge A⁻ᵀ) falls back to g's product, rescaled.
  return Hit{t, at(ray, t), detail::unit_world_normal(m, w, g), object_point};
}

/// The accurate mode for an object-space origin farther than k_recentring_distance (or NaN):
/// the object ray as pairs, refined against M, recentred to its closest approach to the
/// object's centre (as Mitsuba 3 does for spheres), decided there by the fast kernel, then
/// refined_hit. A recentring step s = −o·v/(v·v), rounded, leaves about u of the origin's
/// component along v, so from |o| beyond about 2^10/u one step still leaves the origin beyond
/// k_recentring_distance: the steps repeat while the last moved the origin by more than that
/// (from the fuzz target's 4e38: four, the last moving it by 3e-11; about 20 from 1e308, so
/// at most 24), their sum kept as a pair. The hit point's pair is renormalised: it cancels
/// from the origin's size to the object's, and the Newton step takes its slope at hi alone (a
/// point whose hi had cancelled to the cone's axis, lo 4e5 off it, gave a step of 5e254).
/// Out of line: the benign rays never come here.
template <class Shape>
[[gnu::noinline]] std::optional<Hit> intersect_accurate_far(const Instance<Shape>& instance, const Ray& ray) {
  const ObjectRayPair r = object_ray_pair(instance.world_from_object, ray);
  // A pair that is not finite (solve_refined's residual overflowed, as object_point_pair's
  // does under entries near 2^792 against an object direction near 2^236) would decide a NaN
  // ray, a miss where the fast kernel hits: the fast answer instead.
  if (!(r.origin.hi.allFinite() && r.direction.hi.allFinite())) return fast_answer(instance, ray);
  const Eigen::Vector3d& v = r.direction.hi;
  const double squared_length = v.dot(v), length = v.norm();
  Vector3Pair origin = r.origin;
  DoubleDouble shift{0, 0};
  for (int i = 0; i < 24; ++i) {
    const double step = -origin.hi.dot(v) / squared_length;
    if (!std::isfinite(step) || step == 0) break;
    origin = renormalised(add_scaled(origin, step, r.direction));
    const DoubleDouble sum = two_sum(shift.hi, step);
    shift = {sum.hi, shift.lo + sum.lo};
    if (!(std::abs(step) * length > k_recentring_distance)) break;  // moved less than 1024 units
  }
  const Ray local{origin.hi, v, ray.t_min - shift.hi, ray.t_max - shift.hi};
  const std::optional<PartHit> found = part_hit(instance.shape, local);
  if (!found) return std::nullopt;
  // A point beyond the doubles (a plane crossed at t = 2^990 along an object direction of
  // 2^141: hi ±∞, lo NaN) would reach the object point as NaN, where fast's overflows to ±∞
  // (fuzz/corpus/kernel/plane-far-overflowed-point): the fast answer.
  const Vector3Pair p = renormalised(add_scaled(origin, found->hit.t, r.direction));
  if (!p.hi.allFinite()) return fast_answer(instance, ray);
  return refined_hit<false>(instance, ray, *found, p, r.direction, shift);
}

/// The object point A⁻¹·((o − c) + t·d) of the world ray's point at t, as pairs. Identity and
/// translation: o − c exactly (TwoSum), then t·d added by add_scaled (about u² of the terms'
/// size). Otherwise one step of residual refinement from the exact point y₀ = õ + t·ṽ of the
/// fast kernel's `object_ray` (õ, ṽ), taken as the pair fl(õ + fl(t·ṽ)) + (its two rounding
/// errors, by TwoProd and TwoSum):
/// r = (o − c) + t·d − A·y₀ = r_o + t·r_d with r_o = (o − c) − A·õ and r_d = d − A·ṽ, each
/// by Dot2 (o_i − c_i first, an exact TwoSum, so a far translation costs nothing; each A_ij·õ_j
/// and A_ij·ṽ_j by TwoProd; the hi parts summed pairwise by TwoSum, every error gathered; the
/// last sum, where the terms cancel, rounded: sum_of_squares_minus_one), then r_i by one FMA
/// and y = y₀ + X·r. r_o and r_d do not wait for t, so after the fast root only that FMA and
/// X·r stand on the hit's chain, where the sum over t·d_i and A·y₀ stood before 2026-12-23
/// (measured in docs/performance.md). r is within about 2u·(|r_o| + t·|r_d|) +
/// 3u²·(|o − c| + t·|d| + |A|·(|õ| + t·|ṽ|)) of the exact residual: the single sum's form,
/// but for |A|·(|õ| + t·|ṽ|) in place of |A|·|y₀|. That term is at most κ·(|o − c| + t·|d|),
/// so after X it leaves about κ²·u²·(|õ| + t·|ṽ|): below 2^-55 object units on this path
/// (κ ≤ k_refined_ray_condition, |õ| ≤ k_recentring_distance), 2^-82 on the benign rays
/// (κ ≤ 100). As in
/// solve_refined, y − A⁻¹w = (I − X·A)(A⁻¹w − y₀): y is off by about κ·u times y₀'s error,
/// which is the fast object ray's, about u·(‖X‖·‖o‖ + ‖x_c‖) + κ·u·|t·ṽ| (large against the
/// object when both the origin and the object are far from the world's origin: 10⁻⁷ of a 10⁻³
/// object 10⁶ away), so y is within about u² of that scale. One sum instead of forming the
/// world point as a pair and then solving (measured in `rayform bench`, see
/// docs/performance.md). Under linear transforms the pair is (y₀, X·r plus y₀'s rounding
/// errors), not renormalised: the part's residual takes lo² into account
/// (sum_of_squares_minus_one) and the first slope is taken at y₀, within |lo| of y, so the
/// Newton step does not wait for a TwoSum (rayform bench: see the CHANGELOG).
RAYFORM_INLINE Vector3Pair object_point_pair(const Transform& m, const Ray& ray, double t, const Ray& object_ray) {
  if (m.kind() == TransformKind::identity) return add_scaled(ray.origin, t, ray.direction);
  const Eigen::Matrix4d& f = m.world_from_object();
  if (m.kind() == TransformKind::translation) {
    const Vector3Pair offset = two_sum(ray.origin, Eigen::Vector3d(-f(0, 3), -f(1, 3), -f(2, 3)));
    return add_scaled(offset, t, ray.direction);
  }
  // r = r_o + t·r_d: neither part waits for t.
  const Eigen::Vector3d& o = object_ray.origin;
  const Eigen::Vector3d& v = object_ray.direction;
  Eigen::Vector3d residual;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble offset = two_sum(ray.origin[i], -f(i, 3));
    const DoubleDouble p0 = two_product(-f(i, 0), o[0]), p1 = two_product(-f(i, 1), o[1]),
                       p2 = two_product(-f(i, 2), o[2]);
    const DoubleDouble near = two_sum(p0.hi, p1.hi), image = two_sum(near.hi, p2.hi);
    const double at_origin =
        (offset.hi + image.hi) + ((offset.lo + near.lo) + ((p0.lo + p1.lo) + (p2.lo + image.lo)));
    const DoubleDouble q0 = two_product(-f(i, 0), v[0]), q1 = two_product(-f(i, 1), v[1]),
                       q2 = two_product(-f(i, 2), v[2]);
    const DoubleDouble turn = two_sum(q0.hi, q1.hi), along = two_sum(turn.hi, q2.hi);
    const double per_t = (ray.direction[i] + along.hi) + ((turn.lo + along.lo) + ((q0.lo + q1.lo) + q2.lo));
    residual[i] = std::fma(t, per_t, at_origin);
  }
  // y₀ = õ + t·ṽ as a pair (TwoProd, TwoSum): r is against the exact point, not its rounding.
  Eigen::Vector3d y0, y0_lo;
  for (int i = 0; i < 3; ++i) {
    const DoubleDouble step = two_product(t, v[i]);
    const DoubleDouble sum = two_sum(o[i], step.hi);
    y0[i] = sum.hi;
    y0_lo[i] = sum.lo + step.lo;
  }
  const Eigen::Matrix4d& x = m.object_from_world();
  Eigen::Vector3d correction;
  for (int i = 0; i < 3; ++i) {
    correction[i] = ((x(i, 0) * residual[0] + x(i, 1) * residual[1]) + x(i, 2) * residual[2]) + y0_lo[i];
  }
  // Not renormalised, though the correction, y₀'s error, is not small when the fast object ray
  // cancelled (a world origin 10⁶ from a 10⁻³ object: 10⁻⁷ of the object's size): refined_hit's
  // residual keeps the lo² terms, and where lo moves the slope taken at y₀ by more than 2^-26
  // of it, refined_hit steps again from the renormalised point.
  return {y0, correction};
}

/// Whether every part of a shape is a face (the plane, the disk and the box).
template <class Shape>
inline constexpr bool k_faces_only =
    std::is_same_v<Shape, Plane> || std::is_same_v<Shape, Disk> || std::is_same_v<Shape, Box>;
/// Whether a shape's faces lie off its centre (all but the plane's and the disk's z = 0).
template <class Shape>
inline constexpr bool k_offset_faces = !std::is_same_v<Shape, Plane> && !std::is_same_v<Shape, Disk>;

/// A face or cap side·p_axis = height under an identity or translation transform: the exact
/// object ray is (o − c, v), so the exact t is N/v_axis with N = (c_axis + side·height) − o_axis,
/// a sum of three doubles (side = ±1). N as hi + lo by two TwoSums (the second lo part's
/// rounding is u² of N; the plane's and the disk's height 0 needs only the first). The fast
/// kernel's t is already t₀ = fl(N_hi/v_axis): it divides fl(side·height − o'_axis) by v_axis,
/// and o'_axis = fl(o_axis + (−c_axis)) = −fl(c_axis − o_axis), the inverse's translation being
/// −c exactly for these kinds (Transform's invariant), so its numerator is N_hi. The division's
/// remainder N_hi − t₀·v_axis is then exact by one FMA, and t = t₀ + (remainder + N_lo)·(1/v_axis),
/// whose correction (at most about an ulp of t₀) carries a relative error of 3u: t is rounded
/// once from within u² of the exact t, faithful, and correctly rounded but for near-ties. No
/// Newton step, no pairs for the point. Should t leave (t_min, t_max), the fast answer.
template <class Shape>
RAYFORM_INLINE std::optional<Hit> face_hit_by_division(const Instance<Shape>& instance, const Ray& ray,
                                                       const PartHit& found) {
  const Transform& m = instance.world_from_object;
  const int axis = found.axis;
  const double v = ray.direction[axis];
  const double c = m.kind() == TransformKind::translation ? m.world_from_object()(axis, 3) : 0.0;  // M's translation
  const DoubleDouble shifted = two_sum(c, -ray.origin[axis]);
  const DoubleDouble numerator =
      k_offset_faces<Shape> ? two_sum(shifted.hi, found.side * found.height) : DoubleDouble{shifted.hi, 0.0};
  // t₀ from the fast kernel rather than a second division (rayform bench, interleaved: the
  // plane's translation query 6.5–6.6 → 6.3–6.4 ns).
  const double t0 = found.hit.t;
  const double remainder = std::fma(-t0, v, numerator.hi);
  // The reciprocal rather than a division by v: it does not wait for t₀, so the hit's chain
  // ends in a product (one rounding more on a correction of an ulp; rayform bench, pinned:
  // the plane's translation row 1.92–1.96× → 1.80–1.84× fast).
  const double t = t0 + (remainder + (numerator.lo + shifted.lo)) * (1 / v);
  if (!in_interval(ray, t)) return fast_answer(instance, ray);
  const Eigen::Matrix4d& f = m.world_from_object();
  Eigen::Vector3d object_point;
  for (int i = 0; i < 3; ++i) {
    const double offset = m.kind() == TransformKind::translation ? ray.origin[i] - f(i, 3) : ray.origin[i];
    object_point[i] = std::fma(t, ray.direction[i], offset);
  }
  object_point[axis] = found.side * found.height;  // on the face, exactly
  return Hit{t, at(ray, t), found.hit.normal, object_point};
}

/// The world-space plane of the faces p_axis = ±h of object space under a linear transform
/// M = (A, c), for one axis. With (axis, j, k) a cyclic order, n = a_j × a_k, the cross
/// product of two columns of A, is exactly the direction of row `axis` of A⁻¹ (which is
/// n/det A, as n·a_axis = det A), so the face side·p_axis = height is the world plane
/// n·(x − c) = side·height·det A:
/// - n as pairs, each component a difference of two products by two TwoProds and a TwoSum,
///   the errors gathered in lo: within about u² of the products' size;
/// - det A = n·a_axis, by Dot2 (Ogita, Rump & Oishi 2005: the products by TwoProd, their hi
///   parts summed by TwoSum, the errors and the lo parts' first-order terms gathered) and
///   renormalised, for faces off the centre (`Offset`, the box's and the caps); for the plane
///   and the disk only its sign is used, and it is taken in doubles (A is far from singular);
/// - `outward`, the unit normal of the face p_axis = +h in world space, sign(det A)·n/|n|
///   (the exact normal's direction to a few u; the face −h takes its negation).
struct FacePlane {
  DoubleDouble n[3];
  DoubleDouble det;
  Eigen::Vector3d outward = Eigen::Vector3d::Zero();
};
template <int Axis, bool Offset>
RAYFORM_INLINE FacePlane face_plane(const Transform& m) {
  const Eigen::Matrix4d& f = m.world_from_object();
  constexpr int j = (Axis + 1) % 3, k = (Axis + 2) % 3;
  const auto cross = [&f](int r, int s) RAYFORM_INLINE_LAMBDA {  // (a_j × a_k)_i, i = s + 1 mod 3
    const DoubleDouble plus = two_product(f(r, j), f(s, k)), minus = two_product(-f(s, j), f(r, k));
    const DoubleDouble sum = two_sum(plus.hi, minus.hi);
    return DoubleDouble{sum.hi, sum.lo + (plus.lo + minus.lo)};
  };
  FacePlane plane;
  plane.n[0] = cross(1, 2);
  plane.n[1] = cross(2, 0);
  plane.n[2] = cross(0, 1);
  if constexpr (Offset) {
    double sum = 0, error = 0;
    for (int i = 0; i < 3; ++i) {
      const DoubleDouble product = two_product(plane.n[i].hi, f(i, Axis));
      const DoubleDouble partial = two_sum(sum, product.hi);
      sum = partial.hi;
      error += (partial.lo + product.lo) + plane.n[i].lo * f(i, Axis);
    }
    plane.det = two_sum(sum, error);
  } else {
    plane.det = {(plane.n[0].hi * f(0, Axis) + plane.n[1].hi * f(1, Axis)) + plane.n[2].hi * f(2, Axis), 0.0};
  }
  const double sign = plane.det.hi < 0 ? -1.0 : 1.0;
  plane.outward = unit_vector({sign * (plane.n[0].hi + plane.n[0].lo), sign * (plane.n[1].hi + plane.n[1].lo),
                               sign * (plane.n[2].hi + plane.n[2].lo)});
  return plane;
}

/// The axes whose faces a shape has (its face planes, in this order): the box's three, the
/// z = 0 of the plane and the disk, the caps z = ±1 of the cylinder and the base of the cone;
/// none for the sphere and the mesh (whose triangles take the object-space path).
template <class Shape>
inline constexpr int k_face_axes =
    std::is_same_v<Shape, Box> ? 3 : std::is_same_v<Shape, Sphere> || std::is_same_v<Shape, Mesh> ? 0 : 1;

/// The face planes of an instance's shape under its transform (unused under identity and
/// translation, whose faces take face_hit_by_division): index `axis` for the box, 0 (axis 2)
/// for the others.
template <class Shape>
using FacePlanes = std::array<FacePlane, k_face_axes<Shape>>;
template <class Shape>
FacePlanes<Shape> face_planes(const Transform& m) {
  FacePlanes<Shape> planes{};
  if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) return planes;
  if constexpr (k_face_axes<Shape> == 3) {
    planes = {face_plane<0, true>(m), face_plane<1, true>(m), face_plane<2, true>(m)};
  } else if constexpr (k_face_axes<Shape> == 1) {
    planes = {face_plane<2, k_offset_faces<Shape>>(m)};
  }
  return planes;
}

/// A face or cap side·p_axis = height (side = ±1, height 0 or 1; the plane and the disk are
/// axis 2, height 0) of M = (A, c) crossed in world space: its plane n·(x − c) =
/// side·height·det A (face_plane) gives t* = N/D with N = n·(c − o) + side·height·det A and
/// D = n·d, and needs no inverse, and no object ray, at all:
/// - c − o exactly as pairs, by TwoSum;
/// - N and D by Dot2 over the pairs, neither renormalised (side·height·det A is ±det A or 0,
///   exact);
/// - from t₀, the fast kernel's t, the remainder N_hi − t₀·D_hi by one FMA (exact when t₀ is
///   the nearest double to N_hi/D_hi, else rounded, by u of (t* − t₀)·D), and
///   t = t₀ + ((remainder + N_lo) − t₀·D_lo)·(1/D), D = fl(D_hi + D_lo): the correction's own
///   error is about 2u of its size, 2^-82 of t while it stays within 2^-30·|t₀|. (Divided by
///   D_hi, it also carried D_lo/D_hi, which is u/cos θ where n·d cancels: 2^-25 for a ray at
///   cos θ ≈ 10⁻⁹ to the face.) Reusing t₀ saves the division for it (rayform bench: see
///   docs/performance.md). Should the correction exceed that (a fast t that lost digits, as
///   for a 10⁻³ object 10⁶ from the world origin), t₀ = (N_hi + N_lo)/D instead.
/// An error δn in n moves t by δn·(c + side·height·a_axis − p)/D (p the hit point): the
/// point's distance from the face's centre, not the ray's length, over |d|·cos θ. So t's
/// relative error is about u²/cos θ, whatever κ(A) and however far the origin: faithful, and
/// correctly rounded but for near-ties. The outward normal is side·outward. Empty when N or D
/// leaves [2^-900, 2^900], so that no product or lo part underflows or overflows (objects
/// beyond about 10^±90 in size, an origin in the face's plane, a parallel ray): the caller then
/// refines in object space. Measured in docs/performance.md (the cross product prepared once,
/// against forming it on every hit).
struct WorldFaceCrossing {
  double t = 0;
  Eigen::Vector3d normal;
};
template <bool Offset>
RAYFORM_INLINE std::optional<WorldFaceCrossing> world_face_crossing(const FacePlane& plane, const Transform& m,
                                                                    const Ray& ray, double side, double height,
                                                                    double t0) {
  const Eigen::Matrix4d& f = m.world_from_object();
  const DoubleDouble nx = plane.n[0], ny = plane.n[1], nz = plane.n[2];
  // n·y for a pair y = (y_hi, y_lo), by Dot2, not renormalised. Scalars and pairs passed by
  // value: a Vector3Pair here went through the stack, stored in pieces and reloaded whole (no
  // store forwarding).
  const auto dot2 = [nx, ny, nz](DoubleDouble yx, DoubleDouble yy, DoubleDouble yz) RAYFORM_INLINE_LAMBDA {
    const DoubleDouble p0 = two_product(nx.hi, yx.hi), p1 = two_product(ny.hi, yy.hi), p2 = two_product(nz.hi, yz.hi);
    const DoubleDouble first = two_sum(p0.hi, p1.hi), sum = two_sum(first.hi, p2.hi);
    const double lo = ((first.lo + sum.lo) + ((p0.lo + p1.lo) + p2.lo)) +
                      ((nx.hi * yx.lo + nx.lo * yx.hi) + (ny.hi * yy.lo + ny.lo * yy.hi) + (nz.hi * yz.lo + nz.lo * yz.hi));
    return DoubleDouble{sum.hi, lo};
  };
  DoubleDouble numerator = dot2(two_sum(f(0, 3), -ray.origin.x()), two_sum(f(1, 3), -ray.origin.y()),
                                two_sum(f(2, 3), -ray.origin.z()));
  if constexpr (Offset) {
    const double offset = side * height;  // ±1: the products below are exact
    const DoubleDouble sum = two_sum(numerator.hi, offset * plane.det.hi);
    numerator = {sum.hi, numerator.lo + (sum.lo + offset * plane.det.lo)};
  }
  const DoubleDouble denominator = dot2({ray.direction.x(), 0.0}, {ray.direction.y(), 0.0}, {ray.direction.z(), 0.0});
  const auto in_range = [](double x) RAYFORM_INLINE_LAMBDA {
    return std::abs(x) >= 0x1p-900 && std::abs(x) <= 0x1p900;
  };
  // D rounded from its pair, not D_hi: where n·d cancels (a ray at cos θ ≈ 10⁻⁹ to the face)
  // D_lo holds the terms' roundings, about u·|n|·|d|, up to 2^-25 of D_hi, and a step divided
  // by D_hi alone (or a t₀ = N/D_hi) took that relative error into t: 3 ulps on a flat
  // family's plane (fuzz/corpus/suites/flat-plane-grazing-denominator).
  const double d = denominator.hi + denominator.lo;
  if (!in_range(numerator.hi + numerator.lo) || !in_range(d)) return std::nullopt;
  const double reciprocal = 1 / d;
  const auto correction = [&](double start) RAYFORM_INLINE_LAMBDA {
    const double remainder = std::fma(-start, denominator.hi, numerator.hi);
    return ((remainder + numerator.lo) - start * denominator.lo) * reciprocal;
  };
  double step = correction(t0);
  if (!(std::abs(step) <= 0x1p-30 * std::abs(t0))) {
    t0 = (numerator.hi + numerator.lo) / d;
    step = correction(t0);
  }
  WorldFaceCrossing crossing;
  crossing.t = t0 + step;
  crossing.normal = side * plane.outward;
  return crossing;
}

/// The unit sphere under M = (A, c) with A orthogonal times a uniform scale (rigid and
/// similarity transforms) as a world-space quadric, so that its hits need no object point and
/// no inverse. The sphere is |A⁻¹w|² = 1 for w = x − c, i.e. wᵀG⁻¹w = 1 with G = A·Aᵀ. With
/// r = G₀₀ and E = G/r − I (about u: A's rows are orthogonal and equally long up to their
/// roundings), G⁻¹ = (I + E)⁻¹/r = (I + H)/r with H = −E + O(|E|²), so the surface is
/// F(w) = |w|² + wᵀHw − r = 0, ∇F = 2(I + H)·w. Along a line F is r times the object-space
/// function |y|² − 1 in exact arithmetic, so Newton's steps are the object-space ones and
/// refined_hit's thresholds hold as they are. Formed from A alone:
/// - G's entries by Dot2 (TwoProd, TwoSum), pairs within about u² of them; r = G₀₀ as a pair;
/// - E_ij = (G_ij − r·δ_ij)/r_hi in doubles: about u in size, so their errors are about u²;
/// - H = −E: the dropped wᵀE²w is below 2^-76 of |w|² under the check |E_ij| ≤ 2^-40, and
///   about 40u² (2^-101) for an E of a few u, far below the u of |w|² that t needs
///   (world_sphere_hit).
/// - ρ ≈ 1/√r_hi with its low 27 bits cleared, so that ρ² (26 significant bits squared) is a
///   double exactly: world_sphere_hit normalises the normal with it (unit_normal_near).
/// `usable` is false where that check fails (it should not for these kinds, which
/// `from_matrix` grants only within 16u of orthogonality) or r is outside [2^-900, 2^900], so
/// that no square of a point within 1024 radii, nor its TwoProd's error, overflows or
/// underflows; the object-space path then decides.
struct WorldSphere {
  DoubleDouble r;
  double h00 = 0, h11 = 0, h22 = 0, h01 = 0, h02 = 0, h12 = 0;
  double rho = 0, rho_squared = 0;
  bool usable = false;
};

inline WorldSphere world_sphere(const Transform& m) {
  WorldSphere s;
  if (m.kind() != TransformKind::rigid && m.kind() != TransformKind::similarity) return s;
  const Eigen::Matrix4d& f = m.world_from_object();
  const auto gram = [&f](int i, int j) {  // (A·Aᵀ)_ij = Σ_k a_ik·a_jk by Dot2
    const DoubleDouble p0 = two_product(f(i, 0), f(j, 0)), p1 = two_product(f(i, 1), f(j, 1)),
                       p2 = two_product(f(i, 2), f(j, 2));
    const DoubleDouble first = two_sum(p0.hi, p1.hi), sum = two_sum(first.hi, p2.hi);
    return two_sum(sum.hi, (first.lo + sum.lo) + ((p0.lo + p1.lo) + p2.lo));
  };
  s.r = gram(0, 0);
  if (!(s.r.hi >= 0x1p-900 && s.r.hi <= 0x1p900)) return s;
  const auto diagonal = [&](int i) {  // (G_ii − r)/r_hi
    const DoubleDouble g = gram(i, i);
    const DoubleDouble d = two_sum(g.hi, -s.r.hi);
    return (d.hi + (d.lo + (g.lo - s.r.lo))) / s.r.hi;
  };
  const auto off = [&](int i, int j) {
    const DoubleDouble g = gram(i, j);
    return (g.hi + g.lo) / s.r.hi;
  };
  Eigen::Matrix3d e;
  e(0, 0) = 0;
  e(1, 1) = diagonal(1);
  e(2, 2) = diagonal(2);
  e(0, 1) = e(1, 0) = off(0, 1);
  e(0, 2) = e(2, 0) = off(0, 2);
  e(1, 2) = e(2, 1) = off(1, 2);
  if (!(e.cwiseAbs().maxCoeff() <= 0x1p-40)) return s;
  const Eigen::Matrix3d h = -e;
  s.h00 = h(0, 0);
  s.h11 = h(1, 1);
  s.h22 = h(2, 2);
  s.h01 = h(0, 1);
  s.h02 = h(0, 2);
  s.h12 = h(1, 2);
  s.rho = short_mantissa(1 / std::sqrt(s.r.hi));
  s.rho_squared = s.rho * s.rho;
  s.usable = true;
  return s;
}

/// A fast hit `found` on a sphere under a rigid or similarity transform, refined on the
/// world-space quadric of `sphere` (world_sphere): w = (o − c) + t₀·d as a pair (o − c
/// exactly, by TwoSum; t₀·d by TwoProd), F(w) = |w|² − r by Dot2 (the squares by TwoProd,
/// their hi parts and −r summed pairwise by TwoSum, the errors gathered), plus wᵀHw in
/// doubles (H is about u, so its rounding is about u² of |w|²), and Newton's steps along d
/// exactly as refined_hit takes them, with its thresholds. w is not renormalised: its lo part
/// is within about u·(|o − c| + |t₀·d|), at most about 2^11·u of the radius within
/// k_recentring_distance, so the dropped lo² is below 2^-80 of |w|², where t needs about u. The normal is ∇F = 2(I + H)·w at the refined point,
/// normalised (the exact world gradient to about u², whatever the signs of A's scale); the
/// object point is A⁻¹·w by the kernel's inverse. The error of that inverse reaches neither t
/// nor the normal. Against the object-space path (object_point_pair, then refined_hit) this
/// drops the residual against A and the inverse transpose of the normal (rayform bench: see
/// docs/performance.md).
template <class Shape>
RAYFORM_INLINE std::optional<Hit> world_sphere_hit(const Instance<Shape>& instance, const WorldSphere& sphere,
                                                   const Ray& ray, const PartHit& found) {
  const Transform& m = instance.world_from_object;
  const Eigen::Matrix4d& f = m.world_from_object();
  const Eigen::Vector3d& d = ray.direction;
  const double s0 = found.hit.t;
  Vector3Pair w = add_scaled(two_sum(ray.origin, Eigen::Vector3d(-f(0, 3), -f(1, 3), -f(2, 3))), s0, d);
  const auto h_times = [&sphere](const Eigen::Vector3d& x) RAYFORM_INLINE_LAMBDA {
    return Eigen::Vector3d(sphere.h00 * x[0] + sphere.h01 * x[1] + sphere.h02 * x[2],
                           sphere.h01 * x[0] + sphere.h11 * x[1] + sphere.h12 * x[2],
                           sphere.h02 * x[0] + sphere.h12 * x[1] + sphere.h22 * x[2]);
  };
  const auto newton_step = [&]() RAYFORM_INLINE_LAMBDA {
    const Eigen::Vector3d hw = h_times(w.hi);
    const Eigen::Vector3d g(w.hi[0] + hw[0], w.hi[1] + hw[1], w.hi[2] + hw[2]);
    const double reciprocal = 1 / (2 * dot3(g, d));
    // The squares' hi parts and −r summed pairwise by TwoSum (two deep, not three), every
    // error and the first-order terms in w.lo gathered.
    const DoubleDouble xx = two_product(w.hi[0], w.hi[0]), yy = two_product(w.hi[1], w.hi[1]),
                       zz = two_product(w.hi[2], w.hi[2]);
    // The last sum rounded, not split (sum_of_squares_minus_one).
    const DoubleDouble first = two_sum(xx.hi, yy.hi), rest = two_sum(zz.hi, -sphere.r.hi);
    const double sum = first.hi + rest.hi;
    const double error = ((first.lo + rest.lo) + ((xx.lo + yy.lo) + (zz.lo - sphere.r.lo))) +
                         (2 * ((w.hi[0] * w.lo[0] + w.hi[1] * w.lo[1]) + w.hi[2] * w.lo[2]) + dot3(w.hi, hw));
    const double delta = (sum + error) * reciprocal;
    return std::isfinite(delta) ? delta : 0.0;  // a tangent line: keep s
  };
  double delta = newton_step();
  double correction = delta;
  if (std::abs(delta) > 0x1p-32 * std::abs(s0)) {  // refined_hit's further steps and their test
    for (int step = 1; step < k_newton_steps; ++step) {
      const double first = delta;
      w = add_scaled(w, -delta, d);
      delta = newton_step();
      if (delta * first < 0 && std::abs(delta) > 0.45 * std::abs(first)) return fast_answer(instance, ray);
      correction += delta;
      if (!(std::abs(delta) > 0x1p-32 * std::abs(s0))) break;
    }
  }
  const double t = s0 - correction;
  if (!in_interval(ray, t)) return fast_answer(instance, ray);
  // The object point A⁻¹·(w − δ·d) by the kernel's inverse X, as X·w − δ·(X·d): neither
  // product waits for the step δ, so one FMA follows it (the normal's form, below).
  const Eigen::Matrix4d& x = m.object_from_world();
  const Eigen::Vector3d w_sum(w.hi[0] + w.lo[0], w.hi[1] + w.lo[1], w.hi[2] + w.lo[2]);
  const auto x_row = [&x](int i, const Eigen::Vector3d& y) RAYFORM_INLINE_LAMBDA {
    return (x(i, 0) * y[0] + x(i, 1) * y[1]) + x(i, 2) * y[2];
  };
  Eigen::Vector3d object_point;
  for (int i = 0; i < 3; ++i) object_point[i] = std::fma(-delta, x_row(i, d), x_row(i, w_sum));
  // ∇F/2 at the refined point: |·|² = r + wᵀHw to first order there (F = 0 up to its
  // roundings, and |H_ij| ≤ 2^-40), so unit_normal_near's |e| is about 2^-26 (ρ's) or less.
  // Formed as (I + H)·(w_hi + w_lo) − δ·(I + H)·d, whose products do not wait for δ: one FMA
  // after the step, rather than the point and H's product (the normal's chain is the hit's
  // longest).
  const Eigen::Vector3d h_at_w = h_times(w_sum), h_d = h_times(d);
  Eigen::Vector3d gradient;
  for (int i = 0; i < 3; ++i) gradient[i] = std::fma(-delta, d[i] + h_d[i], w_sum[i] + h_at_w[i]);
  const Eigen::Vector3d normal = unit_normal_near(gradient, sphere.rho, sphere.rho_squared);
  return Hit{t, at(ray, t), normal, object_point};
}

/// Whether κ∞ of M's linear part, with the kernel's inverse, exceeds k_refined_ray_condition
/// (asked of affine transforms only: the other kinds have κ = 1 to within rounding).
inline bool ill_conditioned(const Transform& m) {
  const Eigen::Matrix4d &f = m.world_from_object(), &x = m.object_from_world();
  double a = 0, b = 0;
  for (int i = 0; i < 3; ++i) {
    a = std::max(a, std::abs(f(i, 0)) + std::abs(f(i, 1)) + std::abs(f(i, 2)));
    b = std::max(b, std::abs(x(i, 0)) + std::abs(x(i, 1)) + std::abs(x(i, 2)));
  }
  return !(a * b <= k_refined_ray_condition);
}

/// The face planes of an unprepared instance: each formed on a face hit, in face_hit_in_world.
struct UnpreparedFaces {};

/// A fast hit `found` on a face or cap of the object ray `r`, under a linear transform: t from
/// the hit face's world-space plane (world_face_crossing), read from the instance's prepared
/// `faces` or, for UnpreparedFaces, formed here by the same function (so the answers agree bit
/// for bit), and the object point on `r` at that t, on the face exactly; or, where that
/// declines, refined_hit. Out of line: inline, the larger intersect_accurate made the plane's
/// identity query slower (12.6 → 15.0 ns, rayform bench, interleaved), and inline in the
/// query's copy for each kind (accurate_query_call), the plane's rigid query went from 1.86×
/// fast to 2.01–2.15×, the disk's from 1.77–1.80× to 1.94–1.95× (two alternating runs).
template <class Shape, class Faces>
[[gnu::noinline]] std::optional<Hit> face_hit_in_world(const Instance<Shape>& instance, const Faces& faces,
                                                       const Ray& ray, const Ray& r, const PartHit& found) {
  const Transform& m = instance.world_from_object;
  // The axis and whether the face is off the centre as constants: with the axis read at run
  // time the plane's rigid query took 43.0 ns against 36.5 (rayform bench, interleaved).
  const auto cross = [&](auto axis) RAYFORM_INLINE_LAMBDA {
    constexpr int Axis = decltype(axis)::value;
    constexpr bool offset = k_offset_faces<Shape>;
    if constexpr (std::is_same_v<Faces, UnpreparedFaces>) {
      return world_face_crossing<offset>(face_plane<Axis, offset>(m), m, ray, found.side, found.height, found.hit.t);
    } else {
      return world_face_crossing<offset>(faces[k_face_axes<Shape> == 3 ? Axis : 0], m, ray, found.side, found.height,
                                         found.hit.t);
    }
  };
  const auto crossing = [&]() RAYFORM_INLINE_LAMBDA -> std::optional<WorldFaceCrossing> {
    if constexpr (k_face_axes<Shape> == 3) {
      switch (found.axis) {
        case 0: return cross(std::integral_constant<int, 0>{});
        case 1: return cross(std::integral_constant<int, 1>{});
        default: return cross(std::integral_constant<int, 2>{});
      }
    } else if constexpr (k_face_axes<Shape> == 1) {
      return cross(std::integral_constant<int, 2>{});
    } else {
      return std::nullopt;  // no faces: the sphere and the mesh never come here
    }
  }();
  if (!crossing) {
    // A face's residual is linear, so its step has no slope to be off (slope_off) and a NaN
    // point, from a residual in object_point_pair that overflowed, would take the step as zero
    // and reach the object point (fuzz/corpus/kernel/sphere-affine-overflowed-residual): the
    // fast answer instead. Tested here, on the faces' rare path, not in refined_hit.
    const Vector3Pair p = object_point_pair(m, ray, found.hit.t, r);
    if (!p.lo.allFinite()) return fast_answer(instance, ray);
    return refined_hit<true>(instance, ray, found, p, {r.direction, Eigen::Vector3d::Zero()}, {0, 0});
  }
  if (!in_interval(ray, crossing->t)) return fast_answer(instance, ray);
  Eigen::Vector3d object_point = at(r, crossing->t);
  object_point[found.axis] = found.side * found.height;
  return Hit{crossing->t, at(ray, crossing->t), crossing->normal, object_point};
}

/// What prepare_accurate forms once per instance: its shape's face planes (face_planes), for
/// the sphere its world-space quadric (world_sphere; an empty struct for other shapes), the
/// inverse transpose of an affine A with orthogonal columns (inverse_transpose), a
/// similarity's 1/s for the side normals (side_scale) and whether A is ill-conditioned
/// (ill_conditioned).
struct NoWorldSphere {};
template <class Shape>
struct PreparedParts {
  FacePlanes<Shape> faces;
  std::conditional_t<std::is_same_v<Shape, Sphere>, WorldSphere, NoWorldSphere> sphere;
  InverseTranspose inverse;
  double side_scale = 0;  // side_scale(m): the cylinder's and the cone's side normals
  bool ill_conditioned = false;
};
template <class Shape>
PreparedParts<Shape> prepared_parts(const Transform& m) {
  PreparedParts<Shape> parts;
  parts.faces = face_planes<Shape>(m);
  if constexpr (std::is_same_v<Shape, Sphere>) parts.sphere = world_sphere(m);
  parts.inverse = inverse_transpose(m);
  parts.side_scale = side_scale(m);
  parts.ill_conditioned = ill_conditioned(m);
  return parts;
}

template <class Shape>
RAYFORM_INLINE std::optional<Hit> object_space_hit(const Instance<Shape>& instance, const PreparedParts<Shape>* prepared,
                                                   const Ray& ray, const Ray& r, const PartHit& found);
/// object_space_hit out of line and cold, for a sphere under a rigid or similarity transform
/// whose world quadric is not usable (seldom: world_sphere). Inline, refined_hit's code in
/// those two queries moved their time with changes to it that they never run: the basin
/// test's few instructions in its loop of further steps made both 24.2 → 25.0 ns; out of line
/// they take 22.4–22.6 (rayform bench, two interleaved runs).
template <class Shape>
[[gnu::noinline, gnu::cold]] std::optional<Hit> object_space_hit_cold(const Instance<Shape>& instance,
                                                                      const PreparedParts<Shape>* prepared,
                                                                      const Ray& ray, const Ray& r,
                                                                      const PartHit& found) {
  return object_space_hit(instance, prepared, ray, r, found);
}
/// A fast hit `found` on a curved part (the sphere, the sides of the cylinder and the cone)
/// or a mesh's triangle, made accurate: the sphere's world-space quadric under rigid and
/// similarity transforms (world_sphere_hit), else refined_hit.
template <class Shape>
RAYFORM_INLINE std::optional<Hit> curved_hit(const Instance<Shape>& instance, const PreparedParts<Shape>* prepared,
                                                const Ray& ray, const Ray& r, const PartHit& found) {
  const Transform& m = instance.world_from_object;
  if constexpr (std::is_same_v<Shape, Sphere>) {
    if (m.kind() == TransformKind::rigid || m.kind() == TransformKind::similarity) {
      const WorldSphere sphere = prepared ? prepared->sphere : world_sphere(m);
      if (sphere.usable) return world_sphere_hit(instance, sphere, ray, found);
      return object_space_hit_cold(instance, prepared, ray, r, found);
    }
  }
  return object_space_hit(instance, prepared, ray, r, found);
}
/// curved_hit by refined_hit, in object space.
template <class Shape>
RAYFORM_INLINE std::optional<Hit> object_space_hit(const Instance<Shape>& instance, const PreparedParts<Shape>* prepared,
                                                   const Ray& ray, const Ray& r, const PartHit& found) {
  const Transform& m = instance.world_from_object;
  if (m.kind() == TransformKind::identity || m.kind() == TransformKind::translation) {
    // The world direction, the object ray's here bit for bit, read from the world ray.
    const Vector3Pair direction{ray.direction, Eigen::Vector3d::Zero()};
    return refined_hit<false>(instance, ray, found, object_point_pair(m, ray, found.hit.t, r), direction, {0, 0});
  }
  const Vector3Pair direction{r.direction, Eigen::Vector3d::Zero()};
  return refined_hit<true>(instance, ray, found, object_point_pair(m, ray, found.hit.t, r), direction, {0, 0},
                           prepared ? &prepared->inverse : nullptr, prepared ? prepared->side_scale : -1);
}

/// intersect_accurate, with the instance's parts prepared or (null) not. One function for
/// both: with one for each, GCC stopped inlining the disk's intersect into the prepared one,
/// and its identity query took 18.9 ns against 15.8 (rayform bench, interleaved). Inline, the
/// costly paths out of line (intersect_accurate_far, face_hit_in_world), and itself called out
/// of line, one copy per transform kind (accurate_query_call).
template <class Shape>
RAYFORM_INLINE std::optional<Hit> accurate_query(const Instance<Shape>& instance,
                                                 const PreparedParts<Shape>* prepared, const Ray& ray) {
  const Transform& m = instance.world_from_object;
  const bool linear = m.kind() != TransformKind::identity && m.kind() != TransformKind::translation;
  const Ray r = to_object_space(m.kind(), m.object_from_world(), ray);
  if (!(r.origin.squaredNorm() <= k_recentring_distance * k_recentring_distance) ||
      (m.kind() == TransformKind::affine && (prepared ? prepared->ill_conditioned : ill_conditioned(m)))) {
    return detail::intersect_accurate_far(instance, ray);
  }
  const std::optional<detail::PartHit> found = detail::part_hit(instance.shape, r);
  if (!found) return std::nullopt;
  if constexpr (!k_faces_only<Shape>) {
    if (found->kind != detail::PartKind::face) return curved_hit(instance, prepared, ray, r, *found);
  }
  if (linear) {
    return prepared ? face_hit_in_world(instance, prepared->faces, ray, r, *found)
                  : face_hit_in_world(instance, UnpreparedFaces{}, ray, r, *found);
  }
  if (m.kind() == TransformKind::identity && found->height == 0) {
    // The plane's and the disk's t under the identity: (0 − o_z)/v_z of the world ray itself,
    // one correctly rounded division of exact numbers, so already the double nearest the
    // exact t.
    return Hit{found->hit.t, at(ray, found->hit.t), found->hit.normal, found->hit.point};
  }
  return detail::face_hit_by_division(instance, ray, *found);
}

/// accurate_query out of line, one function for each transform kind, in which every test of
/// the kind is folded; every shape's query is called so. One function for every kind was 14.5
/// KB of code for the sphere (2580 instructions under GCC 12); by kind it is 3.1–7.8 KB each
/// (569 instructions under the identity), and the sphere's identity and translation rows, the
/// cylinder's and the box's rows are 5–13% faster, the others within noise (rayform bench,
/// docs/performance.md). The plane's and the disk's queries were inlined whole into the
/// caller until 2026-12-21, as one function with the kind tested at run time (measured then:
/// the plane's identity query 4.8 → 4.4 ns); by kind, three alternating runs of `rayform
/// bench --primitive P` on one vCPU, accurate/fast: plane translation 1.89–1.94 → 1.58–1.59,
/// rigid 1.98–2.01 → 1.81–1.86, similarity 1.98–2.02 → 1.84–1.88, identity and affine within
/// noise; disk identity 1.61–1.62 → 1.43–1.45, translation 1.60–1.62 → 1.35–1.37, rigid
/// 1.93–1.95 → 1.79–1.80, affine 1.86–1.93 → 1.79–1.80 (docs/performance.md). Each starts on
/// a 64-byte boundary, so that its loops' placement does not move with unrelated code: a
/// change to certified.hpp alone once moved the sphere's rigid query 16 bytes off one and its
/// row from 1.95 to 2.03× fast (docs/performance.md).
template <class Shape, TransformKind Kind>
[[gnu::noinline, gnu::aligned(64)]] std::optional<Hit> accurate_query_of_kind(const Instance<Shape>& instance,
                                                            const PreparedParts<Shape>* prepared, const Ray& ray) {
  RAYFORM_ASSUME(instance.world_from_object.kind() == Kind);  // accurate_query_call's switch
  return accurate_query(instance, prepared, ray);
}
template <class Shape>
RAYFORM_INLINE std::optional<Hit> accurate_query_call(const Instance<Shape>& instance,
                                                      const PreparedParts<Shape>* prepared, const Ray& ray) {
  using Kind = TransformKind;
  switch (instance.world_from_object.kind()) {
    case Kind::identity: return accurate_query_of_kind<Shape, Kind::identity>(instance, prepared, ray);
    case Kind::translation: return accurate_query_of_kind<Shape, Kind::translation>(instance, prepared, ray);
    case Kind::rigid: return accurate_query_of_kind<Shape, Kind::rigid>(instance, prepared, ray);
    case Kind::similarity: return accurate_query_of_kind<Shape, Kind::similarity>(instance, prepared, ray);
    case Kind::affine: break;
  }
  return accurate_query_of_kind<Shape, Kind::affine>(instance, prepared, ray);
}
}  // namespace detail

/// Accurate mode, world space: the closest hit with t within about one ulp of the exact t and
/// the normal from the refined point, on well-conditioned cases (not near tangency, not
/// starting on the surface). Hit/miss and the surface part are the fast kernel's decisions on
/// its own object ray when the object-space origin is within k_recentring_distance (so a miss
/// costs what the fast kernel's does), else on the refined ray recentred to its closest
/// approach (intersect_accurate_far). A fast hit at t₀ is then corrected by Newton steps on
/// the exact line: the world point at t₀ is taken to object space as pairs with one refined
/// solve against M itself (so the error of the double M⁻¹ does not reach t), the part's
/// implicit function is evaluated there by Dot2 and divided by its slope along the fast
/// kernel's object direction (whose relative error κ·u only scales the step, which is itself
/// a few ulps of t). See detail::refined_hit. Hits on a face or cap (the plane, the disk,
/// the box's faces, the caps of the cylinder and the cone) under rigid, similarity and affine
/// transforms take t from the face's world-space plane instead (detail::world_face_crossing),
/// and sphere hits under rigid and similarity transforms from the sphere's world-space
/// quadric (detail::world_sphere_hit). Prepare once with `prepare_accurate` when a transform
/// serves many rays: the face planes and the sphere's quadric are then not formed on every
/// hit.
template <class Shape>
std::optional<Hit> intersect_accurate(const Instance<Shape>& instance, const Ray& ray) {
  return detail::accurate_query_call(instance, static_cast<const detail::PreparedParts<Shape>*>(nullptr), ray);
}

/// An instance prepared for accurate queries: the world-space planes of its shape's faces
/// (detail::face_plane: a cross product of two of A's columns and det A, as pairs), the
/// sphere's world-space quadric under rigid and similarity transforms (detail::world_sphere),
/// the normals' inverse transpose under affine transforms (detail::inverse_transpose), a
/// similarity's scale for the cylinder's and the cone's side normals (detail::side_scale) and
/// whether A is too ill-conditioned for the fast object ray to decide (detail::ill_conditioned),
/// formed once, here, rather than on every hit or query. Its answers are those of the
/// unprepared instance, bit for bit.
template <class Shape>
struct AccurateInstance {
  Instance<Shape> instance;
  detail::PreparedParts<Shape> parts;
};
template <class Shape>
AccurateInstance<Shape> prepare_accurate(const Instance<Shape>& instance) {
  return {instance, detail::prepared_parts<Shape>(instance.world_from_object)};
}
template <class Shape>
std::optional<Hit> intersect_accurate(const AccurateInstance<Shape>& prepared, const Ray& ray) {
  return detail::accurate_query_call(prepared.instance, &prepared.parts, ray);
}

}  // namespace rayform
