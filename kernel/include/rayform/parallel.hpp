// Batches of rays answered on every core with oneTBB (target rayform::parallel).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstddef>
#include <optional>
#include <vector>

#include "rayform/instance.hpp"
#include "rayform/scene.hpp"

namespace rayform {

/// The closest hit of every ray in a built scene, answers[i] for rays[i], spread over TBB's
/// worker threads in chunks of `grain` rays. Each answer is the one Scene::intersect_built
/// gives for that ray alone (the threads share nothing but the read-only scene).
inline std::vector<std::optional<SceneHit>> intersect_parallel(const Scene& scene, const std::vector<Ray>& rays,
                                                              std::size_t grain = 64) {
  std::vector<std::optional<SceneHit>> answers(rays.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), grain), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) answers[i] = scene.intersect_built(rays[i]);
  });
  return answers;
}

/// The closest hit of every ray with one instance, in parallel as above.
template <class Shape>
std::vector<std::optional<Hit>> intersect_parallel(const Instance<Shape>& instance, const std::vector<Ray>& rays,
                                                   std::size_t grain = 1024) {
  std::vector<std::optional<Hit>> answers(rays.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), grain), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) answers[i] = intersect(instance, rays[i]);
  });
  return answers;
}

}  // namespace rayform
