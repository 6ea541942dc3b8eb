// A triangle mesh in object space: closest hit over its triangles by the watertight test.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "rayform/shapes/triangle.hpp"

namespace rayform {

/// A mesh that cannot be built: the message names the face or vertex at fault.
class InvalidMesh : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Triangles given in object space by vertex positions and index triples. Validated once at
/// construction, so a query never reads out of bounds: at least one face, finite vertices,
/// indices in range, and no degenerate face (repeated index, or a zero cross product of its
/// edges as computed in double: a face of zero area to working precision). Copies share the
/// (immutable) data. Normals follow the right-hand rule (b − a) × (c − a) and are not flipped
/// toward the ray; a closed mesh wound counter-clockwise seen from outside has outward ones.
class Mesh {
 public:
  static constexpr const char* name = "mesh";
  using Face = std::array<std::uint32_t, 3>;

  Mesh(std::vector<Eigen::Vector3d> vertices, std::vector<Face> faces) {
    if (faces.empty()) throw InvalidMesh("mesh has no faces");
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (!vertices[i].allFinite()) {
        throw InvalidMesh("mesh vertex " + std::to_string(i) + " is not finite");
      }
    }
    auto data = std::make_shared<Data>();
    data->normals.reserve(faces.size());
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Face& face = faces[f];
      const std::string where = "mesh face " + std::to_string(f);
      for (const std::uint32_t index : face) {
        if (index >= vertices.size()) {
          throw InvalidMesh(where + " has vertex index " + std::to_string(index) + " but the mesh has " +
                            std::to_string(vertices.size()) + " vertices");
        }
      }
      if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) {
        throw InvalidMesh(where + " repeats a vertex index (degenerate triangle)");
      }
      const Eigen::Vector3d& a = vertices[face[0]];
      const Eigen::Vector3d normal = (vertices[face[1]] - a).cross(vertices[face[2]] - a);
      if (normal.isZero(0.0)) throw InvalidMesh(where + " has zero area (degenerate triangle)");
      data->normals.push_back(normal);
      for (std::size_t i = 0; i < 3; ++i) {
        const Eigen::Vector3d edge = vertices[face[(i + 1) % 3]] - vertices[face[i]];
        data->largest_edge = std::max(data->largest_edge, edge.cwiseAbs().maxCoeff());
      }
    }
    for (const Eigen::Vector3d& x : vertices) data->extent = std::max(data->extent, x.cwiseAbs().maxCoeff());
    data->vertices = std::move(vertices);
    data->faces = std::move(faces);
    data_ = std::move(data);
  }

  const std::vector<Eigen::Vector3d>& vertices() const { return data_->vertices; }
  const std::vector<Face>& faces() const { return data_->faces; }
  /// (b − a) × (c − a) of each face, unnormalised.
  const std::vector<Eigen::Vector3d>& face_normals() const { return data_->normals; }
  /// The largest |coordinate| of any vertex (what the certified mode's bounds scale with).
  double extent() const { return data_->extent; }
  /// The largest |coordinate| of any face's edge vector, as computed in double (within a
  /// factor 1 + u of the exact one; the certified mode's bound on a hit face's size).
  double largest_edge() const { return data_->largest_edge; }

  /// The nearest triangle hit in (t_min, t_max), by a linear scan, and the face it lies on;
  /// among triangles hit at exactly the same t (a shared edge or vertex) the first face wins.
  struct FaceHit {
    ObjectHit<double> hit;
    std::size_t face;
  };
  std::optional<FaceHit> nearest_face(const Ray& ray) const {
    NearestHit<double> nearest;
    std::size_t nearest_face = 0;
    const ShearedRay<double> sheared(ray);
    const auto& v = data_->vertices;
    for (std::size_t f = 0; f < data_->faces.size(); ++f) {
      const Face& face = data_->faces[f];
      const auto crossing = cross_triangle(sheared, v[face[0]], v[face[1]], v[face[2]]);
      if (crossing && nearest.accepts(ray, crossing->t)) {
        nearest.keep(crossing->t, at(ray, crossing->t), data_->normals[f]);
        nearest_face = f;
      }
    }
    if (!nearest.hit) return std::nullopt;
    return FaceHit{*nearest.hit, nearest_face};
  }

  /// The nearest triangle hit in (t_min, t_max) (see nearest_face).
  std::optional<ObjectHit<double>> intersect(const Ray& ray) const {
    const auto found = nearest_face(ray);
    if (!found) return std::nullopt;
    return found->hit;
  }

  /// Whether any triangle is hit in (t_min, t_max); stops at the first.
  bool occluded(const Ray& ray) const {
    const ShearedRay<double> sheared(ray);
    const auto& v = data_->vertices;
    for (const Face& face : data_->faces) {
      const auto crossing = cross_triangle(sheared, v[face[0]], v[face[1]], v[face[2]]);
      if (crossing && in_interval(ray, crossing->t)) return true;
    }
    return false;
  }

 private:
  struct Data {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<Face> faces;
    std::vector<Eigen::Vector3d> normals;
    double extent = 0;
    double largest_edge = 0;
  };
  std::shared_ptr<const Data> data_;
};

}  // namespace rayform
