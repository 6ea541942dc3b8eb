// Embree 3 as a peer in the report and the benchmark: the same primitive as an instance of a
// unit object placed by the case's transform, intersected in float by rtcIntersect1.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "cases.hpp"

namespace rayform::cases {

/// One primitive placed by one transform, as an Embree 3 scene holding one instance of a
/// child scene with the canonical object: the sphere as a sphere point of radius 1, the disk
/// as an oriented disc point, the box as 12 triangles, a mesh as its triangles. Embree has no
/// infinite plane and no capped cylinder or cone: those throw CaseError (the variant does not
/// apply). Results come back in double: t as Embree's float, the point as o + t·v, the normal
/// as Embree's object-space geometric normal through the double inverse transpose, oriented
/// as rayform's (outward; the mesh's right-hand rule).
class EmbreeScene {
 public:
  EmbreeScene(const AnyShape& shape, const Transform& transform);
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// Both throw CaseError for a ray outside Embree's range (it would abort on it).
  std::optional<Hit> intersect(const Ray& ray) const;
  bool occluded(const Ray& ray) const;

 private:
  void check(const Ray& ray) const;
  struct State;
  std::unique_ptr<State> state_;
};

/// Many objects as one Embree 3 scene: one instance per object of a child scene per shape
/// (shared by all objects of that shape), Embree's BVH over the instances. The closest hit
/// comes back as EmbreeScene's does, with the index of the object it is on.
class EmbreeInstances {
 public:
  struct Found {
    Hit hit;
    std::size_t object;
  };
  /// Objects as (shape, transform); every shape must be one embree_has accepts.
  explicit EmbreeInstances(const std::vector<std::pair<AnyShape, Transform>>& objects);
  ~EmbreeInstances();
  EmbreeInstances(const EmbreeInstances&) = delete;
  EmbreeInstances& operator=(const EmbreeInstances&) = delete;

  std::optional<Found> intersect(const Ray& ray) const;
  bool occluded(const Ray& ray) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// Whether the Embree peer has the shape (sphere, disk, box, mesh).
bool embree_has(const AnyShape& shape);

}  // namespace rayform::cases
