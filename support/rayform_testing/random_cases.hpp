// Seeded random cases shared by tests, properties and benchmarks: transformed spheres and rays.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "rayform/rayform.hpp"

namespace rayform::testing {

/// One query: a transform placing the canonical primitive and a world ray.
struct TransformedCase {
  Transform transform;
  Ray ray;
};

/// Benign cases: M = Tr·Rz·Ry·Rx·Sc with log-uniform scales in [0.1, 10] per axis, angles
/// uniform in (−π, π), centres within 10 of the origin, and rays from about ten object sizes
/// away. Half the rays aim at a point inside the object (M·p with |p| ≤ 0.9: they hit), half at
/// a random point of the cube of half-width max(scale) around the centre (they may miss).
inline std::vector<TransformedCase> benign_cases(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.14159, 3.14159),
      log_scale(-2.302585, 2.302585);
  std::vector<TransformedCase> cases;
  cases.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d scale(std::exp(log_scale(rng)), std::exp(log_scale(rng)),
                                std::exp(log_scale(rng)));
    const Eigen::Vector3d centre(10 * unit(rng), 10 * unit(rng), 10 * unit(rng));
    const Transform m = Transform::translate(centre) * Transform::rotate_z(angle(rng)) *
                        Transform::rotate_y(angle(rng)) * Transform::rotate_x(angle(rng)) *
                        Transform::scale(scale);
    const double size = scale.maxCoeff();
    const Eigen::Vector3d inside = 0.9 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const Eigen::Vector3d target =
        i % 2 == 0 ? Eigen::Vector3d(m.world_from_object().topLeftCorner<3, 3>() * inside + centre)
                   : Eigen::Vector3d(centre + size * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    const Eigen::Vector3d away = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const Eigen::Vector3d origin = centre + 10 * size * away;
    cases.push_back({m, Ray{origin, target - origin}});
  }
  return cases;
}

}  // namespace rayform::testing
