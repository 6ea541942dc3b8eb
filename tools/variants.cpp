// Dispatch from a variant name and a case's shape to the kernel, a baseline or the reference.
#include "variants.hpp"

#include <stdexcept>
#include <type_traits>

#include "rayform/baselines.hpp"
#include "rayform/certified.hpp"
#ifdef RAYFORM_HAVE_REFERENCE
#include "rayform/reference/reference.hpp"
#endif
#ifdef RAYFORM_HAVE_EMBREE
#include "embree_peer.hpp"
#endif

namespace rayform::cases {
namespace {

std::optional<Hit> fast(const Case& c) {
  return std::visit([&](const auto& shape) { return intersect(Instance{shape, c.transform}, c.ray); },
                    c.shape);
}

std::optional<Hit> accurate(const Case& c) {
  return std::visit([&](const auto& shape) { return intersect_accurate(Instance{shape, c.transform}, c.ray); },
                    c.shape);
}

CertifiedAnswer certified_answer(const Case& c) {
  return std::visit([&](const auto& shape) { return intersect_certified(Instance{shape, c.transform}, c.ray); },
                    c.shape);
}

std::optional<Hit> certified(const Case& c) { return certified_answer(c).hit; }

std::optional<Hit> seed(const Case& c) {
  return std::visit(
      [&](const auto& shape) { return baseline::intersect_seed(Instance{shape, c.transform}, c.ray); },
      c.shape);
}

std::optional<Hit> single_precision(const Case& c) {
  return std::visit(
      [&](const auto& shape) -> std::optional<Hit> {
        if constexpr (std::is_same_v<std::decay_t<decltype(shape)>, Mesh>) {
          throw CaseError("the float variant has no mesh intersector");
        } else {
          const auto hit = baseline::intersect_float(baseline::FloatInstance{shape, c.transform}, c.ray);
          if (!hit) return std::nullopt;
          return Hit{hit->t, hit->point.template cast<double>(), hit->normal.template cast<double>(),
                     hit->object_point.template cast<double>()};
        }
      },
      c.shape);
}

std::optional<Hit> textbook(const Case& c) {
  if (!std::holds_alternative<Sphere>(c.shape)) {
    throw CaseError("the textbook baseline exists for spheres only");
  }
  return baseline::intersect_textbook(Instance<Sphere>{Sphere{}, c.transform}, c.ray);
}

#ifdef RAYFORM_HAVE_EMBREE
/// One scene per case (the report evaluates each case once per timing pass).
std::optional<Hit> embree(const Case& c) { return EmbreeScene(c.shape, c.transform).intersect(c.ray); }
#endif

#ifdef RAYFORM_HAVE_REFERENCE
std::optional<Hit> exact(const Case& c) {
  const auto answer = std::visit(
      [&](const auto& shape) { return reference::intersect(shape, c.transform, c.ray); }, c.shape);
  if (!answer.hit) return std::nullopt;
  return answer.hit->rounded;
}
#endif

/// A double-precision kernel variant, refusing cases outside its range (range_error) rather
/// than answering them wrong.
Evaluator in_range(std::optional<Hit> (*variant)(const Case&)) {
  return [variant](const Case& c) {
    if (const auto error = range_error(c.transform, c.ray)) throw CaseError(*error);
    return variant(c);
  };
}

}  // namespace

std::vector<std::string> variant_names() {
  std::vector<std::string> names{"fast", "accurate", "certified", "float", "textbook", "seed"};
#ifdef RAYFORM_HAVE_EMBREE
  names.push_back("embree");
#endif
#ifdef RAYFORM_HAVE_REFERENCE
  names.push_back("exact");
#endif
  return names;
}

Evaluator evaluator(const std::string& name) {
  if (name == "fast") return in_range(fast);
  if (name == "accurate") return in_range(accurate);
  if (name == "certified") return certified;
  if (name == "seed") return in_range(seed);
  if (name == "float") return single_precision;
  if (name == "textbook") return in_range(textbook);
#ifdef RAYFORM_HAVE_EMBREE
  if (name == "embree") return embree;
#endif
#ifdef RAYFORM_HAVE_REFERENCE
  if (name == "exact") return exact;
#endif
  throw std::invalid_argument("unknown mode \"" + name + "\"");
}

LineWriter line_writer(const std::string& name) {
  if (name != "certified") {
    const Evaluator evaluate = evaluator(name);
    return [evaluate](const Case& c) { return answer_json(c.id, evaluate(c)); };
  }
  return [](const Case& c) {
    const CertifiedAnswer answer = certified_answer(c);
    nlohmann::ordered_json line = answer_json(c.id, answer.hit);
    if (answer.hit) {
      line["t_lo"] = answer.t_lo;
      line["t_hi"] = answer.t_hi;
    }
    line["exact_fallback"] = answer.exact_fallback;
    return line;
  };
}

}  // namespace rayform::cases
