// Intersects one ray with a few transformed primitives in every mode, and prints the hits:
// what a program linking the installed rayform looks like.
#include <cstdio>
#include <optional>

#include "rayform/certified.hpp"
#include "rayform/rayform.hpp"
#include "rayform/reference/reference.hpp"

using namespace rayform;

namespace {

void print(const char* what, const std::optional<Hit>& hit) {
  if (!hit) {
    std::printf("  %-9s miss\n", what);
    return;
  }
  std::printf("  %-9s t = %.17g  point = (%.6g, %.6g, %.6g)  normal = (%.6g, %.6g, %.6g)\n", what, hit->t,
              hit->point.x(), hit->point.y(), hit->point.z(), hit->normal.x(), hit->normal.y(), hit->normal.z());
}

template <class Shape>
void show(const char* name, const Shape& shape, const Transform& placement, const Ray& ray) {
  std::printf("%s\n", name);
  const Instance<Shape> instance{shape, placement};
  print("fast", intersect(instance, ray));
  std::printf("  %-9s %s\n", "occluded", occluded(instance, ray) ? "yes" : "no");
  print("accurate", intersect_accurate(instance, ray));
  const CertifiedAnswer certified = intersect_certified(certify(instance), ray);
  print("certified", certified.hit);
  if (certified.hit) std::printf("  %-9s t in [%.17g, %.17g]\n", "", certified.t_lo, certified.t_hi);
  const reference::Answer exact = reference::intersect(shape, placement, ray);
  print("exact", exact.hit ? std::optional<Hit>(exact.hit->rounded) : std::nullopt);
}

}  // namespace

int main() {
  std::printf("rayform %s\n", rayform::version);
  // M = Tr·Rz·Ry·Rx·Sc, as the architecture composes it.
  const Transform ellipsoid = Transform::translate({0, 0, -5}) * Transform::rotate_z_degrees(30) *
                              Transform::rotate_y_degrees(10) * Transform::rotate_x_degrees(0) *
                              Transform::scale({2, 1, 0.5});
  const Transform box = Transform::translate({0.5, 0, -8}) * Transform::rotate_x_degrees(45);
  const Transform cylinder = Transform::translate({0, 0, -12}) * Transform::scale({3, 3, 1});
  const Ray ray{{0, 0, 0}, {0.05, 0.02, -1}};
  show("ellipsoid (sphere scaled 2, 1, 0.5)", Sphere{}, ellipsoid, ray);
  show("box rotated 45 degrees", Box{}, box, ray);
  show("cylinder of radius 3", Cylinder{}, cylinder, ray);
  return 0;
}
