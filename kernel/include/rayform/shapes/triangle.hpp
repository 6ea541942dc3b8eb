// Watertight ray/triangle intersection (Woop, Benthin & Wald, JCGT 2(1), 2013).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "rayform/object_hit.hpp"

namespace rayform {

/// The per-ray part of the watertight test: the axis kz of the direction's largest component
/// becomes "forward", kx and ky the other two (swapped when v_kz < 0, which keeps the winding),
/// and the shear (S_x, S_y, S_z) = (v_kx, v_ky, 1)/v_kz maps the ray onto the +z axis.
/// |S_x|, |S_y| ≤ 1 because kz holds the largest component.
template <class T>
struct ShearedRay {
  Vector3<T> origin;
  int kx = 0, ky = 0, kz = 0;
  T sx, sy, sz;

  static int largest_axis(const Vector3<T>& v) {
    using std::abs;
    const T x = abs(v.x()), y = abs(v.y()), z = abs(v.z());
    return x >= y ? (x >= z ? 0 : 2) : (y >= z ? 1 : 2);
  }

  explicit ShearedRay(const BasicRay<T>& ray) : ShearedRay(ray, largest_axis(ray.direction)) {}

  /// With a given forward axis: any axis with a non-zero component gives the same exact test;
  /// the largest keeps the shear's factors at most 1 in magnitude.
  ShearedRay(const BasicRay<T>& ray, int forward) : origin(ray.origin), kz(forward) {
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (ray.direction[kz] < T(0)) std::swap(kx, ky);
    sx = ray.direction[kx] / ray.direction[kz];
    sy = ray.direction[ky] / ray.direction[kz];
    sz = T(1) / ray.direction[kz];
  }
};

/// A ray's hit with one triangle: its parameter and unnormalised barycentric weights.
template <class T>
struct TriangleCrossing {
  T t;
  T u, v, w;  ///< weights of vertices a, b, c; their sum is the determinant
};

/// c_x·b_y − c_y·b_x as the watertight test needs it: its sign is exact whenever it decides
/// anything. Rounded to nearest, fl(p − q) is 0 only when the rounded products p and q are
/// equal; then the exact value is the difference of their rounding errors, which FMA gives
/// exactly, and that difference is rounded once. Swapping the operands (the neighbour
/// triangle across a shared edge) negates the result exactly. (Woop et al. fall back to double
/// for float; for double this error-free form is the fallback.) Assumes no underflow.
template <class T>
RAYFORM_INLINE T edge_function(T cx, T by, T cy, T bx) {
  const T p = cx * by, q = cy * bx;
  const T e = p - q;
  if (e != T(0)) return e;
  using std::fma;
  return fma(cx, by, -p) - fma(cy, bx, -q);
}

/// The watertight test's per-triangle quantities: the edge functions u, v, w of the sheared
/// vertices (weights of a, b, c) and the vertices' forward coordinates relative to the origin,
/// not yet scaled by S_z.
template <class T>
struct TriangleEdges {
  T u, v, w;
  T za, zb, zc;
};
template <class T>
RAYFORM_INLINE TriangleEdges<T> triangle_edges(const ShearedRay<T>& r, const Vector3<T>& a, const Vector3<T>& b,
                                               const Vector3<T>& c) {
  const Vector3<T> pa = a - r.origin, pb = b - r.origin, pc = c - r.origin;
  const T ax = pa[r.kx] - r.sx * pa[r.kz], ay = pa[r.ky] - r.sy * pa[r.kz];
  const T bx = pb[r.kx] - r.sx * pb[r.kz], by = pb[r.ky] - r.sy * pb[r.kz];
  const T cx = pc[r.kx] - r.sx * pc[r.kz], cy = pc[r.ky] - r.sy * pc[r.kz];
  return {edge_function(cx, by, cy, bx), edge_function(ax, cy, ay, cx), edge_function(bx, ay, by, ax),
          pa[r.kz], pb[r.kz], pc[r.kz]};
}

/// Whether the edge functions have mixed signs: the line passes outside the closed triangle.
/// Compares each with zero only, so that on balls (certified.hpp) a comparison is undecided
/// only when a weight's sign is.
template <class T>
RAYFORM_INLINE bool mixed_signs(const TriangleEdges<T>& e) {
  return (e.u < T(0) || e.v < T(0) || e.w < T(0)) && (e.u > T(0) || e.v > T(0) || e.w > T(0));
}
/// The same for doubles by their smallest and largest, with fewer branches. A NaN weight that
/// std::min or std::max drops changes nothing: with signs mixed among the others it is a miss
/// either way, and otherwise the determinant is NaN and so is t, which no interval accepts.
RAYFORM_INLINE bool mixed_signs(const TriangleEdges<double>& e) {
  const double lowest = std::min(std::min(e.u, e.v), e.w), highest = std::max(std::max(e.u, e.v), e.w);
  return lowest < 0 && highest > 0;
}

/// The crossing's t = (u·S_z·a_z + v·S_z·b_z + w·S_z·c_z)/(u + v + w), for a non-zero determinant.
template <class T>
RAYFORM_INLINE T triangle_t(const ShearedRay<T>& r, const TriangleEdges<T>& e, const T& determinant) {
  const T tz = e.u * (r.sz * e.za) + e.v * (r.sz * e.zb) + e.w * (r.sz * e.zc);
  return tz / determinant;
}

/// Where the ray crosses the closed triangle (a, b, c), or nothing. A ray through an edge or
/// a vertex shared by two triangles hits at least one of them: the edge functions of a shared
/// edge are computed from the same sheared vertices and are exact negatives of each other, so
/// no crack opens between them (the watertight property). A ray in the triangle's plane
/// (determinant 0) misses. t is not checked against the ray's interval here.
template <class T>
RAYFORM_INLINE std::optional<TriangleCrossing<T>> cross_triangle(const ShearedRay<T>& r,
                                                                 const Vector3<T>& a,
                                                                 const Vector3<T>& b,
                                                                 const Vector3<T>& c) {
  const TriangleEdges<T> e = triangle_edges(r, a, b, c);
  if (mixed_signs(e)) return std::nullopt;
  const T determinant = e.u + e.v + e.w;
  if (determinant == T(0)) return std::nullopt;
  return TriangleCrossing<T>{triangle_t(r, e, determinant), e.u, e.v, e.w};
}

}  // namespace rayform
