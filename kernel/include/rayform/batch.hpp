// Many rays against one transformed sphere, in structure-of-arrays form, vectorised.
#pragma once

#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "rayform/instance.hpp"
#include "rayform/shapes/sphere.hpp"

namespace rayform {

/// Rays as separate arrays of coordinates (structure of arrays), the layout SIMD lanes load.
struct RayBatch {
  std::vector<double> ox, oy, oz, dx, dy, dz, t_min, t_max;

  std::size_t size() const { return ox.size(); }
  void push_back(const Ray& r) {
    ox.push_back(r.origin.x());
    oy.push_back(r.origin.y());
    oz.push_back(r.origin.z());
    dx.push_back(r.direction.x());
    dy.push_back(r.direction.y());
    dz.push_back(r.direction.z());
    t_min.push_back(r.t_min);
    t_max.push_back(r.t_max);
  }
  Ray operator[](std::size_t i) const { return {{ox[i], oy[i], oz[i]}, {dx[i], dy[i], dz[i]}, t_min[i], t_max[i]}; }
};

/// Answers as arrays: hit[i] says whether ray i hit; then t, the world point and the unit world
/// normal of that hit (unspecified for a miss).
struct HitBatch {
  std::vector<unsigned char> hit;
  std::vector<double> t, px, py, pz, nx, ny, nz;

  void resize(std::size_t n) {
    for (auto* v : {&t, &px, &py, &pz, &nx, &ny, &nz}) v->resize(n);
    hit.resize(n);
  }
  std::optional<Hit> operator[](std::size_t i) const {
    if (!hit[i]) return std::nullopt;
    return Hit{t[i], {px[i], py[i], pz[i]}, {nx[i], ny[i], nz[i]}, {}};
  }
};

namespace detail {

/// One row of apply_linear: r2·z + (r1·y + r0·x), fused as there.
RAYFORM_INLINE double linear(const double (&row)[3], double x, double y, double z) {
  return fast_mul_add(row[2], z, fast_mul_add(row[1], y, row[0] * x));
}

/// The batch loop for one way of taking rays to object space and normals back: Move 0 keeps
/// the ray (identity), 1 adds the translation, 2 applies M⁻¹; Normal 0 keeps the object
/// normal, 1 applies M's linear part (rigid, similarity), 2 the inverse transpose (affine).
template <int Move, int Normal>
void sphere_batch_loop(const Transform& m, const RayBatch& rays, HitBatch& out) {
  const Eigen::Matrix4d& g = m.object_from_world();
  const Eigen::Matrix4d& f = m.world_from_object();
  double x[3][3], tr[3], nm[3][3];
  for (int i = 0; i < 3; ++i) {
    tr[i] = g(i, 3);
    for (int j = 0; j < 3; ++j) {
      x[i][j] = g(i, j);
      nm[i][j] = Normal == 2 ? g(j, i) : f(i, j);
    }
  }
  const std::size_t n = rays.size();
  const double* ox = rays.ox.data();
  const double* oy = rays.oy.data();
  const double* oz = rays.oz.data();
  const double* dx = rays.dx.data();
  const double* dy = rays.dy.data();
  const double* dz = rays.dz.data();
  const double* t_min = rays.t_min.data();
  const double* t_max = rays.t_max.data();
  unsigned char* hit = out.hit.data();
  double* t_out = out.t.data();
  double* px = out.px.data();
  double* py = out.py.data();
  double* pz = out.pz.data();
  double* nx = out.nx.data();
  double* ny = out.ny.data();
  double* nz = out.nz.data();
  for (std::size_t i = 0; i < n; ++i) {
    // to_object_space, in apply_linear's fixed order.
    double o0 = ox[i], o1 = oy[i], o2 = oz[i], v0 = dx[i], v1 = dy[i], v2 = dz[i];
    if constexpr (Move == 1) {
      o0 = o0 + tr[0];
      o1 = o1 + tr[1];
      o2 = o2 + tr[2];
    } else if constexpr (Move == 2) {
      o0 = linear(x[0], ox[i], oy[i], oz[i]) + tr[0];
      o1 = linear(x[1], ox[i], oy[i], oz[i]) + tr[1];
      o2 = linear(x[2], ox[i], oy[i], oz[i]) + tr[2];
      v0 = linear(x[0], dx[i], dy[i], dz[i]);
      v1 = linear(x[1], dx[i], dy[i], dz[i]);
      v2 = linear(x[2], dx[i], dy[i], dz[i]);
    }
    // unit_sphere_nearest_root with its branches as selects (dot3's left-to-right sums).
    const double cx = o1 * v2 - o2 * v1, cy = o2 * v0 - o0 * v2, cz = o0 * v1 - o1 * v0;
    const double a = v0 * v0 + v1 * v1 + v2 * v2;
    const double discriminant = a - (cx * cx + cy * cy + cz * cz);
    const double b = -(o0 * v0 + o1 * v1 + o2 * v2);
    const double c = (o0 * o0 + o1 * o1 + o2 * o2) - 1.0;
    // √max(D, 0): the same root where it is used (D ≥ 0), and no domain error (errno).
    const double q = b + std::copysign(std::sqrt(discriminant >= 0 ? discriminant : 0.0), b);
    const double c_q = c / q, q_a = q / a;
    const double near = q > 0 ? c_q : q_a, far = q > 0 ? q_a : c_q;
    // Bitwise & and | on the comparisons: no short-circuit branches in the loop.
    const bool near_in = (near > t_min[i]) & (near < t_max[i]), far_in = (far > t_min[i]) & (far < t_max[i]);
    const bool zero_in = (0.0 > t_min[i]) & (0.0 < t_max[i]);
    const bool found = (discriminant >= 0) & ((q != 0) ? (near_in | far_in) : ((q == 0) & zero_in));
    const double t = q != 0 ? (near_in ? near : far) : 0.0;
    // The object point (the sphere's normal) and the world point, one FMA each, as `at`.
    const double p0 = std::fma(t, v0, o0), p1 = std::fma(t, v1, o1), p2 = std::fma(t, v2, o2);
    double w0 = p0, w1 = p1, w2 = p2;
    if constexpr (Normal != 0) {
      w0 = linear(nm[0], p0, p1, p2);
      w1 = linear(nm[1], p0, p1, p2);
      w2 = linear(nm[2], p0, p1, p2);
    }
    // unit_vector's fast range; outside it (never for a unit-size object seen from a sane
    // distance) hit = 2 asks the scalar fix-up below.
    const double squared = w0 * w0 + w1 * w1 + w2 * w2;
    const double length = std::sqrt(squared);
    const bool in_range = (squared > 0x1p-1000) & (squared < 0x1p1000);
    hit[i] = static_cast<unsigned char>(found ? (in_range ? 1 : 2) : 0);
    t_out[i] = t;
    px[i] = std::fma(t, dx[i], ox[i]);
    py[i] = std::fma(t, dy[i], oy[i]);
    pz[i] = std::fma(t, dz[i], oz[i]);
    nx[i] = w0 / length;
    ny[i] = w1 / length;
    nz[i] = w2 / length;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (hit[i] != 2) continue;
    hit[i] = 1;
    const Ray o = to_object_space(m, rays[i]);
    const Eigen::Vector3d unit = normal_to_world(m, at(o, t_out[i]));
    nx[i] = unit.x();
    ny[i] = unit.y();
    nz[i] = unit.z();
  }
}

}  // namespace detail

/// The closest hit of every ray of `rays` with a transformed sphere. The loop body is the
/// scalar kernel's arithmetic (to_object_space, unit_sphere_nearest_root, at, normal_to_world)
/// with every branch but the transform kind's written as a select, over arrays, and every
/// value is computed by the same operations in the same order as the scalar kernel, so each
/// answer is bit-identical to intersect(instance, rays[i]) (the object point is not
/// reported); tests/test_batch.cpp checks it. Not yet vectorised: GCC 12 at -O3
/// -march=native reports "control flow in loop" for it (`-fopt-info-vec-missed`: under the
/// default -ftrapping-math it does not if-convert the comparisons), so today it runs scalar.
inline void intersect_batch(const Instance<Sphere>& instance, const RayBatch& rays, HitBatch& out) {
  out.resize(rays.size());
  const Transform& m = instance.world_from_object;
  switch (m.kind()) {
    case TransformKind::identity: return detail::sphere_batch_loop<0, 0>(m, rays, out);
    case TransformKind::translation: return detail::sphere_batch_loop<1, 0>(m, rays, out);
    case TransformKind::rigid:
    case TransformKind::similarity: return detail::sphere_batch_loop<2, 1>(m, rays, out);
    case TransformKind::affine: return detail::sphere_batch_loop<2, 2>(m, rays, out);
  }
}

}  // namespace rayform
