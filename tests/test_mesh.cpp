// Triangle meshes: the watertight test on shared edges and vertices, refusal of bad meshes.
#include <catch2/catch.hpp>
#include <random>

#include "rayform/rayform.hpp"

using namespace rayform;

namespace {

/// The square [-1, 1]² in z = 0 as two triangles sharing the diagonal from (−1, −1) to (1, 1).
Mesh quad() {
  return Mesh({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
}

}  // namespace

TEST_CASE("Mesh, a ray through the shared edge or a shared vertex hits exactly once", "[mesh]") {
  const Instance<Mesh> mesh{quad(), Transform()};
  // On the diagonal x = y, and at the shared vertices (±1, ±1): one hit, at t = 1, normal +z.
  for (const Eigen::Vector3d& target : {Eigen::Vector3d(0.25, 0.25, 0), Eigen::Vector3d(-0.7, -0.7, 0),
                                        Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(-1, -1, 0),
                                        Eigen::Vector3d(0, 0, 0)}) {
    const Ray ray{target + Eigen::Vector3d(0, 0, 1), {0, 0, -1}};
    const auto hit = intersect(mesh, ray);
    REQUIRE(hit);
    CHECK(hit->t == 1);
    CHECK(hit->normal == Eigen::Vector3d(0, 0, 1));
    CHECK(occluded(mesh, ray));
  }
}

TEST_CASE("Mesh, edge functions that round to zero get their exact sign, antisymmetrically", "[mesh]") {
  // c_x·b_y − c_y·b_x with c_x = 1 + 2⁻⁵¹, b_y = 1, c_y = b_x = 1 + 2⁻⁵²: exactly
  // (1 + 2⁻⁵¹) − (1 + 2⁻⁵¹ + 2⁻¹⁰⁴) = −2⁻¹⁰⁴, but both products round to 1 + 2⁻⁵¹, so the plain
  // difference is 0 and would put the ray on the edge. The error-free fallback gives −2⁻¹⁰⁴,
  // and the neighbour's operand order gives exactly its negative.
  const double cx = 1 + 0x1p-51, by = 1, cy = 1 + 0x1p-52, bx = 1 + 0x1p-52;
  REQUIRE(cx * by - cy * bx == 0);
  CHECK(edge_function(cx, by, cy, bx) == -0x1p-104);
  CHECK(edge_function(cy, bx, cx, by) == 0x1p-104);
}

TEST_CASE("Mesh, watertight: oblique rays through points of the shared diagonal never miss",
          "[mesh]") {
  // The diagonal's points are generally not representable after the shear, so the two
  // triangles' edge functions are rounded; the watertight property says they never both say
  // "outside". 10⁴ seeded rays from random origins through points of the diagonal.
  const Instance<Mesh> mesh{quad(), Transform::rotate_x_degrees(17) * Transform::rotate_z_degrees(23)};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  long misses = 0;
  for (int i = 0; i < 10000; ++i) {
    const double s = 0.999 * unit(rng);
    const Eigen::Vector4d on_edge = mesh.world_from_object.world_from_object() * Eigen::Vector4d(s, s, 0, 1);
    // Drawn z, y, x, one statement each (a constructor's arguments are evaluated in an
    // unspecified order; this is GCC's).
    const double z = unit(rng), y = unit(rng), x = unit(rng);
    const Eigen::Vector3d origin(3 * x, 3 * y, 3 + z);
    misses += !intersect(mesh, Ray{origin, on_edge.head<3>() - origin}).has_value();
  }
  CHECK(misses == 0);
}

TEST_CASE("Mesh, closest hit over all triangles and the right-hand normal", "[mesh]") {
  // Two parallel triangles at z = 0 and z = 2, the upper one wound clockwise seen from above.
  const Mesh mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 2}, {0, 1, 2}, {1, 0, 2}}, {{0, 1, 2}, {3, 4, 5}});
  const auto hit = intersect(Instance<Mesh>{mesh, Transform()}, Ray{{0.2, 0.2, 5}, {0, 0, -1}});
  REQUIRE(hit);
  CHECK(hit->t == 3);
  CHECK(hit->normal == Eigen::Vector3d(0, 0, -1));
  const auto below = intersect(Instance<Mesh>{mesh, Transform()}, Ray{{0.2, 0.2, 1}, {0, 0, -1}});
  REQUIRE(below);
  CHECK(below->t == 1);
  CHECK(below->normal == Eigen::Vector3d(0, 0, 1));
  // In the plane of a triangle: no crossing.
  CHECK_FALSE(intersect(Instance<Mesh>{mesh, Transform()}, Ray{{-1, 0.2, 0}, {1, 0, 0}}));
}

TEST_CASE("Mesh, bad meshes are refused with the face or vertex named", "[mesh]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(Mesh({{0, 0, 0}}, {}), Contains("no faces"));
  CHECK_THROWS_WITH(Mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}}), Contains("face 0 has vertex index 3"));
  CHECK_THROWS_WITH(Mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 1, 1}}), Contains("face 1 repeats"));
  CHECK_THROWS_WITH(Mesh({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}, {{0, 1, 2}}), Contains("zero area"));
  CHECK_THROWS_WITH(Mesh({{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}}, {{0, 1, 2}}), Contains("vertex 2 is not finite"));
}

TEST_CASE("Mesh, extent and largest edge: the magnitudes the certified mode's bounds scale with", "[mesh]") {
  CHECK(quad().extent() == 1);
  CHECK(quad().largest_edge() == 2);  // the square's sides and its diagonal (−2, −2, 0)
  // Every vertex counts for the extent, used or not; only faces' edges for the largest edge:
  // (1, 0, 0), (−1, 2, 0) and (0, −2, 0).
  const Mesh mesh({{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {-3, 0.5, 0}}, {{0, 1, 2}});
  CHECK(mesh.extent() == 3);
  CHECK(mesh.largest_edge() == 2);
  const Mesh far({{100, 0, 0}, {100.5, 0, 0}, {100, 0, -0.25}}, {{0, 1, 2}});
  CHECK(far.extent() == 100.5);
  CHECK(far.largest_edge() == 0.5);  // edges, not positions
}
