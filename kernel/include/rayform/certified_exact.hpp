// The certified mode's exact fallback: hit/miss, part and t bracketed exactly, in rationals
// (Boost.Multiprecision's front end on GMP's mpq_t). Only the certified mode includes it.
#pragma once

#include <boost/multiprecision/gmp.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "rayform/numeric.hpp"
#include "rayform/shapes/box.hpp"
#include "rayform/shapes/cone.hpp"
#include "rayform/shapes/cylinder.hpp"
#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/mesh.hpp"
#include "rayform/shapes/plane.hpp"
#include "rayform/shapes/sphere.hpp"
#include "rayform/transform.hpp"

namespace rayform::exact {

/// GMP's rationals behind Boost.Multiprecision's operators. Boost's own cpp_rational (header-only)
/// was the first choice; on the fuzz target's slowest inputs (magnitudes near 10^231, whose
/// squares and cross products have thousands of bits) it took 30–40× as long as GMP for the
/// same answers (docs/input.md): its normalisation by binary gcd at every operation is
/// quadratic in the operands' bits, where GMP's gcd is subquadratic and in assembly.
using Rational = boost::multiprecision::mpq_rational;

/// p + s·√D for rationals p, s and the one discriminant D ≥ 0 a primitive's quadric has (s = 0
/// for rational values). Sums and products stay in the same form.
struct Surd {
  Rational p, s;
};

struct Field {
  Rational d;  ///< the discriminant D, ≥ 0

  Surd add(const Surd& x, const Surd& y) const { return {x.p + y.p, x.s + y.s}; }
  Surd sub(const Surd& x, const Surd& y) const { return {x.p - y.p, x.s - y.s}; }
  Surd mul(const Surd& x, const Surd& y) const { return {x.p * y.p + x.s * y.s * d, x.p * y.s + x.s * y.p}; }
  /// The exact sign of p + s·√D: where p and s disagree in sign, that of p² − s²·D decides.
  int sign(const Surd& x) const {
    const int sp = x.p.sign(), ss = d.is_zero() ? 0 : x.s.sign();
    if (ss == 0) return sp;
    if (sp == 0) return ss;
    if (sp == ss) return sp;
    const Rational difference = x.p * x.p - x.s * x.s * d;
    return sp * difference.sign();
  }
  int compare(const Surd& x, const Surd& y) const { return sign(sub(x, y)); }
};

/// A finite double exactly. GMP (mpq_set_d) raises SIGFPE on ±∞ and NaN, so they are refused
/// here with an exception; the callers keep infinite bounds out (t_min = −∞, t_max = ∞ and
/// the walk past the largest double are handled without a rational).
inline Rational rational(double x) {
  if (!std::isfinite(x)) throw std::domain_error("rayform::exact::rational: not a finite double");
  return Rational(x);
}

/// The exact object-space ray: A⁻¹(o − c) and A⁻¹v with A⁻¹ the exact rational inverse
/// (adjugate over determinant) of the double M's linear part.
struct ExactRay {
  Rational o[3], v[3];
};

inline ExactRay exact_object_ray(const Transform& m, const Ray& ray) {
  const Eigen::Matrix4d& f = m.world_from_object();
  Rational a[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a[i][j] = rational(f(i, j));
  }
  Rational inverse[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {  // cofactor of a[j][i]
      const int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
      inverse[i][j] = a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0];
    }
  }
  const Rational det = a[0][0] * inverse[0][0] + a[0][1] * inverse[1][0] + a[0][2] * inverse[2][0];
  ExactRay r;
  for (int i = 0; i < 3; ++i) {
    Rational o = 0, v = 0;
    for (int j = 0; j < 3; ++j) {
      o += inverse[i][j] * (rational(ray.origin[j]) - rational(f(j, 3)));
      v += inverse[i][j] * rational(ray.direction[j]);
    }
    r.o[i] = o / det;
    r.v[i] = v / det;
  }
  return r;
}

/// An exact crossing of the line with one part of the surface: its parameter and which part
/// (numbered as below; certified.hpp's part_normal gives each part's normal).
struct Crossing {
  Surd t;
  int part;
};

/// The exact answer: the nearest crossing in (t_min, t_max) as a bracket of doubles, its part,
/// or nothing.
struct ExactAnswer {
  bool hit = false;
  double t_lo = 0, t_hi = 0;  ///< t_lo ≤ t ≤ t_hi, adjacent or equal doubles
  double t_nearest = 0;       ///< the one of them nearest t (ties to even)
  int part = 0;
};

/// The largest double ≤ x and the smallest ≥ x for an exact finite x (equal when x is a
/// double; ±∞ on the side where x is beyond every finite double), proved by exact comparisons: a double guess walked a few ulps, else a bisection
/// over all doubles (ordered_bits), which cancellation in the guess cannot mislead.
inline std::pair<double, double> bracket(const Field& field, const Surd& x) {
  // sign(x − y); x is finite, so below +∞ and above −∞ (the walk can step onto either).
  const auto side = [&](double y) { return std::isinf(y) ? (y > 0 ? -1 : 1) : field.compare(x, {rational(y), 0}); };
  // The guess in long double, whose range holds the squares of doubles: with double, p, s or
  // D beyond 10^308 overflow and leave only the bisection (seconds on such inputs).
  long double estimate = x.p.convert_to<long double>();
  if (!x.s.is_zero()) estimate += x.s.convert_to<long double>() * std::sqrt(field.d.convert_to<long double>());
  const double guess = static_cast<double>(estimate);
  double lo = std::isfinite(guess) ? guess : 0;
  bool found = false;
  for (int step = 0; step < 8 && !found; ++step) {
    if (side(lo) < 0) {
      lo = std::nextafter(lo, -INFINITY);
    } else if (side(std::nextafter(lo, INFINITY)) >= 0) {
      lo = std::nextafter(lo, INFINITY);
    } else {
      found = true;
    }
  }
  const double max = std::numeric_limits<double>::max();
  if (!found && side(max) > 0) return {max, INFINITY};     // beyond every double
  if (!found && side(-max) < 0) return {-INFINITY, -max};  // below every double
  if (!found) {  // invariant: x ≥ double(low), x < double(high)
    std::int64_t low = ordered_bits(-max), high = ordered_bits(max);
    const auto from_ordered = [](std::int64_t k) {
      const std::int64_t bits = k < 0 ? std::numeric_limits<std::int64_t>::min() - k : k;
      double y = 0;
      std::memcpy(&y, &bits, sizeof y);
      return y;
    };
    // The span of all doubles exceeds int64: take the gap in uint64 (exact modulo 2^64).
    const auto gap = [&] { return static_cast<std::uint64_t>(high) - static_cast<std::uint64_t>(low); };
    while (gap() > 1) {
      const std::int64_t mid = low + static_cast<std::int64_t>(gap() / 2);
      (side(from_ordered(mid)) >= 0 ? low : high) = mid;
    }
    lo = from_ordered(low);
  }
  return {lo, side(lo) == 0 ? lo : std::nextafter(lo, INFINITY)};
}

/// The nearest crossing in the open interval, compared exactly.
inline ExactAnswer nearest(const Field& field, const std::vector<Crossing>& crossings, const Ray& ray) {
  // An infinite end bounds nothing (t_min may be −∞, t_max +∞; ray_error refuses the others).
  const bool bounded_below = std::isfinite(ray.t_min), bounded = std::isfinite(ray.t_max);
  const Surd t_min{bounded_below ? rational(ray.t_min) : Rational(0), 0};
  const Surd t_max{bounded ? rational(ray.t_max) : Rational(0), 0};
  const Crossing* best = nullptr;
  for (const Crossing& c : crossings) {
    if ((bounded_below && field.compare(c.t, t_min) <= 0) || (bounded && field.compare(c.t, t_max) >= 0)) continue;
    if (!best || field.compare(c.t, best->t) < 0) best = &c;
  }
  ExactAnswer answer;
  if (!best) return answer;
  answer.hit = true;
  answer.part = best->part;
  std::tie(answer.t_lo, answer.t_hi) = bracket(field, best->t);
  answer.t_nearest = answer.t_lo;
  if (!std::isfinite(answer.t_lo) || !std::isfinite(answer.t_hi)) {
    // Beyond the largest double: the finite end is the nearest double that is a number.
    answer.t_nearest = std::isfinite(answer.t_lo) ? answer.t_lo : answer.t_hi;
  } else if (answer.t_lo != answer.t_hi) {
    const int side = field.compare(best->t, {(rational(answer.t_lo) + rational(answer.t_hi)) / 2, 0});
    std::uint64_t bits = 0;
    std::memcpy(&bits, &answer.t_lo, sizeof bits);
    if (side > 0 || (side == 0 && (bits & 1) != 0)) answer.t_nearest = answer.t_hi;
  }
  return answer;
}

/// Point coordinate i of the line at t: o_i + t·v_i.
inline Surd coordinate(const Field& field, const ExactRay& r, int i, const Surd& t) {
  return field.add({r.o[i], 0}, field.mul(t, {r.v[i], 0}));
}

inline bool within_one(const Field& field, const Surd& x) {
  return field.compare(x, {1, 0}) <= 0 && field.compare(x, {-1, 0}) >= 0;
}

inline bool in_unit_disk(const Field& field, const ExactRay& r, const Surd& t) {
  const Surd x = coordinate(field, r, 0, t), y = coordinate(field, r, 1, t);
  return field.compare(field.add(field.mul(x, x), field.mul(y, y)), {1, 0}) <= 0;
}

/// Crossings of the plane x_i = h, if the line is not parallel to it.
inline std::optional<Surd> plane_crossing(const ExactRay& r, int i, const Rational& h) {
  if (r.v[i].is_zero()) return std::nullopt;
  return Surd{(h - r.o[i]) / r.v[i], 0};
}

/// The roots of a·t² + 2b·t + c = 0 (a may be 0; none for a = b = 0) in the field of D = b² − ac.
inline std::vector<Surd> quadratic_roots(Field& field, const Rational& a, const Rational& b, const Rational& c) {
  if (a.is_zero()) {
    if (b.is_zero()) return {};
    return {Surd{-c / (2 * b), 0}};
  }
  field.d = b * b - a * c;
  if (field.d.sign() < 0) return {};
  const Rational centre = -b / a;
  if (field.d.is_zero()) return {Surd{centre, 0}};
  return {Surd{centre, -1 / a}, Surd{centre, 1 / a}};
}

// Parts: 0 the curved side (sphere, cylinder, cone) or the plane; 1..6 faces and caps, numbered
// 1 + 2·axis + (side > 0); 7 + f the mesh's face f; k_apex the cone's apex (normal +z).
inline constexpr int k_apex = -1;
inline int face_part(int axis, int side) { return 1 + 2 * axis + (side > 0 ? 1 : 0); }

inline ExactAnswer answer(const Sphere&, const ExactRay& r, const Ray& ray) {
  Field field;
  Rational a = 0, b = 0, c = -1;
  for (int i = 0; i < 3; ++i) {
    a += r.v[i] * r.v[i];
    b += r.o[i] * r.v[i];
    c += r.o[i] * r.o[i];
  }
  std::vector<Crossing> crossings;
  for (const Surd& t : quadratic_roots(field, a, b, c)) crossings.push_back({t, 0});
  return nearest(field, crossings, ray);
}

inline ExactAnswer answer(const Plane&, const ExactRay& r, const Ray& ray) {
  std::vector<Crossing> crossings;
  if (const auto t = plane_crossing(r, 2, 0)) crossings.push_back({*t, 0});
  return nearest(Field{}, crossings, ray);
}

inline ExactAnswer answer(const Disk&, const ExactRay& r, const Ray& ray) {
  std::vector<Crossing> crossings;
  if (const auto t = plane_crossing(r, 2, 0); t && in_unit_disk(Field{}, r, *t)) crossings.push_back({*t, 0});
  return nearest(Field{}, crossings, ray);
}

inline ExactAnswer answer(const Box&, const ExactRay& r, const Ray& ray) {
  const Field field;
  std::vector<Crossing> crossings;
  for (int i = 0; i < 3; ++i) {
    for (const int side : {-1, 1}) {
      const auto t = plane_crossing(r, i, side);
      if (t && within_one(field, coordinate(field, r, (i + 1) % 3, *t)) &&
          within_one(field, coordinate(field, r, (i + 2) % 3, *t))) {
        crossings.push_back({*t, face_part(i, side)});
      }
    }
  }
  return nearest(field, crossings, ray);
}

inline void add_caps(const ExactRay& r, std::initializer_list<int> sides, std::vector<Crossing>& out) {
  for (const int side : sides) {
    if (const auto t = plane_crossing(r, 2, side); t && in_unit_disk(Field{}, r, *t)) out.push_back({*t, face_part(2, side)});
  }
}

inline ExactAnswer answer(const Cylinder&, const ExactRay& r, const Ray& ray) {
  Field field;
  std::vector<Crossing> crossings;
  const Rational a = r.v[0] * r.v[0] + r.v[1] * r.v[1];
  if (!a.is_zero()) {
    for (const Surd& t : quadratic_roots(field, a, r.o[0] * r.v[0] + r.o[1] * r.v[1], r.o[0] * r.o[0] + r.o[1] * r.o[1] - 1)) {
      if (within_one(field, coordinate(field, r, 2, t))) crossings.push_back({t, 0});
    }
  }
  add_caps(r, {-1, 1}, crossings);  // rational: comparable in any field
  return nearest(field, crossings, ray);
}

inline ExactAnswer answer(const Cone&, const ExactRay& r, const Ray& ray) {
  Field field;
  std::vector<Crossing> crossings;
  const Rational ow = (1 - r.o[2]) / 2, vw = -r.v[2] / 2;
  const Rational a = r.v[0] * r.v[0] + r.v[1] * r.v[1] - vw * vw;
  const Rational b = r.o[0] * r.v[0] + r.o[1] * r.v[1] - ow * vw;
  const Rational c = r.o[0] * r.o[0] + r.o[1] * r.o[1] - ow * ow;
  for (const Surd& t : quadratic_roots(field, a, b, c)) {
    const Surd z = coordinate(field, r, 2, t);
    if (!within_one(field, z)) continue;
    const bool apex = field.sign(field.sub(z, {1, 0})) == 0 && field.sign(coordinate(field, r, 0, t)) == 0 &&
                      field.sign(coordinate(field, r, 1, t)) == 0;
    crossings.push_back({t, apex ? k_apex : 0});
  }
  add_caps(r, {-1}, crossings);
  return nearest(field, crossings, ray);
}

inline ExactAnswer answer(const Mesh& mesh, const ExactRay& r, const Ray& ray) {
  std::vector<Crossing> crossings;
  const auto& vertices = mesh.vertices();
  for (std::size_t f = 0; f < mesh.faces().size(); ++f) {
    const Mesh::Face& face = mesh.faces()[f];
    Rational p[3][3];
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 3; ++i) p[k][i] = rational(vertices[face[static_cast<std::size_t>(k)]][i]);
    }
    const auto cross = [](const Rational x[3], const Rational y[3], Rational out[3]) {
      out[0] = x[1] * y[2] - x[2] * y[1];
      out[1] = x[2] * y[0] - x[0] * y[2];
      out[2] = x[0] * y[1] - x[1] * y[0];
    };
    Rational e1[3], e2[3], n[3];
    for (int i = 0; i < 3; ++i) {
      e1[i] = p[1][i] - p[0][i];
      e2[i] = p[2][i] - p[0][i];
    }
    cross(e1, e2, n);
    Rational rate = 0, offset = 0;
    for (int i = 0; i < 3; ++i) {
      rate += n[i] * r.v[i];
      offset += n[i] * (p[0][i] - r.o[i]);
    }
    if (rate.is_zero()) continue;
    const Rational t = offset / rate;
    Rational q[3];
    for (int i = 0; i < 3; ++i) q[i] = r.o[i] + t * r.v[i];
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k) {  // q on the inner side of, or on, each edge
      Rational edge[3], to_q[3], c[3];
      for (int i = 0; i < 3; ++i) {
        edge[i] = p[(k + 1) % 3][i] - p[k][i];
        to_q[i] = q[i] - p[k][i];
      }
      cross(edge, to_q, c);
      inside = Rational(c[0] * n[0] + c[1] * n[1] + c[2] * n[2]).sign() >= 0;
    }
    if (inside) crossings.push_back({Surd{t, 0}, 7 + static_cast<int>(f)});
  }
  return nearest(Field{}, crossings, ray);
}

}  // namespace rayform::exact
