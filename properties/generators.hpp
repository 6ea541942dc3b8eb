// RapidCheck generators: transforms built from random steps, and rays aimed at the object.
#pragma once

#include <rapidcheck.h>

#include <cmath>
#include <vector>

#include "rayform/rayform.hpp"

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

/// Per-axis scale factors: log-uniform in [10^-e, 10^e] each, or uniform (all equal).
inline rc::Gen<Eigen::Vector3d> scales(double e) {
  return rc::gen::oneOf(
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
