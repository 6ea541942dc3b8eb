// First-order error bounds of the fast sphere kernel against the exact reference's answer.
#pragma once

#include <algorithm>
#include <cmath>

#include "rayform/instance.hpp"
#include "rayform/reference/reference.hpp"
#include "rayform_testing/error_bounds.hpp"

namespace rayform::testing {

struct FastBounds {
  double tangency;  ///< |margin| above this: the fast kernel must decide hit/miss right
  double t;         ///< |t_fast − t_exact| below this, when both hit
};

/// First-order bounds for the fast sphere (perturbation analysis of a·t² + 2b·t + c = 0 at a
/// root, where ∂t/∂(o', v') = −p·(δo + t·δv)/(p·v') and |p·v'| = √D), doubled for the
/// second-order terms. δo, δv: the object-space ray's error (object_space_error, ×√3 to go from
/// ∞- to 2-norms). The kernel's own roundings: a, b, c within gamma(3) of their magnitudes
/// a, |o||v|, |o|² + 1; the cross-product discriminant within gamma(8)·a·(1 + |o|²); q and the
/// final division within gamma(3)·|t|.
inline FastBounds fast_bounds(const Transform& m, const Ray& ray, const reference::Answer& a) {
  const double o = a.object_origin_norm, v = a.object_direction_norm, root_d = a.sqrt_discriminant;
  const auto [d_o, d_v] = object_ray_errors(m, ray.origin, ray.direction);
  FastBounds bounds;
  // ∂D from δo, δv relative to a·(1 + |o|²): ≤ 4·δv/|v| + δo (2|o|/(1 + |o|²) ≤ 1).
  bounds.tangency = 2 * (4 * d_v / v + d_o + gamma(8));
  if (!a.hit) return bounds;
  const double t = std::abs(a.hit->rounded.t);
  const double input = (d_o + t * d_v) / root_d;
  const double discriminant = gamma(8) * (1 + o * o) / (2 * root_d);
  const double b_term = gamma(3) * o * v * (1 + o * v / root_d) / (v * v);
  const double c_term = gamma(3) * (o * o + 1) / (2 * root_d);
  const double a_term = gamma(3) * ((o * o + 1) / (2 * root_d) + t);
  bounds.t = 2 * (input + discriminant + b_term + c_term + a_term + gamma(3) * t);
  return bounds;
}

}  // namespace rayform::testing

namespace rayform::testing {

/// First-order bound on |t_fast − t_exact| from the object-space ray's own error: the line
/// moves by δo + |t|·δv at the hit, and t moves by that over the rate |n̂·v'| at which the line
/// crosses the surface (∂t = −n̂·(δo + t·δv)/(n̂·v') for any implicit surface).
inline double input_term(const Transform& m, const Ray& ray, const reference::Answer& a) {
  const auto [d_o, d_v] = object_ray_errors(m, ray.origin, ray.direction);
  return (d_o + std::abs(a.hit->rounded.t) * d_v) / a.hit->crossing_rate;
}

/// A face crossing (h − o_i)/v_i rounds twice: gamma(2)·|t|.
inline double planar_term(const reference::Answer& a) { return gamma(2) * std::abs(a.hit->rounded.t); }

/// The kernel's own rounding of a root of a·t² + 2b·t + c = 0 found as q/a or c/q with
/// q = −(b + sign(b)·√D): perturbing a, b, c, D by δa, δb, δc, δD moves either root by at most
/// (t²·δa + |t|·δb + δc + |t|·δD/(2√D))/|q| (for q/a use 1/|a| = |t|/|q|; for c/q use
/// |c|/q² = |t|/|q|), |q| = |b| + √D; q's own sum and square root and the final division add
/// gamma(3)·|t|.
struct QuadraticErrors {
  double a, b, c, discriminant;  ///< bounds on |δa|, |δb|, |δc|, |δD|
};
inline double quadratic_term(double t, double b, double root_d, const QuadraticErrors& e) {
  t = std::abs(t);
  const double q = std::abs(b) + root_d;
  return (t * t * e.a + t * e.b + e.c + t * e.discriminant / (2 * root_d)) / q + gamma(3) * t;
}

inline double fast_t_bound(const Sphere&, const Transform& m, const Ray& ray, const reference::Answer& a) {
  return fast_bounds(m, ray, a).t;
}
inline double fast_t_bound(const Plane&, const Transform& m, const Ray& ray, const reference::Answer& a) {
  return 2 * (input_term(m, ray, a) + planar_term(a));
}
inline double fast_t_bound(const Disk&, const Transform& m, const Ray& ray, const reference::Answer& a) {
  return 2 * (input_term(m, ray, a) + planar_term(a));
}
inline double fast_t_bound(const Box&, const Transform& m, const Ray& ray, const reference::Answer& a) {
  return 2 * (input_term(m, ray, a) + planar_term(a));
}

/// Cylinder side, the unit circle's quadratic in (x, y) with the cross-product discriminant:
/// a = |v|² within gamma(2)·a, b = o·v within gamma(2)|o||v|, c = |o|² − 1 within
/// gamma(3)(|o|² + 1), D = a − (o × v)² within gamma(6)·a(1 + |o|²) (the cross product within
/// gamma(2)|o||v|, its square within gamma(5)|o|²|v|², the subtraction u). A cap is a face
/// crossing. Where the rounded point does not tell cap from side (z = ±1 within half an ulp)
/// both bounds are taken; √D is formed from the kernel's object ray (first order).
inline double fast_t_bound(const Cylinder&, const Transform& m, const Ray& ray, const reference::Answer& a) {
  const Ray r = to_object_space(m, ray);
  const double t = a.hit->rounded.t;
  const Eigen::Vector2d o2 = r.origin.head<2>(), v2 = r.direction.head<2>();
  const double o = o2.norm(), v = v2.norm();
  const double cross = o2.x() * v2.y() - o2.y() * v2.x();
  const double root_d = std::sqrt(std::max(0.0, v * v - cross * cross));
  const bool cap = std::abs(a.hit->rounded.object_point.z()) == 1;
  double own = cap ? planar_term(a) : 0;
  const QuadraticErrors e{gamma(2) * v * v, gamma(2) * o * v, gamma(3) * (o * o + 1),
                          gamma(6) * v * v * (1 + o * o)};
  if (root_d > 0) own = std::max(own, quadratic_term(t, o2.dot(v2), root_d, e));
  else if (!cap) return INFINITY;  // a tangent line: no first-order bound
  return 2 * (input_term(m, ray, a) + own);
}

/// Cone side, ⟨p, p⟩ = 0 in (x, y, w), w = (1 − z)/2, ⟨·,·⟩ the Lorentz form: with
/// o_h = (o_x, o_y, o_w), v_h = (v_x, v_y, v_w) (o_w rounded once, v_w exact) a within
/// gamma(3)|v_h|², b within gamma(4)|o_h||v_h|, c within gamma(5)|o_h|², and D, three squared
/// minors each within gamma(3)|o_h||v_h| before squaring, within 3·gamma(9)|o_h|²|v_h|². The
/// base is a face crossing; where the rounded point has z = −1 both bounds are taken.
inline double fast_t_bound(const Cone&, const Transform& m, const Ray& ray, const reference::Answer& a) {
  const Ray r = to_object_space(m, ray);
  const double t = a.hit->rounded.t;
  const Eigen::Vector3d oh(r.origin.x(), r.origin.y(), (1 - r.origin.z()) / 2);
  const Eigen::Vector3d vh(r.direction.x(), r.direction.y(), -r.direction.z() / 2);
  const double o = oh.norm(), v = vh.norm();
  const double m_xw = oh.x() * vh.z() - oh.z() * vh.x(), m_yw = oh.y() * vh.z() - oh.z() * vh.y();
  const double m_xy = oh.x() * vh.y() - oh.y() * vh.x();
  const double root_d = std::sqrt(std::max(0.0, m_xw * m_xw + m_yw * m_yw - m_xy * m_xy));
  const bool base = a.hit->rounded.object_point.z() == -1;
  double own = base ? planar_term(a) : 0;
  const QuadraticErrors e{gamma(3) * v * v, gamma(4) * o * v, gamma(5) * o * o, 3 * gamma(9) * o * o * v * v};
  const double b = oh.x() * vh.x() + oh.y() * vh.y() - oh.z() * vh.z();
  if (root_d > 0) own = std::max(own, quadratic_term(t, b, root_d, e));
  else if (!base) return INFINITY;  // the apex or a tangent line: no first-order bound
  return 2 * (input_term(m, ray, a) + own);
}

/// The watertight triangle test (Woop et al.) on a mesh. With L the largest ∞-norm of
/// (vertex − o') and v_kz the ray's largest direction component: the sheared vertex
/// coordinates have magnitude ≤ 2L (|S_x|, |S_y| ≤ 1) and error ≤ gamma(4)·2L; each edge
/// function ≤ 8L² within gamma(10)·8L²; the determinant U + V + W within gamma(12)·24L²; the
/// scaled depths S_z·(vertex − o')_kz ≤ L/|v_kz| within gamma(3) of that; T = ΣU·z within
/// gamma(16)·24L³/|v_kz|. The exact determinant is n·v'/v_kz (the shear has determinant
/// 1/v_kz and maps v' to +z), so |δt| ≤ 24L²(gamma(16)·L + |t||v_kz|·gamma(12))/|n·v'| + u|t|,
/// with |n·v'| = |n̂·v'|·|n| and |n| taken as the smallest face normal of the mesh.
inline double fast_t_bound(const Mesh& mesh, const Transform& m, const Ray& ray, const reference::Answer& a) {
  const Ray r = to_object_space(m, ray);
  const double t = std::abs(a.hit->rounded.t);
  double l = 0, n = INFINITY;
  for (const Eigen::Vector3d& x : mesh.vertices()) l = std::max(l, (x - r.origin).cwiseAbs().maxCoeff());
  for (const Eigen::Vector3d& x : mesh.face_normals()) n = std::min(n, x.norm());
  const double vkz = r.direction.cwiseAbs().maxCoeff();
  const double rate = a.hit->crossing_rate * n;
  const double own = 24 * l * l * (gamma(16) * l + t * vkz * gamma(12)) / rate + unit_roundoff<double> * t;
  return 2 * (input_term(m, ray, a) + own);
}

}  // namespace rayform::testing
