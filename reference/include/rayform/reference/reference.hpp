// The exact reference: decides every hit exactly and rounds t, point and normal correctly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rayform/hit.hpp"
#include "rayform/ray.hpp"
#include "rayform/shapes/box.hpp"
#include "rayform/shapes/cone.hpp"
#include "rayform/shapes/cylinder.hpp"
#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/mesh.hpp"
#include "rayform/shapes/plane.hpp"
#include "rayform/shapes/sphere.hpp"
#include "rayform/transform.hpp"

namespace rayform::reference {

/// An exact hit, every number of it rounded once, to nearest, from its exact value.
struct ExactHit {
  Hit rounded;    ///< t, world point, unit world normal, object point: each correctly rounded
  /// Which crossing of the line was taken: the index of t in Answer::line_hits.
  int root = 0;
  std::string t_decimal;  ///< the exact t to 40 significant digits (MPFR), for checks finer than double
  /// The largest double ≤ t and the smallest double ≥ t (equal when t is a double): a double x
  /// is ≤ t exactly when x ≤ t_floor, and ≥ t exactly when x ≥ t_ceil.
  double t_floor = 0, t_ceil = 0;
  /// Unit world normals (correctly rounded) of the other surface parts through the same exact
  /// point: the other faces at a box edge or corner, the cap at a cylinder's rim, the second
  /// triangle at a shared mesh edge. Any of them is as right as `rounded.normal`.
  std::vector<Eigen::Vector3d> other_normals;
  /// |n̂·v'| at the hit, n̂ the unit exact object normal and v' the exact object direction
  /// (rounded): how fast the line crosses the surface, the denominator of t's sensitivity.
  double crossing_rate = 0;
};

/// The reference's answer to one query, with what a comparison needs to judge the kernel.
struct Answer {
  std::optional<ExactHit> hit;
  /// Every t, correctly rounded and ascending, where the line (ignoring t_min, t_max) crosses
  /// the surface at isolated points: both roots of a quadric, the entry and exit of a solid,
  /// each triangle crossed. Where a segment of the line lies in the surface (a ray along a
  /// face, the side of a cylinder, a generator of the cone, in a mesh triangle's plane) only
  /// that segment's end points count; see docs/accuracy.md.
  std::vector<double> line_hits;
  bool line_meets() const { return !line_hits.empty(); }
  /// Magnitudes of the exact object-space ray, rounded: inputs to error bounds.
  double object_origin_norm = 0;
  double object_direction_norm = 0;
  /// κ∞ of M's linear part, computed from the exact inverse and rounded.
  double condition_number = 0;
  /// Sphere only: how far the exact line is from tangency, D / (a·(1 + |o'|²)), rounded, for
  /// the object-space quadratic a·t² + 2b·t + c = 0 (a = |v'|², b = o'·v', c = |o'|² − 1,
  /// D = b² − a·c); negative for a miss, 0 for a tangent line. a·(1 + |o'|²) is the size of
  /// the terms a double discriminant is formed from, so a kernel whose discriminant has
  /// relative error ε against them can get hit/miss wrong only where |margin| ≤ ε. √D rounded.
  std::optional<double> tangency_margin;
  double sqrt_discriminant = 0;
};

/// The exact answer for the primitive placed by `transform` (its doubles taken as exact
/// rationals, inverted exactly), for `ray` with t in the open interval (t_min, t_max).
/// Precondition: `ray_error(ray)` is empty.
Answer intersect(const Sphere& sphere, const Transform& transform, const Ray& ray);
Answer intersect(const Plane& plane, const Transform& transform, const Ray& ray);
Answer intersect(const Disk& disk, const Transform& transform, const Ray& ray);
Answer intersect(const Box& box, const Transform& transform, const Ray& ray);
Answer intersect(const Cylinder& cylinder, const Transform& transform, const Ray& ray);
Answer intersect(const Cone& cone, const Transform& transform, const Ray& ray);
Answer intersect(const Mesh& mesh, const Transform& transform, const Ray& ray);

}  // namespace rayform::reference
