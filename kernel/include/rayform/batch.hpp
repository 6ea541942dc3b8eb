// Many rays against one transformed sphere, in structure-of-arrays form, vectorised.
#pragma once

#include <Eigen/Core>
#include <cmath>
#if defined(__AVX__)
#include <immintrin.h>
#endif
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

using Lanes = Eigen::Array<double, 8, 1>;

/// a·b + c lane by lane as fast_mul_add does: one rounding where the CPU has FMA (the vector
/// FMA instruction; std::fma in a loop is not vectorised, errno), a·b + c elsewhere.
RAYFORM_INLINE Lanes fma_lanes(const Lanes& a, const Lanes& b, const Lanes& c) {
#if defined(__AVX512F__) && defined(__FMA__)
  Lanes r;
  _mm512_storeu_pd(r.data(), _mm512_fmadd_pd(_mm512_loadu_pd(a.data()), _mm512_loadu_pd(b.data()), _mm512_loadu_pd(c.data())));
  return r;
#elif defined(__AVX__) && defined(__FMA__)
  Lanes r;
  for (int h = 0; h < 8; h += 4) {
    _mm256_storeu_pd(r.data() + h, _mm256_fmadd_pd(_mm256_loadu_pd(a.data() + h), _mm256_loadu_pd(b.data() + h),
                                                   _mm256_loadu_pd(c.data() + h)));
  }
  return r;
#else
  Lanes r;
  for (int k = 0; k < 8; ++k) r[k] = fast_mul_add(a[k], b[k], c[k]);
  return r;
#endif
}
/// √x lane by lane, correctly rounded as std::sqrt is. Not Eigen's Array::sqrt: under its
/// default EIGEN_FAST_MATH it computes double square roots from an approximate reciprocal
/// square root (measured: 4·10⁵ of 8·10⁵ lanes off by an ulp).
RAYFORM_INLINE Lanes sqrt_lanes(const Lanes& x) {
  Lanes r;
#if defined(__AVX512F__)
  _mm512_storeu_pd(r.data(), _mm512_sqrt_pd(_mm512_loadu_pd(x.data())));
#elif defined(__AVX__)
  _mm256_storeu_pd(r.data(), _mm256_sqrt_pd(_mm256_loadu_pd(x.data())));
  _mm256_storeu_pd(r.data() + 4, _mm256_sqrt_pd(_mm256_loadu_pd(x.data() + 4)));
#else
  for (int k = 0; k < 8; ++k) r[k] = std::sqrt(x[k]);
#endif
  return r;
}

/// One row of apply_linear on lanes: r2·z + (r1·y + r0·x), fused as there.
RAYFORM_INLINE Lanes linear_lanes(const double (&row)[3], const Lanes& x, const Lanes& y, const Lanes& z) {
  return fma_lanes(Lanes::Constant(row[2]), z, fma_lanes(Lanes::Constant(row[1]), y, row[0] * x));
}

/// The batch loop for one way of taking rays to object space and normals back: Move 0 keeps
/// the ray (identity), 1 adds the translation, 2 applies M⁻¹; Normal 0 keeps the object
/// normal, 1 applies M's linear part (rigid, similarity), 2 the inverse transpose (affine).
/// Eight rays at a time in Eigen arrays, whose comparisons and selects Eigen evaluates with
/// vector compare and blend instructions (the compiler's own vectoriser would not if-convert
/// them under -ftrapping-math); the rest one by one with the scalar kernel.
template <int Move, int Normal>
void sphere_batch_loop(const Instance<Sphere>& instance, const RayBatch& rays, HitBatch& out) {
  const Transform& m = instance.world_from_object;
  const Eigen::Matrix4d& g = m.object_from_world();
  const Eigen::Matrix4d& f = m.world_from_object();
  double x[3][3], nm[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      x[i][j] = g(i, j);
      nm[i][j] = Normal == 2 ? g(j, i) : f(i, j);
    }
  }
  const std::size_t n = rays.size(), blocks = n / 8 * 8;
  const auto load = [](const std::vector<double>& v, std::size_t i) { return Eigen::Map<const Lanes>(v.data() + i); };
  for (std::size_t i = 0; i < blocks; i += 8) {
    const Lanes ox = load(rays.ox, i), oy = load(rays.oy, i), oz = load(rays.oz, i);
    const Lanes dx = load(rays.dx, i), dy = load(rays.dy, i), dz = load(rays.dz, i);
    const Lanes t_min = load(rays.t_min, i), t_max = load(rays.t_max, i);
    Lanes o0 = ox, o1 = oy, o2 = oz, v0 = dx, v1 = dy, v2 = dz;
    if constexpr (Move == 1) {
      o0 = ox + g(0, 3);
      o1 = oy + g(1, 3);
      o2 = oz + g(2, 3);
    } else if constexpr (Move == 2) {
      o0 = linear_lanes(x[0], ox, oy, oz) + g(0, 3);
      o1 = linear_lanes(x[1], ox, oy, oz) + g(1, 3);
      o2 = linear_lanes(x[2], ox, oy, oz) + g(2, 3);
      v0 = linear_lanes(x[0], dx, dy, dz);
      v1 = linear_lanes(x[1], dx, dy, dz);
      v2 = linear_lanes(x[2], dx, dy, dz);
    }
    // unit_sphere_nearest_root, its branches as selects (dot3's left-to-right sums).
    const Lanes cx = o1 * v2 - o2 * v1, cy = o2 * v0 - o0 * v2, cz = o0 * v1 - o1 * v0;
    const Lanes a = (v0 * v0 + v1 * v1) + v2 * v2;
    const Lanes discriminant = a - ((cx * cx + cy * cy) + cz * cz);
    const Lanes b = -((o0 * v0 + o1 * v1) + o2 * v2);
    const Lanes c = ((o0 * o0 + o1 * o1) + o2 * o2) - 1.0;
    const Lanes root = sqrt_lanes(discriminant.max(0.0));
    // copysign(root, b) for b ≠ 0; the lanes with b = ±0 (where the sign bit decides) are
    // redone by the scalar kernel below.
    const Lanes q = (b > 0).select(b + root, b - root);
    const Lanes c_q = c / q, q_a = q / a;
    const Lanes near = (q > 0).select(c_q, q_a), far = (q > 0).select(q_a, c_q);
    const auto near_in = (near > t_min) && (near < t_max);
    const auto far_in = (far > t_min) && (far < t_max);
    const Lanes t = near_in.select(near, far);
    const auto found = (discriminant >= 0) && (near_in || far_in);
    // The object point (the sphere's normal) and the world point, one FMA each, as `at`.
    const Lanes p0 = fma_lanes(t, v0, o0), p1 = fma_lanes(t, v1, o1), p2 = fma_lanes(t, v2, o2);
    Lanes w0 = p0, w1 = p1, w2 = p2;
    if constexpr (Normal != 0) {
      w0 = linear_lanes(nm[0], p0, p1, p2);
      w1 = linear_lanes(nm[1], p0, p1, p2);
      w2 = linear_lanes(nm[2], p0, p1, p2);
    }
    const Lanes squared = (w0 * w0 + w1 * w1) + w2 * w2;
    const Lanes length = sqrt_lanes(squared);
    // Lanes for the scalar kernel: b = ±0 or q = 0 (the double root at t = 0 and the sign of
    // zero), and normals outside unit_vector's fast range.
    const auto redo = (b == 0) || (q == 0) || !((squared > 0x1p-1000) && (squared < 0x1p1000));
    const auto store = [&](std::vector<double>& v, const Lanes& value) { Eigen::Map<Lanes>(v.data() + i) = value; };
    store(out.t, t);
    store(out.px, fma_lanes(t, dx, ox));
    store(out.py, fma_lanes(t, dy, oy));
    store(out.pz, fma_lanes(t, dz, oz));
    store(out.nx, w0 / length);
    store(out.ny, w1 / length);
    store(out.nz, w2 / length);
    const Lanes code = redo.select(Lanes::Constant(2), found.select(Lanes::Constant(1), Lanes::Zero()));
    for (int k = 0; k < 8; ++k) out.hit[i + static_cast<std::size_t>(k)] = static_cast<unsigned char>(code[k]);
  }
  for (std::size_t j = 0; j < n; ++j) {
    if (j < blocks && out.hit[j] != 2) continue;
    const std::optional<Hit> h = intersect(instance, rays[j]);
    out.hit[j] = h.has_value();
    if (!h) continue;
    out.t[j] = h->t;
    out.px[j] = h->point.x();
    out.py[j] = h->point.y();
    out.pz[j] = h->point.z();
    out.nx[j] = h->normal.x();
    out.ny[j] = h->normal.y();
    out.nz[j] = h->normal.z();
  }
}

}  // namespace detail

/// The closest hit of every ray of `rays` with a transformed sphere: eight rays at a time in
/// SIMD lanes, the scalar kernel's arithmetic (to_object_space, unit_sphere_nearest_root, at,
/// normal_to_world) with its branches as vector selects, the same operations in the same
/// order, so each answer is bit-identical to intersect(instance, rays[i]) (the object point is
/// not reported); tests/test_batch.cpp checks it. The vector width is the build's (AVX-512 or
/// AVX2 with FMA under -march=native, as rayform's own targets build; Eigen's packets and a
/// few intrinsics), chosen at build time; without AVX the same code runs lane by lane.
/// Measured in `rayform bench`: 1.4× (identity) to 1.8× (affine) the scalar kernel on the
/// same rays; five vector divisions per eight rays, kept for bit-identity, bound it.
inline void intersect_batch(const Instance<Sphere>& instance, const RayBatch& rays, HitBatch& out) {
  out.resize(rays.size());
  switch (instance.world_from_object.kind()) {
    case TransformKind::identity: return detail::sphere_batch_loop<0, 0>(instance, rays, out);
    case TransformKind::translation: return detail::sphere_batch_loop<1, 0>(instance, rays, out);
    case TransformKind::rigid:
    case TransformKind::similarity: return detail::sphere_batch_loop<2, 1>(instance, rays, out);
    case TransformKind::affine: return detail::sphere_batch_loop<2, 2>(instance, rays, out);
  }
}

}  // namespace rayform
