// Property suites over every primitive: t invariance, unit and perpendicular normals, exact
// scaling, occluded = intersect, on aimed, missing, inside, boundary, grazing and far rays.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <rapidcheck/catch.h>

#include "generators.hpp"
#include "rayform_testing/error_bounds.hpp"

using namespace rayform;
using namespace rayform::properties;

namespace {

/// The kernel's world hit and its object-space hit (for the object normal) on a case.
struct ShapeHit {
  Hit world;
  ObjectHit<double> object;
};

std::optional<ShapeHit> shape_hit(const ShapeCase& c) {
  return std::visit(
      [&](const auto& shape) -> std::optional<ShapeHit> {
        const auto world = intersect(Instance{shape, c.built.transform}, c.ray);
        const auto object = shape.intersect(to_object_space(c.built.transform, c.ray));
        RC_ASSERT(world.has_value() == object.has_value());
        if (!world) return std::nullopt;
        RC_ASSERT(world->t == object->t);
        return ShapeHit{*world, *object};
      },
      c.shape);
}

void tag(const ShapeCase& c) {
  RC_TAG(c.shape_name, to_string(c.kind));
  RC_LOG() << c.shape_name << " " << to_string(c.kind) << "\nM =\n" << c.built.transform.world_from_object()
           << "\nray " << c.ray.origin.transpose() << " + t·" << c.ray.direction.transpose() << "\n";
}

}  // namespace

TEST_CASE("Shape properties, t is the same in world and object space", "[properties]") {
  rc::prop("o + t·v equals M·(o' + t·v') at the kernel's t, for every primitive", [] {
    const ShapeCase c = *shape_case(seed_order_transform());
    tag(c);
    const auto hit = shape_hit(c);
    if (!hit) return;
    const Ray object_ray = to_object_space(c.built.transform, c.ray);
    const Eigen::Vector3d p = at(object_ray, hit->world.t);
    const Eigen::Matrix4d& f = c.built.transform.world_from_object();
    const Eigen::Vector3d mapped = f.topLeftCorner<3, 3>() * p + f.topRightCorner<3, 1>();
    RC_ASSERT((mapped - hit->world.point).norm() <=
              testing::world_gap(c.built.transform, c.ray.origin, c.ray.direction, hit->world.t, p, hit->world.point));
  });
}

TEST_CASE("Shape properties, world normals are unit and perpendicular to M·(object tangents)",
          "[properties]") {
  rc::prop("every primitive, every ray kind", [] {
    const ShapeCase c = *shape_case(arbitrary_order_transform());
    tag(c);
    const auto hit = shape_hit(c);
    if (!hit) return;
    // n/|n|: |n| within gamma(3), the division u, measuring |n̂| here gamma(3).
    RC_ASSERT(std::abs(hit->world.normal.norm() - 1) <= gamma(7));
    // The world normal is normalise(X_kᵀ·n') for the kernel's inverse X_k (or A·n' when the
    // kind says A = s·Q); the exact normal is A⁻ᵀ·n' for the same object normal n'. The
    // direction of B·w moves by at most κ₂(B) ≤ 3κ∞ times the relative change of B: X_k
    // against A⁻¹ (inverse_relative_error), or A·(AᵀA)⁻¹·s² against A (its departure from
    // orthogonality ‖AᵀA/s² − I‖∞); gamma(6) for the product and the normalisation. A
    // world tangent A·τ rounds by gamma(8) in direction. Doubled for second order.
    const Transform& m = c.built.transform;
    const Eigen::Matrix3d a = m.world_from_object().topLeftCorner<3, 3>();
    double change = testing::inverse_relative_error(m);
    if (m.kind() == TransformKind::rigid || m.kind() == TransformKind::similarity) {
      const Eigen::Matrix3d ata = a.transpose() * a;
      change += testing::infinity_norm(Eigen::Matrix3d(ata / ata(0, 0) - Eigen::Matrix3d::Identity())) + gamma(4);
    }
    const double bound = 2 * (3 * testing::condition_number(m) * (change + gamma(6))) + gamma(8);
    const Eigen::Vector3d n = hit->object.normal.normalized();
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    for (const Eigen::Vector3d& tangent : {Eigen::Vector3d(a * t1), Eigen::Vector3d(a * t2)}) {
      RC_ASSERT(std::abs(hit->world.normal.dot(tangent.normalized())) <= bound);
    }
  });
}

TEST_CASE("Shape properties, scaling the direction by 2^k divides t by 2^k exactly", "[properties]") {
  rc::prop("every primitive: every intermediate scales by a power of two", [] {
    const ShapeCase c = *shape_case(seed_order_transform());
    tag(c);
    const auto hit = shape_hit(c);
    if (!hit) return;
    const int k = *rc::gen::inRange(-20, 21);
    ShapeCase scaled = c;
    scaled.ray.direction = std::ldexp(1.0, k) * c.ray.direction;
    const auto scaled_hit = shape_hit(scaled);
    // v' = A⁻¹v, the quadrics' a, b, D, q, the slab and cap crossings, the mesh's shear S_z and
    // depths: each scales by a power of two, exactly, while nothing under- or overflows (the
    // generators keep |v'| within about 10^±20 and every square far inside double's range).
    RC_ASSERT(scaled_hit.has_value());
    RC_ASSERT(scaled_hit->world.t == std::ldexp(hit->world.t, -k));
  });
}

TEST_CASE("Shape properties, occluded agrees with intersect", "[properties]") {
  rc::prop("every primitive, every ray kind, cut by t_min and t_max", [] {
    ShapeCase c = *shape_case(arbitrary_order_transform());
    c.ray.t_min = *rc::gen::element(0.0, 0.5, 2.0);
    c.ray.t_max = *rc::gen::element(INFINITY, 1.0, 3.0);
    tag(c);
    std::visit(
        [&](const auto& shape) {
          const Instance instance{shape, c.built.transform};
          RC_ASSERT(occluded(instance, c.ray) == intersect(instance, c.ray).has_value());
        },
        c.shape);
  });
}

TEST_CASE("Shape properties, zero and −0 direction components under axis-aligned transforms",
          "[properties]") {
  rc::prop("no NaN: a hit has finite t, point and normal, and occluded agrees", [] {
    // Quarter turns, power-of-two scales and dyadic translations keep zeros zero in object
    // space, so the slab and cap code meets exact ±0 components and origins on slab planes.
    const int rx = *rc::gen::inRange(0, 4), rz = *rc::gen::inRange(0, 4);
    const Eigen::Vector3d scale(std::ldexp(1.0, *rc::gen::inRange(-3, 4)), std::ldexp(1.0, *rc::gen::inRange(-3, 4)),
                                std::ldexp(1.0, *rc::gen::inRange(-3, 4)));
    const Transform m = Transform::translate({*rc::gen::inRange(-4, 5) * 0.5, 0, 0.25}) *
                        Transform::rotate_z_degrees(90.0 * rz) * Transform::rotate_x_degrees(90.0 * rx) *
                        Transform::scale(scale);
    const double choices[] = {0.0, -0.0, 1.0, -1.0, 0.5};
    Eigen::Vector3d origin, direction;
    for (int i = 0; i < 3; ++i) {
      origin[i] = *rc::gen::element(-4.0, -1.0, 0.0, 0.25, 1.0, 2.0) * 2;
      direction[i] = choices[*rc::gen::inRange(0, 5)];
    }
    if (direction.isZero(0.0)) direction.x() = -1;
    const std::string name = *rc::gen::elementOf(cases::shape_names());
    RC_TAG(name);
    std::visit(
        [&](const auto& shape) {
          const Instance instance{shape, m};
          const Ray ray{origin, direction};
          const auto hit = intersect(instance, ray);
          RC_ASSERT(occluded(instance, ray) == hit.has_value());
          if (!hit) return;
          RC_ASSERT(std::isfinite(hit->t));
          RC_ASSERT(hit->point.allFinite());
          RC_ASSERT(hit->normal.allFinite());
          RC_ASSERT(hit->t > 0);
        },
        make_shape(name));
  });
}
