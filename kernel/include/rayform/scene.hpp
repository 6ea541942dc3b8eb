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

/// An axis-aligned box [lo, hi] in world space.
struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  void grow(const Bounds& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  Eigen::Vector3d centre() const { return 0.5 * lo + 0.5 * hi; }
  /// Half the surface area (the SAH only compares them).
  double half_area() const {
    const Eigen::Vector3d e = (hi - lo).cwiseMax(0.0);
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  }
};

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
/// makes a BVH over their world bounds (binned surface-area heuristic, Wald 2007, 16 bins,
/// at most 4 objects a leaf); planes, being unbounded, stay outside it and are tested on every
/// ray. Queries equal brute force over the objects: the closest hit is the nearest of the
/// objects' own fast-kernel hits (among exactly equal t, the object added first of its type,
/// types in Types order), and `occluded` is whether any object is hit.
class Scene {
 public:
  using Types = std::tuple<Sphere, Plane, Disk, Box, Cylinder, Cone, Mesh>;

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
    refs_.clear();
    unbounded_.clear();
    for_each_type([&](const auto& list, std::uint32_t type) {
      for (std::uint32_t i = 0; i < list.size(); ++i) {
        const Bounds b = world_bounds(list[i]);
        if (b.lo.allFinite() && b.hi.allFinite()) {
          refs_.push_back({b, {type, i}});
        } else {
          unbounded_.push_back({type, i});
        }
      }
    });
    nodes_.clear();
    order_.clear();
    if (!refs_.empty()) {
      nodes_.reserve(2 * refs_.size());
      nodes_.push_back({});
      split(0, 0, static_cast<std::uint32_t>(refs_.size()));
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
    std::optional<SceneHit> best;
    Ray r = ray;
    const auto consider = [&](ObjectId id) {
      const std::optional<Hit> h = intersect_object(id, r);
      // Strictly nearer, or as near and first in brute-force order: the answer does not
      // depend on the BVH's visiting order.
      if (h && (!best || h->t < best->hit.t || (h->t == best->hit.t && before(id, best->object)))) {
        best = SceneHit{*h, id};
        r.t_max = std::nextafter(h->t, std::numeric_limits<double>::infinity());  // keep ties
      }
    };
    for (const ObjectId id : unbounded_) consider(id);
    traverse(r, [&](ObjectId id) {
      consider(id);
      return false;
    });
    return best;
  }

  bool occluded_built(const Ray& ray) const {
    for (const ObjectId id : unbounded_) {
      if (occluded_object(id, ray)) return true;
    }
    bool found = false;
    traverse(ray, [&](ObjectId id) { return found = occluded_object(id, ray); });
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

 private:
  struct Ref {
    Bounds bounds;
    ObjectId id;
  };
  struct Node {
    Bounds bounds;
    std::uint32_t first = 0;  ///< a leaf's first entry in order_, or an inner node's left child
    std::uint32_t count = 0;  ///< objects in a leaf; 0 for an inner node (right child = left + 1)
  };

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

  template <std::size_t I = 0, class F>
  auto visit(ObjectId id, F&& f) const {
    if constexpr (I + 1 == std::tuple_size_v<Types>) {
      return f(std::get<I>(objects_)[id.index]);
    } else {
      if (id.type == I) return f(std::get<I>(objects_)[id.index]);
      return visit<I + 1>(id, std::forward<F>(f));
    }
  }
  std::optional<Hit> intersect_object(ObjectId id, const Ray& ray) const {
    return visit(id, [&](const auto& instance) { return rayform::intersect(instance, ray); });
  }
  bool occluded_object(ObjectId id, const Ray& ray) const {
    return visit(id, [&](const auto& instance) { return rayform::occluded(instance, ray); });
  }

  /// Binned SAH split of refs_[begin, end) into node `index`.
  void split(std::uint32_t index, std::uint32_t begin, std::uint32_t end) {
    Bounds bounds, centres;
    for (std::uint32_t i = begin; i < end; ++i) {
      bounds.grow(refs_[i].bounds);
      const Eigen::Vector3d c = refs_[i].bounds.centre();
      centres.grow({c, c});
    }
    nodes_[index].bounds = bounds;
    const std::uint32_t count = end - begin;
    const auto make_leaf = [&] {
      nodes_[index].first = static_cast<std::uint32_t>(order_.size());
      nodes_[index].count = count;
      for (std::uint32_t i = begin; i < end; ++i) order_.push_back(refs_[i].id);
    };
    if (count <= k_leaf_size) return make_leaf();
    constexpr int bins = 16;
    int best_axis = -1;
    int best_bin = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = centres.lo[axis], extent = centres.hi[axis] - lo;
      if (!(extent > 0)) continue;
      std::array<Bounds, bins> bin_bounds;
      std::array<std::uint32_t, bins> bin_count{};
      for (std::uint32_t i = begin; i < end; ++i) {
        const int b = std::min(bins - 1, static_cast<int>(bins * (refs_[i].bounds.centre()[axis] - lo) / extent));
        bin_bounds[static_cast<std::size_t>(b)].grow(refs_[i].bounds);
        ++bin_count[static_cast<std::size_t>(b)];
      }
      std::array<double, bins> right_area{};
      std::array<std::uint32_t, bins> right_count{};
      Bounds acc;
      std::uint32_t n = 0;
      for (int b = bins - 1; b > 0; --b) {
        acc.grow(bin_bounds[static_cast<std::size_t>(b)]);
        n += bin_count[static_cast<std::size_t>(b)];
        right_area[static_cast<std::size_t>(b)] = acc.half_area();
        right_count[static_cast<std::size_t>(b)] = n;
      }
      acc = Bounds{};
      n = 0;
      for (int b = 0; b + 1 < bins; ++b) {
        acc.grow(bin_bounds[static_cast<std::size_t>(b)]);
        n += bin_count[static_cast<std::size_t>(b)];
        const std::uint32_t right = right_count[static_cast<std::size_t>(b + 1)];
        if (n == 0 || right == 0) continue;
        const double cost = acc.half_area() * n + right_area[static_cast<std::size_t>(b + 1)] * right;
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = axis;
          best_bin = b;
        }
      }
    }
    if (best_axis < 0 || best_cost >= bounds.half_area() * count) return make_leaf();
    const double lo = centres.lo[best_axis], extent = centres.hi[best_axis] - lo;
    const auto middle = std::partition(refs_.begin() + begin, refs_.begin() + end, [&](const Ref& r) {
      return std::min(bins - 1, static_cast<int>(bins * (r.bounds.centre()[best_axis] - lo) / extent)) <= best_bin;
    });
    const auto mid = static_cast<std::uint32_t>(middle - refs_.begin());
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_[index].first = left;
    nodes_[index].count = 0;
    nodes_.push_back({});
    nodes_.push_back({});
    split(left, begin, mid);
    split(left + 1, mid, end);
  }

  /// Whether the ray's (t_min, t_max) meets the closed box, decided conservatively: a slab
  /// test in which each slab distance (b − o_i)·(1/v_i), with its three roundings (relative
  /// error ≤ gamma(3)), is moved outward by 2·gamma(3) of its magnitude, so rounding never culls
  /// a box the exact ray enters (after Ize, "Robust BVH Ray Traversal", JCGT 2(2), 2013). A zero
  /// direction component is decided by comparison: the ray then stays in the slab or never
  /// enters it, and no 0·∞ arises.
  static bool meets(const Bounds& b, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                    const Eigen::Vector3d& inverse, double t_min, double t_max, double& entry) {
    constexpr double widen = 2 * gamma(3);
    double near = t_min, far = t_max;
    for (int i = 0; i < 3; ++i) {
      if (direction[i] == 0) {
        if (origin[i] < b.lo[i] || origin[i] > b.hi[i]) return false;
        continue;
      }
      const double t0 = (b.lo[i] - origin[i]) * inverse[i], t1 = (b.hi[i] - origin[i]) * inverse[i];
      const double lo = std::min(t0, t1), hi = std::max(t0, t1);
      near = std::max(near, lo - std::abs(lo) * widen);
      far = std::min(far, hi + std::abs(hi) * widen);
    }
    entry = near;
    return near <= far;
  }

  /// Visits the objects of every leaf the ray meets, nearer boxes first; `at_object` returns
  /// true to stop. Both children's boxes are tested before either is visited, the nearer
  /// entered first, and a box entered beyond the ray's current t_max (a closest-hit search
  /// shrinks it as it goes) is skipped when popped.
  template <class F>
  void traverse(const Ray& r, F&& at_object) const {
    if (nodes_.empty()) return;
    const Eigen::Vector3d inverse = r.direction.cwiseInverse();
    struct Entry {
      std::uint32_t node;
      double t;
    };
    // A fixed stack for the usual depth, spilling into a vector for degenerate trees.
    std::array<Entry, 64> fixed;
    std::vector<Entry> spill;
    std::size_t top = 0;
    const auto push = [&](Entry e) {
      if (top < fixed.size()) {
        fixed[top++] = e;
      } else {
        spill.push_back(e);
      }
    };
    const auto pop = [&] {
      if (!spill.empty()) {
        const Entry e = spill.back();
        spill.pop_back();
        return e;
      }
      return fixed[--top];
    };
    double root_entry = 0;
    if (!meets(nodes_[0].bounds, r.origin, r.direction, inverse, r.t_min, r.t_max, root_entry)) return;
    push({0, root_entry});
    while (top > 0 || !spill.empty()) {
      const Entry e = pop();
      if (!(e.t <= r.t_max)) continue;  // only ever later than the hit found since it was pushed
      const Node& node = nodes_[e.node];
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
          if (at_object(order_[i])) return;
        }
        continue;
      }
      double t_left = 0, t_right = 0;
      const bool left = meets(nodes_[node.first].bounds, r.origin, r.direction, inverse, r.t_min, r.t_max, t_left);
      const bool right = meets(nodes_[node.first + 1].bounds, r.origin, r.direction, inverse, r.t_min, r.t_max, t_right);
      if (left && right) {
        const bool left_first = t_left <= t_right;
        push(left_first ? Entry{node.first + 1, t_right} : Entry{node.first, t_left});
        push(left_first ? Entry{node.first, t_left} : Entry{node.first + 1, t_right});
      } else if (left) {
        push({node.first, t_left});
      } else if (right) {
        push({node.first + 1, t_right});
      }
    }
  }

  static constexpr std::uint32_t k_leaf_size = 4;

  std::tuple<std::vector<Instance<Sphere>>, std::vector<Instance<Plane>>, std::vector<Instance<Disk>>,
             std::vector<Instance<Box>>, std::vector<Instance<Cylinder>>, std::vector<Instance<Cone>>,
             std::vector<Instance<Mesh>>>
      objects_;
  std::vector<Ref> refs_;
  std::vector<ObjectId> unbounded_;
  std::vector<Node> nodes_;
  std::vector<ObjectId> order_;
  bool built_ = true;
};

}  // namespace rayform
