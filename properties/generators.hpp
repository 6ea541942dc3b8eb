// RapidCheck generators: transforms built from random steps, and rays aimed at the object.
#pragma once

#include <rapidcheck.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "rayform/rayform.hpp"
#include "suites.hpp"

namespace rayform::properties {

/// Uniform in [lo, hi] on a grid of 2^40 points (shrinks toward lo).
inline rc::Gen<double> uniform(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange<std::int64_t>(0, std::int64_t(1) << 40), [=](std::int64_t k) {
    return lo + (hi - lo) * (static_cast<double>(k) / static_cast<double>(std::int64_t(1) << 40));
  });
}

/// 10^e with e uniform in [lo, hi].
inline rc::Gen<double> log_uniform(double lo, double hi) {
  return rc::gen::map(uniform(lo, hi), [](double e) { return std::pow(10.0, e); });
}

/// Angles in degrees: anything in (−360, 360), exact quarter turns, tiny ones, and near 360.
inline rc::Gen<double> degrees() {
  return rc::gen::oneOf(uniform(-360, 360), rc::gen::element(0.0, 90.0, 180.0, 270.0, -90.0),
                        uniform(-1e-6, 1e-6),
                        rc::gen::map(uniform(0, 1e-6), [](double e) { return 360 - e; }));
}

/// One step of a transform, and the transform with the list of steps it was built from.
struct Step {
  int kind;  // 0 scale, 1 rotate_x, 2 rotate_y, 3 rotate_z, 4 translate
  Eigen::Vector3d value;
};

struct BuiltTransform {
  std::vector<Step> steps;  ///< applied first to last
  Transform transform;
};

inline Transform step_transform(const Step& s) {
  switch (s.kind) {
    case 0: return Transform::scale(s.value);
    case 1: return Transform::rotate_x_degrees(s.value.x());
    case 2: return Transform::rotate_y_degrees(s.value.x());
    case 3: return Transform::rotate_z_degrees(s.value.x());
    default: return Transform::translate(s.value);
  }
}

inline BuiltTransform build(std::vector<Step> steps) {
  Transform m;
  for (const Step& s : steps) m = step_transform(s) * m;
  return {std::move(steps), m};
}

/// Per-axis scale factors: log-uniform in [10^-e, 10^e] each, uniform (all equal), or none
/// (all 1, so that a seed-order transform is rigid).
inline rc::Gen<Eigen::Vector3d> scales(double e) {
  return rc::gen::oneOf(
      rc::gen::just(Eigen::Vector3d(1, 1, 1)),
      rc::gen::map(rc::gen::tuple(log_uniform(-e, e), log_uniform(-e, e), log_uniform(-e, e)),
                   [](const std::tuple<double, double, double>& s) {
                     return Eigen::Vector3d(std::get<0>(s), std::get<1>(s), std::get<2>(s));
                   }),
      rc::gen::map(log_uniform(-e, e), [](double s) { return Eigen::Vector3d(s, s, s); }));
}

/// M = Tr·Rz·Ry·Rx·Sc, scales within 10^±scale_exponent, translations up to `reach`
/// (defaults: 10^±3 and 10^6).
inline rc::Gen<BuiltTransform> seed_order_transform(double scale_exponent = 3, double reach = 1e6) {
  return rc::gen::map(
      rc::gen::tuple(scales(scale_exponent), degrees(), degrees(), degrees(), uniform(-reach, reach),
                     uniform(-reach, reach), uniform(-reach, reach)),
      [](const auto& t) {
        const auto& [s, rx, ry, rz, x, y, z] = t;
        return build({{0, s}, {1, {rx, 0, 0}}, {2, {ry, 0, 0}}, {3, {rz, 0, 0}}, {4, {x, y, z}}});
      });
}

/// Up to eight steps in any order.
inline rc::Gen<BuiltTransform> arbitrary_order_transform() {
  const auto step = rc::gen::mapcat(rc::gen::inRange(0, 5), [](int kind) {
    if (kind == 0) return rc::gen::map(scales(2), [](Eigen::Vector3d s) { return Step{0, s}; });
    if (kind == 4) {
      return rc::gen::map(rc::gen::tuple(uniform(-1e3, 1e3), uniform(-1e3, 1e3), uniform(-1e3, 1e3)),
                          [](const std::tuple<double, double, double>& v) {
                            return Step{4, {std::get<0>(v), std::get<1>(v), std::get<2>(v)}};
                          });
    }
    return rc::gen::map(degrees(), [kind](double a) { return Step{kind, {a, 0, 0}}; });
  });
  const auto steps = rc::gen::mapcat(rc::gen::inRange<std::size_t>(1, 9), [step](std::size_t n) {
    return rc::gen::container<std::vector<Step>>(n, step);
  });
  return rc::gen::map(steps, [](std::vector<Step> list) { return build(std::move(list)); });
}

/// A unit vector (object space): a uniform point of the cube [−1, 1]³, normalised.
inline rc::Gen<Eigen::Vector3d> unit_vector() {
  return rc::gen::map(rc::gen::tuple(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)),
                      [](const std::tuple<double, double, double>& v) {
                        const Eigen::Vector3d p(std::get<0>(v), std::get<1>(v), std::get<2>(v));
                        return p.norm() < 1e-3 ? Eigen::Vector3d::UnitX() : p.normalized();
                      });
}

/// A world ray that must hit the unit sphere placed by m: from 2 to 100 radii away in object
/// space, aimed at a point at most 0.9 from the centre, direction scaled by 10^±3.
inline rc::Gen<Ray> aimed_ray(const Transform& m) {
  return rc::gen::map(rc::gen::tuple(unit_vector(), uniform(2, 100), unit_vector(), uniform(0, 0.9),
                                     log_uniform(-3, 3)),
                      [m](const auto& t) {
                        const auto& [from, distance, to, depth, length] = t;
                        const Eigen::Matrix4d& f = m.world_from_object();
                        const auto world = [&](const Eigen::Vector3d& p) {
                          return Eigen::Vector3d(f.topLeftCorner<3, 3>() * p + f.topRightCorner<3, 1>());
                        };
                        const Eigen::Vector3d origin = world(distance * from);
                        const Eigen::Vector3d target = world(depth * to);
                        return Ray{origin, length * (target - origin)};
                      });
}

}  // namespace rayform::properties

namespace rayform::properties {

/// The kinds of object-space rays the shape properties draw from.
enum class RayKind {
  aimed,     ///< from 3 to 30 away through a point 0.1 deep inside: hits, with margin 0.1
  missing,   ///< a line 1.9 to 3 from the centre (the plane: pointing away): misses, margin 0.1
  inside,    ///< from a point 0.1 deep inside, any direction (closed shapes): hits on the way out
  boundary,  ///< through an edge, rim, apex, corner or mesh edge: hit/miss not predetermined
  grazing,   ///< tangent to the sphere or the cylinder's side, offset by ±10^-k, k in [1, 17]
  far,       ///< aimed, but from 10^2 to 10^12 away
};

inline const char* to_string(RayKind kind) {
  switch (kind) {
    case RayKind::aimed: return "aimed";
    case RayKind::missing: return "missing";
    case RayKind::inside: return "inside";
    case RayKind::boundary: return "boundary";
    case RayKind::grazing: return "grazing";
    case RayKind::far: return "far";
  }
  return "?";
}

/// Whether the kind's answer is known by construction (with a margin of 0.1 in object space).
inline bool decided(RayKind kind) {
  return kind == RayKind::aimed || kind == RayKind::missing || kind == RayKind::inside || kind == RayKind::far;
}

/// An object-space ray of `kind` for `shape`, from a seed RapidCheck draws (so the case is
/// reproduced from the printed counterexample).
inline cases::ObjectRay object_ray(const std::string& shape, RayKind kind, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  switch (kind) {
    case RayKind::aimed: return cases::benign_object_ray(shape, true, rng);
    case RayKind::missing: return cases::benign_object_ray(shape, false, rng);
    case RayKind::inside: {
      const Eigen::Vector3d d = cases::drawn_vector([&] { return unit(rng); }) + Eigen::Vector3d(0, 0, 1e-3);
      return {cases::interior_point(shape, rng), d};
    }
    case RayKind::boundary: return cases::boundary_object_ray(shape, rng);
    case RayKind::grazing: return cases::grazing_object_ray(shape, rng);
    case RayKind::far: {
      cases::ObjectRay r = cases::benign_object_ray(shape, true, rng);
      const Eigen::Vector3d target = r.origin + r.direction;
      r.origin *= std::pow(10.0, std::uniform_real_distribution<double>(1, 11)(rng));
      r.direction = target - r.origin;
      return r;
    }
  }
  return {};
}

/// The ray kinds that make sense for a shape: open shapes have no inside.
inline rc::Gen<RayKind> ray_kind(const std::string& shape) {
  if (shape == "plane" || shape == "disk") {
    return rc::gen::element(RayKind::aimed, RayKind::missing, RayKind::boundary, RayKind::far);
  }
  return rc::gen::element(RayKind::aimed, RayKind::missing, RayKind::inside, RayKind::boundary,
                          RayKind::grazing, RayKind::far);
}

/// The object-space ray r taken to the world by m, its direction scaled by 10^±3.
inline Ray world_ray(const Transform& m, const cases::ObjectRay& r, double length) {
  const Eigen::Matrix4d& f = m.world_from_object();
  return {f.topLeftCorner<3, 3>() * r.origin + f.topRightCorner<3, 1>(),
          length * (f.topLeftCorner<3, 3>() * r.direction)};
}

/// A primitive by name; the mesh is the suites' octahedron.
inline cases::AnyShape make_shape(const std::string& name) {
  if (name == "mesh") return cases::octahedron();
  for (const cases::AnyShape& s : {cases::AnyShape(Sphere{}), cases::AnyShape(Plane{}), cases::AnyShape(Disk{}),
                                   cases::AnyShape(Box{}), cases::AnyShape(Cylinder{}), cases::AnyShape(Cone{})}) {
    if (cases::shape_name(s) == name) return s;
  }
  throw std::invalid_argument("unknown shape " + name);
}

/// A case for the shape properties: a primitive, a transform, a ray of a known kind.
struct ShapeCase {
  std::string shape_name;
  cases::AnyShape shape;
  BuiltTransform built;
  RayKind kind;
  Ray ray;
};

inline rc::Gen<ShapeCase> shape_case(const rc::Gen<BuiltTransform>& transforms) {
  return rc::gen::exec([transforms] {
    const std::string name = *rc::gen::elementOf(cases::shape_names());
    const BuiltTransform built = *transforms;
    const RayKind kind = *ray_kind(name);
    const auto seed = *rc::gen::arbitrary<std::uint64_t>();
    const double length = *log_uniform(-3, 3);
    return ShapeCase{name, make_shape(name), built, kind, world_ray(built.transform, object_ray(name, kind, seed), length)};
  });
}

}  // namespace rayform::properties
