// Exact number types of the reference and correct rounding of exact values to double.
#pragma once

#include <CGAL/Cartesian.h>
#include <CGAL/Gmpq.h>
#include <CGAL/Sqrt_extension.h>

#include <Eigen/Core>
#include <functional>
#include <string>

namespace rayform::reference::exact {

/// Rationals (GMP through CGAL): every double is one exactly.
using Rational = CGAL::Gmpq;
/// Numbers a0 + a1·√r with rational a0, a1, r: every root of a rational quadratic is one, and
/// comparisons between them are exact (CGAL reduces them to signs of rationals).
using Root = CGAL::Sqrt_extension<Rational, Rational>;
using Kernel = CGAL::Cartesian<Rational>;
using Point = Kernel::Point_3;
using Vector = Kernel::Vector_3;
using Affine = Kernel::Aff_transformation_3;

/// sign(x − q) for the exact value x being rounded: −1, 0 or +1.
using CompareWith = std::function<int(const Rational& q)>;

/// The double nearest to an exact value x (ties to even), given an approximation of x and an
/// exact comparison of x with rationals. The result is proved, not trusted: it is the double d
/// for which both midpoints to its neighbours compare on the right side of x. The approximation
/// only saves steps; a poor one costs a bisection over the doubles, never a wrong answer.
double round_to_nearest(double approximation, const CompareWith& compare);

/// A Root correctly rounded to double.
double round_to_nearest(const Root& x);

/// y / √s correctly rounded to double, for y a Root and s > 0 a Root in the same extension
/// (a component of a normal divided by its length).
double round_quotient_by_sqrt(const Root& y, const Root& s);

/// A high-precision approximation (MPFR, 300 bits) of a0 + a1·√r, rounded to double.
double approximate(const Root& x);

/// An approximation of y / √s (MPFR, 300 bits), rounded to double.
double approximate_quotient_by_sqrt(const Root& y, const Root& s);

/// x to `digits` significant decimal digits (MPFR, 300 bits).
std::string decimal(const Root& x, int digits);

/// The exact rational inverse of the affine matrix a double Transform holds.
Affine exact_object_from_world(const Eigen::Matrix4d& world_from_object);

}  // namespace rayform::reference::exact
