// What every primitive's reference shares: the exact object-space ray, and choosing and
// rounding the nearest of a line's exact crossings with a surface.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "exact.hpp"
#include "rayform/reference/reference.hpp"

namespace rayform::reference::exact {

using Rationals = std::array<Rational, 3>;
using Roots = std::array<Root, 3>;

/// The world ray through the exact rational inverse of M, and what it came from.
struct Problem {
  const Transform& transform;
  const Ray& ray;
  Affine inverse;
  Rationals origin, direction;  ///< the exact object-space ray
};

Problem object_space_problem(const Transform& transform, const Ray& ray);

Rational dot(const Rationals& a, const Rationals& b);
inline double to_double(const Rational& q) { return CGAL::to_double(q); }

/// An isolated point where the line meets the surface: its exact t and an exact outward (or,
/// for open shapes, right-hand) object-space normal, unnormalised.
struct Crossing {
  Root t;
  Roots normal;
};

/// The roots of a·t² + 2b·t + c = 0 as exact Roots (in no particular order: `resolve` sorts): one for a = 0 or a double root,
/// none for D = b² − a·c < 0 or the degenerate a = b = 0 (a line lying in the quadric, or
/// missing it everywhere).
std::vector<Root> quadratic_roots(const Rational& a, const Rational& b, const Rational& c);

/// The object-space point o' + t·v' of an exact t.
Roots object_point(const Problem& problem, const Root& t);

/// Normals of surface parts other than the crossing's own that pass through an exact object
/// point (box faces meeting at an edge, a cylinder's cap at its rim); may be empty.
using OtherNormals = std::function<std::vector<Roots>(const Roots& point)>;

/// The answer from all crossings of the line: line_hits, the nearest crossing in the open
/// interval (compared exactly), its correctly rounded t, points and unit world normal
/// (∝ (M⁻¹)ᵀ·n with the exact inverse), and the normals of crossings at the same exact t and
/// of `others` at its point.
Answer resolve(const Problem& problem, std::vector<Crossing> crossings, const OtherNormals& others = {});

}  // namespace rayform::reference::exact
