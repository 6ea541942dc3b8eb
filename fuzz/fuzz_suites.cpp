// libFuzzer target: the suites' own cases (tools/suites.hpp: benign, grazing, far, scale, flat,
// surface, axis, extreme), each moved by a few steps of whole ulps in its ray or its matrix.
// fuzz_kernel's arbitrary bit patterns seldom land near a surface; these cases start there
// (tangent lines moved off by 10^-k, rays from a rounded surface point, objects near 10^±150),
// and moving a coordinate by ulps flips the exact answer across a tangency or an edge, where
// the certified filters must decline rather than decide. The invariants are fuzz_kernel's
// (kernel_invariants.hpp), on every case ray_error and from_matrix accept. On a case of the six
// families docs/accuracy.md calls well-conditioned (benign, far, scale, flat, axis, extreme:
// hit or miss by a margin of 0.1 in object space by construction) left as generated, also the
// accurate mode's promise: the exact hit or miss, and t faithful (inside the rationals' bracket
// of the exact t between adjacent doubles).
//
// Input, read from the front: family (1 byte, mod 8), shape (1 byte, mod 7), case index (1
// byte, mod 6: the families alternate hit and miss, t_min = 0 and t_min > 0, and the flat axis,
// by index), seed (8 bytes, little-endian), then up to 8 steps, each a field (1 byte, mod 20:
// the matrix's 12 entries row by row, origin x y z, direction x y z, t_min, t_max) and a signed
// number of ulps (4 bytes). The case's transform keeps its closed-form inverse unless a step
// moves a matrix entry; then the moved matrix goes through Transform::from_matrix.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <type_traits>
#include <variant>

#include "kernel_invariants.hpp"
#include "suites.hpp"

using namespace rayform;

namespace {

/// x moved by `steps` doubles (the ordering of the doubles as integers, through ±0 as one),
/// or x itself where that would leave the finite doubles.
double moved_by_ulps(double x, std::int32_t steps) {
  if (!std::isfinite(x)) return x;
  std::int64_t bits = 0;
  std::memcpy(&bits, &x, sizeof bits);
  // Sign-magnitude to a monotone integer: negative doubles below zero, −0 onto +0.
  const std::int64_t ordered = bits < 0 ? -(bits & std::numeric_limits<std::int64_t>::max()) : bits;
  constexpr std::int64_t largest = 0x7FEFFFFFFFFFFFFF;  // the largest finite double's bits
  const std::int64_t target = ordered + steps;
  if (target > largest || target < -largest) return x;
  const std::int64_t out_bits = target < 0 ? ((-target) | std::numeric_limits<std::int64_t>::min()) : target;
  double out = 0;
  std::memcpy(&out, &out_bits, sizeof out);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider input(data, size);
  const auto families = cases::suite_names();
  const auto& shapes = cases::shape_names();
  const std::string& family = families[fuzzing::take<std::uint8_t>(input) % families.size()];
  const std::string& shape = shapes[fuzzing::take<std::uint8_t>(input) % shapes.size()];
  const std::size_t index = fuzzing::take<std::uint8_t>(input) % 6;
  const auto seed = fuzzing::take<std::uint64_t>(input);
  const cases::Case c = cases::suite_cases(family, shape, index + 1, seed).back();

  Eigen::Matrix4d matrix = c.transform.world_from_object();
  Ray ray = c.ray;
  bool matrix_moved = false, moved = false;
  for (int step = 0; step < 8 && input.remaining_bytes() > 0; ++step) {
    moved = true;
    const int field = fuzzing::take<std::uint8_t>(input) % 20;
    const auto ulps = fuzzing::take<std::int32_t>(input);
    if (field < 12) {
      double& entry = matrix(field / 4, field % 4);
      entry = moved_by_ulps(entry, ulps);
      matrix_moved = true;
    } else if (field < 15) {
      ray.origin[field - 12] = moved_by_ulps(ray.origin[field - 12], ulps);
    } else if (field < 18) {
      ray.direction[field - 15] = moved_by_ulps(ray.direction[field - 15], ulps);
    } else if (field == 18) {
      ray.t_min = moved_by_ulps(ray.t_min, ulps);
    } else {
      ray.t_max = moved_by_ulps(ray.t_max, ulps);
    }
  }
  if (ray_error(ray)) return 0;
  Transform m = c.transform;
  if (matrix_moved) {
    try {
      m = Transform::from_matrix(matrix);
    } catch (const InvalidTransform&) {
      return 0;
    }
  }
  const bool well_conditioned = family != "grazing" && family != "surface";
  std::visit(
      [&](const auto& s) {
        fuzzing::check(s, m, ray);
        if (!well_conditioned || moved || range_error(m, ray)) return;
        using Shape = std::decay_t<decltype(s)>;
        const Instance<Shape> instance{s, m};
        const CertifiedAnswer exact = detail::certified_by_exact(instance, ray);
        const std::optional<Hit> accurate = intersect_accurate(instance, ray);
        if (accurate.has_value() != exact.hit.has_value()) {
          fuzzing::fail(Shape::name, "accurate decided otherwise than the rationals on a well-conditioned case", ray);
        }
        if (accurate && !(exact.t_lo <= accurate->t && accurate->t <= exact.t_hi)) {
          std::fprintf(stderr, "%s: accurate t %.17g, exact in [%.17g, %.17g]\n", Shape::name, accurate->t, exact.t_lo,
                       exact.t_hi);
          fuzzing::fail(Shape::name, "accurate t is not faithful on a well-conditioned case", ray);
        }
      },
      c.shape);
  return 0;
}
