// The certified mode's building blocks without the reference: intervals that enclose and refuse
// to guess, exact signs of p + s·√D, and brackets that survive a cancelled guess.
#include <catch2/catch.hpp>

#include "rayform/certified.hpp"

using namespace rayform;

TEST_CASE("Interval, operations enclose the exact result and comparisons refuse to guess", "[certified]") {
  // 0.1 + 0.2 rounds to 0.30000000000000004; the exact sum of the two doubles lies inside.
  const Interval sum = Interval(0.1) + Interval(0.2);
  CHECK(sum.lo < 0.1 + 0.2);
  CHECK(sum.hi >= 0.1 + 0.2);
  CHECK(exact::Rational(sum.lo) <= exact::Rational(0.1) + exact::Rational(0.2));
  CHECK(exact::Rational(sum.hi) >= exact::Rational(0.1) + exact::Rational(0.2));
  const Interval third = Interval(1.0) / Interval(3.0);
  CHECK(exact::Rational(third.lo) * 3 <= 1);
  CHECK(exact::Rational(third.hi) * 3 >= 1);
  CHECK(Interval(1, 2) < Interval(3, 4));
  CHECK_FALSE(Interval(3, 4) < Interval(1, 2));
  CHECK_THROWS_AS(Interval(1, 3) < Interval(2, 4), Undecided);
  CHECK_THROWS_AS(Interval(1) / Interval(-1, 1), Undecided);
  CHECK_THROWS_AS(copysign(Interval(1), Interval(-1, 1)), Undecided);
  CHECK(Interval(0) == Interval(0));  // point intervals compare as doubles
  CHECK_FALSE(Interval(std::numeric_limits<double>::quiet_NaN()) < Interval(1));  // NaN: false, as for doubles
}

TEST_CASE("Interval, down and up move x outward by more than one rounding and keep infinities and NaN",
          "[certified]") {
  const double inf = std::numeric_limits<double>::infinity();
  const exact::Rational three_u = exact::Rational(3) * exact::Rational(0x1p-53);
  for (const double x : {1.0, -3.5, 0x1p1000, -0x1p-1000, 0x1p-1074, 0.0, -std::numeric_limits<double>::max()}) {
    CAPTURE(x);
    // The step is 4u·|x| + 2^-1074 and rounding x ∓ step gives back at most u·|x ∓ step|, so
    // the result is at least 3u·|x| (to first order) beyond x: more than the u·|x| by which a
    // value rounded once can miss its exact result.
    const double lo = detail::down(x), hi = detail::up(x);
    if (std::isfinite(lo)) CHECK(exact::Rational(lo) <= exact::Rational(x) - three_u * exact::Rational(std::abs(x)));
    CHECK(exact::Rational(hi) >= exact::Rational(x) + three_u * exact::Rational(std::abs(x)));
    CHECK(lo < x);
    CHECK(hi > x);
  }
  CHECK(detail::up(std::numeric_limits<double>::max()) == inf);  // outward past the largest double
  CHECK(detail::down(-std::numeric_limits<double>::max()) == -inf);
  CHECK(detail::down(inf) == inf);
  CHECK(detail::up(-inf) == -inf);
  CHECK(detail::down(-inf) == -inf);
  CHECK(detail::up(inf) == inf);
  CHECK(std::isnan(detail::down(std::numeric_limits<double>::quiet_NaN())));
  CHECK(std::isnan(detail::up(std::numeric_limits<double>::quiet_NaN())));
}

TEST_CASE("Exact, signs of p + s·√D and brackets, even where the double guess cancels", "[certified]") {
  exact::Field field{exact::Rational(2)};
  CHECK(field.sign({3, -2}) == 1);   // 3 − 2√2 > 0
  CHECK(field.sign({-3, 2}) == -1);
  CHECK(field.sign({2, -1}) == 1);   // 2 − √2
  CHECK(field.sign({1, -1}) == -1);  // 1 − √2
  exact::Field four{exact::Rational(4)};
  CHECK(four.sign({2, -1}) == 0);  // 2 − √4, exactly 0
  // x = (1 + 2^-60) − √1 = 2^-60, whose double guess fl(1 + 2^-60) − 1 is 0: the few-ulp walk
  // from 0 cannot reach it, and the bisection over all doubles must.
  exact::Field one{exact::Rational(1)};
  const exact::Surd x{exact::Rational(1) + exact::Rational(std::ldexp(1.0, -60)), -1};
  const auto [lo, hi] = exact::bracket(one, x);
  CHECK(lo == std::ldexp(1.0, -60));
  CHECK(hi == std::ldexp(1.0, -60));
  // 1/3 lies strictly between two adjacent doubles.
  exact::Field none;
  const auto [third_lo, third_hi] = exact::bracket(none, {exact::Rational(1) / 3, 0});
  CHECK(third_hi == std::nextafter(third_lo, 1.0));
  CHECK(exact::Rational(third_lo) * 3 < 1);
  CHECK(exact::Rational(third_hi) * 3 > 1);
}

TEST_CASE("Certified, undecided cases go to the exact fallback and are answered exactly", "[certified]") {
  // A ray along the edge y = 1 of the cube: the interval slab test cannot tell the tie of the
  // x and y slabs apart, the fallback decides: t = 4 exactly.
  const auto edge = intersect_certified(Instance<Box>{Box{}, Transform()}, Ray{{-5, 1, 0}, {1, 0, 0}});
  REQUIRE(edge.hit);
  CHECK(edge.exact_fallback);
  CHECK(edge.t_lo == 4);
  CHECK(edge.t_hi == 4);
  CHECK(edge.hit->t == 4);
  // The smallest step off the sphere's tangent line misses; the tangent line itself hits.
  const Instance<Sphere> sphere{Sphere{}, Transform()};
  CHECK_FALSE(intersect_certified(sphere, Ray{{std::nextafter(1.0, 2.0), 0, -5}, {0, 0, 1}}).hit);
  const auto tangent = intersect_certified(sphere, Ray{{1, 0, -5}, {0, 0, 1}});
  REQUIRE(tangent.hit);
  CHECK(tangent.hit->t == 5);
  // A benign case needs no fallback, and its t lies in its enclosure, which holds the exact
  // t = 5 − √(1 − 0.25² − 0.5²) = 5 − √0.6875, checked in rationals: t_lo² and t_hi² around it.
  const auto benign = intersect_certified(sphere, Ray{{0.25, 0.5, -5}, {0, 0, 1}});
  REQUIRE(benign.hit);
  CHECK_FALSE(benign.exact_fallback);
  CHECK(benign.t_lo <= benign.hit->t);
  CHECK(benign.hit->t <= benign.t_hi);
  const exact::Rational low = 5 - exact::Rational(benign.t_hi), high = 5 - exact::Rational(benign.t_lo);
  CHECK(low * low <= exact::Rational(11) / 16);  // 0.6875 = 11/16
  CHECK(high * high >= exact::Rational(11) / 16);
}
