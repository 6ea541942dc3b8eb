// Property suite: the fast kernel agrees with the exact reference within the derived bounds.
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include "generators.hpp"
#include "rayform_testing/fast_bounds.hpp"

using namespace rayform;
using namespace rayform::properties;

TEST_CASE("Properties, the fast kernel agrees with the exact reference", "[properties][reference]") {
  rc::prop("hit/miss where separated from tangency, t within the first-order bound", [] {
    const auto b = *seed_order_transform();
    const Ray ray = *aimed_ray(b.transform);
    const auto exact = reference::intersect(Sphere{}, b.transform, ray);
    const auto fast = intersect(Instance{Sphere{}, b.transform}, ray);
    const auto bounds = testing::fast_bounds(b.transform, ray, exact);
    RC_PRE(std::abs(*exact.tangency_margin) > bounds.tangency);
    RC_ASSERT(fast.has_value() == exact.hit.has_value());
    if (!exact.hit) return;
    const double t = exact.hit->rounded.t;
    RC_ASSERT(std::abs(fast->t - t) <= bounds.t + 0.5 * (std::nextafter(t, INFINITY) - t));
  });
}
