// Micro-benchmarks of the transformed sphere: fast kernel against the textbook and seed baselines.
#include <benchmark/benchmark.h>

#include <vector>

#include "rayform/baselines.hpp"
#include "rayform/rayform.hpp"
#include "suites.hpp"

namespace {

using namespace rayform;

struct SphereCase {
  Instance<Sphere> sphere;
  Ray ray;
};

const std::vector<SphereCase>& cases() {
  static const std::vector<SphereCase> all = [] {
    std::vector<SphereCase> result;
    for (const auto& c : cases::suite_cases("benign", "sphere", 4096, 42)) {
      result.push_back({{Sphere{}, c.transform}, c.ray});
    }
    return result;
  }();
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
