// Micro-benchmarks of the transformed sphere: fast kernel against the textbook and seed baselines.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "rayform/baselines.hpp"
#include "rayform/rayform.hpp"

namespace {

using namespace rayform;

struct SphereCase {
  Instance<Sphere> sphere;
  Ray ray;
};

/// Benign cases: M = Tr·Rz·Ry·Rx·Sc with log-uniform scales in [0.1, 10], rays from about ten
/// object sizes away aimed at a random point of the object's bounding region (most hit).
std::vector<SphereCase> benign_cases(std::size_t count) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.2, 3.2), log_scale(-2.3, 2.3);
  std::vector<SphereCase> cases;
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d scale(std::exp(log_scale(rng)), std::exp(log_scale(rng)),
                                std::exp(log_scale(rng)));
    const Eigen::Vector3d centre(10 * unit(rng), 10 * unit(rng), 10 * unit(rng));
    const Transform m = Transform::translate(centre) * Transform::rotate_z(angle(rng)) *
                        Transform::rotate_y(angle(rng)) * Transform::rotate_x(angle(rng)) *
                        Transform::scale(scale);
    const Eigen::Vector3d target = centre + scale.maxCoeff() * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const Eigen::Vector3d origin =
        centre + 10 * scale.maxCoeff() * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    cases.push_back({{Sphere{}, m}, {origin, target - origin}});
  }
  return cases;
}

const std::vector<SphereCase>& cases() {
  static const std::vector<SphereCase> all = benign_cases(4096);
  return all;
}

template <class Query>
void run(benchmark::State& state, Query query) {
  const auto& all = cases();
  for (auto _ : state) {
    for (const SphereCase& c : all) benchmark::DoNotOptimize(query(c));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * all.size()));
}

void sphere_intersect_fast(benchmark::State& state) {
  run(state, [](const SphereCase& c) { return intersect(c.sphere, c.ray); });
}
void sphere_intersect_textbook(benchmark::State& state) {
  run(state, [](const SphereCase& c) { return baseline::intersect_textbook(c.sphere, c.ray); });
}
void sphere_intersect_seed(benchmark::State& state) {
  run(state, [](const SphereCase& c) { return baseline::intersect_seed(c.sphere, c.ray); });
}
void sphere_occluded_fast(benchmark::State& state) {
  run(state, [](const SphereCase& c) { return occluded(c.sphere, c.ray); });
}

}  // namespace

BENCHMARK(sphere_intersect_textbook);
BENCHMARK(sphere_intersect_seed);
BENCHMARK(sphere_intersect_fast);
BENCHMARK(sphere_occluded_fast);
