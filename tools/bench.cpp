// The benchmark: typed kernel loops timed in interleaved rounds, errors from the reference.
#include "bench.hpp"

#include <alloca.h>

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <functional>
#include <ostream>
#include <random>
#include <stdexcept>

#include "parallel.hpp"
#ifdef RAYFORM_HAVE_EMBREE
#include "embree_peer.hpp"
#endif
#include "rayform/baselines.hpp"
#include "rayform/batch.hpp"
#include "rayform/certified.hpp"
#include "rayform/parallel.hpp"
#include "rayform/scene.hpp"
#include "suites.hpp"
#include "variants.hpp"

namespace rayform::cases {
namespace {

constexpr TransformKind k_kinds[] = {TransformKind::identity, TransformKind::translation, TransformKind::rigid,
                                     TransformKind::similarity, TransformKind::affine};

/// A transform of exactly the given kind, with the benign family's parameter ranges.
Transform transform_of_kind(TransformKind kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1, 1), angle(-3.14159, 3.14159), log_scale(std::log(0.1), std::log(10.0));
  const Transform move = Transform::translate(10 * drawn_vector([&] { return unit(rng); }));
  const double about_x = angle(rng), about_y = angle(rng), about_z = angle(rng);
  const Transform turn = Transform::rotate_z(about_z) * Transform::rotate_y(about_y) * Transform::rotate_x(about_x);
  const double s = std::exp(log_scale(rng));
  const Eigen::Vector3d scales = drawn_vector([&] { return std::exp(log_scale(rng)); });
  switch (kind) {
    case TransformKind::identity: return Transform();
    case TransformKind::translation: return move;
    case TransformKind::rigid: return move * turn;
    case TransformKind::similarity: return move * turn * Transform::scale({s, s, s});
    case TransformKind::affine: return move * turn * Transform::scale(scales);
  }
  return Transform();
}

/// The rays of one primitive and kind: the benign family's object-space rays (half hit, half
/// miss by construction) taken to the world by transforms of that kind.
std::vector<Case> bench_cases(const std::string& primitive, TransformKind kind, std::size_t count, std::mt19937_64& rng) {
  const AnyShape shape = primitive == "mesh" ? AnyShape(octahedron()) : [&] {
    for (const AnyShape& s : {AnyShape(Sphere{}), AnyShape(Plane{}), AnyShape(Disk{}), AnyShape(Box{}),
                              AnyShape(Cylinder{}), AnyShape(Cone{})}) {
      if (shape_name(s) == primitive) return s;
    }
    throw std::invalid_argument("unknown primitive \"" + primitive + "\"");
  }();
  std::vector<Case> cases;
  for (std::size_t i = 0; i < count; ++i) {
    const Transform m = transform_of_kind(kind, rng);
    if (m.kind() != kind) throw std::logic_error("bench: transform of the wrong kind");
    const ObjectRay r = benign_object_ray(primitive, i % 2 == 0, rng);
    const Eigen::Matrix4d& f = m.world_from_object();
    cases.push_back({nlohmann::json(i), shape, m,
                     Ray{f.topLeftCorner<3, 3>() * r.origin + f.topRightCorner<3, 1>(), f.topLeftCorner<3, 3>() * r.direction}});
  }
  return cases;
}

/// A value that depends on every field of a hit (t, both points, the normal), so that a timed
/// loop adding it up cannot drop any of them: the sum is a tree of independent additions, and
/// only its one addition to the loop's total waits for the previous ray. (Until 2026-12-13 the
/// loops added t + normal.x only, so the compiler dropped the world point, the object point
/// where the normal did not need it, and the certified enclosure: see docs/performance.md.)
template <class H>
double checksum(const H& h) {
  return double(h.t) + ((double(h.point.x()) + double(h.point.y())) + (double(h.point.z()) + double(h.normal.x()))) +
         ((double(h.normal.y()) + double(h.normal.z())) +
          (double(h.object_point.x()) + (double(h.object_point.y()) + double(h.object_point.z()))));
}
template <class H>
double checksum(const std::optional<H>& h) {
  return h ? checksum(*h) : 0.0;
}
/// A certified answer's, with its enclosure.
double checksum(const CertifiedAnswer& a) { return a.hit ? checksum(*a.hit) + (a.t_lo + a.t_hi) : 0.0; }

/// A timed loop over every ray of a group; it returns a value that depends on every answer, or
/// stores every answer in memory that outlives it, so nothing the query computes can be
/// optimised away.
struct Task {
  std::string variant, query;
  std::function<double()> run;
};

template <class Shape>
std::vector<Task> tasks(const Shape& shape, const std::vector<Case>& cases) {
  auto instances = std::make_shared<std::vector<Instance<Shape>>>();
  auto rays = std::make_shared<std::vector<Ray>>();
  for (const Case& c : cases) {
    instances->push_back({shape, c.transform});
    rays->push_back(c.ray);
  }
  std::vector<Task> out;
  out.push_back({"fast", "intersect", [=] {
                   double sink = 0;
                   for (std::size_t i = 0; i < rays->size(); ++i) sink += checksum(intersect((*instances)[i], (*rays)[i]));
                   return sink;
                 }});
  out.push_back({"fast", "t", [=] {
                   double sink = 0;
                   for (std::size_t i = 0; i < rays->size(); ++i) {
                     const std::optional<double> t = intersect_t((*instances)[i], (*rays)[i]);
                     sink += t ? *t : 0.0;
                   }
                   return sink;
                 }});
  out.push_back({"fast", "occluded", [=] {
                   double sink = 0;
                   for (std::size_t i = 0; i < rays->size(); ++i) sink += occluded((*instances)[i], (*rays)[i]);
                   return sink;
                 }});
  // Accurate queries on prepared instances (prepare_accurate: the face planes, once), as a
  // scene would hold them.
  auto accurate = std::make_shared<std::vector<AccurateInstance<Shape>>>();
  for (const Instance<Shape>& instance : *instances) accurate->push_back(prepare_accurate(instance));
  out.push_back({"accurate", "intersect", [=] {
                   double sink = 0;
                   for (std::size_t i = 0; i < rays->size(); ++i) {
                     sink += checksum(intersect_accurate((*accurate)[i], (*rays)[i]));
                   }
                   return sink;
                 }});
  // Certified queries on prepared instances (certify: the transform's bound, once), as a
  // scene would hold them; the float baseline likewise converts its instances beforehand.
  auto certified = std::make_shared<std::vector<CertifiedInstance<Shape>>>();
  for (const Instance<Shape>& instance : *instances) certified->push_back(certify(instance));
  out.push_back({"certified", "intersect", [=] {
                   double sink = 0;
                   for (std::size_t i = 0; i < rays->size(); ++i) {
                     sink += checksum(intersect_certified((*certified)[i], (*rays)[i]));
                   }
                   return sink;
                 }});
  out.push_back({"seed", "intersect", [=] {
                   double sink = 0;
                   for (std::size_t i = 0; i < rays->size(); ++i) {
                     sink += checksum(baseline::intersect_seed((*instances)[i], (*rays)[i]));
                   }
                   return sink;
                 }});
  if constexpr (std::is_same_v<Shape, Sphere>) {
    out.push_back({"textbook", "intersect", [=] {
                     double sink = 0;
                     for (std::size_t i = 0; i < rays->size(); ++i) {
                       sink += checksum(baseline::intersect_textbook((*instances)[i], (*rays)[i]));
                     }
                     return sink;
                   }});
  }
  if constexpr (!std::is_same_v<Shape, Mesh>) {
    auto floats = std::make_shared<std::vector<baseline::FloatInstance<Shape>>>();
    for (const Case& c : cases) floats->emplace_back(shape, c.transform);
    out.push_back({"float", "intersect", [=] {
                     double sink = 0;
                     for (std::size_t i = 0; i < rays->size(); ++i) {
                       const auto hit = baseline::intersect_float((*floats)[i], (*rays)[i]);
                       sink += checksum(hit);
                     }
                     return sink;
                   }});
    out.push_back({"float", "occluded", [=] {
                     double sink = 0;
                     for (std::size_t i = 0; i < rays->size(); ++i) sink += baseline::occluded_float((*floats)[i], (*rays)[i]);
                     return sink;
                   }});
  }
#ifdef RAYFORM_HAVE_EMBREE
  if (embree_has(AnyShape(shape))) {
    // Embree 3: one prebuilt scene per case (an instance of the unit object under the case's
    // transform), rtcIntersect1 / rtcOccluded1 on one core.
    auto scenes = std::make_shared<std::vector<EmbreeScene>>();
    for (const Case& c : cases) scenes->emplace_back(c.shape, c.transform);
    out.push_back({"embree", "intersect", [=] {
                     double sink = 0;
                     for (std::size_t i = 0; i < rays->size(); ++i) sink += checksum((*scenes)[i].intersect((*rays)[i]));
                     return sink;
                   }});
    out.push_back({"embree", "occluded", [=] {
                     double sink = 0;
                     for (std::size_t i = 0; i < rays->size(); ++i) sink += (*scenes)[i].occluded((*rays)[i]);
                     return sink;
                   }});
  }
#endif
  return out;
}

/// One result row: a task's median time and its variant's error on the same rays.
struct Result {
  std::string primitive, variant, query, transform;
  double ns_per_ray = 0;
  Summary error;  ///< intersect: the full comparison; occluded: hit/miss only
  std::size_t rounds = 0;
  std::string scene;  ///< for scene rows: its name (errors then against rayform's brute force)
};

double median(std::vector<double> x) {
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2), x.end());
  return x[x.size() / 2];
}

volatile double g_sink = 0;  // keeps every timed loop's answers alive
}  // namespace

/// The rounds are interleaved, in a fresh random order each round, so that drifts of a shared
/// machine fall on all loops alike; each timed pass comes right after an untimed one of the
/// same loop.
///
/// Each pass runs with the stack moved down by a random multiple of 16 bytes within a page
/// (call_with_stack_lowered), so that the median is over the loop's stack placements, not one
/// process's. A loop's time can depend on where its stack slots fall within their page: the
/// certified plane's identity loop took 7.2–12.2 ns per ray instead of 4.0 in 4 of 44
/// processes (the kernel places each process's stack at random; reproduced with `setarch -R`
/// and the environment's size, which moves the stack), and 3.9 again in such a process with
/// its stack moved down by 64 bytes (docs/performance.md). Measurement bias from the
/// environment's size: Mytkowicz, Diwan, Hauswirth and Sweeney, "Producing wrong data without
/// doing anything obviously wrong!" (ASPLOS 2009); randomising the layout and summarising
/// over it: Curtsinger and Berger, "Stabilizer" (ASPLOS 2013).
std::vector<double> time_passes(const std::vector<std::function<double()>>& all, std::size_t rays, double seconds,
                                std::size_t& rounds, std::mt19937_64& shuffle_rng) {
  std::uniform_int_distribution<std::size_t> slot(1, 256);  // 16 to 4096 bytes
  const auto once = [&](const std::function<double()>& run) {
    const std::size_t lower = 16 * slot(shuffle_rng);
    // One untimed pass first: the previous task's branches and data must not be billed to
    // this one (the certified loop, run just before, slowed the fast box twofold otherwise).
    g_sink = g_sink + call_with_stack_lowered(lower, run);
    const auto start = std::chrono::steady_clock::now();
    g_sink = g_sink + call_with_stack_lowered(lower, run);
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
           static_cast<double>(rays);
  };
  double round_ns = 0;
  for (const auto& run : all) round_ns += once(run) * static_cast<double>(rays);  // warm-up and calibration
  rounds = std::clamp<std::size_t>(static_cast<std::size_t>(seconds * 1e9 / std::max(round_ns, 1.0)), 5, 100000);
  std::vector<std::vector<double>> samples(all.size());
  std::vector<std::size_t> order(all.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  for (std::size_t r = 0; r < rounds; ++r) {
    std::shuffle(order.begin(), order.end(), shuffle_rng);
    for (const std::size_t k : order) samples[k].push_back(once(all[k]));
  }
  std::vector<double> medians;
  for (auto& s : samples) medians.push_back(median(s));
  return medians;
}

namespace {

/// Times `all` (result k's loop is all[k]) and writes each median and the round count into
/// its result.
void time_results(std::vector<Result>& results, const std::vector<std::pair<std::size_t, Task>>& all,
                  const BenchOptions& options, std::mt19937_64& shuffle_rng) {
  std::size_t rounds = 0;
  std::vector<std::function<double()>> runs;
  for (const auto& entry : all) runs.push_back(entry.second.run);
  const std::vector<double> medians = time_passes(runs, options.rays, options.seconds, rounds, shuffle_rng);
  for (std::size_t k = 0; k < results.size(); ++k) {
    results[k].ns_per_ray = medians[k];
    results[k].rounds = rounds;
  }
}

std::vector<Result> bench_primitive(const std::string& primitive, const BenchOptions& options, std::mt19937_64& rng,
                                    std::mt19937_64& shuffle_rng) {
  std::vector<std::vector<Case>> groups;
  std::vector<const Case*> all_cases;
  for (const TransformKind kind : k_kinds) groups.push_back(bench_cases(primitive, kind, options.rays, rng));
  for (const auto& g : groups) {
    for (const Case& c : g) all_cases.push_back(&c);
  }
  const std::atomic<bool> never{false};
  const std::vector<reference::Answer> exact = exact_answers(all_cases, never);

  std::vector<std::pair<std::size_t, Task>> all;  // (group, task)
  std::vector<Result> results;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto group_tasks = std::visit([&](const auto& shape) { return tasks(shape, groups[g]); }, groups[g].front().shape);
    for (const Task& t : group_tasks) {
      Result r{primitive, t.variant, t.query, to_string(k_kinds[g]), 0, {}, 0, {}};
      const Evaluator evaluate = evaluator(t.variant);
      for (std::size_t i = 0; i < groups[g].size(); ++i) {
        const reference::Answer& answer = exact[g * options.rays + i];
        const std::optional<Hit> hit = evaluate(groups[g][i]);
        if (t.query == "intersect") {
          r.error.add(compare(hit, answer));
        } else if (t.query == "t") {
          // intersect_t's own answer, as a hit with only its t (no normal to compare).
          const Case& c = groups[g][i];
          const std::optional<double> only_t = std::visit(
              [&](const auto& shape) { return intersect_t(Instance{shape, c.transform}, c.ray); }, c.shape);
          Comparison compared = compare(only_t ? std::optional<Hit>(Hit{*only_t, {}, {}, {}}) : std::nullopt, answer);
          compared.normal_radians.reset();
          r.error.add(compared);
        } else {
          r.error.add({hit.has_value() != answer.hit.has_value(), false, std::nullopt, std::nullopt});
        }
      }
      results.push_back(std::move(r));
      all.emplace_back(g, t);
    }
    if (primitive == "sphere") {
      // Many rays against one object: the group's rays all against its first instance, by the
      // scalar kernel in a loop (fast-one) and by the SoA batch (fast-batch), with errors from
      // the reference on those same pairs.
      // Each ray is carried into the first instance's frame (its object-space ray mapped out by
      // that instance's M), so the rays keep their half-hit, half-miss mix.
      std::vector<Case> one;
      const Eigen::Matrix4d& m0 = groups[g].front().transform.world_from_object();
      for (const Case& c : groups[g]) {
        const Ray o = to_object_space(c.transform, c.ray);
        const Ray carried{apply_linear(m0, o.origin) + m0.topRightCorner<3, 1>(), apply_linear(m0, o.direction), c.ray.t_min,
                          c.ray.t_max};
        one.push_back({c.id, c.shape, groups[g].front().transform, carried});
      }
      std::vector<const Case*> pointers;
      for (const Case& c : one) pointers.push_back(&c);
      const std::vector<reference::Answer> one_exact = exact_answers(pointers, never);
      const auto instance = std::make_shared<Instance<Sphere>>(Instance<Sphere>{Sphere{}, one.front().transform});
      auto batch = std::make_shared<RayBatch>();
      for (const Case& c : one) batch->push_back(c.ray);
      auto hits = std::make_shared<HitBatch>();
      // The scalar loop reads its rays as Ray structs, as the `fast` rows do: gathering each
      // from the eight SoA arrays made it up to 3x slower in some runs (layout-dependent).
      auto scalar_rays = std::make_shared<std::vector<Ray>>();
      for (const Case& c : one) scalar_rays->push_back(c.ray);
      // Both variants do the whole job of a batch query: every answer (hit flag, t, point,
      // normal) stored in a HitBatch, which outlives the task, so no store can be dropped. (A
      // scalar loop that only summed t + n_x would let the compiler skip the world point.)
      auto scalar_hits = std::make_shared<HitBatch>();
      scalar_hits->resize(scalar_rays->size());
      const Task scalar{"fast-one", "intersect", [=] {
                          HitBatch& out = *scalar_hits;
                          for (std::size_t i = 0; i < scalar_rays->size(); ++i) {
                            out.set(i, intersect(*instance, (*scalar_rays)[i]));
                          }
                          return out.t.back();
                        }};
      const Task simd{"fast-batch", "intersect", [=] {
                        intersect_batch(*instance, *batch, *hits);
                        return hits->t.back();
                      }};
      // One ray against many objects: the group's first 64 instances as a SphereSet, and
      // options.rays / 64 of its rays (each aimed at one of those 64) against all of them, so
      // a row's ns per ray is per ray-sphere test. The scalar loop (set-one) is the kernel's t
      // for each sphere (intersect_t, as a Scene leaf does) and the nearest sphere's
      // full hit; set-batch is intersect_nearest. Errors against brute force over the set.
      const std::size_t set_size = std::min<std::size_t>(64, groups[g].size());
      std::vector<Instance<Sphere>> members;
      for (std::size_t i = 0; i < set_size; ++i) members.push_back({Sphere{}, groups[g][i].transform});
      const auto set = std::make_shared<SphereSet>(members);
      auto set_rays = std::make_shared<std::vector<Ray>>();
      for (std::size_t i = 0; i < std::max<std::size_t>(1, options.rays / set_size); ++i) {
        set_rays->push_back(groups[g][i % set_size].ray);
      }
      const auto scalar_nearest = [set](const Ray& ray) {
        std::optional<double> best_t;
        std::size_t best = 0;
        for (std::size_t i = 0; i < set->size(); ++i) {
          const std::optional<double> t = intersect_t((*set)[i], ray);
          if (t && (!best_t || *t < *best_t)) {
            best_t = t;
            best = i;
          }
        }
        return best_t ? intersect((*set)[best], ray) : std::nullopt;
      };
      const Task set_scalar{"set-one", "intersect", [=] {
                              double sink = 0;
                              for (const Ray& r : *set_rays) {
                                const auto h = scalar_nearest(r);
                                sink += checksum(h);
                              }
                              return sink;
                            }};
      const Task set_simd{"set-batch", "intersect", [=] {
                            double sink = 0;
                            for (const Ray& r : *set_rays) {
                              const auto h = intersect_nearest(*set, r);
                              sink += h ? checksum(h->hit) : 0.0;
                            }
                            return sink;
                          }};
      for (const Task& t : {set_scalar, set_simd}) {
        Result r{primitive, t.variant, t.query, to_string(k_kinds[g]), 0, {}, 0, {}};
        for (const Ray& ray : *set_rays) {
          const std::optional<SetHit> nearest = intersect_nearest_brute_force(*set, ray);
          const std::optional<Hit> truth = nearest ? std::optional<Hit>(nearest->hit) : std::nullopt;
          const std::optional<Hit> answer = t.variant == "set-one" ? scalar_nearest(ray) : [&]() -> std::optional<Hit> {
            const auto h = intersect_nearest(*set, ray);
            return h ? std::optional<Hit>(h->hit) : std::nullopt;
          }();
          Comparison c;
          c.hit_miss_wrong = answer.has_value() != truth.has_value();
          if (answer && truth) c.t_ulp = ulp_distance(answer->t, truth->t);
          r.error.add(c);
        }
        results.push_back(std::move(r));
        all.emplace_back(g, t);
      }
      HitBatch answers;
      intersect_batch(*instance, *batch, answers);
      for (const Task& t : {scalar, simd}) {
        Result r{primitive, t.variant, t.query, to_string(k_kinds[g]), 0, {}, 0, {}};
        for (std::size_t i = 0; i < one.size(); ++i) {
          const std::optional<Hit> hit = t.variant == "fast-batch" ? answers[i] : intersect(*instance, one[i].ray);
          r.error.add(compare(hit, one_exact[i]));
        }
        results.push_back(std::move(r));
        all.emplace_back(g, t);
      }
    }
  }
  time_results(results, all, options, shuffle_rng);
  return results;
}


/// A benchmark scene: objects spread through the cube [-100, 100]³ (per-axis scales 10^±0.3,
/// any rotation), and rays from 300 away aimed at random points of the cube.
struct BenchScene {
  std::string name;
  std::vector<std::pair<AnyShape, Transform>> objects;
  std::vector<Ray> rays;
};

BenchScene bench_scene(const std::string& name, bool mixed, std::size_t count, std::size_t rays, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1, 1), angle(-180, 180);
  BenchScene s{name, {}, {}};
  const Mesh mesh = octahedron();
  for (std::size_t i = 0; i < count; ++i) {
    const auto scale = [&] { return std::pow(10.0, 0.3 * unit(rng)); };
    // Drawn in reverse: the scales (x first), the angles about x, y and z, then the centre.
    const Eigen::Vector3d scales{scale(), scale(), scale()};
    const double about_x = angle(rng), about_y = angle(rng), about_z = angle(rng);
    const Eigen::Vector3d centre{100 * unit(rng), 100 * unit(rng), 100 * unit(rng)};
    const Transform m = Transform::translate(centre) * Transform::rotate_z_degrees(about_z) *
                        Transform::rotate_y_degrees(about_y) * Transform::rotate_x_degrees(about_x) *
                        Transform::scale(scales);
    AnyShape shape = Sphere{};
    if (mixed) {
      switch (i % 6) {
        case 1: shape = Disk{}; break;
        case 2: shape = Box{}; break;
        case 3: shape = Cylinder{}; break;
        case 4: shape = Cone{}; break;
        case 5: shape = mesh; break;
        default: break;
      }
    }
    s.objects.emplace_back(std::move(shape), m);
  }
  for (std::size_t i = 0; i < rays; ++i) {
    Eigen::Vector3d from = drawn_vector([&] { return unit(rng); });
    if (from.isZero(0)) from = Eigen::Vector3d::UnitX();
    const Eigen::Vector3d origin = 300 * from.normalized();
    const Eigen::Vector3d target = drawn_vector([&] { return 100 * unit(rng); });
    s.rays.push_back(Ray{origin, target - origin});
  }
  return s;
}

std::vector<Result> bench_scenes(const BenchOptions& options, std::mt19937_64& rng, std::mt19937_64& shuffle_rng) {
  std::vector<BenchScene> scenes;
  scenes.push_back(bench_scene("spheres-10000", false, 10000, options.rays, rng));
  scenes.push_back(bench_scene("mixed-10000", true, 10000, options.rays, rng));
  std::vector<std::pair<std::size_t, Task>> all;
  std::vector<Result> results;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const BenchScene& bs = scenes[k];
    auto scene = std::make_shared<Scene>();
    for (const auto& [shape, m] : bs.objects) {
      std::visit([&, &m = m](const auto& s) { scene->add(Instance{s, m}); }, shape);
    }
    scene->build();
    auto rays = std::make_shared<std::vector<Ray>>(bs.rays);
    // Brute force over the objects: what the BVH must equal, and what Embree is held against.
    std::vector<std::optional<SceneHit>> truth;
    for (const Ray& r : *rays) truth.push_back(scene->intersect_brute_force(r));
    // A row: its timed loop, and the answers it gave (an occluded answer as a hit without
    // data), held against brute force.
    const auto add = [&](const std::string& variant, const std::string& query, std::function<double()> run,
                         const std::vector<std::optional<Hit>>& answers) {
      Result r{bs.name == "spheres-10000" ? "sphere" : "mixed", variant, query, "affine", 0, {}, 0, bs.name};
      for (std::size_t i = 0; i < rays->size(); ++i) {
        Comparison c;
        c.hit_miss_wrong = answers[i].has_value() != truth[i].has_value();
        if (answers[i] && truth[i] && query == "intersect") c.t_ulp = ulp_distance(answers[i]->t, truth[i]->hit.t);
        r.error.add(c);
      }
      results.push_back(std::move(r));
      all.emplace_back(k, Task{variant, query, std::move(run)});
    };
    // The answers of a per-ray query, and a timed loop over it.
    const auto answers_of = [&](const auto& query) {
      std::vector<std::optional<Hit>> out;
      for (const Ray& r : *rays) out.push_back(query(r));
      return out;
    };
    const auto loop_of = [rays](auto query) {
      return std::function<double()>([rays, query] {
        double sink = 0;
        for (const Ray& r : *rays) {
          const std::optional<Hit> h = query(r);
          sink += checksum(h);
        }
        return sink;
      });
    };
    const auto hit_of = [](const auto& found) { return found ? std::optional<Hit>(found->hit) : std::nullopt; };
    const auto as_hit = [](bool blocked) { return blocked ? std::optional<Hit>(Hit{}) : std::nullopt; };

    const auto closest = [=](const Ray& r) { return hit_of(scene->intersect_built(r)); };
    const auto any = [=](const Ray& r) { return as_hit(scene->occluded_built(r)); };
    add("rayform", "intersect", loop_of(closest), answers_of(closest));
    // The same batch on every core (TBB), the wall-clock time per ray; its errors are those of
    // its own parallel answers.
    std::vector<std::optional<Hit>> parallel;
    for (const auto& h : intersect_parallel(*scene, *rays)) parallel.push_back(hit_of(h));
    add("rayform-tbb", "intersect",
        [=] {
          double sink = 0;
          for (const auto& h : intersect_parallel(*scene, *rays)) sink += h ? checksum(h->hit) : 0.0;
          return sink;
        },
        parallel);
    add("rayform", "occluded", loop_of(any), answers_of(any));
#ifdef RAYFORM_HAVE_EMBREE
    const bool embree_can = std::all_of(bs.objects.begin(), bs.objects.end(), [](const auto& o) { return embree_has(o.first); });
    if (embree_can) {
      auto embree = std::make_shared<EmbreeInstances>(bs.objects);
      const auto embree_closest = [=](const Ray& r) { return hit_of(embree->intersect(r)); };
      const auto embree_any = [=](const Ray& r) { return as_hit(embree->occluded(r)); };
      add("embree", "intersect", loop_of(embree_closest), answers_of(embree_closest));
      add("embree", "occluded", loop_of(embree_any), answers_of(embree_any));
    }
#endif
  }
  time_results(results, all, options, shuffle_rng);
  return results;
}

/// Issue 6's cost goals for the accurate and certified modes, against fast on the same rays.
constexpr double k_accurate_cost_goal = 2.0, k_certified_cost_goal = 1.3;

/// A primitive and transform kind's accurate and certified intersect times over fast's, from
/// the same run (0 where that mode has no row).
struct CostRatio {
  std::string primitive, transform;
  double accurate = 0, certified = 0;
};

std::vector<CostRatio> cost_ratios(const std::vector<Result>& results) {
  const auto ns = [&](const std::string& primitive, const std::string& transform, const std::string& variant) {
    for (const Result& r : results) {
      if (r.scene.empty() && r.primitive == primitive && r.transform == transform && r.variant == variant &&
          r.query == "intersect") {
        return r.ns_per_ray;
      }
    }
    return 0.0;
  };
  std::vector<CostRatio> ratios;
  for (const Result& r : results) {
    if (!r.scene.empty() || r.variant != "fast" || r.query != "intersect" || !(r.ns_per_ray > 0)) continue;
    ratios.push_back({r.primitive, r.transform, ns(r.primitive, r.transform, "accurate") / r.ns_per_ray,
                      ns(r.primitive, r.transform, "certified") / r.ns_per_ray});
  }
  return ratios;
}

/// How many of `ratios` meet each goal, as "N of M".
std::string goal_count(const std::vector<CostRatio>& ratios, double CostRatio::*mode, double goal) {
  std::size_t met = 0;
  for (const CostRatio& c : ratios) met += c.*mode > 0 && c.*mode <= goal;
  return fmt::format("{} of {}", met, ratios.size());
}

}  // namespace

[[gnu::noinline]] double call_with_stack_lowered(std::size_t bytes, const std::function<double()>& run) {
  void* pad = alloca(bytes);
  asm volatile("" : : "r"(pad) : "memory");  // the pad is used, so the stack pointer moves
  return run();
}

void run_bench(const BenchOptions& options, std::ostream& out) {
  std::vector<std::string> primitives;
  const bool scenes = options.primitive == "all" || options.primitive == "scenes";
  if (options.primitive == "all") {
    primitives = shape_names();
  } else if (options.primitive == "scenes") {
  } else {
    const auto& names = shape_names();
    if (std::find(names.begin(), names.end(), options.primitive) == names.end()) {
      throw std::invalid_argument("unknown primitive \"" + options.primitive + "\"");
    }
    primitives = {options.primitive};
  }
  // The cases' draws and the rounds' orders from two generators: the number of rounds depends
  // on the machine's speed, so with one generator every primitive after the first got other
  // rays in every run.
  std::mt19937_64 rng(options.seed), shuffle_rng(options.seed + 1);
  std::vector<Result> results;
  for (const std::string& p : primitives) {
    for (Result& r : bench_primitive(p, options, rng, shuffle_rng)) results.push_back(std::move(r));
  }
  if (scenes) {
    for (Result& r : bench_scenes(options, rng, shuffle_rng)) results.push_back(std::move(r));
  }
  if (options.json) {
    nlohmann::ordered_json json;
    json["rays"] = options.rays;
    json["results"] = nlohmann::ordered_json::array();
    for (const Result& r : results) {
      nlohmann::ordered_json row{{"primitive", r.primitive}, {"variant", r.variant}, {"query", r.query},
                                 {"transform", r.transform}, {"ns_per_ray", r.ns_per_ray},
                                 {"hit_miss_wrong", r.error.hit_miss_wrong}, {"rounds", r.rounds}};
      if (!r.scene.empty()) row["scene"] = r.scene;
      if (r.query == "intersect" || r.query == "t") {
        row["wrong_root"] = r.error.wrong_root;
        row["t_ulp_median"] = r.error.t_ulp_quantile(0.5);
        row["t_ulp_p99"] = r.error.t_ulp_quantile(0.99);
      }
      if (r.query == "intersect") row["normal_rad_max"] = r.error.normal_radians_max;
      json["results"].push_back(std::move(row));
    }
    json["cost_against_fast"] = nlohmann::ordered_json::array();
    for (const CostRatio& c : cost_ratios(results)) {
      json["cost_against_fast"].push_back(
          {{"primitive", c.primitive}, {"transform", c.transform}, {"accurate", c.accurate}, {"certified", c.certified}});
    }
    out << json.dump(2) << '\n';
    return;
  }
  fmt::print(out, "{} rays per primitive and transform kind (half hit, half miss); median ns per ray over "
                  "interleaved rounds, one core; errors against the exact reference on the same rays\n\n",
             options.rays);
  fmt::print(out, "{:<10}{:<12}{:<12}{:<10}{:>9}{:>9}{:>15}{:>8}\n", "primitive", "transform", "variant", "query",
             "ns/ray", "hit/miss", "t ulp p99", "rounds");
  for (const Result& r : results) {
    if (!r.scene.empty() && (&r == &results.front() || (&r)[-1].scene.empty())) {
      fmt::print(out, "\nscenes of 10^4 objects in [-100, 100]^3, rays from 300 away; errors against rayform's brute "
                      "force over the objects\n");
    }
    fmt::print(out, "{:<10}{:<12}{:<12}{:<10}{:>9.1f}{:>9}{:>15}{:>8}\n", r.scene.empty() ? r.primitive : r.scene,
               r.scene.empty() ? r.transform : "", r.variant, r.query,
               r.ns_per_ray, r.error.hit_miss_wrong,
               r.query != "occluded" ? fmt::format("{}", r.error.t_ulp_quantile(0.99)) : std::string("-"), r.rounds);
  }
  const std::vector<CostRatio> ratios = cost_ratios(results);
  if (ratios.empty()) return;
  fmt::print(out, "\ncost against fast, intersect, this run (accurate ns / fast ns, certified ns / fast ns)\n");
  fmt::print(out, "{:<10}{:<12}{:>10}{:>11}\n", "primitive", "transform", "accurate", "certified");
  for (const CostRatio& c : ratios) {
    fmt::print(out, "{:<10}{:<12}{:>10.2f}{:>11.2f}\n", c.primitive, c.transform, c.accurate, c.certified);
  }
  fmt::print(out, "accurate <= {}x fast in {} rows; certified <= {}x fast in {} rows\n", k_accurate_cost_goal,
             goal_count(ratios, &CostRatio::accurate, k_accurate_cost_goal), k_certified_cost_goal,
             goal_count(ratios, &CostRatio::certified, k_certified_cost_goal));
}

}  // namespace rayform::cases
