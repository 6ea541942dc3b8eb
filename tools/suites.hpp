// Built-in, seeded case suites written in the JSON-lines case format.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <random>
#include <string>
#include <vector>

#include "cases.hpp"

namespace rayform::cases {

/// Names of the suite families `rayform generate` knows.
std::vector<std::string> suite_names();

/// The closed octahedron |x| + |y| + |z| = 1 as a mesh of 8 outward-wound triangles: the
/// mesh of the built-in suites.
Mesh octahedron();

/// Three draws made in a fixed order, z then y then x, returned as (x, y, z). The suites', the
/// bench's and the tests' random vectors are drawn through this (or by statements of their
/// own) rather than as the three arguments of one constructor, whose evaluation order C++
/// leaves unspecified: GCC evaluated them right to left and Clang left to right, so the cases
/// differed between compilers. The order kept is GCC's, in which the suites and runs quoted in
/// docs/ were made.
template <class Draw>
Eigen::Vector3d drawn_vector(Draw&& draw) {
  const double z = draw();
  const double y = draw();
  const double x = draw();
  return {x, y, z};
}

/// A ray in object space (not normalised).
struct ObjectRay {
  Eigen::Vector3d origin, direction;
};

/// The object-space ray of a benign case: `hit` gives a ray from 3 to 30 away aimed at a point
/// at least 0.1 deep inside `shape` (on the disk of radius 0.9 for the plane and the disk),
/// otherwise one whose line passes 1.9 to 3 from the centre (for the plane: pointing away).
ObjectRay benign_object_ray(const std::string& shape, bool hit, std::mt19937_64& rng);

/// A random point at least 0.1 inside the closed primitive (on the disk of radius 0.9 in
/// z = 0 for the plane and the disk).
Eigen::Vector3d interior_point(const std::string& shape, std::mt19937_64& rng);

/// A point of the shape's boundary where surface parts meet, or of a cap or base, in object
/// space: box edges and corners, the cylinder's rims and caps, the cone's apex, rim and base,
/// the disk's rim, the octahedron's edges and vertices (for the sphere and the plane: a
/// surface point).
Eigen::Vector3d boundary_point(const std::string& shape, std::mt19937_64& rng);

/// A ray from 5 away through boundary_point.
ObjectRay boundary_object_ray(const std::string& shape, std::mt19937_64& rng);

/// A line tangent to the sphere or to the cylinder's side, moved off the surface along the
/// normal by ±10^-k, k in [1, 17]: a grazing ray, hit or miss by a hair. Other shapes get a
/// ray through a boundary point.
ObjectRay grazing_object_ray(const std::string& shape, std::mt19937_64& rng);

/// `count` cases of a suite family for one shape (a name from shape_names()) or for "all"
/// (shapes in turn), deterministic in `seed`, as JSON case objects: the same bytes from a GCC
/// and a Clang build (every draw sequenced, drawn_vector), given the same standard library
/// (its distributions are not specified bit for bit by C++).
/// benign: M = Tr·Rz·Ry·Rx·Sc with log-uniform scales in [0.1, 10], angles uniform in
/// (−180°, 180°), centres within 10 of the origin. Even cases hit by construction: from 3 to 30
/// object radii away in object space, aimed at a point at least 0.1 deep inside the solid (on
/// the disk of radius 0.9, for the plane and the disk). Odd cases miss by construction: their
/// object-space line passes 1.9 to 3 from the centre, beyond the circumscribed ball (radius
/// √3) of every bounded primitive; for the plane they point away from it. Either way the
/// answer holds with a margin of 0.1 in object space. Throws std::invalid_argument for an
/// unknown family or shape.
std::vector<nlohmann::ordered_json> suite_json(const std::string& family, const std::string& shape,
                                              std::size_t count, std::uint64_t seed);

/// The same cases parsed, as the tests and benchmarks use them: exactly what
/// `rayform generate` writes.
std::vector<Case> suite_cases(const std::string& family, const std::string& shape, std::size_t count,
                              std::uint64_t seed);

/// Writes the cases of suite_json, one JSON line each.
void write_suite(std::ostream& out, const std::string& family, const std::string& shape, std::size_t count,
                 std::uint64_t seed);

}  // namespace rayform::cases
