// The worked example of ../shared/ARCHITECTURE.md, computed by the kernel and printed step by step.
#include "example.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <ostream>

#include <Eigen/Geometry>

#include "rayform/baselines.hpp"
#include "rayform/rayform.hpp"

namespace rayform::tools {
namespace {

std::string vec(const Eigen::Vector3d& v) {
  return fmt::format("({:.9g}, {:.9g}, {:.9g})", v.x(), v.y(), v.z());
}

void print_matrix(std::ostream& out, const char* title, const Eigen::Matrix4d& m) {
  fmt::print(out, "{}\n", title);
  for (int i = 0; i < 4; ++i) {
    fmt::print(out, "  [{:>13.9g} {:>13.9g} {:>13.9g} {:>13.9g}]\n", m(i, 0), m(i, 1), m(i, 2),
               m(i, 3));
  }
}

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a×b| and a·b keeps its accuracy for small angles, where acos does not.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / 3.14159265358979323846;
}

}  // namespace

void print_worked_example(std::ostream& out) {
  const Transform m = Transform::translate({-3, 1, 0}) * Transform::rotate_z_degrees(45) *
                      Transform::scale({3, 2, 1});
  const Ray ray{{3, 4, 0}, {-2, -1, 0}};
  const Instance<Sphere> sphere{Sphere{}, m};

  fmt::print(out, "Worked example: unit sphere placed by M = Tr(-3,1,0)·Rz(45°)·Sc(3,2,1)\n");
  fmt::print(out, "world ray: o = {}, v = {}\n\n", vec(ray.origin), vec(ray.direction));
  print_matrix(out, "M (object to world):", m.world_from_object());
  print_matrix(out, "M⁻¹ = Sc⁻¹·Rz⁻¹·Tr⁻¹ (closed forms, no inversion):", m.object_from_world());
  print_matrix(out, "M·M⁻¹:", m.world_from_object() * m.object_from_world());

  const Ray object_ray = to_object_space(m, ray);
  fmt::print(out, "\nobject-space ray (direction not normalised): o' = {}, v' = {}\n",
             vec(object_ray.origin), vec(object_ray.direction));

  const auto hit = intersect(sphere, ray);
  if (!hit) {
    fmt::print(out, "no hit: the kernel disagrees with the worked example\n");
    return;
  }
  const Eigen::Vector3d world_from_object_point =
      m.world_from_object().topLeftCorner<3, 3>() * hit->object_point +
      m.world_from_object().topRightCorner<3, 1>();
  const double t_world = (world_from_object_point - ray.origin).dot(ray.direction) /
                         ray.direction.squaredNorm();
  fmt::print(out, "t in object space (nearest root of |o' + t·v'| = 1): {:.16g}\n", hit->t);
  fmt::print(out, "t in world space ((M·p' − o)·v / v·v):              {:.16g}\n\n", t_world);
  fmt::print(out, "world point o + t·v:          {}\n", vec(hit->point));
  fmt::print(out, "world point M·(o' + t·v'):    {}\n", vec(world_from_object_point));
  fmt::print(out, "object point p' = o' + t·v':  {}   (2/√5, −1/√5, 0) = {}\n",
             vec(hit->object_point), vec({2 / std::sqrt(5.0), -1 / std::sqrt(5.0), 0}));
  fmt::print(out, "object normal (unit sphere: p'): {}\n\n", vec(hit->object_point));

  const auto seed = baseline::intersect_seed(sphere, ray);
  fmt::print(out, "world normal by the inverse transpose (M⁻¹)ᵀ·n: {}   (7,1,0)/√50 = {}\n",
             vec(hit->normal), vec(Eigen::Vector3d(7, 1, 0) / std::sqrt(50.0)));
  fmt::print(out, "world normal by M (seed baseline, wrong):        {}\n", vec(seed->normal));
  fmt::print(out, "angle between them: {:.2f}°\n", degrees_between(hit->normal, seed->normal));
}

}  // namespace rayform::tools
