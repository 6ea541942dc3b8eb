// Scenes of many transformed objects of mixed primitive types, with a BVH over their bounds.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <tuple>
#include <vector>

#include "rayform/bvh.hpp"
#include "rayform/instance.hpp"
#include "rayform/interval.hpp"
#include "rayform/shapes/box.hpp"
#include "rayform/shapes/cone.hpp"
#include "rayform/shapes/cylinder.hpp"
#include "rayform/shapes/disk.hpp"
#include "rayform/shapes/mesh.hpp"
#include "rayform/shapes/plane.hpp"
#include "rayform/shapes/sphere.hpp"

namespace rayform {

namespace detail {

/// The world box of an object whose object-space extent is the box c ± h (h ≥ 0): per world
/// axis i, centre (A·c + t)_i and half-width (|A|·h)_i. Every rounding is covered by moving
/// each end outward: the centre and the half-width are each computed with at most three
/// roundings (relative error below 4u), so a relative 2^-50 plus the outward step of
/// Interval's rounding (≥ 2 ulps) contains the exact box.
inline Bounds image_of_box(const Transform& m, const Eigen::Vector3d& c, const Eigen::Vector3d& h) {
  const Eigen::Matrix4d& f = m.world_from_object();
  Bounds b;
  for (int i = 0; i < 3; ++i) {
    double centre = f(i, 3), half = 0;
    for (int j = 0; j < 3; ++j) {
      centre += f(i, j) * c[j];
      half += std::abs(f(i, j)) * h[j];
    }
    const double pad = (std::abs(centre) + half) * 0x1p-50;
    b.lo[i] = down(centre - half - pad);
    b.hi[i] = up(centre + half + pad);
  }
  return b;
}

}  // namespace detail

/// World bounds that provably contain the instance. The ellipsoid M·(unit sphere) has the
/// exact extent c_i ± |row_i(A)| (the support function of an ellipsoid); the other bounded
/// primitives lie in the cube [-1, 1]³ (the disk in its z = 0 face), whose image has extent
/// c_i ± Σ_j |A_ij|; a mesh's is the image of its vertices' box. Rounding is covered by
/// outward padding (image_of_box). The plane is unbounded: infinite bounds.
inline Bounds world_bounds(const Instance<Sphere>& s) {
  const Eigen::Matrix4d& f = s.world_from_object.world_from_object();
  Bounds b;
  for (int i = 0; i < 3; ++i) {
    // |row_i| with sqrt and three products and sums: relative error below 3u, padded 2^-50.
    const double half = std::sqrt(f(i, 0) * f(i, 0) + f(i, 1) * f(i, 1) + f(i, 2) * f(i, 2));
    const double pad = (std::abs(f(i, 3)) + half) * 0x1p-50;
    b.lo[i] = detail::down(f(i, 3) - half - pad);
    b.hi[i] = detail::up(f(i, 3) + half + pad);
  }
  return b;
}
template <class Shape>
Bounds world_bounds(const Instance<Shape>& s) {
  return detail::image_of_box(s.world_from_object, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
}
inline Bounds world_bounds(const Instance<Mesh>& s) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Vector3d& v : s.shape.vertices()) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  // The object box's centre and half-width, rounded outward so that c ± h still holds it.
  Eigen::Vector3d c, h;
  for (int i = 0; i < 3; ++i) {
    c[i] = 0.5 * lo[i] + 0.5 * hi[i];
    h[i] = detail::up(std::max(detail::up(hi[i] - c[i]), detail::up(c[i] - lo[i])));
  }
  return detail::image_of_box(s.world_from_object, c, h);
}
inline Bounds world_bounds(const Instance<Plane>&) {
  Bounds b;
  b.lo.setConstant(-std::numeric_limits<double>::infinity());
  b.hi.setConstant(std::numeric_limits<double>::infinity());
  return b;
}

/// Which object of a scene: its primitive type (the index in Scene::Types) and its index
/// among the objects of that type, in the order they were added.
struct ObjectId {
  std::uint32_t type = 0, index = 0;
  friend bool operator==(ObjectId a, ObjectId b) { return a.type == b.type && a.index == b.index; }
};

/// The closest hit in a scene and the object it is on.
struct SceneHit {
  Hit hit;
  ObjectId object;
};

/// Many transformed objects of mixed primitive types. Objects are stored per type, so a test
/// is a direct call of that type's kernel (a switch on the type, no virtual call); `build`
/// makes a wide BVH over their world bounds (detail::WideBvh: eight children a node with
/// AVX-512, four otherwise). Planes, being unbounded,
/// stay outside it and are tested on every ray, as are objects whose bounds reach beyond the
/// traversal's range (k_traversal_limit); a ray outside that range is tested against every
/// object.
///
/// Queries equal brute force over the objects: the closest hit is the nearest of the objects'
/// own fast-kernel hits over the ray's whole (t_min, t_max) (among exactly equal t, the object
/// added first of its type, types in Types order), and `occluded` is whether any object is
/// hit. The BVH culls only boxes the exact ray misses, so one caveat remains: a fast-kernel hit
/// that rounding puts outside its object's exact box (within the kernel's own error of a box
/// face, as near tangency) can be culled where brute force would report it.
class Scene {
 public:
  using Types = std::tuple<Sphere, Plane, Disk, Box, Cylinder, Cone, Mesh>;

 private:
  /// f(the instance `id` names), called with that instance's own type (defined before the
  /// members that call it: its return type is deduced).
  template <std::size_t I = 0, class F>
  RAYFORM_INLINE auto visit(ObjectId id, F&& f) const {
    if constexpr (I + 1 == std::tuple_size_v<Types>) {
      return f(std::get<I>(objects_)[id.index]);
    } else {
      if (id.type == I) return f(std::get<I>(objects_)[id.index]);
      return visit<I + 1>(id, std::forward<F>(f));
    }
  }

 public:

  template <class Shape>
  ObjectId add(const Instance<Shape>& instance) {
    auto& list = std::get<std::vector<Instance<Shape>>>(objects_);
    list.push_back(instance);
    built_ = false;
    return {type_index<Shape>(), static_cast<std::uint32_t>(list.size() - 1)};
  }

  template <class Shape>
  const std::vector<Instance<Shape>>& objects() const {
    return std::get<std::vector<Instance<Shape>>>(objects_);
  }

  /// Builds the BVH; queries call it when objects were added since.
  void build() {
    std::vector<detail::BoxRef> refs;
    std::vector<ObjectId> bounded;
    unbounded_.clear();
    for_each_type([&](const auto& list, std::uint32_t type) {
      for (std::uint32_t i = 0; i < list.size(); ++i) {
        const Bounds b = world_bounds(list[i]);
        const bool in_range = (b.lo.array().abs() <= k_traversal_limit).all() &&
                              (b.hi.array().abs() <= k_traversal_limit).all();
        if (in_range) {
          refs.push_back({b, static_cast<std::uint32_t>(bounded.size())});
          bounded.push_back({type, i});
        } else {
          unbounded_.push_back({type, i});
        }
      }
    });
    bvh_.build(refs);
    records_.clear();
    for (const std::uint32_t item : bvh_.items()) {
      const ObjectId id = bounded[item];
      visit(id, [&](const auto& instance) {
        const Transform& m = instance.world_from_object;
        records_.push_back({m.object_from_world().template topRows<3>(), m.kind(), id});
      });
    }
    built_ = true;
  }

  /// The closest hit of `ray` in (t_min, t_max) over every object, or nothing.
  std::optional<SceneHit> intersect(const Ray& ray) {
    if (!built_) build();
    return intersect_built(ray);
  }

  /// Whether any object is hit in (t_min, t_max); stops at the first.
  bool occluded(const Ray& ray) {
    if (!built_) build();
    return occluded_built(ray);
  }

  /// The same queries on a built scene, callable from many threads at once.
  std::optional<SceneHit> intersect_built(const Ray& ray) const {
    // Each object's t is over the whole (t_min, t_max), as brute force has it; only the
    // traversal's copy of the ray shrinks, to cull boxes entered beyond the nearest hit.
    Ray culling = ray;
    std::optional<double> best_t;
    ObjectId best;
    const auto consider = [&](ObjectId id, std::optional<double> t) RAYFORM_INLINE_LAMBDA {
      if (t && (!best_t || *t < *best_t || (*t == *best_t && before(id, best)))) {
        best_t = t;
        best = id;
        culling.t_max = *t;  // a box entered exactly at t may still hold a tie
      }
      return false;
    };
    for (const ObjectId id : unbounded_) {
      consider(id, visit(id, [&](const auto& instance) { return detail::nearest_t(instance.shape,
          instance.world_from_object.kind(), instance.world_from_object.object_from_world(), ray); }));
    }
    each_candidate(culling, [&](const Record& record) RAYFORM_INLINE_LAMBDA {
      return consider(record.id, nearest_t_of(record, ray));
    });
    if (!best_t) return std::nullopt;
    // The full hit of the one object found: the same computation, so the same t. (Were the
    // headers built with FP contraction on, against the kernel's flags, the two could round
    // differently; brute force then still gives a consistent answer.)
    if (const std::optional<Hit> h = intersect_object(best, ray)) return SceneHit{*h, best};
    return intersect_brute_force(ray);
  }

  bool occluded_built(const Ray& ray) const {
    for (const ObjectId id : unbounded_) {
      if (occluded_object(id, ray)) return true;
    }
    bool found = false;
    each_candidate(ray, [&](const Record& record) RAYFORM_INLINE_LAMBDA { return found = occluded_record(record, ray); });
    return found;
  }

  /// Brute force over every object, without the BVH: what the queries must equal.
  std::optional<SceneHit> intersect_brute_force(const Ray& ray) const {
    std::optional<SceneHit> best;
    for_each_type([&](const auto& list, std::uint32_t type) {
      for (std::uint32_t i = 0; i < list.size(); ++i) {
        const std::optional<Hit> h = rayform::intersect(list[i], ray);
        if (h && (!best || h->t < best->hit.t)) best = SceneHit{*h, {type, i}};
      }
    });
    return best;
  }

  std::size_t size() const {
    std::size_t n = 0;
    for_each_type([&](const auto& list, std::uint32_t) { n += list.size(); });
    return n;
  }

  /// The objects kept out of the BVH and tested on every ray (planes, and objects whose
  /// bounds reach beyond the traversal's range).
  const std::vector<ObjectId>& unbounded() const { return unbounded_; }

 private:
  template <class Shape, std::size_t I = 0>
  static constexpr std::uint32_t type_index() {
    if constexpr (std::is_same_v<std::tuple_element_t<I, Types>, Shape>) {
      return I;
    } else {
      return type_index<Shape, I + 1>();
    }
  }

  template <class F>
  void for_each_type(F&& f) const {
    std::apply([&](const auto&... lists) {
      std::uint32_t type = 0;
      (f(lists, type++), ...);
    }, objects_);
  }

  static bool before(ObjectId a, ObjectId b) { return a.type != b.type ? a.type < b.type : a.index < b.index; }

  std::optional<Hit> intersect_object(ObjectId id, const Ray& ray) const {
    return visit(id, [&](const auto& instance) { return rayform::intersect(instance, ray); });
  }
  bool occluded_object(ObjectId id, const Ray& ray) const {
    return visit(id, [&](const auto& instance) { return rayform::occluded(instance, ray); });
  }

  /// A BVH item: its object's inverse transform copied beside its id, in leaf order, so that a
  /// leaf's tests read one compact run of memory (an instance's Transform holds both matrices;
  /// a test needs only three rows of the inverse). The shape itself comes from the per-type
  /// list (only a mesh has data).
  struct Record {
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor> inverse;
    TransformKind kind;
    ObjectId id;
  };

  RAYFORM_INLINE std::optional<double> nearest_t_of(const Record& record, const Ray& ray) const {
    return visit(record.id, [&](const auto& instance) RAYFORM_INLINE_LAMBDA {
      return detail::nearest_t(instance.shape, record.kind, record.inverse, ray);
    });
  }
  RAYFORM_INLINE bool occluded_record(const Record& record, const Ray& ray) const {
    return visit(record.id, [&](const auto& instance) RAYFORM_INLINE_LAMBDA {
      return instance.shape.occluded(to_object_space(record.kind, record.inverse, ray));
    });
  }

  /// Calls at_object(record) for the bounded objects whose boxes `ray` may meet, nearer boxes first
  /// (every bounded object for a ray outside the traversal's range); at_object returns true
  /// to stop. `ray.t_max` may shrink during the walk.
  template <class F>
  void each_candidate(const Ray& ray, F&& at_object) const {
    const auto at_item = [&](std::uint32_t position) RAYFORM_INLINE_LAMBDA { return at_object(records_[position]); };
    detail::SlabRay slab;
    if (detail::slab_ray(ray, bvh_.extent(), slab)) {
      bvh_.traverse(ray, slab, at_item);
    } else {
      bvh_.each(at_item);
    }
  }

  std::tuple<std::vector<Instance<Sphere>>, std::vector<Instance<Plane>>, std::vector<Instance<Disk>>,
             std::vector<Instance<Box>>, std::vector<Instance<Cylinder>>, std::vector<Instance<Cone>>,
             std::vector<Instance<Mesh>>>
      objects_;
  std::vector<Record> records_;  ///< the BVH's objects, in its leaf order
  std::vector<ObjectId> unbounded_;
  detail::WideBvh bvh_;
  bool built_ = true;
};

}  // namespace rayform
