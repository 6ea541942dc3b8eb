// The certified mode against the exact reference: decisions equal, enclosures hold, on every
// primitive and every suite family, grazing and surface rays included.
#include <catch2/catch.hpp>

#include "check.hpp"
#include "rayform/certified.hpp"
#include "suites.hpp"

using namespace rayform;

namespace {

CertifiedAnswer certified(const cases::Case& c) {
  return std::visit([&](const auto& shape) { return intersect_certified(Instance{shape, c.transform}, c.ray); }, c.shape);
}

}  // namespace

TEST_CASE("Certified, exact decisions and enclosures that hold on every family of every primitive",
          "[certified][reference]") {
  const std::uint64_t seed = 20261215;
  for (const std::string& family : cases::suite_names()) {
    for (const std::string& shape : cases::shape_names()) {
      const auto suite = cases::suite_cases(family, shape, 150, seed);
      for (std::size_t i = 0; i < suite.size(); ++i) {
        const cases::Case& c = suite[i];
        CAPTURE(family, shape, seed, i, c.transform.world_from_object(), c.ray.origin.transpose(),
                c.ray.direction.transpose());
        const auto exact = cases::exact_answer(c);
        const CertifiedAnswer answer = certified(c);
        REQUIRE(answer.hit.has_value() == exact.hit.has_value());
        if (!exact.hit) continue;
        // The enclosure holds exactly: a double ≤ t is ≤ its floor, a double ≥ t ≥ its ceiling.
        CAPTURE(answer.t_lo, answer.t_hi, exact.hit->t_floor, exact.hit->t_ceil, answer.exact_fallback);
        REQUIRE(answer.t_lo <= exact.hit->t_floor);
        REQUIRE(answer.t_hi >= exact.hit->t_ceil);
        REQUIRE(answer.t_lo <= answer.hit->t);
        REQUIRE(answer.hit->t <= answer.t_hi);
        REQUIRE_FALSE(cases::compare(answer.hit, exact).wrong_root);
      }
    }
  }
}

TEST_CASE("Certified, the exact fallback is rare on benign cases", "[certified][reference]") {
  // The goal is at most one case in 10⁴; the suite's cases are decided with a margin, so the
  // interval filter should decide all of them.
  long fallbacks = 0;
  for (const cases::Case& c : cases::suite_cases("benign", "all", 10000, 20261216)) fallbacks += certified(c).exact_fallback;
  CHECK(fallbacks <= 1);
}
