// Many rays against one transformed sphere, in structure-of-arrays form, vectorised.
#pragma once

#include <Eigen/Core>
#include <cmath>
#if defined(__AVX__)
#include <immintrin.h>
#endif
#include <cstddef>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>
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
  /// Stores answer i: its hit flag and, for a hit, t, the point and the normal.
  void set(std::size_t i, const std::optional<Hit>& h) {
    hit[i] = h.has_value();
    if (!h) return;
    t[i] = h->t;
    px[i] = h->point.x();
    py[i] = h->point.y();
    pz[i] = h->point.z();
    nx[i] = h->normal.x();
    ny[i] = h->normal.y();
    nz[i] = h->normal.z();
  }
  std::optional<Hit> operator[](std::size_t i) const {
    if (!hit[i]) return std::nullopt;
    return Hit{t[i], {px[i], py[i], pz[i]}, {nx[i], ny[i], nz[i]}, {}};
  }
};

namespace detail {

// Lanes are passed by value between always-inlined functions only; without AVX-512 GCC and
// Clang warn that such a 64-byte vector argument's ABI differs, which cannot matter here.
#if defined(__GNUC__) || defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

/// Rays per step: one vector register of doubles, eight with AVX-512, four otherwise (chosen at
/// build time, by the compiler's target).
#if defined(__AVX512F__)
inline constexpr int k_lanes = 8;
#else
inline constexpr int k_lanes = 4;
#endif

/// k_lanes doubles in one vector (GCC and Clang vector extensions): arithmetic, comparisons
/// and `mask ? a : b` selects compile to one AVX-512 or AVX register, and to lane-by-lane code
/// without AVX.
using Lanes = double __attribute__((vector_size(8 * k_lanes)));
/// A comparison's result: all bits set in a lane where it holds, none where it fails.
using LaneMask = long long __attribute__((vector_size(8 * k_lanes)));

RAYFORM_INLINE Lanes load_lanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
RAYFORM_INLINE void store_lanes(double* p, Lanes v) { std::memcpy(p, &v, sizeof v); }
RAYFORM_INLINE Lanes broadcast(double x) { return Lanes{} + x; }
/// Whether any lane of the mask is set.
RAYFORM_INLINE bool any(LaneMask m) {
#if defined(__AVX512F__)
  return _mm512_test_epi64_mask(reinterpret_cast<__m512i>(m), reinterpret_cast<__m512i>(m)) != 0;
#elif defined(__AVX__)
  return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0;
#else
  long long bits = 0;
  for (int k = 0; k < k_lanes; ++k) bits |= m[k];
  return bits != 0;
#endif
}
/// Each lane's small integer value (0 to 255) stored as one byte.
RAYFORM_INLINE void store_bytes(unsigned char* p, LaneMask values) {
#if defined(__AVX512F__)
  _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm512_cvtepi64_epi8(reinterpret_cast<__m512i>(values)));
#else
  for (int k = 0; k < k_lanes; ++k) p[k] = static_cast<unsigned char>(values[k]);
#endif
}

/// a·b + c lane by lane as fast_mul_add does: one rounding where the CPU has FMA (the vector
/// FMA instruction; std::fma in a loop is not vectorised, errno), a·b + c elsewhere.
RAYFORM_INLINE Lanes fma_lanes(Lanes a, Lanes b, Lanes c) {
#if defined(__AVX512F__)
  return _mm512_fmadd_pd(a, b, c);
#elif defined(__AVX__) && defined(__FMA__)
  return _mm256_fmadd_pd(a, b, c);
#else
  Lanes r;
  for (int k = 0; k < k_lanes; ++k) r[k] = fast_mul_add(a[k], b[k], c[k]);
  return r;
#endif
}
/// √x lane by lane, correctly rounded as std::sqrt is (the vector square-root instruction).
RAYFORM_INLINE Lanes sqrt_lanes(Lanes x) {
#if defined(__AVX512F__)
  return _mm512_sqrt_pd(x);
#elif defined(__AVX__)
  return _mm256_sqrt_pd(x);
#else
  Lanes r;
  for (int k = 0; k < k_lanes; ++k) r[k] = std::sqrt(x[k]);
  return r;
#endif
}

/// One row of apply_linear on lanes: r2·z + (r1·y + r0·x), fused as there.
RAYFORM_INLINE Lanes linear_lanes(const double (&row)[3], Lanes x, Lanes y, Lanes z) {
  return fma_lanes(broadcast(row[2]), z, fma_lanes(broadcast(row[1]), y, row[0] * x));
}

/// What unit_sphere_nearest_root finds, lane by lane: the root t where `found`, and b = −o·v,
/// whose ±0 lanes the caller hands to the scalar kernel (the sign of zero picks its formula).
struct SphereRoots {
  Lanes t, b;
  LaneMask found;
};

/// unit_sphere_nearest_root on lanes of object rays, its branches as selects (dot3's
/// left-to-right sums): the same operations in the same order, so each found lane's t is the
/// scalar kernel's bit for bit, except where b = ±0. The root and the near division are
/// skipped when every lane misses, and the far root's division is done only when some lane
/// needs it, as the scalar kernel does each only for rays that need it.
RAYFORM_INLINE SphereRoots sphere_roots(Lanes o0, Lanes o1, Lanes o2, Lanes v0, Lanes v1, Lanes v2, Lanes t_min,
                                        Lanes t_max) {
  const Lanes cx = o1 * v2 - o2 * v1, cy = o2 * v0 - o0 * v2, cz = o0 * v1 - o1 * v0;
  const Lanes a = (v0 * v0 + v1 * v1) + v2 * v2;
  const Lanes discriminant = a - ((cx * cx + cy * cy) + cz * cz);
  const Lanes b = -((o0 * v0 + o1 * v1) + o2 * v2);
  const Lanes c = ((o0 * o0 + o1 * o1) + o2 * o2) - 1.0;
  const LaneMask real = discriminant >= 0;
  if (!any(real)) return {broadcast(0), b, real};  // every lane misses: no root to take
  const Lanes root = sqrt_lanes(real ? discriminant : broadcast(0));
  // copysign(root, b) for b ≠ 0.
  const LaneMask positive = b > 0;
  const Lanes q = positive ? b + root : b - root;
  const LaneMask q_positive = q > 0;
  // The near root is c/q for q > 0 and q/a for q < 0: one division picks its operands.
  const Lanes near = (q_positive ? c : q) / (q_positive ? q : a);
  const LaneMask near_in = (near > t_min) & (near < t_max);
  SphereRoots out{near, b, real & near_in};
  if (any(real & ~near_in)) {
    const Lanes far = (q_positive ? q : c) / (q_positive ? a : q);
    const LaneMask far_in = (far > t_min) & (far < t_max);
    out.t = near_in ? near : far;
    out.found = real & (near_in | far_in);
  }
  return out;
}

/// The batch loop for one way of taking rays to object space and normals back: Move 0 keeps
/// the ray (identity), 1 adds the translation, 2 applies M⁻¹; Normal 0 keeps the object
/// normal, 1 applies M's linear part (rigid, similarity), 2 the inverse transpose (affine).
/// k_lanes rays at a time in Lanes, the roots by sphere_roots. Lanes the vector code does not
/// cover are redone one by one with the scalar kernel.
template <int Move, int Normal>
void sphere_batch_loop(const Instance<Sphere>& instance, const RayBatch& rays, HitBatch& out) {
  const Transform& m = instance.world_from_object;
  const Eigen::Matrix4d& g = m.object_from_world();
  const Eigen::Matrix4d& f = m.world_from_object();
  // M⁻¹'s entries and the normal's matrix as locals: read through `g` in the loop, they would
  // be reloaded after every store (a double* store may alias the matrix).
  double x[3][3], nm[3][3], shift[3];
  for (int i = 0; i < 3; ++i) {
    shift[i] = g(i, 3);
    for (int j = 0; j < 3; ++j) {
      x[i][j] = g(i, j);
      nm[i][j] = Normal == 2 ? g(j, i) : f(i, j);
    }
  }
  const std::size_t n = rays.size(), blocks = n / k_lanes * k_lanes;
  // Local pointers: a store through one of `out`'s vectors could otherwise alias the vectors'
  // own data pointers, which the compiler would then reload after every store.
  const double *ox_ = rays.ox.data(), *oy_ = rays.oy.data(), *oz_ = rays.oz.data();
  const double *dx_ = rays.dx.data(), *dy_ = rays.dy.data(), *dz_ = rays.dz.data();
  const double *t_min_ = rays.t_min.data(), *t_max_ = rays.t_max.data();
  double *t_ = out.t.data(), *px_ = out.px.data(), *py_ = out.py.data(), *pz_ = out.pz.data();
  double *nx_ = out.nx.data(), *ny_ = out.ny.data(), *nz_ = out.nz.data();
  unsigned char* hit_ = out.hit.data();
  bool any_redo = false;
  for (std::size_t i = 0; i < blocks; i += k_lanes) {
    const Lanes ox = load_lanes(ox_ + i), oy = load_lanes(oy_ + i), oz = load_lanes(oz_ + i);
    const Lanes dx = load_lanes(dx_ + i), dy = load_lanes(dy_ + i), dz = load_lanes(dz_ + i);
    const Lanes t_min = load_lanes(t_min_ + i), t_max = load_lanes(t_max_ + i);
    Lanes o0 = ox, o1 = oy, o2 = oz, v0 = dx, v1 = dy, v2 = dz;
    if constexpr (Move == 1) {
      o0 = ox + shift[0];
      o1 = oy + shift[1];
      o2 = oz + shift[2];
    } else if constexpr (Move == 2) {
      o0 = linear_lanes(x[0], ox, oy, oz) + shift[0];
      o1 = linear_lanes(x[1], ox, oy, oz) + shift[1];
      o2 = linear_lanes(x[2], ox, oy, oz) + shift[2];
      v0 = linear_lanes(x[0], dx, dy, dz);
      v1 = linear_lanes(x[1], dx, dy, dz);
      v2 = linear_lanes(x[2], dx, dy, dz);
    }
    const SphereRoots roots = sphere_roots(o0, o1, o2, v0, v1, v2, t_min, t_max);
    const Lanes t = roots.t;
    const LaneMask found = roots.found;
    const Lanes b = roots.b;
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
    // Lanes for the scalar kernel: b = ±0 (the sign of zero decides there; q = 0, the double
    // root at t = 0, needs b = 0, since |q| ≥ |b|), and normals outside unit_vector's fast range.
    const LaneMask redo = (b == 0) | ~((squared > 0x1p-1000) & (squared < 0x1p1000));
    any_redo |= any(redo);
    store_lanes(t_ + i, t);
    store_lanes(px_ + i, fma_lanes(t, dx, ox));
    store_lanes(py_ + i, fma_lanes(t, dy, oy));
    store_lanes(pz_ + i, fma_lanes(t, dz, oz));
    store_lanes(nx_ + i, w0 / length);
    store_lanes(ny_ + i, w1 / length);
    store_lanes(nz_ + i, w2 / length);
    // 2: redo, 1: hit, 0: miss (found and redo are all ones or zeros per lane).
    store_bytes(hit_ + i, (redo & 2) | (~redo & found & 1));
  }
  // The scalar kernel for the lanes marked, if any, and for the rays after the last full block.
  for (std::size_t j = any_redo ? 0 : blocks; j < n; ++j) {
    if (j < blocks && out.hit[j] != 2) continue;
    out.set(j, intersect(instance, rays[j]));
  }
}


}  // namespace detail

/// The closest hit of every ray of `rays` with a transformed sphere: k_lanes rays at a time in
/// SIMD lanes (eight with AVX-512, four with AVX2; the build's target decides, and rayform's own
/// targets build with -march=native), the scalar kernel's arithmetic (to_object_space,
/// unit_sphere_nearest_root, at, normal_to_world) with its branches as vector selects, the same
/// operations in the same order, so each answer is bit-identical to intersect(instance,
/// rays[i]) (the object point is not reported); tests/test_batch.cpp checks it. Without AVX
/// the same code runs lane by lane. Measured in `rayform bench` (AVX-512): 4.6–5.2× the
/// throughput of the scalar kernel in a loop that stores the same answers into a HitBatch, on
/// the same rays; see docs/performance.md.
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

/// Many transformed spheres, for one ray against all of them (a scene's leaf, a particle
/// system): each sphere's M⁻¹ (its top three rows) as twelve arrays, so k_lanes spheres are
/// tested in one pass of vector instructions.
class SphereSet {
 public:
  SphereSet() = default;
  explicit SphereSet(std::vector<Instance<Sphere>> spheres) : spheres_(std::move(spheres)) {
    for (auto& column : inverse_) column.reserve(spheres_.size());
    for (const Instance<Sphere>& s : spheres_) {
      const Eigen::Matrix4d& g = s.world_from_object.object_from_world();
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 4; ++j) inverse_[4 * i + j].push_back(g(i, j));
      }
    }
  }
  std::size_t size() const { return spheres_.size(); }
  const Instance<Sphere>& operator[](std::size_t i) const { return spheres_[i]; }
  /// Entry (i, j) of M⁻¹ (i < 3, j < 4) of every sphere, in order.
  const std::vector<double>& inverse(int i, int j) const { return inverse_[4 * i + j]; }

 private:
  std::vector<Instance<Sphere>> spheres_;
  std::vector<double> inverse_[12];
};

/// The nearest hit among a set's spheres, and which sphere (its index) gave it.
struct SetHit {
  Hit hit;
  std::size_t index = 0;
};

/// Brute force over the set with the scalar kernel: the nearest hit, the lowest index among
/// equal t. What intersect_nearest must equal.
inline std::optional<SetHit> intersect_nearest_brute_force(const SphereSet& set, const Ray& ray) {
  std::optional<SetHit> nearest;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const std::optional<Hit> h = intersect(set[i], ray);
    if (h && (!nearest || h->t < nearest->hit.t)) nearest = SetHit{*h, i};
  }
  return nearest;
}

/// The nearest hit of `ray` among the spheres of `set` in (t_min, t_max), or nothing: what
/// brute force over intersect(set[i], ray) gives, bit for bit, the lowest index among equal t
/// (tests/test_batch.cpp). k_lanes spheres at a time: each one's object ray by the general
/// path and its root by sphere_roots, t only. For identity and translation the general path
/// gives the scalar kernel's doubles but for the sign of a zero coordinate (0·x + (−0) = +0),
/// which matters only through b = ±0: those spheres, and the ones after the last full block,
/// go through the scalar kernel. Only the nearest sphere's point and normal are computed, by
/// intersect.
inline std::optional<SetHit> intersect_nearest(const SphereSet& set, const Ray& ray) {
  using namespace detail;
  const std::size_t n = set.size(), blocks = n / k_lanes * k_lanes;
  const double inf = std::numeric_limits<double>::infinity();
  const double* m[12];
  for (int k = 0; k < 12; ++k) m[k] = set.inverse(k / 4, k % 4).data();
  const Lanes t_min = broadcast(ray.t_min), t_max = broadcast(ray.t_max);
  Lanes best_t = broadcast(inf);
  Lanes best_index = broadcast(-1);  // sphere indices as doubles: exact below 2^53
  double t_best = inf;
  std::size_t best = n;
  const auto consider = [&](std::size_t i) {
    const std::optional<double> t = intersect_t(set[i], ray);
    if (t && (*t < t_best || (*t == t_best && i < best))) {
      t_best = *t;
      best = i;
    }
  };
  Lanes index = Lanes{};
  for (int k = 0; k < k_lanes; ++k) index[k] = k;
  for (std::size_t i = 0; i < blocks; i += k_lanes, index += k_lanes) {
    Lanes o[3], v[3];
    for (int r = 0; r < 3; ++r) {
      const Lanes m0 = load_lanes(m[4 * r] + i), m1 = load_lanes(m[4 * r + 1] + i), m2 = load_lanes(m[4 * r + 2] + i);
      // apply_linear's order, m_r2·z + (m_r1·y + m_r0·x), then the translation.
      o[r] = fma_lanes(m2, broadcast(ray.origin.z()), fma_lanes(m1, broadcast(ray.origin.y()), m0 * ray.origin.x())) +
             load_lanes(m[4 * r + 3] + i);
      v[r] = fma_lanes(m2, broadcast(ray.direction.z()),
                       fma_lanes(m1, broadcast(ray.direction.y()), m0 * ray.direction.x()));
    }
    const SphereRoots roots = sphere_roots(o[0], o[1], o[2], v[0], v[1], v[2], t_min, t_max);
    const LaneMask redo = roots.b == 0;
    // Strictly nearer only: an earlier block keeps its lane on equal t (it has the lower index).
    const LaneMask nearer = roots.found & ~redo & (roots.t < best_t);
    best_t = nearer ? roots.t : best_t;
    best_index = nearer ? index : best_index;
    if (any(redo)) {
      for (int k = 0; k < k_lanes; ++k) {
        if (redo[k]) consider(i + static_cast<std::size_t>(k));
      }
    }
  }
  for (int k = 0; k < k_lanes; ++k) {
    if (best_index[k] < 0) continue;
    const auto i = static_cast<std::size_t>(best_index[k]);
    if (best_t[k] < t_best || (best_t[k] == t_best && i < best)) {
      t_best = best_t[k];
      best = i;
    }
  }
  for (std::size_t i = blocks; i < n; ++i) consider(i);
  if (best == n) return std::nullopt;
  // The full hit of the sphere found: the same computation as its t, so the same t. (Were the
  // header built with FP contraction on, against the kernel's flags, the two could differ:
  // brute force then still answers consistently.)
  if (const std::optional<Hit> h = intersect(set[best], ray)) return SetHit{*h, best};
  return intersect_nearest_brute_force(set, ray);
}

#if defined(__GNUC__) || defined(__clang__)
#pragma GCC diagnostic pop
#endif

}  // namespace rayform
