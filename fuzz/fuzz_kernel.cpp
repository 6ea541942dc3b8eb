// libFuzzer target: the kernel on arbitrary bit patterns in the matrix and the ray, every
// primitive and mode. Invariants on every ray ray_error accepts and every matrix from_matrix
// accepts: no crash; for the fast and accurate modes inside their range (range_error), a hit's
// t is finite and inside (t_min, t_max), its normal unit, and occluded agrees with intersect;
// the certified mode, on every such input, returns t with t_lo ≤ t ≤ t_hi inside (t_min, t_max),
// and when its filter decided, the rationals' decision with their exact t inside the enclosure,
// and for a hit exactly the fast kernel's t (for the cylinder and the cone, unless that t is
// outside the enclosure).
#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>

#include "kernel_invariants.hpp"
#include "suites.hpp"

using namespace rayform;
using fuzzing::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider input(data, size);
  const auto number = [&] { return fuzzing::take<double>(input); };
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) matrix(i, j) = number();
  }
  Ray ray;
  for (int i = 0; i < 3; ++i) ray.origin[i] = number();
  for (int i = 0; i < 3; ++i) ray.direction[i] = number();
  if (input.ConsumeBool()) ray.t_min = number();
  if (input.ConsumeBool()) ray.t_max = number();
  if (ray_error(ray)) return 0;
  Transform m;
  try {
    m = Transform::from_matrix(matrix);
  } catch (const InvalidTransform&) {
    return 0;
  }
  static const Mesh mesh = cases::octahedron();  // the suites' closed 8-face mesh
  check(Sphere{}, m, ray);
  check(Plane{}, m, ray);
  check(Disk{}, m, ray);
  check(Box{}, m, ray);
  check(Cylinder{}, m, ray);
  check(Cone{}, m, ray);
  check(mesh, m, ray);
  return 0;
}
