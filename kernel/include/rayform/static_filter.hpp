// The certified mode's first stage for every primitive but the mesh: the fast kernel's own
// doubles and an error bound of a few multiply-adds per decision (a static filter, after
// CGAL's), no ball arithmetic.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>

#include "rayform/config.hpp"
#include "rayform/instance.hpp"
#include "rayform/interval.hpp"
#include "rayform/shapes/box.hpp"
#include "rayform/shapes/cone.hpp"
#include "rayform/shapes/cylinder.hpp"
#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/mesh.hpp"
#include "rayform/shapes/plane.hpp"
#include "rayform/shapes/sphere.hpp"

namespace rayform::detail {

/// An upper bound on 1/|x| from x's exponent alone (at most twice 1/|x|): 2^(1023 − e) for a
/// normal x with biased exponent e, as |x| ≥ 2^(e − 1023). +∞ for 0, subnormals, ∞ and NaN,
/// so that a bound using it never decides.
RAYFORM_INLINE double reciprocal_bound(double x) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  const std::uint64_t e = (bits >> 52) & 0x7FF;
  if (e == 0 || e == 0x7FF) return std::numeric_limits<double>::infinity();
  const std::uint64_t r = (2046 - std::min<std::uint64_t>(e, 2045)) << 52;  // |x| ≥ 2^1023: 2^-1022
  double out = 0;
  std::memcpy(&out, &r, sizeof out);
  return out;
}

/// What a static filter concluded.
struct StaticFilter {
  enum class Outcome { undecided, miss, hit } outcome = Outcome::undecided;
  double t = 0;      ///< the fast kernel's t (a hit)
  double error = 0;  ///< |t − t_exact| ≤ error (a hit); the enclosure's radius for k_filter_radius shapes
  // Zeros by the components' constructor: with Eigen's Zero() expression GCC kept the default
  // constructor out of line, two calls in the cylinder's and cone's certified loops.
  Eigen::Vector3d point{0.0, 0.0, 0.0};   ///< the fast kernel's object point (a hit)
  Eigen::Vector3d normal{0.0, 0.0, 0.0};  ///< the fast kernel's object normal (a hit)
};

/// A static filter's outcome, t̃ and bound without the hit's object point and normal, which
/// the caller forms from t̃ (planar_crossing_filter).
struct FilterCrossing {
  StaticFilter::Outcome outcome = StaticFilter::Outcome::undecided;
  double t = 0;      ///< the fast kernel's t (a hit)
  double error = 0;  ///< |t − t_exact| ≤ error (a hit)
};

/// The static filters' constants: u; the absolute term each bound gets for roundings in the
/// subnormal range (at most 2^-1075 each); and the factor 1 + 2^-45 ≥ 1 + 256u each bound is
/// multiplied by, which covers its own evaluation (fewer than 60 roundings of non-negative
/// terms) and the few (1 + 2u) factors the derivations drop.
inline constexpr double k_filter_u = 0x1p-53, k_filter_tiny = 0x1p-1040, k_filter_safety = 1 + 0x1p-45;
inline constexpr double k_infinity = std::numeric_limits<double>::infinity();

/// A bound on |t̃ − x*/y*| for the kernel's t̃ = fl(x̃/ỹ), where |x̃ − x*| ≤ e_x, |ỹ − y*| ≤ e_y
/// and |ỹ| ≥ 2e_y: |x̃/ỹ − x*/y*| = |x̃·(y* − ỹ) + ỹ·(x̃ − x*)|/(|ỹ|·|y*|) gives
/// (e_x + |t̃|·e_y)/(|ỹ| − e_y) + 2u·|t̃|, and 1/(|ỹ| − e_y) ≤ 2/|ỹ| ≤ 2·reciprocal_bound(ỹ).
RAYFORM_INLINE double quotient_error(double t, double e_x, double y, double e_y) {
  const double magnitude = std::abs(t);
  return k_filter_safety *
         ((e_x + magnitude * e_y) * 2 * reciprocal_bound(y) + 2 * k_filter_u * magnitude + k_filter_tiny);
}

/// quotient_error with 2/|ỹ| divided, not reciprocal_bound's power of two (up to twice as
/// large, and about ten integer instructions a call): the division's rounding is one more
/// dropped (1 + u). Only for an e_y with a term of at least u·|ỹ|, so that an infinite ỹ, whose
/// reciprocal is 0, still makes the bound ∞ or NaN (undecided). Measured with the sphere's
/// identity query in a scratch loop, with its E_s's division: certified/fast 1.73 → 1.65.
/// It is an enclosure radius R too: with 3u·|t̃| where the bound needs 2u·|t̃|, R·(1 − u) ≥ E +
/// u·|t̃| + 2^-1075 for the bound E above, so fl(t̃ − R) ≤ t* ≤ fl(t̃ + R) (enclosure()'s
/// argument), and the filters that take it (the sphere's roots, the cylinder's and the
/// cone's sides) place t̃ and bracket it with those two doubles, without enclosure()'s second
/// radius: certified/fast 1.37–1.38 → 1.33–1.34 for the sphere's rigid, similarity and
/// affine rows in rayform bench (docs/performance.md).
RAYFORM_INLINE double quotient_error_divided(double t, double e_x, double y, double e_y) {
  const double magnitude = std::abs(t);
  return k_filter_safety * ((e_x + magnitude * e_y) * (2 / std::abs(y)) + 3 * k_filter_u * magnitude + k_filter_tiny);
}

/// The bound E_q on q̃ = fl(−(b̃ + σ·√D̃)) (the sphere's b̃ + σ√D̃, the same magnitudes) from b̃'s
/// bound e_b and D̃'s e_d, with s̃ = fl(√D̃) > 0: E_b + E_s + 2u·|q̃| with E_s = E_D·(1 + u)/s̃ +
/// 2u·s̃ and s̃ ≤ |q̃| (derived with the sphere's filter), the safety factor on E_D's division
/// and on the whole, and 3·2^-1040 for E_s's division and q̃'s subnormal roundings. The sphere's
/// filter, bounded_roots and entry_filter take it.
RAYFORM_INLINE double q_bound(double e_b, double e_d, double s, double q) {
  constexpr double u = k_filter_u;
  return k_filter_safety * (e_b + e_d * (k_filter_safety * (1 + u)) / s + 4 * u * std::abs(q) + 3 * k_filter_tiny);
}

/// Whether the exact b* exceeds the exact a*, for a* within e_a of ã and b* within e_b of b̃:
/// b̃ − ã > e_a + e_b, decided exactly from fl(b̃ − ã) > fl(e_a + e_b), as rounding is monotone
/// (overflow and the subnormal range included): b̃ − ã ≤ e_a + e_b would give fl(b̃ − ã) ≤
/// fl(e_a + e_b). An infinite end with bound 0 (no crossing) compares as ±∞ does; ∞ − ∞ and
/// NaN are not above. Three operations where down(b̃ − e_b) > up(ã + e_a) took ten.
RAYFORM_INLINE bool exceeds(double b, double e_b, double a, double e_a) { return b - a > e_a + e_b; }

/// Where the exact t, within e of t̃, lies against the ray's open (t_min, t_max). Rounded
/// differences compare correctly with these tests: rounding is monotone and t_min, t_max are
/// doubles. NaN or ∞ in e leaves it undecided.
enum class Placement { inside, outside, undecided };
/// For a bound that is an enclosure radius as well (quotient_error_divided, slab_bound),
/// fl(t̃ − e) ≤ t* ≤ fl(t̃ + e), and these same tests are the exact ones on that bracket.
RAYFORM_INLINE Placement place(double t, double e, const Ray& r) {
  if (t - e > r.t_min && t + e < r.t_max) return Placement::inside;
  if (t + e <= r.t_min || t - e >= r.t_max) return Placement::outside;
  return Placement::undecided;
}

/// An enclosure [t_lo, t_hi] of an exact t within e of t̃, as doubles rounded to nearest: with
/// R = safety·(e + u·|t̃| + tiny), fl(t̃ − R) ≤ t̃ − R + u·(|t̃| + R) + 2^-1075 ≤ t̃ − e, since
/// R·(1 − u) ≥ e + u·|t̃| + 2^-1075 (the safety factor covers 1/(1 − u) and R's own three
/// roundings), and likewise fl(t̃ + R) ≥ t̃ + e. The margin u·|t̃| is a quarter of the
/// outward step of down and up (4u·|x|), and one multiply-add instead of two steps: measured
/// with the sphere's identity query in a scratch loop, certified/fast 1.77 → 1.72.
struct Enclosure {
  double lo, hi;
};
RAYFORM_INLINE Enclosure enclosure(double t, double e) {
  const double radius = k_filter_safety * (e + k_filter_u * std::abs(t) + k_filter_tiny);
  return {t - radius, t + radius};
}

/// The sphere filter's constants for one transform: each bound below is a constant times one
/// of the kernel's own quantities (docs/accuracy.md, "the sphere's static filter"), the
/// safety factor folded in. certify forms them once per instance (sphere_filter_constants);
/// the defaults are the identity's, the roundings alone.
struct SphereFilterConstants {
  // E_a = a·ã; E_b = b_dot·|b̃| + b_direction·‖ṽ‖₁; E_c = c_square·õõ + c_linear·‖õ‖₁ + c_one;
  // E_D = ã·(d_one + d_linear·‖õ‖₁ + d_square·õõ); each with the subnormal term besides.
  double a = k_filter_safety * 4 * k_filter_u;
  double b_dot = k_filter_safety * 4 * k_filter_u * (1 + 4 * k_filter_u), b_direction = b_dot;
  double c_square = k_filter_safety * 5 * k_filter_u, c_linear = 0, c_one = c_square;
  double d_one = k_filter_safety * 9 * k_filter_u, d_linear = 0, d_square = k_filter_safety * 18 * k_filter_u;
};

/// Constants that never decide (every bound ∞): a transform whose bound cannot be put in the
/// relative form.
inline SphereFilterConstants sphere_undecided_constants() {
  SphereFilterConstants k;
  k.a = k.b_dot = k.b_direction = k.c_square = k.c_linear = k.c_one = k.d_one = k.d_linear = k.d_square = k_infinity;
  return k;
}

/// The constants for an object ray whose kernel's doubles (õ, ṽ) are within ‖õ − o*‖∞ ≤
/// ρ_o·‖õ‖∞ + σ_o and ‖ṽ − v*‖∞ ≤ ρ_v·‖ṽ‖∞ of the exact ray (o*, v*), all three arguments upper
/// bounds; ∞ or NaN makes every bound ∞ (the filter never decides). Evaluated in outward-rounded
/// intervals. Derived in docs/accuracy.md: with e_o = 2ρ_o, f_o = 2σ_o, e_v = 2ρ_v (so that
/// |õ − o*| ≤ e_o·|õ| + f_o and |ṽ − v*| ≤ e_v·|ṽ| in 2-norms), g = e_o + e_v + e_o·e_v and
/// h = f_o·(1 + e_v).
inline SphereFilterConstants sphere_filter_constants(double rho_o, double sigma_o, double rho_v) {
  // NaN would make the intervals throw; ∞ goes through them as ∞.
  if (!(rho_o >= 0 && sigma_o >= 0 && rho_v >= 0)) return sphere_undecided_constants();
  const Interval u(k_filter_u), one(1), two(2), s(k_filter_safety);
  const Interval e_o = two * Interval(rho_o), f_o = two * Interval(sigma_o), e_v = two * Interval(rho_v);
  const Interval g = e_o + e_v + e_o * e_v, h = f_o * (one + e_v);
  const Interval b_dot = (Interval(4) * u + g) * (one + Interval(4) * u);
  SphereFilterConstants k;
  const auto upper = [&](const Interval& x) {
    const double bound = (s * x).hi;
    return bound >= 0 ? bound : k_infinity;  // NaN: never decides
  };
  k.a = upper(Interval(4) * u + two * e_v + e_v * e_v);
  k.b_dot = upper(b_dot);
  k.b_direction = upper(b_dot + h);
  k.c_square = upper(Interval(5) * u + two * e_o + e_o * e_o);
  k.c_linear = upper(two * f_o * (one + e_o));
  k.c_one = upper(Interval(5) * u + f_o * f_o);
  k.d_one = upper(Interval(9) * u + two * e_v + e_v * e_v + h * h);
  k.d_linear = upper(two * h * (one + g));
  k.d_square = upper(Interval(18) * u + two * g + g * g);
  return k;
}

/// A translation's constants: the origin within u·|õ_i| of the exact one in each component
/// (õ = fl(o + x), x = −c exactly), the direction exact: E_b's, E_c's and E_D's terms in u
/// beyond the roundings' (docs/accuracy.md).
inline SphereFilterConstants sphere_translation_constants() {
  constexpr double u = k_filter_u, safety = k_filter_safety;
  SphereFilterConstants k;
  k.b_dot = k.b_direction = safety * 5 * u * (1 + 4 * u);
  k.c_square = safety * 7 * u;
  k.d_square = safety * 22 * u;
  return k;
}

/// The sphere's static filter: the fast kernel's unit-sphere computation on the object ray
/// (õ, ṽ) it computed, with a bound on how far each quantity is from its value on the exact
/// object ray (o*, v*). Derived in docs/accuracy.md ("the sphere's static filter"); in short,
/// with N_o = |õ|, N_v = |ṽ| and the instance's error model |õ − o*| ≤ e_o·N_o + f_o,
/// |ṽ − v*| ≤ e_v·N_v (2-norms; sphere_filter_constants), g = e_o + e_v + e_o·e_v,
/// h = f_o·(1 + e_v), u = 2^-53, and the kernel's own ã = fl(ṽ·ṽ), õõ = fl(õ·õ):
/// - a = ṽ·ṽ:           E_a = (2e_v + e_v²)·ã + 4u·ã
/// - b = −õ·ṽ:          E_b = (4u + g)·N_o·N_v + h·N_v, where on the hit path (D̃ > E_D, so
///   the exact discriminant of the kernel's own (õ, ṽ) is positive and |õ × ṽ| < N_v)
///   N_o·N_v ≤ |õ·ṽ| + |õ × ṽ| ≤ (|b̃| + N_v)/(1 − 3u), and N_v ≤ ‖ṽ‖₁
/// - c = õ·õ − 1:       E_c = (2e_o + e_o²)·õõ + 2f_o·(1 + e_o)·N_o + f_o² + 5u·(õõ + 1), with
///   N_o ≤ ‖õ‖₁
/// - D = a − |õ × ṽ|²:  E_D = |Δa| + Δw·(2|w| + Δw) + 9u·ã·(1 + 2õõ), Δw = g·N_o·N_v + h·N_v ≥
///   |õ × ṽ − o* × v*|, |w| = |õ × ṽ| ≤ N_o·N_v and N_o ≤ ‖õ‖₁ again; the roundings are
///   gamma(8) of the expression in absolute values (a cross component carries gamma(2), its
///   square gamma(5), the sum of squares gamma(7), the final subtraction one more), which is
///   Σṽ_i² + Σ(|õ_j·ṽ_k| + |õ_k·ṽ_j|)² ≤ |ṽ|² + 2·|õ|²·|ṽ|² ((x + y)² ≤ 2x² + 2y², and the
///   six products õ_j²·ṽ_k², j ≠ k, are terms of |õ|²·|ṽ|²)
/// - s = √D:            E_s = E_D·(1 + u)/s̃ + 2u·s̃   (|√D̃ − √D*| ≤ E_D/√D̃)
/// - q = b ± s:         E_q = E_b + E_s + 2u·|q̃| ≤ E_b + E_D·(1 + u)/s̃ + 4u·|q̃|   (± is the
///   sign the kernel chose, not b*'s; |q̃| = fl(|b̃| + s̃) ≥ s̃, rounding being monotone)
/// - t = x/y (c/q, q/a): E = (E_x + |t̃|·E_y)/(|ỹ| − E_y) + 2u·|t̃|, with |ỹ| ≥ 2E_y so
///   that 1/(|ỹ| − E_y) ≤ 2/|ỹ| ≤ fl(2/|ỹ|)·(1 + u).
/// So each of E_a, E_b, E_c and E_D is a few of the instance's constants times the kernel's
/// own ã, |b̃|, ‖ṽ‖₁, ‖õ‖₁ and õõ: the same operations under every transform, where the
/// bounds took the prepared radii and twenty operations of input parts a ray until 2026-12-24
/// (`rayform bench --primitive sphere`: rigid, similarity and affine 20.1–20.2 → 17.2–17.3
/// ns, fast 12.6). A translation's constants carry its one rounded addition instead, an
/// origin within u·|õ_i| of the exact one in each component (sphere_translation_constants).
/// E_D's terms are multiples of |ṽ|², taken as multiples of ã + 2^-1072 (ã's squares may
/// underflow: at e_d below). The roundings in the subnormal range (absolute, at most 2^-1075
/// each) get 2^-1040 in E_D, E_a and t's bound, and 3·2^-1040 in E_q for E_b's, E_s's and q̃'s;
/// E_c's are inside c_one, which is at least 5u·(1 + 2^-45), 2^-96 beyond the 5u it covers.
/// The constants carry the safety factor 1 + 2^-45 ≥ 1 + 256u, which covers the bounds' own
/// evaluation (a few roundings of non-negative terms) and the few (1 + 2u) factors the
/// derivation drops (N_v² ≤ (ã + 2^-1072)·(1 + 4u),
/// |x̃/ỹ| ≤ |t̃|(1 + 2u) and the like). A decision is taken only when the quantity is farther
/// from its threshold than its bound; otherwise the filter is undecided and the ball filter
/// runs. NaN and ∞ anywhere leave it undecided.
///
/// t's bound is returned as the radius R of the enclosure itself, R = safety·(E' + 3u·|t̃| +
/// 2^-1040) with E' = (E_x + |t̃|·E_y)·fl(2/|ỹ|) (quotient_error_divided): one more u·|t̃| than
/// E, so that R·(1 − u) ≥ E + u·|t̃| + 2^-1075 and fl(t̃ − R) ≤ t* ≤ fl(t̃ + R) (enclosure()'s
/// argument). place() tests those two doubles, fl(t̃ ∓ R) against t_min and t_max, which then
/// decide exactly, so one radius serves both, as in the planar identity path
/// (certified_axis_crossing): rigid, similarity and affine certified/fast 1.37–1.38 → 1.33–1.34
/// in `rayform bench --primitive sphere` (three rounds interleaved), and 1.28–1.30 with E_s
/// inside E_q (above); the enclosures up to 0.1% wider. The caller takes the enclosure as
/// [fl(t̃ − R), fl(t̃ + R)] (certified.hpp).
RAYFORM_INLINE StaticFilter sphere_static_filter(const Ray& r, const SphereFilterConstants& k) {
  using Outcome = StaticFilter::Outcome;
  constexpr double tiny = k_filter_tiny, safety = k_filter_safety;
  const Eigen::Vector3d& o = r.origin;
  const Eigen::Vector3d& v = r.direction;
  StaticFilter out;
  // The fast kernel's doubles, by its own expressions (unit_sphere_nearest_root).
  const double discriminant = unit_sphere_discriminant(o, v);
  const double a = dot3(v, v);
  const double oo = dot3(o, o);
  const double n_o = std::abs(o.x()) + std::abs(o.y()) + std::abs(o.z());
  constexpr double base = safety * tiny;
  // E_D's terms are multiples of N_v² = |ṽ|², taken as multiples of ã: N_v² ≤ (ã + 3·2^-1075)·
  // (1 + 4u), its three products rounding by 2^-1075 at most where they underflow. Hence
  // ã + 2^-1072, the same double as ã from 2^-1020 up; without it an ã that underflowed to 0
  // made E_D the subnormal term alone (fuzz/corpus/kernel/sphere-underflowed-a: |ṽ|² ≈ 10⁻³⁹⁸
  // beside õõ ≈ 10¹¹⁹, a D̃ of rounding alone decided a miss where the exact line hits).
  const double e_d = base + (a + 0x1p-1072) * ((k.d_one + k.d_linear * n_o) + k.d_square * oo);
  if (discriminant < -e_d) {
    out.outcome = Outcome::miss;  // no real root: the exact line misses the sphere
    return out;
  }
  if (!(discriminant > e_d)) return out;  // tangency (or NaN): undecided
  const double b = -dot3(o, v);
  const double c = oo - 1.0;
  const double s = std::sqrt(discriminant);
  const double n_v = std::abs(v.x()) + std::abs(v.y()) + std::abs(v.z());
  const double q = b + std::copysign(s, b);
  const double e_a = base + k.a * a;
  const double e_b = k.b_dot * std::abs(b) + k.b_direction * n_v;
  const double e_c = (k.c_one + k.c_linear * n_o) + k.c_square * oo;
  const double e_q = q_bound(e_b, e_d, s, q);
  if (!(std::abs(q) >= 2 * e_q)) return out;
  // q > 0: near = c/q, far = q/a; q < 0: near = q/a, far = c/q (the exact roots keep this
  // order: the sign chosen for q, not b's, says which formula is the smaller root). The far
  // root's division only where the kernel does it, and a's test only where a divides.
  // The quotients' bounds divide (quotient_error_divided: E_q has 4u·|q̃| and E_a 4u·ã), and
  // are the enclosure's radius (above).
  const auto radius = [](double t, double e_x, double y, double e_y) RAYFORM_INLINE_LAMBDA {
    return quotient_error_divided(t, e_x, y, e_y);
  };
  const bool positive = q > 0;
  if (!positive && !(a >= 2 * e_a)) return out;
  double t = positive ? c / q : q / a;
  double e = positive ? radius(t, e_c, q, e_q) : radius(t, e_q, a, e_a);
  Placement placement = place(t, e, r);
  if (placement == Placement::outside) {
    if (positive && !(a >= 2 * e_a)) return out;
    t = positive ? q / a : c / q;
    e = positive ? radius(t, e_q, a, e_a) : radius(t, e_c, q, e_q);
    placement = place(t, e, r);
  }
  if (placement == Placement::undecided) return out;
  if (placement == Placement::outside) {
    out.outcome = Outcome::miss;  // both exact roots outside (t_min, t_max)
    return out;
  }
  out.outcome = Outcome::hit;
  out.t = t;
  out.error = e;
  out.point = at(r, t);
  out.normal = nonzero_normal(out.point, v);  // the fast kernel's object normal
  return out;
}

/// The plane's and the disk's static filter: the fast kernel's t = −õ_z/ṽ_z (plane_crossing)
/// with E_t = (r_o + |t̃|·r_v)/(|ṽ_z| − r_v) + 2u·|t̃| (a quotient as in the sphere's filter,
/// |ṽ_z| ≥ 2r_v so that the exact v_z has ṽ_z's sign and 1/(|ṽ_z| − r_v) ≤ 2·reciprocal_bound);
/// a zero ṽ_z with r_v = 0 is an exact parallel ray (a decided miss). For the disk, the exact
/// point is inside the closed disk iff m_x² + m_y² ≤ v_z², m_i = o_i·v_z − o_z·v_i (the point
/// times v_z): no division, so it is tested first and a ray past the rim is a miss without t̃'s
/// division and bound. Each m̃_i is within
/// E_i = r_o·(|ṽ_z| + |ṽ_i|) + r_v·(|õ_i| + |õ_z|) + 2r_o·r_v + 2u·(|fl(õ_i·ṽ_z)| + |fl(õ_z·ṽ_i)|)
/// of the exact m_i (the inputs, then gamma(2) of the two products), so m_x² + m_y² − v_z² is
/// within Σ(2|m̃_i| + E_i)·E_i + (2|ṽ_z| + r_v)·r_v + 3u·(m̃_x² + m̃_y² + ṽ_z²): decided inside
/// when it is below minus that, outside when above. Same safety factor and subnormal term as
/// the sphere's.
///
/// planar_crossing_filter decides and returns the outcome, t̃ and its bound only; the hit's
/// object point (point_on_plane) and normal (+z) are the caller's. The certified mode's planar
/// path under linear transforms (certified.hpp) takes it so: through the StaticFilter below,
/// whose point and normal vectors GCC kept in memory, the plane's rigid query was 1.61–1.63×
/// fast against 1.51–1.54× (a scratch loop of 1024 rigid planes, two alternating processes).
template <bool Disk>
RAYFORM_INLINE FilterCrossing planar_crossing_filter(const Ray& r, double ro, double rv) {
  using Outcome = StaticFilter::Outcome;
  constexpr double u = k_filter_u, tiny = k_filter_tiny, safety = k_filter_safety;
  FilterCrossing out;
  const double vz = r.direction.z();
  if (vz == 0 && rv == 0) {
    out.outcome = Outcome::miss;  // exactly parallel (or in the plane): the kernel's miss
    return out;
  }
  if (!(std::abs(vz) >= 2 * rv) || vz == 0) return out;
  // The disk's rim test first (see above). Undecided at the rim, the t test may still decide a
  // miss, so no case decided with the t test first is left undecided.
  bool rim_undecided = false;
  if constexpr (Disk) {
    const Eigen::Vector3d& o = r.origin;
    const Eigen::Vector3d& v = r.direction;
    const double xz = o.x() * vz, zx = o.z() * v.x(), yz = o.y() * vz, zy = o.z() * v.y();
    const double mx = xz - zx, my = yz - zy;
    const double m = mx * mx + my * my, vv = vz * vz;
    const double avz = std::abs(vz), aoz = std::abs(o.z()), rr = 2 * ro * rv;
    const double ex = safety * (ro * (avz + std::abs(v.x())) + rv * (std::abs(o.x()) + aoz) + rr + 2 * u * (std::abs(xz) + std::abs(zx)) + tiny);
    const double ey = safety * (ro * (avz + std::abs(v.y())) + rv * (std::abs(o.y()) + aoz) + rr + 2 * u * (std::abs(yz) + std::abs(zy)) + tiny);
    const double e_s = safety * ((2 * std::abs(mx) + ex) * ex + (2 * std::abs(my) + ey) * ey + (2 * avz + rv) * rv + 3 * u * (m + vv) + tiny);
    const double side = m - vv;  // m_x² + m_y² − v_z²
    if (side > e_s) {
      out.outcome = Outcome::miss;
      return out;
    }
    rim_undecided = !(side < -e_s);
  }
  const double t = plane_crossing(r, 0.0);  // −õ_z/ṽ_z: a quotient of numbers off by r_o and r_v
  const double e = quotient_error(t, ro, vz, rv);
  const Placement placement = place(t, e, r);
  if (placement != Placement::inside) {
    if (placement == Placement::outside) out.outcome = Outcome::miss;
    return out;
  }
  if (rim_undecided) return out;  // the rim: undecided
  out.outcome = Outcome::hit;
  out.t = t;
  out.error = e;
  return out;
}
/// planar_crossing_filter with the hit's object point and normal, for the general path.
template <bool Disk>
RAYFORM_INLINE StaticFilter planar_static_filter(const Ray& r, double ro, double rv) {
  const FilterCrossing crossing = planar_crossing_filter<Disk>(r, ro, rv);
  StaticFilter out;
  out.outcome = crossing.outcome;
  if (crossing.outcome != StaticFilter::Outcome::hit) return out;
  out.t = crossing.t;
  out.error = crossing.error;
  out.point = point_on_plane(r, crossing.t, 0.0);
  out.normal = Eigen::Vector3d::UnitZ();
  return out;
}

/// The bound for the two crossings t̃ = fl(ñ/ṽ_i), ñ = fl(±1 − õ_i), of a slab, one multiply-add
/// per crossing: with q = ñ/ṽ_i, |t̃ − q| ≤ u·|t̃| + 2^-1075; the numerator ñ is within u·|ñ| +
/// r_o of the exact ±1 − o_i (a rounded difference is within u of its result, and exact where it
/// underflows), so quotient_error's |q − t*| ≤ (u·|ñ| + r_o + |q|·r_v)/(|ṽ_i| − r_v); and as
/// |ṽ_i| > 2r_v, u·|ñ|/(|ṽ_i| − r_v) = u·|q|·|ṽ_i|/(|ṽ_i| − r_v) ≤ 2u·|q|, while 1/(|ṽ_i| − r_v)
/// ≤ 2/|ṽ_i| ≤ R = 2·reciprocal_bound(ṽ_i). With |q| ≤ (1 + u)·|t̃| + 2^-1075 and R·r_v < 2:
/// |t̃ − t*| ≤ R·r_o + S·(R·r_v + 3u)·|t̃| + 2^-1073, S = safety ≥ 1 + u. Evaluated as C + B·|t̃|
/// with R' = 2·(1 + 2^-43)·reciprocal_bound(ṽ_i) ≥ S²·R, C = R'·r_o + S·tiny and B = R'·r_v +
/// 4u·S ≥ S²·(R·r_v + 3u), from non-negative terms in a dozen roundings, which one of the two
/// factors S covers; both are folded into R''s constant, five operations where
/// S²·R·r_o + S·tiny and S·(S·R·r_v + 4u) took eight (2026-12-23, docs/performance.md). (A
/// sharper step also holds:
/// |ṽ_i|/(|ṽ_i| − r_v) = 1 + r_v/(|ṽ_i| − r_v) ≤ 1 + R·r_v, and the excess u·|q|·R·r_v is u times
/// the r_v term, so 2u·|t̃| with an S² on R·r_v would do; 4u keeps the simpler derivation's
/// margin, at most 2u·|t̃| more per crossing.) The numerator's u·|ñ| becomes 2u·|t̃|
/// through the quotient itself, where its own term A·|ñ|, A = S²·R·u (up to 4u·|t̃|, R being up
/// to 4/|ṽ_i|), cost a multiply-add and an absolute value per crossing until 2026-12-23. No
/// subnormal term multiplies R: a product with one takes a microcode assist (with r_o + tiny
/// in C, the identity box's query took twice as long). B ≥ 4u, so a bound is finite only where
/// its crossing is (an infinite R makes R·0 NaN), and a sum of bounds only where every one is.
/// Against two quotient_error calls and four finiteness tests per slab: 495 → 420 instructions
/// per rigid box query (callgrind, a scratch loop), certified/fast 1.81–1.84 → 1.45–1.47 in
/// `rayform bench --primitive box` (docs/performance.md).
/// The bound is an enclosure radius too, R·(1 − u) ≥ E + u·|t̃| + 2^-1075 for the bound E derived
/// above, as quotient_error_divided's is: B·|t̃| has 4u·S·|t̃| where E needs 3u·S·|t̃|, and the
/// spare u·S·|t̃| holds u·|t̃| and the (1 − u) factors of R's five roundings (4u·S·|t̃|·6u is
/// below u·|t̃|·2^-45), while C's S·tiny holds the 2^-1073 and the 2^-1075. So a slab crossing
/// the cylinder or the cone answers is bracketed by fl(t̃ ∓ e). (The box's entry takes the
/// largest bound over its axes, which need not be a radius for the crossing it answers with:
/// it keeps enclosure().)
struct SlabBound {
  double c, b;
  RAYFORM_INLINE double operator()(double t) const { return c + b * std::abs(t); }
};
RAYFORM_INLINE SlabBound slab_bound(double v, double ro, double rv) {
  constexpr double u = k_filter_u, tiny = k_filter_tiny, safety = k_filter_safety;
  const double r = 2 * (1 + 0x1p-43) * reciprocal_bound(v);
  return {r * ro + safety * tiny, r * rv + 4 * u * safety};
}

/// The box's static filter, on the fast kernel's own slab arithmetic (unit_cube_slabs, the same
/// operations in the same order, so the same crossings and axes). Per axis, with |õ_i − o_i| ≤ r_o
/// and |ṽ_i − v_i| ≤ r_v for the exact object ray (o, v):
/// - ṽ_i = 0 and r_v = 0: the exact v_i is 0 and the slab holds the whole line iff |o_i| ≤ 1,
///   decided when |õ_i| + r_o ≤ 1 or |õ_i| − r_o > 1 (each side rounded outward: down, up);
/// - |ṽ_i| > 2r_v: the exact v_i has ṽ_i's sign, so the slab's entering and leaving
///   crossings are the same ones; each crossing fl(fl(±1 − õ_i)/ṽ_i) is a quotient whose
///   numerator is within u·|fl(±1 − õ_i)| + r_o of ±1 − o_i (a rounded difference is within u
///   of its result), bounded as quotient_error bounds it, the two crossings sharing its terms;
/// - otherwise undecided.
/// The exact entry (exit) is the largest entering (smallest leaving) crossing, within the
/// largest of their bounds E of the kernel's (|max a_i − max b_i| ≤ max |a_i − b_i|). The line
/// meets the closed cube when entry ≤ exit: decided when exit − entry > E_entry + E_exit, or
/// entry − exit > E_entry + E_exit (`exceeds`; the first strict, which leaves the cases of
/// equality undecided, where the closed test would decide). Then the entry's placement in
/// (t_min, t_max), and if it is outside the exit's, as the kernel tries them. Infinite entry or
/// exit (no crossing on any axis) carry E = 0; an overflowed crossing or a bound that is not
/// finite leaves the case undecided (tests/test_extreme.cpp's subnormal direction: the crossings
/// overflow to +∞, outside (t_min, ∞), though the exact ones are finite).
RAYFORM_INLINE StaticFilter box_static_filter(const Ray& r, double ro, double rv) {
  using Outcome = StaticFilter::Outcome;
  StaticFilter out;
  SlabInterval<double> s;
  double e_entry = 0, e_exit = 0;
  bool empty = false;  // a zero-direction slab the exact line lies outside of
  double bounds = 0;  // the sum of every crossing's bound: finite iff every one is
  for (int i = 0; i < 3; ++i) {
    const double o = r.origin[i], v = r.direction[i];
    // |ṽ_i| > 2r_v (so ṽ_i ≠ 0) in one test, or the rare cases: ṽ_i = r_v = 0, an exact zero
    // direction; anything else (|ṽ_i| ≤ 2r_v, NaN) is undecided. (|ṽ_i| = 2r_v > 0 would
    // still fix the sign; it is left to the balls.)
    if (!(std::abs(v) > 2 * rv)) {
      if (!(v == 0 && rv == 0)) return out;
      const double magnitude = std::abs(o);
      if (down(magnitude - ro) > 1) {
        empty = true;
      } else if (!(up(magnitude + ro) <= 1)) {
        return out;  // the line may graze the slab's face: undecided
      }
      continue;
    }
    const double n_low = -1 - o, n_high = 1 - o;
    const double low = n_low / v, high = n_high / v;
    const SlabBound bound = slab_bound(v, ro, rv);
    const double e_low = bound(low), e_high = bound(high);
    // An overflowed crossing (a subnormal ṽ_i) is not the exact one's double, and a NaN or
    // infinite bound would vanish in the max below: neither decides (slab_bound: the sum of
    // the bounds is finite only where every crossing and bound is).
    bounds += e_low + e_high;
    const bool forward = v > 0;
    const double enter = forward ? low : high, leave = forward ? high : low;
    e_entry = std::max(e_entry, forward ? e_low : e_high);
    e_exit = std::max(e_exit, forward ? e_high : e_low);
    if (enter > s.entry) s = {enter, s.exit, i, s.exit_axis};
    if (leave < s.exit) s = {s.entry, leave, s.entry_axis, i};
  }
  if (!(bounds < k_infinity)) return out;
  if (empty) {
    out.outcome = Outcome::miss;
    return out;
  }
  // The kernel's order first: a decided miss needs entry > exit, and the hit-or-miss branch,
  // which benign rays mispredict, then waits for the crossings only, not for their bounds
  // (rayform bench: box rigid certified/fast 1.30–1.32 → 1.26–1.27, docs/performance.md).
  if (!(s.entry <= s.exit)) {  // the kernel's miss (or NaN)
    if (exceeds(s.entry, e_entry, s.exit, e_exit)) out.outcome = Outcome::miss;  // the exact line's too
    return out;
  }
  if (!exceeds(s.exit, e_exit, s.entry, e_entry)) return out;  // near an edge or corner
  double t = s.entry, e = e_entry;
  int axis = s.entry_axis;
  double side = -1;
  Placement placement = place(t, e, r);
  if (placement == Placement::outside) {
    t = s.exit;
    e = e_exit;
    axis = s.exit_axis;
    side = 1;
    placement = place(t, e, r);
  }
  if (placement == Placement::undecided) return out;
  if (placement == Placement::outside) {
    out.outcome = Outcome::miss;  // both exact crossings outside (t_min, t_max)
    return out;
  }
  const ObjectHit<double> hit = Box::face_hit(r, t, axis, side);
  out.outcome = Outcome::hit;
  out.t = t;
  out.error = e;
  out.point = hit.point;
  out.normal = hit.normal;
  return out;
}

/// A crossing of the exact line with one boundary, as the kernel computes it: t̃ and a bound
/// e ≥ |t̃ − t*| on the exact t*. ±∞ with e = 0 stands for "none on that side".
struct BoundedCrossing {
  double t = 0, e = 0;
};

/// The kernel's quadratic_roots(ã, b̃, c̃, D̃) with a bound on each, for D̃ > E_D and |ã| ≥ 2E_a
/// (the caller's checks), as the sphere's: √D̃ within E_s = E_D·(1 + u)/√D̃ + 2u·√D̃,
/// q̃ = −(b̃ + σ√D̃) within E_q = E_b + E_s + 2u·|q̃| ≤ E_b + E_D·(1 + u)/√D̃ + 4u·|q̃| (|q̃| =
/// fl(|b̃| + √D̃) ≥ √D̃; |q̃| ≥ 2E_q keeps its sign), the roots q̃/ã and c̃/q̃ by
/// quotient_error_divided, whose bounds are their enclosures' radii. Their order must be
/// decided (their enclosures apart), as the kernel orders them by value, and both finite.
/// False otherwise, and for an infinite ã: the bounds hold for the computed doubles only where
/// nothing overflowed, and ã = −∞ (an overflowed square) with a finite E_a makes q̃/ã = 0 with
/// a bound of 2^-1040. The fuzz target's cone (fuzz/corpus/kernel/cone-apex-overflowed-a): a
/// ray from 1.7e-77 off the apex along −z at 2.7e154, whose ṽ_w² = (1.3407807929942597e154)²
/// rounds to ∞ while its 1-norm bound 4u·n_v·n_v, evaluated left to right, stays finite; the
/// filter decided the base at t = 7.5e-155 where the exact hit is the side at 1.3e-231.
RAYFORM_INLINE bool bounded_roots(double a, double b, double c, double discriminant, double e_a, double e_b,
                                  double e_c, double e_d, BoundedCrossing& near, BoundedCrossing& far) {
  const double root = std::sqrt(discriminant);
  const double q = -(b + std::copysign(root, b));
  // Divisions, not reciprocal_bound (as the sphere's; E_a has a term of u·|ã| or more, E_q
  // 4u·|q̃|, and √D̃ = ∞ makes it ∞).
  const double e_q = q_bound(e_b, e_d, root, q);
  if (!(std::abs(q) >= 2 * e_q)) return false;
  const QuadraticRoots<double> roots = quadratic_roots(a, b, c, discriminant);
  const double r0 = q / a, r1 = c / q;
  const double e0 = quotient_error_divided(r0, e_q, a, e_a), e1 = quotient_error_divided(r1, e_c, q, e_q);
  const bool first = r0 < r1;  // the kernel's order
  near = {roots.near, first ? e0 : e1};
  far = {roots.far, first ? e1 : e0};
  return exceeds(far.t, far.e, near.t, near.e) && std::abs(near.t) < k_infinity &&
         std::abs(far.t) < k_infinity && far.e < k_infinity &&  // the exact order too; no overflow
         std::abs(a) < k_infinity;
}

/// The interval on which the exact line lies in the slab −1 ≤ z ≤ 1: `in` and `out` as the
/// kernel computes the crossings of z = −1 and z = 1 (plane_crossing), with the box's bounds
/// (box_static_filter): each is fl(fl(±1 − õ_z)/ṽ_z), whose numerator is within
/// u·|fl(±1 − õ_z)| + r_o of ±1 − o_z, bounded by slab_bound, and |ṽ_z| > 2r_v fixes the
/// exact v_z's sign, so which one enters. An exactly zero v_z (r_v = 0) makes the slab all of t
/// when |õ_z| + r_o < 1 and empty when |õ_z| − r_o > 1 (outward-rounded); anything between,
/// an overflowed crossing or a bound that is not finite is undecided.
enum class SpanOutcome { empty, undecided, found };
struct SlabSpan {
  SpanOutcome outcome = SpanOutcome::undecided;
  BoundedCrossing in{-k_infinity, 0}, out{k_infinity, 0};
  double in_height = -1;  ///< the plane `in` crosses (`out` crosses the other)
};
RAYFORM_INLINE SlabSpan slab_span(const Ray& r, double ro, double rv) {
  const Eigen::Vector3d& o = r.origin;
  const Eigen::Vector3d& v = r.direction;
  SlabSpan span;
  if (!(std::abs(v.z()) > 2 * rv)) {  // as the box's: one test, the rare cases inside
    if (!(v.z() == 0 && rv == 0)) return span;
    const double magnitude = std::abs(o.z());
    if (down(magnitude - ro) > 1) {
      span.outcome = SpanOutcome::empty;  // a line parallel to the planes, outside the slab
    } else if (up(magnitude + ro) < 1) {
      span.outcome = SpanOutcome::found;  // inside it: all of t
    }
    return span;
  }
  const double low = plane_crossing(r, -1.0), high = plane_crossing(r, 1.0);
  const SlabBound bound = slab_bound(v.z(), ro, rv);
  const double e_low = bound(low), e_high = bound(high);
  if (!(e_low + e_high < k_infinity)) return span;  // an overflowed crossing or bound (slab_bound)
  span.outcome = SpanOutcome::found;
  if (v.z() > 0) {
    span.in = {low, e_low};
    span.out = {high, e_high};
  } else {
    span.in = {high, e_high};
    span.out = {low, e_low};
    span.in_height = 1;
  }
  return span;
}

/// The cone's filter's first stage, and the cylinder's second (cylinder_entry_filter, where its
/// span filter cannot decide), on a line with two distinct side roots (D̃ > E_D, |ã| ≥ 2E_a):
/// the end where the exact line enters the primitive, from the one cap the line can enter
/// through and the side's one root that can be the entry, rather than from both roots, both
/// cap planes and span_filter's ordering of their four crossings (docs/accuracy.md, "the entry
/// filter"; its cost, docs/performance.md).
/// - The entry root. The kernel's roots are q̃/ã = (−b − σ√D)/a and c̃/q̃ = (−b + σ√D)/a (σ the
///   sign of b̃, q̃ < 0 for σ = +1; the exact ones with the same σ, within their
///   quotient_error_divided bounds when |q̃| ≥ 2E_q, as in bounded_roots). For a > 0 the smaller
///   root, t₁, is (−b − √D)/a; for a < 0 the larger, t₂, is the same expression. So
///   t_e = q̃ < 0 ? q̃/ã : c̃/q̃ is t₁ for a > 0, where the line enters the quadric's solid
///   [t₁, t₂] (one nappe for the cone), and t₂ for the cone's a < 0, where it enters the piece
///   [t₂, ∞) of the nappe w > 0 when v_z < 0 (cone_static_filter).
/// - Its height: z̃ = fl(õ_z + t̃_e·ṽ_z) (`at`, the kernel's point) is within
///   E_z = r_oz + |t̃|·r_v + e·(|ṽ_z| + r_v) + u·(1 + u)·(|z̃| + |t̃·ṽ_z|) of the exact line's
///   height at the exact t_e (its origin's and direction's errors, t's bound e, and at most two
///   roundings, fused or not; the code takes 2u for u·(1 + u), here and in d_i).
///   - Strictly inside the slab (1 − |z̃| > E_z): the entry is t_e itself, on the side (the line
///     is outside the solid just before t_e, and inside the slab there; for the cone, w > 0
///     there, its own nappe).
///   - Above (z̃ − 1 > E_z) for the cone with a > 0: w(t₁) < 0, so [t₁, t₂] lies in the other
///     nappe: a miss. For the cylinder: a miss when v_z ≥ 0 (z grows or stays along [t₁, t₂]),
///     else the top cap decides (below).
///   - Below (−1 − z̃ > E_z): a miss when v_z ≤ 0 (z falls or stays; for the cone's a < 0 the
///     piece [t₂, ∞) falls from below the base, and its other piece is in the other nappe),
///     else the bottom cap (the cone's base) decides.
/// - The cone with a < 0 and v_z > 0 needs no root: its nappe's piece is (−∞, t₁], which rises
///   from below the base, so the base decides.
/// - A cap z = h the line crosses into the slab (v_z's sign decided, |ṽ_z| > 2r_v): t̃_h =
///   plane_crossing, within slab_bound; its point (point_on_plane) has x̃, ỹ each within
///   d_i = r_oxy + |t̃_h|·r_v + e_h·(|ṽ_i| + r_v) + u·(1 + u)·(|x̃_i| + |t̃_h·ṽ_i|) of the exact
///   line's, so x² + y² − 1 is within Σ d_i·(2|x̃_i| + d_i) + 3u·s̃ of s̃ − 1 (s̃ = fl(x̃² + ỹ²),
///   one rounding per square and one for the sum, all of non-negative terms). Strictly inside
///   the disk, the line is inside the side's solid there (the cone's base is the solid's
///   section w = 1), and outside the slab just before: the entry is t_h, on the cap. Strictly
///   outside, t_h is not in [t₁, t₂] and lies beyond t₁ (the line reaches the cap after t₁
///   from the side of the slab z(t₁) is on), so beyond t₂, or past the nappe's piece that
///   rises through the base: the line misses.
/// - The entry decided, it is the hit if it is placed inside (t_min, t_max) (`place`), and a
///   miss if it is at t_max or beyond (every crossing is at or after it); before t_min (a ray
///   from inside) is left to the full filter, as is anything undecided.
/// All bounds carry the safety factor and the subnormal term. Returns the answer (a hit: the
/// kernel's t̃ of that part with its bound as the enclosure radius, its point and object
/// normal, `side_normal(p)` or (0, 0, h)), or undecided, and then the caller goes on.
/// `IsCone` selects the cone's cases (its top plane is the apex's, not a surface); r_oxy, r_oz
/// are the origin's radii in x and y, and in z (a translation's u·|õ_i|), r_v the direction's.
template <bool IsCone, class SideNormal>
RAYFORM_INLINE StaticFilter entry_filter(const Ray& r, double a, double b, double c, double discriminant,
                                         double e_a, double e_b, double e_c, double e_d, double r_oxy, double r_oz,
                                         double rv, SideNormal side_normal) {
  using Outcome = StaticFilter::Outcome;
  constexpr double u = k_filter_u, tiny = k_filter_tiny, safety = k_filter_safety;
  StaticFilter out;
  const Eigen::Vector3d& v = r.direction;
  const double vz = v.z();
  const bool rising = vz > 2 * rv, falling = vz < -2 * rv, level = vz == 0 && rv == 0;
  // The entry placed: a hit inside (t_min, t_max), a miss at t_max or beyond.
  const auto enter = [&](double t, double e, const Eigen::Vector3d& p, const Eigen::Vector3d& normal)
                         RAYFORM_INLINE_LAMBDA {
    const Placement placement = place(t, e, r);
    if (placement == Placement::inside) {
      out.outcome = Outcome::hit;
      out.t = t;
      out.error = e;
      out.point = p;
      out.normal = normal;
    } else if (placement == Placement::outside && t - e >= r.t_max) {
      out.outcome = Outcome::miss;
    }
    return out;
  };
  // The cap the line enters the slab through (the bottom rising, the top falling: a surface
  // of the cylinder only), first: a point strictly inside its disk is the entry whatever the
  // side's roots are.
  const bool capped = rising || (!IsCone && falling);
  bool cap_outside = false;
  if (capped) {
    const double height = rising ? -1.0 : 1.0;
    const double t = plane_crossing(r, height);
    const double e = slab_bound(vz, r_oz, rv)(t);
    const Eigen::Vector3d p = point_on_plane(r, t, height);
    const double magnitude = std::abs(t);
    const auto d = [&](double x, double vi) RAYFORM_INLINE_LAMBDA {
      return safety * (r_oxy + magnitude * rv + e * (std::abs(vi) + rv) +
                       2 * u * (std::abs(x) + std::abs(magnitude * vi)) + tiny);
    };
    const double dx = d(p.x(), v.x()), dy = d(p.y(), v.y());
    const double squares = p.x() * p.x() + p.y() * p.y();
    const double margin =
        safety * ((dx * (2 * std::abs(p.x()) + dx) + dy * (2 * std::abs(p.y()) + dy)) + 3 * u * squares + tiny);
    const bool finite = e < k_infinity;  // not an overflowed crossing or bound
    // The kernel's own disk test first, its margin's after (as for the side, below).
    if (squares < 1) {
      if (finite && 1 - squares > margin) return enter(t, e, p, Eigen::Vector3d(0, 0, height));
    } else {
      cap_outside = finite && squares - 1 > margin;
    }
  }
  if (IsCone && a < 0 && rising) {  // (−∞, t₁] rises through the base: the base decides
    if (cap_outside) out.outcome = Outcome::miss;
    return out;
  }
  if (!(std::abs(a) < k_infinity)) return out;  // an overflowed ã (bounded_roots)
  const double root = std::sqrt(discriminant);
  const double q = -(b + std::copysign(root, b));  // quadratic_roots' q̃
  const double e_q = q_bound(e_b, e_d, root, q);
  if (!(std::abs(q) >= 2 * e_q)) return out;
  const bool first = q < 0;
  const double t = first ? q / a : c / q;
  const double e = first ? quotient_error_divided(t, e_q, a, e_a) : quotient_error_divided(t, e_c, q, e_q);
  if (!(std::abs(t) < k_infinity && e < k_infinity)) return out;
  const Eigen::Vector3d p = at(r, t);
  const double magnitude = std::abs(t);
  const double e_z = safety * (r_oz + magnitude * rv + e * (std::abs(vz) + rv) +
                               2 * u * (std::abs(p.z()) + std::abs(magnitude * vz)) + tiny);
  // The kernel's own height test first, its margin's after: benign hits enter through the side
  // or a cap at random, so this branch mispredicts, and it then waits for t̃ and its point
  // only, not for their bounds (span_filter's reason).
  if (std::abs(p.z()) < 1) return 1 - std::abs(p.z()) > e_z ? enter(t, e, p, side_normal(p)) : out;
  // Entered above the slab: the cone's other nappe (a > 0), or the cylinder rising or level, or
  // falling past its top cap; below: falling or level, or rising past the bottom cap.
  bool miss = false;
  if (p.z() - 1 > e_z) {
    miss = IsCone ? a > 0 : rising || level || (falling && cap_outside);
  } else if (-1 - p.z() > e_z) {
    miss = falling || level || (rising && cap_outside);
  }
  if (miss) out.outcome = Outcome::miss;
  return out;
}

/// The answer for a convex primitive that is a quadric's solid cut by the slab −1 ≤ z ≤ 1,
/// from the exact line's interval in the quadric's solid, [side_in, side_out], and in the slab
/// (`slab`). The line meets the primitive on their intersection, whose ends are its only
/// surface crossings: entry = max(side_in*, slab_in*) and exit = min(side_out*, slab_out*),
/// when entry < exit (a side root outside the slab, or a plane crossing outside the side's
/// interval, is not on the surface: the kernels' height and in-disk tests say the same).
/// - An end's part (side or plane) is the one the kernel's own comparison of the two
///   candidates' t̃ picks; it is decided when the exact order is the same (their t̃ apart by
///   more than their bounds), and the end is then that candidate with its own bound;
///   otherwise the larger (smaller) t̃ with the larger bound (|max a_i − max b_i| ≤
///   max |a_i − b_i|), good for deciding emptiness but not for a hit. (No NaN reaches here:
///   bounded_roots and slab_span give finite crossings with finite bounds, or ±∞ with 0 for
///   none.)
/// - The entry above the exit by more than their bounds is a decided miss; otherwise they must
///   be apart by more than their bounds (not near a rim), and then the entry is the hit if it
///   is placed inside (t_min, t_max), else the exit if that is, else it is a miss: the nearest
///   surface crossing in the open interval, which the kernels' NearestHit keeps. The end
///   answered must have its part decided, and be a surface: `top` says whether the plane z = 1
///   is one (the cylinder's cap; the cone's apex plane meets its solid in one point only).
/// The hit is the kernel's: t̃ the double it computes for that part (QuadraticRoots,
/// plane_crossing), its point (at, point_on_plane) and its object normal (`side_normal(p)`,
/// or ±z). The ends are compared by `exceeds`. Measured with `rayform bench --primitive P
/// --seconds 1`, three rounds interleaved with the build before each change
/// (docs/performance.md):
/// - the cylinder compared its ends by outward steps (down, up: the same decisions up to
///   equality) until 2026-12-24, the faster form under an older layout; by difference its rows
///   are now 0.5–0.7 ns faster;
/// - each part taken from the kernel's comparison, its bounds' test after it (before,
///   decided_extreme tested the two orders by `exceeds` first, and the branch on the part,
///   which benign hits take at random, waited for the bounds): every cylinder row 1.3–1.5 ns
///   faster again (certified/fast 1.41–1.60 → 1.36–1.52), the cone's within noise;
/// - the order's test as one comparison of |t̃_side − t̃_plane|, rather than `exceeds` on the
///   chosen pair: the cylinder's rigid, similarity and affine rows 0.4–0.5 ns faster, identity
///   and translation 0.8 ns slower; kept as the simpler code.
template <class SideNormal>
RAYFORM_INLINE StaticFilter span_filter(const Ray& r, BoundedCrossing side_in, BoundedCrossing side_out,
                                        const SlabSpan& slab, bool top, SideNormal side_normal) {
  using Outcome = StaticFilter::Outcome;
  StaticFilter out;
  // Each end's part as the kernel's own comparison of the two candidates picks it (benign rays
  // take either at random, so the branches on it mispredict: they wait for the crossings only,
  // not for their bounds), and whether the exact order is that one (rarely not): when
  // |t̃_side − t̃_plane| > e_side + e_plane, which is `exceeds` for whichever is larger, as
  // fl(a − b) = −fl(b − a) (equal t̃'s give 0: not known). Not known, the end is the larger
  // (smaller) t̃ with the larger bound.
  const bool side_enters = side_in.t > slab.in.t, side_leaves = side_out.t < slab.out.t;
  const auto end = [](bool side_chosen, BoundedCrossing side, BoundedCrossing plane,
                       bool& known) RAYFORM_INLINE_LAMBDA {
    BoundedCrossing chosen = side_chosen ? side : plane;
    known = std::abs(side.t - plane.t) > side.e + plane.e;
    if (!known) chosen.e = std::max(side.e, plane.e);
    return chosen;
  };
  bool in_known = false, out_known = false;
  const BoundedCrossing entry = end(side_enters, side_in, slab.in, in_known);
  const BoundedCrossing exit = end(side_leaves, side_out, slab.out, out_known);
  // Whether high* > low* is decided.
  const auto above = [](BoundedCrossing high, BoundedCrossing low) RAYFORM_INLINE_LAMBDA {
    return exceeds(high.t, high.e, low.t, low.e);
  };
  if (above(entry, exit)) {
    out.outcome = Outcome::miss;  // the exact line misses the closed solid
    return out;
  }
  if (!above(exit, entry)) return out;  // near a rim or the apex
  BoundedCrossing hit = entry;
  bool known = in_known, side = side_enters;
  double height = slab.in_height;
  Placement placement = place(entry.t, entry.e, r);
  if (placement == Placement::outside) {
    hit = exit;
    known = out_known;
    side = side_leaves;
    height = -slab.in_height;
    placement = place(exit.t, exit.e, r);
  }
  if (placement == Placement::outside) {
    out.outcome = Outcome::miss;  // both exact crossings outside (t_min, t_max)
    return out;
  }
  // (The cone's apex plane as the answer would contradict D* > 0, which keeps the line off the
  // apex; the test is a guard, not a case the bounds produce.)
  if (placement == Placement::undecided || !known || (!side && height > 0 && !top)) return out;
  out.outcome = Outcome::hit;
  out.t = hit.t;
  out.error = hit.e;
  if (side) {
    out.point = at(r, hit.t);
    out.normal = side_normal(out.point);
  } else {
    out.point = point_on_plane(r, hit.t, height);
    out.normal = Eigen::Vector3d(0, 0, height);
  }
  return out;
}

/// The cylinder filter's radii under a linear transform (rigid, similarity, affine), in
/// relative form: r_o = origin·(‖õ‖∞ + κ) and r_v = direction·‖ṽ‖∞ from the kernel's own
/// object ray, whose magnitudes the filter takes anyway, where they were the world ray's
/// ∞-norms times the prepared bound (`radii`, two more norms and two widenings a ray) until
/// 2026-12-25. The error model is the sphere's (sphere_filter_constants, docs/accuracy.md):
/// every component of õ within ρ_o·‖õ‖∞ + σ_o of the exact object ray's, every component of ṽ
/// within ρ_v·‖ṽ‖∞, which with κ ≥ σ_o/ρ_o is ρ_o·(‖õ‖∞ + κ). certify forms the constants
/// once (relative_radius_constants), each with the safety factor, which covers the radii's two
/// roundings each; both radii add 2^-1070 (as `widen` does) for a product that underflows.
/// `linear` says whether they apply: false for the identity and a translation, whose bounds
/// are folded into the rounding terms.
struct RelativeRadii {
  bool linear = false;
  double origin = 0, kappa = 0, direction = 0;
  RAYFORM_INLINE double origin_radius(const Eigen::Vector3d& o) const {
    return origin * (largest(o) + kappa) + 0x1p-1070;
  }
  RAYFORM_INLINE double direction_radius(const Eigen::Vector3d& v) const {
    return direction * largest(v) + 0x1p-1070;
  }
  /// ‖x‖∞, by components (the filter has their magnitudes at hand).
  RAYFORM_INLINE static double largest(const Eigen::Vector3d& x) {
    return std::max(std::max(std::abs(x.x()), std::abs(x.y())), std::abs(x.z()));
  }
};

/// The constants above for ρ_o, σ_o, ρ_v (upper bounds, as sphere_filter_constants takes
/// them), in outward-rounded intervals; ρ_o must be positive (a linear transform's is at least
/// 5u·‖X‖∞·‖A‖∞), else, as for ∞ or NaN, the radii are ∞ and the filter never decides.
inline RelativeRadii relative_radius_constants(double rho_o, double sigma_o, double rho_v) {
  RelativeRadii k;
  k.linear = true;
  if (!(rho_o > 0 && sigma_o >= 0 && rho_v >= 0)) {
    k.origin = k.kappa = k.direction = k_infinity;
    return k;
  }
  const Interval safety(k_filter_safety);
  const auto upper = [](const Interval& x) {
    return x.hi >= 0 ? x.hi : k_infinity;  // NaN: never decides
  };
  k.origin = upper(safety * Interval(rho_o));
  k.kappa = upper(Interval(sigma_o) / Interval(rho_o));
  k.direction = upper(safety * Interval(rho_v));
  return k;
}

/// The cone's radii under a linear transform: RelativeRadii with the constants of its
/// discriminant's bound in relative form, so that D̃ < −E_D, the brackets' miss for a line off
/// the double cone, takes five operations over the kernel's 1-norms n_o = |õ_x| + |õ_y| +
/// |õ_w| and n_v = |ṽ_x| + |ṽ_y| + |ṽ_w| instead of cone_bounds' input parts (about 35 a ray).
/// cone_bounds bounds D̃'s move by E = 3·(2n_o·n_v + Δw)·Δw + 24u·(n_o·n_v)² (with the safety
/// factor and 2^-1040 for the subnormal range), Δw = d_o·n_v + n_o·d_v + d_o·d_v, d_o and d_v
/// twice the per-coordinate radii of (õ_x, õ_y, õ_w) and (ṽ_x, ṽ_y, ṽ_w). Those radii are at
/// most ε_o = ρ·(‖õ‖∞ + κ) + u·|õ_w| (õ_w = fl(1 − õ_z)/2 within u·|õ_w| of (1 − õ_z)/2, and
/// õ_z's radius halved) and ε_v = ρ_v·‖ṽ‖∞ + 2^-1075 (ṽ_w = −ṽ_z/2 rounds by 2^-1075 at most,
/// and only when subnormal), with ρ = `origin`, κ = `kappa`, ρ_v = `direction`. Here
/// |õ_z| ≤ 1 + |fl(1 − õ_z)|·(1 + 2u) gives ‖õ‖∞ ≤ 1 + 2(1 + 2u)·n_o, and |ṽ_z| ≤ 2|ṽ_w| +
/// 2^-1074 gives ‖ṽ‖∞ ≤ 2n_v + 2^-1074. With ρ_v < 1 (relative_ray_bound's α_v‖A‖ < 1/2
/// gives it; cone_radii makes the constants ∞ otherwise):
///   ε_o ≤ A_o·n_o + B_o,  A_o = 2ρ(1 + 2u) + u,  B_o = ρ·(1 + κ);
///   ε_v ≤ A_v·n_v + B_v,  A_v = 2ρ_v,  B_v = 2^-1073 (≥ ρ_v·2^-1074 + 2^-1075).
/// With Y = n_v + τ, τ = 2^-500 (so that Y² does not underflow), and X = n_o·Y ≥ n_o·n_v, each
/// of Δw's terms is a multiple of X or Y (n_o ≤ X/τ and 1 ≤ Y/τ take the absolute parts):
///   Δw ≤ P·X + Q·Y,  P = 2A_o + 2A_v + 4A_o·A_v + (2B_v + 4A_o·B_v)/τ,
///                    Q = 2B_o + 4B_o·A_v + 4B_o·B_v/τ,
/// and E grows with Δw and n_o·n_v, so
///   E ≤ (3(2 + P)·P + 24u)·X² + 6(1 + P)·Q·X·Y + 3Q²·Y² = Y²·(K₂·n_o² + K₁·n_o + K₀).
/// cone_radii forms K₂, K₁, K₀ (d_square, d_linear, d_one) once, in outward-rounded
/// intervals, with the safety factor, which covers the few roundings of the bound's
/// evaluation (discriminant_bound: sums and products of non-negative terms); 2^-1040 is added
/// for the roundings in the subnormal range, as cone_bounds adds it. Overflow gives ∞ (no
/// decision); the constants are ∞ where the radii are.
struct ConeRadii : RelativeRadii {
  double d_square = 0, d_linear = 0, d_one = 0;
  RAYFORM_INLINE double discriminant_bound(double n_o, double n_v) const {
    const double y = n_v + 0x1p-500;
    return std::fma(y * y, std::fma(std::fma(d_square, n_o, d_linear), n_o, d_one), k_filter_safety * k_filter_tiny);
  }
};
inline ConeRadii cone_radii(const RelativeRadii& radii) {
  ConeRadii k;
  static_cast<RelativeRadii&>(k) = radii;
  if (!radii.linear) return k;
  const auto upper = [](const Interval& x) {
    return x.hi >= 0 ? x.hi : k_infinity;  // NaN: never decides
  };
  if (!(radii.origin < k_infinity && radii.kappa < k_infinity && radii.direction < 1)) {  // B_v needs ρ_v < 1
    k.d_square = k.d_linear = k.d_one = k_infinity;
    return k;
  }
  const Interval u(k_filter_u), one(1), two(2), three(3), four(4), six(6), safety(k_filter_safety);
  const Interval rho(radii.origin), kappa(radii.kappa), rho_v(radii.direction), tau(0x1p-500);
  const Interval a_o = two * rho * (one + two * u) + u, b_o = rho * (one + kappa);
  const Interval a_v = two * rho_v, b_v(0x1p-1073);
  const Interval p = two * a_o + two * a_v + four * a_o * a_v + (two * b_v + four * a_o * b_v) / tau;
  const Interval q = two * b_o + four * b_o * a_v + four * b_o * b_v / tau;
  k.d_square = upper(safety * (three * (two + p) * p + Interval(24) * u));
  k.d_linear = upper(safety * (six * (one + p) * q));
  k.d_one = upper(safety * (three * q * q));
  return k;
}

/// The rounding part of the cylinder's E_D (before the safety factor), over the xy 1-norms'
/// product n_ov = n_o·n_v, n_v and W = |w̃| (the derivation: docs/accuracy.md, "the cylinder's
/// discriminant"); cylinder_static_filter adds the input part, and its identity and
/// translation bound, which the brackets share, is this alone.
RAYFORM_INLINE double cylinder_rounding_d(double n_v, double n_ov, double w) {
  constexpr double u = k_filter_u;
  return (4 * u * (n_v * n_v) + 3 * u * (w * w)) + (8 * u * (w * n_ov) + 16 * u * u * (n_ov * n_ov));
}

/// The cylinder's static filter: the solid x² + y² ≤ 1 cut by the slab (span_filter).
/// - The side's quadratic in x, y is the sphere's in two dimensions, with the same bounds over
///   the xy 1-norms n_o, n_v: E_a = (2n_v + d_v)·d_v + 3u·ã, E_b = Δw + 4u·n_o·n_v, E_c =
///   (2n_o + d_o)·d_o + 6u·n_o² + 4u, with d_o = 2r_o, d_v = 2r_v and Δw = d_o·n_v + n_o·d_v +
///   d_o·d_v, which bounds both b̃'s and the cross product's move from the exact ray (the
///   roundings: ã two products and a sum, b̃ gamma(3) of n_o·n_v, c̃ gamma(4) of n_o² + 1).
/// - E_D over the kernel's own W = |w̃|, w̃ = fl(fl(õ_x·ṽ_y) − fl(õ_y·ṽ_x)), rather than its
///   bound n_o·n_v (docs/accuracy.md, "the cylinder's discriminant"): w̃ is within
///   e_w = gamma(2)·n_o·n_v of the cross product w of (õ, ṽ), so |fl(w̃²) − w²| ≤ u·W² +
///   e_w·(2W + e_w); with ã's gamma(2)·n_v² and the subtraction's u·(ã + fl(w̃²)) the roundings
///   are within 3u·n_v² + 2u·W² + 4u·W·n_o·n_v + 4u²·(n_o·n_v)² (each with a factor 1 + O(u)),
///   and the exact ray's w* within Δw of w: (2|w| + Δw)·Δw ≤ (2W + 5u·n_o·n_v + Δw)·Δw. On a
///   hit W is at most about n_v (D̃ ≥ 0 means fl(w̃²) ≤ ã), so E_D is about n_o times smaller
///   than with n_o·n_v for W: until 2026-12-25 E_D = E_a-input + (2n_o·n_v + Δw)·Δw + 8u·n_v² +
///   10u·(n_o·n_v)².
/// - The terms in u beyond the roundings' (u·n_o·n_v in E_b, 2u·n_o² in E_c, 2u·W·n_o·n_v +
///   6u²·(n_o·n_v)² in E_D, all inside the multiples taken) are the same bounds for an exact
///   direction and an exact origin within u·|õ_i| of õ_i, a translation's object ray (called
///   with r_o = r_v = 0), as the sphere's: b̃ and the cross product move by u·n_o·n_v at most,
///   c̃ by (2u + u²)·n_o², the cross product's square by u·n_o·n_v·(2|w| + u·n_o·n_v); the slab's
///   crossings then take `slab_ro` = u·|õ_z| for r_o. For the other transforms they are slack.
/// - Under a linear transform the radii come from the instance's RelativeRadii and the
///   kernel's own õ, ṽ (`k.linear`); otherwise they are the arguments, and slab_ro is r_o.
/// - D̃ < −E_D is a decided miss: a line that misses the infinite cylinder misses the caps,
///   which lie inside it. D̃ > E_D with ã ≥ 2E_a gives the solid's interval between the two
///   roots (bounded_roots). An exactly zero v_xy (ã = 0, r_v = 0) gives all of t or nothing,
///   by the sign of c̃ against E_c. Anything else is undecided.
/// - The caps are the slab's planes (slab_span), both surfaces.
/// `Entry`: the entry filter in place of the span filter (cylinder_entry_filter, for a ray the
/// span filter left undecided), with `xy_ro` the origin's radius in x and y where the radii are
/// not the relative ones (a translation's u·max(|õ_x|, |õ_y|)).
template <bool Entry = false>
RAYFORM_INLINE StaticFilter cylinder_static_filter(const Ray& r, double ro, double rv, double slab_ro,
                                                  const RelativeRadii& k = {}, double xy_ro = 0) {
  using Outcome = StaticFilter::Outcome;
  constexpr double u = k_filter_u, tiny = k_filter_tiny, safety = k_filter_safety;
  StaticFilter out;
  const Eigen::Vector3d& o = r.origin;
  const Eigen::Vector3d& v = r.direction;
  BoundedCrossing side_in{-k_infinity, 0}, side_out{k_infinity, 0};
  const auto side_normal = [&r](const Eigen::Vector3d& p) RAYFORM_INLINE_LAMBDA {
    return nonzero_normal(Eigen::Vector3d(p.x(), p.y(), 0), r.direction);  // as Cylinder::intersect
  };
  const double a = v.x() * v.x() + v.y() * v.y();
  const double cross = o.x() * v.y() - o.y() * v.x();
  const double discriminant = a - cross * cross;
  const double n_o = std::abs(o.x()) + std::abs(o.y()), n_v = std::abs(v.x()) + std::abs(v.y());
  if (k.linear) {  // a linear transform's radii, from õ and ṽ (RelativeRadii)
    ro = k.origin_radius(o);
    rv = k.direction_radius(v);
    slab_ro = ro;
  }
  const double d_o = 2 * ro, d_v = 2 * rv, n_ov = n_o * n_v, w = std::abs(cross);
  // The input parts only where the object ray is not exact (identity: r_o = r_v = 0, and then
  // they are zero, which the compiler cannot drop from doubles). Computed always, the identity
  // row was 1.76–1.78× fast against 1.60–1.61× (three alternating `rayform bench --primitive
  // cylinder` runs; translation 1.80–1.81 → 1.71–1.72, the others within 0.03).
  double input_a = 0, input_d = 0, input_c = 0, input_b = 0;
  if (ro != 0 || rv != 0) {
    const double dw = d_o * n_v + n_o * d_v + d_o * d_v;
    input_a = (2 * n_v + d_v) * d_v;
    input_d = input_a + (2 * w + 5 * u * n_ov + dw) * dw;
    input_c = (2 * n_o + d_o) * d_o;
    input_b = dw;
  }
  const double e_a = safety * (input_a + 3 * u * a + tiny);
  const double e_d = safety * (input_d + cylinder_rounding_d(n_v, n_ov, w) + tiny);
  const double c = o.x() * o.x() + o.y() * o.y() - 1;
  const double e_c = safety * (input_c + (6 * u * (n_o * n_o) + 4 * u) + tiny);
  if (a == 0) {
    if (!(rv == 0 && v.x() == 0 && v.y() == 0)) return out;  // the exact v_xy may be nonzero
    if (c > e_c) {
      out.outcome = Outcome::miss;  // a line parallel to the axis, outside the cylinder
      return out;
    }
    if (!(c < -e_c)) return out;  // on or near the side: undecided
  } else {
    // The kernel's own sign of D̃ first, then E_D's test: a benign miss passes outside the
    // infinite cylinder or through it beyond the caps at random, so this branch mispredicts,
    // and it waits for D̃ alone (span_filter's reason). Identity and translation rows 1.6–1.8
    // ns faster in rayform bench (certified/fast 1.52 → 1.40), the others within noise.
    if (discriminant < 0) {
      if (discriminant < -e_d) out.outcome = Outcome::miss;
      return out;
    }
    if (!(discriminant > e_d) || !(a >= 2 * e_a)) return out;  // tangency, or a* near 0
    const double b = o.x() * v.x() + o.y() * v.y();
    const double e_b = safety * (input_b + 4 * u * n_ov + tiny);
    if constexpr (Entry) {
      // The span filter below left this ray undecided already (the first call).
      return entry_filter<false>(r, a, b, c, discriminant, e_a, e_b, e_c, e_d, k.linear ? ro : xy_ro, slab_ro,
                                 rv, side_normal);
    }
    if (!bounded_roots(a, b, c, discriminant, e_a, e_b, e_c, e_d, side_in, side_out)) return out;
  }
  const SlabSpan slab = slab_span(r, slab_ro, rv);
  if (slab.outcome != SpanOutcome::found) {
    if (slab.outcome == SpanOutcome::empty) out.outcome = Outcome::miss;
    return out;
  }
  return span_filter(r, side_in, side_out, slab, true, side_normal);
}

/// The cylinder's filter with the entry filter in place of its span filter, for the rays the
/// span filter leaves undecided (the certified query's cold ball fallback calls it first), out
/// of line and cold, with the radii of the first call: a translation's u·|õ_i| (`translated`),
/// else the relative radii under linear transforms, or none. As the filter's first stage the
/// entry filter made every cylinder row of `rayform bench` slower (docs/performance.md).
[[gnu::noinline, gnu::cold]] inline StaticFilter cylinder_entry_filter(const Ray& r, bool translated,
                                                                      const RelativeRadii& k) {
  constexpr double u = k_filter_u;
  const Eigen::Vector3d& o = r.origin;
  const double slab_ro = translated ? u * std::abs(o.z()) : 0.0;
  const double xy_ro = translated ? u * std::max(std::abs(o.x()), std::abs(o.y())) : 0.0;
  return cylinder_static_filter<true>(r, 0, 0, slab_ro, k, xy_ro);
}

/// A bracket filter's entry t̃ (cylinder_bracket_filter, cone_bracket_filter), the exact one
/// proven inside [lo, hi] = [fl(t̃ − radius), fl(t̃ + radius)] with the line outside the solid
/// before it: the hit when [lo, hi] is inside (t_min, t_max), with that as its enclosure
/// (filter_enclosure), a miss when lo is at t_max or beyond; false, `out` untouched, otherwise.
RAYFORM_INLINE bool enter_bracketed(StaticFilter& out, const Ray& r, double t, double lo, double hi, double radius,
                                    const Eigen::Vector3d& p, const Eigen::Vector3d& normal) {
  if (lo > r.t_min && hi < r.t_max) {
    out.outcome = StaticFilter::Outcome::hit;
    out.t = t;
    out.error = radius;
    out.point = p;
    out.normal = normal;
    return true;
  }
  if (lo >= r.t_max) {
    out.outcome = StaticFilter::Outcome::miss;
    return true;
  }
  return false;
}

/// The cylinder's first filter in the certified query, by brackets: the exact crossing that
/// the kernel's t̃ stands for is put between t_lo = fl(t̃ − R) and t_hi = fl(t̃ + R) by signs
/// at those two doubles, rather than by bounds on the quadratic's coefficients, its roots'
/// quotients and the slab's crossings (cylinder_static_filter). Any R is sound; R = ρ·|t̃| with
/// ρ = 2^-48 for the identity and a translation, and 2^-42 + 16·(origin + direction) of the
/// instance's relative radii for a linear transform (Kind = affine stands for rigid,
/// similarity and affine). The facts (docs/accuracy.md, "The cylinder's brackets"):
/// - g(t) = x*(t)² + y*(t)² − 1 on the exact line is a convex quadratic, so g(t_lo) > 0 >
///   g(t_hi) puts its smaller root t₁* in (t_lo, t_hi), with g > 0 before it: the line enters
///   the infinite solid x² + y² ≤ 1 there, and no cap point (inside that solid) is crossed
///   before. z*(t) is linear: the same side of a height at t_lo and t_hi is that side on all
///   of [t_lo, t_hi], and opposite sides put the plane's crossing in (t_lo, t_hi).
/// - Signs from the kernel's doubles at a double t: p̃_i = fl(õ_i + t·ṽ_i) (one fused
///   multiply-add) is within u·|p̃_i| + e of the exact line's p*_i(t) (+2^-1075 for a
///   subnormal), with e = 0 for the identity (õ, ṽ exact), e = u·|õ_i| for a translation
///   (õ = fl(o + x), x = −c exactly, ṽ exact) and e = r_o + |t|·r_v for a linear transform
///   (RelativeRadii: every component of õ within r_o, of ṽ within r_v). S̃ = fl(x̃² + ỹ²) is
///   within γ₂ of x̃² + ỹ², so g > 0 where S̃ > A and g < 0 where S̃ < B, with A = fl(fl(y² +
///   y) + fl(1 + 16u)), B = fl(fl(1 − 16u) − y) and y at least twice the 2-norm of e's x and
///   y parts with 2^-5 to spare: y = 2.1u·(|õ_x| + |õ_y|) for a translation, 3.1·E with E =
///   r_o + 1.0001·(|t̃| + R)·r_v ≥ the linear e at both ends (2√2 < 3.1/(1 + 2^-5)). That is
///   the sphere's argument in two dimensions: |p*_xy| ≥ (1 − u)·|p̃_xy| − z and ≤ (1 + u)·
///   |p̃_xy| + z for z = |e_xy|₂, and A ≥ (1 + 5.01u)·(1 + z)² + 2^-1070, B ≤ (1 − 5.01u)·(1 −
///   2z), the thresholds' own roundings inside the 16u − 5.01u margins. Likewise z* < 1 where
///   z̃ < I and z* > 1 where z̃ > O (and so for −z̃ and −1), with I = fl(fl(1 − 4u) − m), O =
///   fl(fl(1 + 4u) + m), m = 1.5u·|õ_z| for a translation and 1.01·E for a linear transform:
///   the fused multiply-add rounds the value õ_z + t·ṽ_z within e_z of z*, and rounding is
///   monotone, so z̃ < I ⇒ õ_z + t·ṽ_z < I ⇒ z* < I + e_z ≤ 1. For the identity I = O = 1.
/// The cases, for a line with D̃ ≥ 0 and ã > 0 and the kernel's entry root t̃₁ = q̃ < 0 ? q̃/ã :
/// c̃/q̃ (the smaller root, as in entry_filter) bracketed by g's signs:
/// - z* strictly inside (−1, 1) at both ends: t₁* is on the side and is the entry;
/// - above the slab at both ends (z* > 1): for v*_z ≥ 0 (ṽ_z ≥ r_v) z stays above on [t₁*,
///   t₂*], a miss; for ṽ_z < 0 the top cap decides (its bracket proves v*_z < 0). Below:
///   ṽ_z ≤ −r_v a miss, ṽ_z > 0 the bottom cap;
/// - a cap h (the plane the line crosses into the slab through): its crossing t̃_h =
///   plane_crossing bracketed by z's sides (beyond h at t_lo, inside at t_hi). z* beyond h at
///   the side's t_hi puts t_h* after it, so g < 0 at the cap's t_hi puts t_h* in (t₁*, t₂*),
///   inside the open disk: the entry. g > 0 at the cap's t_lo with t_lo ≥ the side's t_hi
///   puts t_lo past t₂*: the line leaves the infinite solid before it reaches the slab, a
///   miss.
/// An entry bracketed in (t_min, t_max) is the hit (the line is outside the solid before it),
/// with [t_lo, t_hi] as its enclosure; one at t_max or beyond is a miss. D̃ < −E_D is
/// cylinder_static_filter's miss (the same bound, under the identity and a translation; a
/// linear transform's D̃ < 0 goes to that filter, whose E_D has the radii). Everything else
/// (tangency, a rim, a ray from inside, an entry at t_min, a line parallel to the axis, NaN)
/// goes to cylinder_static_filter, with `slab_ro` = u·|õ_z| under a translation and the
/// instance's radii `k`; with `Alone` (the tests') it is undecided instead.
template <TransformKind Kind, bool Alone = false>
RAYFORM_INLINE StaticFilter cylinder_bracket_filter(const Ray& r, double slab_ro, const RelativeRadii& k) {
  constexpr bool translated = Kind == TransformKind::translation;
  constexpr bool linear = Kind != TransformKind::identity && !translated;
  using Outcome = StaticFilter::Outcome;
  constexpr double u = k_filter_u, safety = k_filter_safety;
  const Eigen::Vector3d& o = r.origin;
  const Eigen::Vector3d& v = r.direction;
  StaticFilter out;
  const double a = v.x() * v.x() + v.y() * v.y();
  const double cross = o.x() * v.y() - o.y() * v.x();
  const double discriminant = a - cross * cross;
  if (linear && discriminant < 0) {
    if constexpr (Alone) return out;
    return cylinder_static_filter(r, 0, 0, slab_ro, k);  // its E_D has the radii's parts
  }
  if (discriminant < 0) {
    // cylinder_static_filter's E_D with r_o = r_v = 0 (its translation's bounds as well).
    const double n_v = std::abs(v.x()) + std::abs(v.y()), n_ov = (std::abs(o.x()) + std::abs(o.y())) * n_v;
    if (discriminant < -(safety * (cylinder_rounding_d(n_v, n_ov, std::abs(cross)) + k_filter_tiny))) {
      out.outcome = Outcome::miss;
      return out;
    }
    if constexpr (Alone) return out;
    return cylinder_static_filter(r, 0, 0, slab_ro, k);
  }
  // Thresholds on S̃ and z̃ (above): constants for the identity, the ray's for a translation,
  // and for a linear transform the ray's at each bracket's t. For the identity z̃ = fl(z*) at
  // the double t, and rounding is monotone: z̃ < 1 ⇒ z* < 1, z̃ > 1 ⇒ z* > 1, no margin.
  constexpr double z_margin = Kind == TransformKind::identity ? 0.0 : 4 * u;
  double above = 1 + 16 * u, below = 1 - 16 * u, inside = 1 - z_margin, outside = 1 + z_margin;
  if constexpr (translated) {
    const double y = 2.1 * u * (std::abs(o.x()) + std::abs(o.y()));
    above = std::fma(y, y, y) + above;
    below = below - y;
    const double m = 1.5 * u * std::abs(o.z());
    inside = inside - m;
    outside = outside + m;
  }
  const double r_o = linear ? k.origin_radius(o) : 0.0, r_v = linear ? k.direction_radius(v) : 0.0;
  // The bracket's half-width relative to |t̃| (any width is sound; docs/accuracy.md has how
  // these were chosen): 2^-48 for the identity and a translation, which decides 99.3% of the
  // benign suite's hits with enclosures a median 0.66 of the span filter's; for a linear
  // transform 2^-42 plus 16 times the radii's relative constants, 97–99% of the hits with
  // enclosures a median 1.3–1.8 of its (2^-42 alone decides 49% under an affine transform).
  const double relative = linear ? 0x1p-42 + 16 * (k.origin + k.direction) : 0x1p-48;
  struct Ends {
    double radius, lo, hi, s_lo, s_hi, z_lo, z_hi, above, below, inside, outside;
  };
  const auto ends = [&](double t) RAYFORM_INLINE_LAMBDA {
    const double radius = relative * std::abs(t);
    Ends e{radius, t - radius, t + radius, 0, 0, 0, 0, above, below, inside, outside};
    const auto square = [&](double at_t) RAYFORM_INLINE_LAMBDA {
      const double x = std::fma(at_t, v.x(), o.x()), y = std::fma(at_t, v.y(), o.y());
      return std::fma(x, x, y * y);
    };
    e.s_lo = square(e.lo);
    e.s_hi = square(e.hi);
    e.z_lo = std::fma(e.lo, v.z(), o.z());
    e.z_hi = std::fma(e.hi, v.z(), o.z());
    if constexpr (linear) {
      // The error at either end, |t| + radius ≥ |lo|, |hi|; 1.0001 covers the roundings.
      const double error = r_o + 1.0001 * (std::abs(t) + radius) * r_v, y = 3.1 * error, m = 1.01 * error;
      e.above = std::fma(y, y, y) + above;
      e.below = below - y;
      e.inside = inside - m;
      e.outside = outside + m;
    }
    return e;
  };
  const auto enter = [&](double t, const Ends& e, const Eigen::Vector3d& p, const Eigen::Vector3d& normal)
                         RAYFORM_INLINE_LAMBDA { return enter_bracketed(out, r, t, e.lo, e.hi, e.radius, p, normal); };
  if (a > 0) {
    const double b = o.x() * v.x() + o.y() * v.y();
    const double c = o.x() * o.x() + o.y() * o.y() - 1;
    const double q = -(b + std::copysign(std::sqrt(discriminant), b));  // quadratic_roots' q̃
    const double t = q < 0 ? q / a : c / q;
    const Ends side = ends(t);
    if (side.s_lo > side.above && side.s_hi < side.below) {
      double height = 0;  // the cap that decides, if any
      if (std::abs(side.z_lo) < side.inside && std::abs(side.z_hi) < side.inside) {
        const Eigen::Vector3d p = at(r, t);
        if (enter(t, side, p, nonzero_normal(Eigen::Vector3d(p.x(), p.y(), 0), v))) return out;
      } else if (side.z_lo > side.outside && side.z_hi > side.outside) {
        if (v.z() >= r_v) {  // the exact v_z ≥ 0
          out.outcome = Outcome::miss;
          return out;
        }
        height = v.z() < 0 ? 1 : 0;  // the cap's bracket decides v_z's sign itself
      } else if (-side.outside > side.z_lo && -side.outside > side.z_hi) {
        if (v.z() <= -r_v) {
          out.outcome = Outcome::miss;
          return out;
        }
        height = v.z() > 0 ? -1 : 0;
      }
      if (height != 0) {
        const double t_h = plane_crossing(r, height);
        const Ends cap = ends(t_h);
        // Outside the slab at lo (beyond `height`), inside it at hi.
        const bool crossing = height > 0 ? (cap.z_lo > cap.outside && cap.z_hi < cap.inside)
                                         : (-cap.outside > cap.z_lo && cap.z_hi > -cap.inside);
        if (crossing) {
          // g < 0 at the cap's hi alone suffices: z* beyond the plane at the side's hi puts
          // t_h* past it, so t₁* < side.hi < t_h* < cap.hi < t₂*.
          if (cap.s_hi < cap.below) {
            if (enter(t_h, cap, point_on_plane(r, t_h, height), Eigen::Vector3d(0, 0, height))) return out;
          } else if (cap.s_lo > cap.above && cap.lo >= side.hi) {
            out.outcome = Outcome::miss;
            return out;
          }
        }
      }
    }
  }
  if constexpr (Alone) return out;
  return cylinder_static_filter(r, 0, 0, slab_ro, k);
}

/// A radius r_o for a translation's object origin: õ = fl(o + x) with x = −c exactly
/// (Transform's invariant) is one rounded addition from the exact o − c, so within u·|õ_i| ≤
/// u·‖õ‖∞ of it in each component. The product with the safety factor rounds, but rounding is
/// monotone and that error is itself a double (o, x and õ are), so the radius still holds it.
RAYFORM_INLINE double translated_origin_radius(const Ray& object_ray) {
  return k_filter_safety * k_filter_u * object_ray.origin.cwiseAbs().maxCoeff();
}

/// The bounds E_a, E_b, E_c, E_D of the cone's ã, b̃, c̃ and D̃ (cone_static_filter has their
/// derivation) for origin and direction radii r_o, r_v, or a translation's (`translated`, with
/// r_o = r_v = 0); cone_static_filter's and the cone's brackets'.
struct ConeBounds {
  double a, b, c, d;
};
RAYFORM_INLINE ConeBounds cone_bounds(const Ray& r, double ro, double rv, bool translated) {
  constexpr double u = k_filter_u, tiny = k_filter_tiny, safety = k_filter_safety;
  const Eigen::Vector3d& o = r.origin;
  const Eigen::Vector3d& v = r.direction;
  const double ow = (1 - o.z()) / 2, vw = -v.z() / 2;
  // −ṽ_z/2 is exact unless it underflows. (Not rv + tiny always: a subnormal r_v would make
  // every product with it subnormal, which this CPU runs about 30 ns slower per query.)
  const double rv3 = v.z() == 0 || std::abs(v.z()) >= 0x1p-1021 ? rv : rv + 0x1p-1074;
  const double n_v = std::abs(v.x()) + std::abs(v.y()) + std::abs(vw);
  const double n_xyw = std::abs(o.x()) + std::abs(o.y()) + std::abs(ow);
  if (ro == 0 && rv3 == 0) {  // folded (cone_static_filter)
    const double n_o = translated ? n_xyw + std::abs(o.z()) / 2 : n_xyw, n_ov = n_o * n_v;
    return {safety * (4 * u * n_v * n_v + tiny), safety * (5 * u * n_ov + tiny), safety * (6 * u * n_o * n_o + tiny),
            safety * (26 * u * n_ov * n_ov + tiny)};
  }
  // (A translation's ray here has a subnormal ṽ_z, whose half may round: the box's radius.)
  if (translated) ro = translated_origin_radius(r);
  const double n_o = n_xyw, n_ov = n_o * n_v;
  const double ro3 = std::max(ro, safety * (ro / 2 + u * std::abs(ow) + tiny));
  const double d_o = 2 * ro3, d_v = 2 * rv3;
  const double dw = d_o * n_v + n_o * d_v + d_o * d_v;  // each minor's, and b̃'s, input part
  return {safety * ((2 * n_v + d_v) * d_v + 4 * u * n_v * n_v + tiny), safety * (dw + 4 * u * n_ov + tiny),
          safety * ((2 * n_o + d_o) * d_o + 4 * u * n_o * n_o + tiny),
          safety * (3 * (2 * n_ov + dw) * dw + 24 * u * n_ov * n_ov + tiny)};
}

/// The cone's static filter: the solid x² + y² ≤ w² (w = (1 − z)/2) cut by the slab
/// (span_filter): inside the slab w ∈ [0, 1], where that is the cone's nappe, and the plane
/// z = 1 touches the solid only at the apex, so it is not a surface.
/// - The side is the cylinder's quadratic for the Lorentz form in (x, y, w): õ_w = fl(1 − õ_z)/2
///   is within r_o/2 + u·|õ_w| of the exact o_w and ṽ_w = −ṽ_z/2 within r_v/2, so the bounds
///   take r_o' = max(r_o, that) and r_v' = r_v over the 1-norms of all three coordinates (the
///   form's signs do not enlarge |Σ ±x_i·y_i| ≤ Σ|x_i|·|y_i|). D̃, a signed sum of three squared
///   2x2 minors, is within 3·(2n_o·n_v + Δw)·Δw of the exact D from the inputs and
///   24u·(n_o·n_v)² from rounding (each minor gamma(2) of n_o·n_v, its square about 5u of
///   (n_o·n_v)², the sum and difference 2u of three such terms). ã, b̃ and c̃ each round three
///   products and two sums: gamma(3), taken as 4u of their absolute-value sums.
/// - An exact direction (r_v = 0, ṽ_w exact) and an origin that is exact (r_o = 0) or a
///   translation's (`translated`, with r_o = r_v = 0: õ = fl(o + x), x = −c exactly, each
///   õ_i within u·|õ_i| of the exact o*_i) take no input parts: the inputs' perturbation folds
///   into the multiples of u, over a 1-norm n_o that has |õ_z|/2 in it under a translation.
///   fl(1 − õ_z) is within u·|fl(1 − õ_z)| of 1 − õ_z (which is 0 or at least 2^-53 in
///   magnitude: no underflow, and halving is exact), and under a translation (1 − õ_z)/2 is
///   within u·|õ_z|/2 of o*_w: |õ_w − o*_w| ≤ u·w' with w' = |õ_w|, or |õ_w| + |õ_z|/2, and
///   n_o = |õ_x| + |õ_y| + w'. The three minors' products pair an origin and a direction
///   coordinate of different indices, each pair at most once, so together the minors move by at
///   most u·n_o·n_v, each is at most n_o·n_v, and D moves by at most (2 + u)·u·(n_o·n_v)²:
///   E_D's 24u becomes 26u (the u² inside the safety factor). b̃'s products pair equal indices,
///   u·n_o·n_v more: 5u; c̃'s squares move by Σ(2|o_i| + Δ_i)·Δ_i ≤ (2 + u)·u·n_o²: 6u; ã none.
///   The rounding terms hold over the larger n_o too. In `rayform bench --primitive cone`, three
///   rounds interleaved with the build before (translation had taken the box's radius
///   u·‖õ‖∞ as r_o): certified ns identity 26.9–27.2 → 24.9 (certified/fast 1.68–1.74 →
///   1.55–1.56), translation 26.7–27.3 → 25.8–25.9 (1.72–1.74 → 1.64–1.66), rigid and
///   similarity 0.5–1.3 ns slower (1.59–1.63 → 1.63–1.66), affine 1.60–1.61 both: the general
///   path's one test more. (Its b̃ input part is now Δw, the same sum as the minors', which
///   brought the rigid row back from 1.69.)
/// - D̃ < −E_D is a decided miss: no real root means the quadric's value keeps one sign along
///   the line, and it cannot be negative throughout (where the line crosses w = 0 it is
///   x² + y² ≥ 0; a line with v_w = 0 has a = |v_xy|² ≥ 0), so the line misses the double
///   cone, and the base, inside it, too.
/// - D̃ > E_D and |ã| ≥ 2E_a: two distinct roots t₁ < t₂ (bounded_roots). For a > 0 the solid's
///   interval is [t₁, t₂] (in one nappe; the wrong one is outside the slab). For a < 0 the
///   double cone holds (−∞, t₁] and [t₂, ∞), one piece in each nappe, and the nappe of w > 0
///   is the one w grows toward: [t₂, ∞) for v_w > 0 (v_z < 0), (−∞, t₁] for v_z > 0 (ṽ_z's
///   sign is v_z's when |ṽ_z| ≥ 2r_v, which slab_span needs too). Anything else (a line
///   nearly parallel to a generator, or tangency) is undecided.
RAYFORM_INLINE StaticFilter cone_static_filter(const Ray& r, double ro, double rv, bool translated = false) {
  using Outcome = StaticFilter::Outcome;
  constexpr double u = k_filter_u;
  StaticFilter out;
  const Eigen::Vector3d& o = r.origin;
  const Eigen::Vector3d& v = r.direction;
  const double ow = (1 - o.z()) / 2, vw = -v.z() / 2;
  const double m_xw = o.x() * vw - ow * v.x();
  const double m_yw = o.y() * vw - ow * v.y();
  const double m_xy = o.x() * v.y() - o.y() * v.x();
  const double discriminant = m_xw * m_xw + m_yw * m_yw - m_xy * m_xy;
  const ConeBounds bounds = cone_bounds(r, ro, rv, translated);
  const double e_a = bounds.a, e_b = bounds.b, e_c = bounds.c, e_d = bounds.d;
  // The kernel's own sign of D̃ first, as the cylinder's (a benign miss may cross the
  // infinite double cone or not): every certified row 0.6–1.0 ns faster in rayform bench,
  // but the fast ones moved by 0.4–0.5 ns in the same runs, so certified/fast within noise.
  if (discriminant < 0) {
    if (discriminant < -e_d) out.outcome = Outcome::miss;
    return out;
  }
  if (!(discriminant > e_d)) return out;  // tangency (or NaN): undecided
  const double a = v.x() * v.x() + v.y() * v.y() - vw * vw;
  const double b = o.x() * v.x() + o.y() * v.y() - ow * vw;
  const double c = o.x() * o.x() + o.y() * o.y() - ow * ow;
  if (!(std::abs(a) >= 2 * e_a)) return out;  // a line nearly parallel to the side
  const auto side_normal = [](const Eigen::Vector3d& p) RAYFORM_INLINE_LAMBDA { return Cone::side_normal(p); };
  {
    // The entry filter's radii: a translation's u·|õ_i| (with r_o = r_v = 0 here), else r_o.
    const bool folded = translated && ro == 0;
    const double xy_ro = folded ? u * std::max(std::abs(o.x()), std::abs(o.y())) : ro;
    const double z_ro = folded ? u * std::abs(o.z()) : ro;
    const StaticFilter entry =
        entry_filter<true>(r, a, b, c, discriminant, e_a, e_b, e_c, e_d, xy_ro, z_ro, rv, side_normal);
    if (entry.outcome != Outcome::undecided) return entry;
  }
  BoundedCrossing near, far;
  if (!bounded_roots(a, b, c, discriminant, e_a, e_b, e_c, e_d, near, far)) return out;
  // A translation's slab takes u·|õ_z| for r_o, as the cylinder's.
  const SlabSpan slab = slab_span(r, translated && ro == 0 ? u * std::abs(o.z()) : ro, rv);
  if (slab.outcome != SpanOutcome::found) {
    if (slab.outcome == SpanOutcome::empty) out.outcome = Outcome::miss;
    return out;
  }
  BoundedCrossing side_in = near, side_out = far;
  if (a < 0) {
    // ṽ_z ≠ 0 with |ṽ_z| ≥ 2r_v here: slab_span found the slab's interval, and its other way,
    // ṽ_z = r_v = 0, would make ã = |ṽ_xy|² ≥ 0.
    if (v.z() < 0) {
      side_in = far;
      side_out = {k_infinity, 0};
    } else {
      side_in = {-k_infinity, 0};
      side_out = near;
    }
  }
  return span_filter(r, side_in, side_out, slab, false, side_normal);
}

/// The cone's first filter in the certified query, by brackets: cylinder_bracket_filter's
/// argument for g(t) = x*(t)² + y*(t)² − w*(t)², w = (1 − z)/2, on the exact line (the
/// derivation: docs/accuracy.md, "the cone's brackets"). t̃ = q̃ < 0 ? q̃/ã : c̃/q̃ is the kernel's
/// root (−b − √D)/a, where g falls through 0 whatever a's sign (the smaller root for a > 0, the
/// larger for a < 0); t̃' = q̃ < 0 ? c̃/q̃ : q̃/ã is where it rises. Each is bracketed by t_lo =
/// fl(t̃ − R), t_hi = fl(t̃ + R), R = ρ·|t̃| with the cylinder's ρ (2⁸ρ for the side where ρ
/// leaves its signs undecided, and for t̃'). The facts:
/// - g(t_lo) > 0 > g(t_hi) puts one root t* of g in (t_lo, t_hi); with w*(t*) > 0 the line is
///   outside the solid before it: for a ≥ 0, g > 0 there; for a < 0 the earlier piece of the
///   double cone, (−∞, t₁*], is in the nappe w < 0 (w has its one zero in [t₁*, t₂*], where
///   g = x² + y² ≥ 0, and not at a root, which would be the apex and make g = a·(t − t_w)² of
///   one sign). So too w* > 0 on all of g ≤ 0 after t*.
/// - w* ∈ (0, 1) at both ends (the slab): t* is on the side, and the entry.
/// - The base, for a line that rises: its crossing t̃_h = plane_crossing with w* > 1 at its
///   t_lo and w* < 1 at its t_hi (which proves v*_z > 0 and puts t_h* inside) and x*² + y*² < 1
///   at both ends (convex in t: below 1 on the whole bracket) is the entry, the line below the
///   base before it. g > 0 at its t_lo ≥ the side's t_hi puts t_h* past t₂*, t* being below
///   the base: a miss.
/// - w* > 1 at both of the side's ends (below the base) with ṽ_z ≤ −r_v: a miss (z stays
///   below). w* < 0 at both (the other nappe): for a > 0 (ã > E_a) all of g ≤ 0, [t₁*, t₂*],
///   has w < 0, a miss; for a < 0 and v_z > 0 (ã < −E_a, ṽ_z > r_v) t* is t₂*, the solid's
///   nappe holds (−∞, t₁*] (w falls), and g rising through 0 at t̃' with w* > 1 at both of its
///   ends puts that piece below the base: a miss.
/// - D̃ < −E_D is cone_static_filter's miss: cone_bounds' E_D for the identity and a
///   translation, its relative form (ConeRadii::discriminant_bound) under a linear transform.
///   Everything else (tangency, the apex, a ray from inside, an entry at t_min, ṽ_z below
///   2^-1021 under the identity or a translation, whose half may round) is undecided:
///   cone_static_filter, the caller's.
/// - Signs from doubles at a double t: x̃ = fl(õ_x + t·ṽ_x), ỹ and w̃ = fl(õ_w + t·ṽ_w) (õ_w =
///   fl(1 − õ_z)/2 and ṽ_w = −ṽ_z/2, the kernel's) are within u·|x̃| + e_x, and so on, of the
///   exact line's: e_x, e_y as the cylinder's (0, u·|õ_i|, or E = r_o + |t|·r_v), e_w = u·|õ_w|
///   for the identity, u·|õ_w| + u·|õ_z|/2 for a translation, at most u·|õ_w| + E for a linear
///   transform (whose ṽ_w is within r_v/2 + 2^-1075 ≤ r_v). Rounding is monotone: w̃ > m ⇒
///   w* > m − e_w, so with m ≥ e_w the thresholds are w̃ > m (w* > 0), w̃ < −m (w* < 0),
///   w̃ < fl(1 − 4u − m) (w* < 1) and w̃ > fl(1 + 4u + m) (w* > 1). With W = |w̃| (within u·W +
///   e_w of |w*|), ζ ≥ the 2-norm of e's x, y parts and C ≥ 1.02·(e_w + ζ) + 2^-510: S̃ =
///   fl(x̃² + ỹ²) > fl(P²), P = fl(W·(1 + 6u) + C), ⇒ |p*_xy| > |w*|, and S̃ < fl(M²), M =
///   max(fl(W·(1 − 6u) − C), 0), ⇒ |p*_xy| < |w*| (2^-510 keeps P² normal and covers the
///   subnormal terms); W = 1 exactly for the base's disk.
template <TransformKind Kind>
RAYFORM_INLINE StaticFilter cone_bracket_filter(const Ray& r, const ConeRadii& k) {
  constexpr bool translated = Kind == TransformKind::translation;
  constexpr bool linear = Kind != TransformKind::identity && !translated;
  using Outcome = StaticFilter::Outcome;
  constexpr double u = k_filter_u;
  const Eigen::Vector3d& o = r.origin;
  const Eigen::Vector3d& v = r.direction;
  StaticFilter out;
  // The radii before the quadratic (placed after the off-cone miss, which takes none, GCC
  // compiled the rigid query's hits to 401 instructions against 393, cachegrind).
  const double r_o = linear ? k.origin_radius(o) : 0.0, r_v = linear ? k.direction_radius(v) : 0.0;
  // The kernel's quadratic (Cone::intersect).
  const double ow = (1 - o.z()) / 2, vw = -v.z() / 2;
  const double m_xw = o.x() * vw - ow * v.x();
  const double m_yw = o.y() * vw - ow * v.y();
  const double m_xy = o.x() * v.y() - o.y() * v.x();
  const double discriminant = m_xw * m_xw + m_yw * m_yw - m_xy * m_xy;
  if (discriminant < 0) {
    double e_d;
    if constexpr (linear) {
      const double n_o = std::abs(o.x()) + std::abs(o.y()) + std::abs(ow);
      const double n_v = std::abs(v.x()) + std::abs(v.y()) + std::abs(vw);
      e_d = k.discriminant_bound(n_o, n_v);
    } else {
      e_d = cone_bounds(r, 0, 0, translated).d;
    }
    if (discriminant < -e_d) out.outcome = Outcome::miss;
    return out;
  }
  if (!linear && v.z() != 0 && std::abs(v.z()) < 0x1p-1021) return out;  // ṽ_w may round
  const double a = v.x() * v.x() + v.y() * v.y() - vw * vw;
  const double b = o.x() * v.x() + o.y() * v.y() - ow * vw;
  const double c = o.x() * o.x() + o.y() * o.y() - ow * ow;
  const double q = -(b + std::copysign(std::sqrt(discriminant), b));  // quadratic_roots' q̃
  // The ray's parts of the thresholds (above): m ≥ e_w and the offset C, once for the
  // identity and a translation; for a linear transform m = fl(fma(|t̃| + R, 1.03·r_v,
  // 1.03·(r_o + u·|õ_w|))) at each bracket's t̃, which with 3% to spare for its roundings is
  // at least e_w + E, and C = fl(2.45·m + 2^-510) ≥ 1.02·(e_w + E + √2·E) + 2^-510.
  const double u_w = u * std::abs(ow);
  const double m_ray = translated ? 1.02 * (u_w + 0.5 * u * std::abs(o.z())) : 1.02 * u_w;
  const double c_ray = translated ? m_ray + (1.02 * 1.01 * u) * (std::abs(o.x()) + std::abs(o.y())) + 0x1p-510
                                  : m_ray + 0x1p-510;
  const double m_o = linear ? 1.03 * (r_o + u_w) : 0.0, m_v = 1.03 * r_v;
  const double relative = linear ? 0x1p-42 + 16 * (k.origin + k.direction) : 0x1p-48;
  struct Ends {
    double radius, lo, hi, s_lo, s_hi, w_lo, w_hi, offset, m, inside, outside;
  };
  const auto ends = [&](double at_t, double width) RAYFORM_INLINE_LAMBDA {
    const double magnitude = std::abs(at_t), radius = width * magnitude;
    Ends e{radius, at_t - radius, at_t + radius, 0, 0, 0, 0, c_ray, m_ray, 0, 0};
    if constexpr (linear) {
      e.m = std::fma(magnitude + radius, m_v, m_o);
      e.offset = std::fma(e.m, 2.45, 0x1p-510);
    }
    e.inside = (1 - 4 * u) - e.m;
    e.outside = (1 + 4 * u) + e.m;
    const auto point = [&](double s, double& w) RAYFORM_INLINE_LAMBDA {
      const double x = std::fma(s, v.x(), o.x()), y = std::fma(s, v.y(), o.y());
      w = std::fma(s, vw, ow);
      return std::fma(x, x, y * y);
    };
    e.s_lo = point(e.lo, e.w_lo);
    e.s_hi = point(e.hi, e.w_hi);
    return e;
  };
  // g* > 0 (off the double cone) and g* < 0 (inside it) at one end.
  const auto off_cone = [](double s, double w, double c_w) RAYFORM_INLINE_LAMBDA {
    const double p = std::fma(std::abs(w), 1 + 6 * u, c_w);
    return s > p * p;
  };
  const auto in_cone = [](double s, double w, double c_w) RAYFORM_INLINE_LAMBDA {
    const double m = std::max(std::fma(std::abs(w), 1 - 6 * u, -c_w), 0.0);
    return s < m * m;
  };
  const auto in_slab = [](const Ends& e) RAYFORM_INLINE_LAMBDA {
    return e.w_lo > e.m && e.w_hi > e.m && e.w_lo < e.inside && e.w_hi < e.inside;
  };
  const auto below = [](const Ends& e) RAYFORM_INLINE_LAMBDA { return e.w_lo > e.outside && e.w_hi > e.outside; };
  // The base's crossing for a line proven to rise by its bracket: below the base at t_lo,
  // inside the slab at t_hi.
  const auto base = [](const Ends& e) RAYFORM_INLINE_LAMBDA { return e.w_lo > e.outside && e.w_hi < e.inside; };
  const auto enter = [&](double at_t, const Ends& e, const Eigen::Vector3d& p, const Eigen::Vector3d& normal)
                         RAYFORM_INLINE_LAMBDA { enter_bracketed(out, r, at_t, e.lo, e.hi, e.radius, p, normal); };
  const double t = q < 0 ? q / a : c / q;
  Ends side = ends(t, relative);
  bool falls = off_cone(side.s_lo, side.w_lo, side.offset) && in_cone(side.s_hi, side.w_hi, side.offset);
  if (!falls) {
    side = ends(t, relative * 0x1p8);
    falls = off_cone(side.s_lo, side.w_lo, side.offset) && in_cone(side.s_hi, side.w_hi, side.offset);
  }
  if (falls && in_slab(side)) {
    const Eigen::Vector3d p = at(r, t);
    enter(t, side, p, Cone::side_normal(p));
    return out;
  }
  if (v.z() > 0) {  // through the base, if its crossing is in the disk (base() proves v*_z > 0)
    const double t_h = plane_crossing(r, -1.0);
    const Ends cap = ends(t_h, relative);
    if (base(cap)) {
      if (in_cone(cap.s_lo, 1.0, cap.offset) && in_cone(cap.s_hi, 1.0, cap.offset)) {
        enter(t_h, cap, point_on_plane(r, t_h, -1.0), Eigen::Vector3d(0, 0, -1));
        return out;
      }
      // Off the cone at the base's t_lo ≥ the side's t_hi: t* < t_h*, so the entry is below
      // the base (w* > 1 there, the line rising), and g > 0 at t_lo puts t_h* past t₂*.
      if (falls && off_cone(cap.s_lo, cap.w_lo, cap.offset) && cap.lo >= side.hi) {
        out.outcome = Outcome::miss;
        return out;
      }
    }
  }
  if (!falls) return out;
  if (below(side)) {
    if (v.z() <= -r_v) out.outcome = Outcome::miss;  // the exact v_z ≤ 0: z stays below
  } else if (side.w_lo < -side.m && side.w_hi < -side.m) {  // the other nappe
    const double e_a = cone_bounds(r, r_o, r_v, translated).a;
    if (a > e_a) {
      out.outcome = Outcome::miss;
    } else if (a < -e_a && v.z() > r_v) {
      // The solid's nappe's piece (−∞, t₁*] ends below the base: a miss.
      const double t_rise = q < 0 ? c / q : q / a;
      const Ends exit = ends(t_rise, relative * 0x1p8);
      if (in_cone(exit.s_lo, exit.w_lo, exit.offset) && off_cone(exit.s_hi, exit.w_hi, exit.offset) && below(exit)) {
        out.outcome = Outcome::miss;
      }
    }
  }
  return out;
}

/// The mesh's static filter, on the fast kernel's own arithmetic (Mesh::nearest_face: the
/// watertight test on every face, the nearest crossing in (t_min, t_max) kept). Its bounds are
/// per ray, not per face: with P ≥ |ã_i − õ_i| for every vertex ã (the mesh's extent plus
/// ‖õ‖∞), the forward axis k of ṽ and |ṽ_k| ≥ 2r_v (so the exact v*_k is non-zero with ṽ_k's
/// sign, and the exact test with the same axes is the exact answer), derived in docs/accuracy.md
/// ("the mesh's static filter"):
/// - the shear S_x = ṽ_x/ṽ_k (|S_x| ≤ 1) is within E_S = 2r_v/(|ṽ_k| − r_v) + u of the exact
///   one (a quotient, as in quotient_error), and S_z = 1/ṽ_k within
///   E_Sz = r_v·|S_z|/(|ṽ_k| − r_v) + u·|S_z|;
/// - each sheared coordinate, fl(p_x − S_x·p_k) of p = fl(ã − õ), is within
///   E = 2r_o + E_S·(P + r_o) + 5u·P of the exact one and at most C = 2P in magnitude;
/// - each edge function, a difference of two products (edge_function), is within
///   E_e(C) = (4C + 2E)·E + 6u·C² (the inputs, then gamma(2) of 2C²);
/// - a face is decided hit when its three edge functions are all beyond E_e(2P) of 0 with one
///   sign (the exact ones then share it, and the determinant is not 0), decided missed when
///   two are beyond it with opposite signs; anything else is undecided;
/// - on a decided hit the exact origin lies inside the exact sheared triangle, so every
///   sheared coordinate is at most H = (2 + E_S)·L + E with L the mesh's largest edge
///   coordinate (|S*| ≤ 1 + E_S), and the weights are within E_h = min(E_e(2P), E_e(H));
/// - the determinant, fl(u + v + w), is within E_det = 3E_h + 3u·|det| (the three weights have
///   one sign, so their sum of magnitudes is |u + v + w|); each scaled forward coordinate
///   S_z·p_k is within E_z = |S_z|·(r_o + u·P) + E_Sz·(P + r_o) + u·Z of the exact one and at
///   most Z = |S_z|·P, so the numerator is within E_tz = |det|·(E_z + 4u·Z) + 3E_h·(Z + E_z),
///   and t = t_z/det within quotient_error;
/// - every decided hit's t must be placed against (t_min, t_max) (`place`), and the nearest
///   one's enclosure must lie below every other's: then the exact nearest crossing is on that
///   face and the fast kernel chose it too (it keeps the strictly nearest).
/// Same safety factor and subnormal term as the other filters. A decided hit is the fast
/// kernel's (t, point, face normal).
inline StaticFilter mesh_static_filter(const Mesh& mesh, const Ray& r, double ro, double rv) {
  using Outcome = StaticFilter::Outcome;
  constexpr double u = k_filter_u, tiny = k_filter_tiny, safety = k_filter_safety;
  StaticFilter out;
  const ShearedRay<double> sheared(r);
  const double vk = r.direction[sheared.kz];
  // An overflowed direction (kz is the largest component, so any infinite one is v_k) is not
  // within its bound of the exact one: its shear came out exact zeros, every crossing at t = 0
  // (the fuzz target's mesh scaled 1.7e-305 in z: a decided miss, the exact t being 1e-310).
  // The other filters' bounds go to ∞ through reciprocal_bound; this one divides.
  if (!(std::abs(vk) >= 2 * rv) || vk == 0 || !(std::abs(vk) < k_infinity)) return out;
  const double sz = std::abs(sheared.sz);
  const double p = safety * (mesh.extent() + r.origin.cwiseAbs().maxCoeff());
  const double z = safety * sz * p;
  // A weight's bound for sheared coordinates at most `size` in magnitude, each within e.
  const auto weight_error = [&](double size, double e) RAYFORM_INLINE_LAMBDA {
    return safety * ((4 * size + 2 * e) * e + 6 * u * size * size + tiny);
  };
  // The shear's bounds, with one division a ray (reciprocal_bound could be twice 1/|ṽ_k|, and
  // E_S multiplies every sheared coordinate's bound): gap ≥ 1/|v*_k| within the safety factor.
  const double gap = 1 / (std::abs(vk) - rv);
  const double e_s = safety * (2 * rv * gap + u + tiny);
  const double e_sz = safety * (rv * sz * gap + u * sz + tiny);
  // The sheared coordinates' bound E and the scaled forward coordinates' E_z.
  const double e = safety * (2 * ro + e_s * (p + ro) + 5 * u * p + tiny);
  const double e_z = safety * (sz * (ro + u * p) + e_sz * (p + ro) + u * z + tiny);
  const double e_edge = weight_error(2 * safety * p, e);
  // On a decided hit the exact ray's origin lies inside the exact sheared triangle, so each
  // exact sheared coordinate is within the triangle's sheared size, (2 + E_S)·(largest edge),
  // of 0 (|S*| ≤ 1 + E_S), and each computed one within that plus E: the weights' bound again
  // with this size for 2P, tighter by up to P over the face's size, for t's enclosure.
  const double size = safety * ((2 + e_s) * safety * mesh.largest_edge() + e);
  const double e_hit = std::min(e_edge, weight_error(size, e));
  const double e_num_face = safety * 3 * e_hit * (z + e_z);
  double best_t = 0, best_e = 0, others_lo = k_infinity;
  std::size_t best = mesh.faces().size();
  const auto& vertices = mesh.vertices();
  for (std::size_t f = 0; f < mesh.faces().size(); ++f) {
    const Mesh::Face& face = mesh.faces()[f];
    const TriangleEdges<double> x = triangle_edges(sheared, vertices[face[0]], vertices[face[1]], vertices[face[2]]);
    // std::min and std::max may drop a NaN weight: a miss is then decided by two others of
    // opposite signs (right whatever the third), and a hit by none (its determinant is NaN).
    const double lowest = std::min(std::min(x.u, x.v), x.w), highest = std::max(std::max(x.u, x.v), x.w);
    const bool above = lowest > e_edge, below = highest < -e_edge;
    if (!above && !below) {
      if (highest > e_edge && lowest < -e_edge) continue;  // decided miss of this face
      return out;                                           // an edge or a vertex too close to call
    }
    const double determinant = x.u + x.v + x.w;
    const double magnitude = std::abs(determinant);
    const double e_det = safety * (3 * e_hit + 3 * u * magnitude + tiny);
    if (!(magnitude >= 2 * e_det)) return out;
    const double t = triangle_t(sheared, x, determinant);
    const double e_t = quotient_error(t, safety * (magnitude * (e_z + 4 * u * z) + e_num_face + tiny), determinant, e_det);
    const Placement placement = place(t, e_t, r);
    if (placement == Placement::undecided) return out;
    if (placement == Placement::outside) continue;
    if (best == mesh.faces().size() || t < best_t) {  // NearestHit keeps the strictly nearer
      if (best != mesh.faces().size()) others_lo = std::min(others_lo, down(best_t - best_e));
      best = f;
      best_t = t;
      best_e = e_t;
    } else {
      others_lo = std::min(others_lo, down(t - e_t));
    }
  }
  if (best == mesh.faces().size()) {
    out.outcome = Outcome::miss;
    return out;
  }
  if (!(up(best_t + best_e) < others_lo)) return out;  // two crossings too close to order
  out.outcome = Outcome::hit;
  out.t = best_t;
  out.error = best_e;
  out.point = at(r, best_t);
  out.normal = mesh.face_normals()[best];
  return out;
}

/// The static filter of each primitive on object-ray radii, by overload: certified.hpp's first
/// stage. The sphere's takes its instance's constants instead (sphere_static_filter).
RAYFORM_INLINE StaticFilter static_filter(const Plane&, const Ray& r, double ro, double rv) {
  return planar_static_filter<false>(r, ro, rv);
}
RAYFORM_INLINE StaticFilter static_filter(const Disk&, const Ray& r, double ro, double rv) {
  return planar_static_filter<true>(r, ro, rv);
}
RAYFORM_INLINE StaticFilter static_filter(const Box&, const Ray& r, double ro, double rv) {
  return box_static_filter(r, ro, rv);
}
RAYFORM_INLINE StaticFilter static_filter(const Cylinder&, const Ray& r, double ro, double rv) {
  return cylinder_static_filter(r, ro, rv, ro);
}
RAYFORM_INLINE StaticFilter static_filter(const Cone&, const Ray& r, double ro, double rv) {
  return cone_static_filter(r, ro, rv);
}
inline StaticFilter static_filter(const Mesh& mesh, const Ray& r, double ro, double rv) {
  return mesh_static_filter(mesh, r, ro, rv);
}

}  // namespace rayform::detail
