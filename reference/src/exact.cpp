// Correct rounding of exact rationals and quadratic irrationals to double, proved by comparison.
#include "exact.hpp"

#include <boost/multiprecision/mpfr.hpp>
#include <cmath>
#include <limits>

#include "rayform/numeric.hpp"

namespace rayform::reference::exact {
namespace {

/// 300 bits: far more than needed for a first guess in all but pathological cancellations,
/// which the proof in round_to_nearest then catches and repairs.
using Big = boost::multiprecision::number<boost::multiprecision::mpfr_float_backend<90>>;

Big big(const Rational& q) {
  Big x;
  mpfr_set_q(x.backend().data(), q.mpq(), MPFR_RNDN);
  return x;
}

Big big(const Root& x) {
  if (!x.is_extended()) return big(x.a0());
  return big(x.a0()) + big(x.a1()) * boost::multiprecision::sqrt(big(x.root()));
}

int sign_of(CGAL::Comparison_result r) { return r == CGAL::SMALLER ? -1 : r == CGAL::LARGER ? 1 : 0; }

double from_ordered_bits(std::int64_t ordered) {
  const std::int64_t bits = ordered < 0 ? std::numeric_limits<std::int64_t>::min() - ordered : ordered;
  double x = 0;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}

bool even_significand(double x) {
  std::int64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  return (bits & 1) == 0;
}

Rational midpoint(double a, double b) { return (Rational(a) + Rational(b)) / 2; }

/// The largest finite double d with d ≤ x, by bisection over the ordered doubles.
double floor_to_double(const CompareWith& compare) {
  const double max = std::numeric_limits<double>::max();
  std::int64_t lo = ordered_bits(-max), hi = ordered_bits(max);
  if (compare(Rational(-max)) < 0) return -max;  // below every finite double
  if (compare(Rational(max)) >= 0) return max;
  // invariant: x ≥ double(lo), x < double(hi). The span of all doubles exceeds int64, so the
  // gap is taken in uint64 (exact modulo 2^64).
  const auto gap = [&] { return static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo); };
  while (gap() > 1) {
    const std::int64_t mid = lo + static_cast<std::int64_t>(gap() / 2);
    (compare(Rational(from_ordered_bits(mid))) >= 0 ? lo : hi) = mid;
  }
  return from_ordered_bits(lo);
}

}  // namespace

double round_to_nearest(double approximation, const CompareWith& compare) {
  const double max = std::numeric_limits<double>::max();
  double d = std::isfinite(approximation) ? approximation : 0.0;
  for (int step = 0; step < 8; ++step) {
    if (std::abs(d) == max) break;  // neighbour midpoints leave the finite doubles: bisect
    const double below = std::nextafter(d, -max), above = std::nextafter(d, max);
    const int low = compare(midpoint(below, d));
    const int high = compare(midpoint(d, above));
    if (low > 0 && high < 0) return d;
    if (low == 0) return even_significand(d) ? d : below;
    if (high == 0) return even_significand(d) ? d : above;
    d = low < 0 ? below : above;
  }
  const double floor = floor_to_double(compare);
  if (std::abs(floor) == max) return floor;
  const double above = std::nextafter(floor, max);
  const int side = compare(midpoint(floor, above));
  if (side == 0) return even_significand(floor) ? floor : above;
  return side < 0 ? floor : above;
}

std::string decimal(const Root& x, int digits) {
  return big(x).str(digits, std::ios_base::scientific);
}

double approximate(const Root& x) { return static_cast<double>(big(x)); }

double approximate_quotient_by_sqrt(const Root& y, const Root& s) {
  return static_cast<double>(big(y) / boost::multiprecision::sqrt(big(s)));
}

double round_to_nearest(const Root& x) {
  return round_to_nearest(approximate(x), [&](const Rational& q) { return sign_of(x.compare(q)); });
}

double round_quotient_by_sqrt(const Root& y, const Root& s) {
  // sign(y/√s − m) = sign(y − m·√s); when y and m share a sign σ it is σ·sign(y² − m²·s),
  // a comparison inside the extension, so it is exact.
  const int sign_y = CGAL::sign(y);
  const auto compare = [&](const Rational& m) {
    const int sign_m = CGAL::sign(m);
    if (sign_m == 0) return sign_y;
    if (sign_y == 0) return -sign_m;
    if (sign_y != sign_m) return sign_y;
    const Root difference = y * y - s * (m * m);
    return sign_y * static_cast<int>(CGAL::sign(difference));
  };
  return round_to_nearest(approximate_quotient_by_sqrt(y, s), compare);
}

Affine exact_object_from_world(const Eigen::Matrix4d& m) {
  const auto q = [&](int i, int j) { return Rational(m(i, j)); };
  const Affine world_from_object(q(0, 0), q(0, 1), q(0, 2), q(0, 3), q(1, 0), q(1, 1), q(1, 2),
                                 q(1, 3), q(2, 0), q(2, 1), q(2, 2), q(2, 3), Rational(1));
  return world_from_object.inverse();
}

}  // namespace rayform::reference::exact
