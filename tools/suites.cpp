// The built-in suites: random transformed primitives and rays built in object space.
#include "suites.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <ostream>
#include <random>
#include <stdexcept>

namespace rayform::cases {
namespace {

using Rng = std::mt19937_64;

nlohmann::json array(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

/// A uniformly distributed unit vector (normalised Gaussian triple).
Eigen::Vector3d unit_vector(Rng& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v;
  do {
    v = {normal(rng), normal(rng), normal(rng)};
  } while (v.norm() < 1e-6);
  return v.normalized();
}

}  // namespace

/// By rejection from the cube [-0.9, 0.9]³.
Eigen::Vector3d interior_point(const std::string& shape, Rng& rng) {
  for (;;) {
    Eigen::Vector3d p(uniform(rng, -0.9, 0.9), uniform(rng, -0.9, 0.9), uniform(rng, -0.9, 0.9));
    const double r = std::hypot(p.x(), p.y());
    if (shape == "plane" || shape == "disk") {
      p.z() = 0;
      if (r <= 0.9) return p;
    } else if (shape == "sphere") {
      if (p.norm() <= 0.9) return p;
    } else if (shape == "box") {
      return p;
    } else if (shape == "cylinder") {
      if (r <= 0.9) return p;
    } else if (shape == "cone") {
      // Distance to the side is (w − r)·2/√5 with w = (1 − z)/2; ≥ 0.1 needs w − r ≥ 0.112.
      if ((1 - p.z()) / 2 - r >= 0.112) return p;
    } else if (shape == "mesh") {
      // The octahedron's faces are |x| + |y| + |z| = 1, at distance (1 − Σ|x_i|)/√3.
      if (p.cwiseAbs().sum() <= 1 - 0.1 * std::sqrt(3.0)) return p;
    } else {
      throw std::invalid_argument("unknown shape \"" + shape + "\"");
    }
  }
}

ObjectRay benign_object_ray(const std::string& shape, bool hit, Rng& rng) {
  if (hit) {
    const Eigen::Vector3d origin = uniform(rng, 3, 30) * unit_vector(rng);
    return {origin, interior_point(shape, rng) - origin};
  }
  if (shape == "plane") {  // from above or below, pointing away by at least 0.1 rad
    const double side = uniform(rng, 0, 1) < 0.5 ? -1 : 1;
    Eigen::Vector3d d = unit_vector(rng);
    d.z() = side * std::max(std::abs(d.z()), 0.1);
    return {Eigen::Vector3d(uniform(rng, -3, 3), uniform(rng, -3, 3), side * uniform(rng, 0.5, 3)), d};
  }
  // The closest point of the line to the centre: 1.9 to 3 away, perpendicular to d.
  const Eigen::Vector3d d = unit_vector(rng);
  const Eigen::Vector3d across = d.cross(unit_vector(rng)).normalized();
  const Eigen::Vector3d closest = uniform(rng, 1.9, 3) * across;
  return {closest - uniform(rng, 3, 30) * d, d};
}

namespace {

nlohmann::ordered_json benign_case(const std::string& shape, std::size_t i, Rng& rng) {
  const auto log_uniform = [&](double lo, double hi) { return std::exp(uniform(rng, std::log(lo), std::log(hi))); };
  const Eigen::Vector3d scale(log_uniform(0.1, 10), log_uniform(0.1, 10), log_uniform(0.1, 10));
  const double rx = uniform(rng, -180, 180), ry = uniform(rng, -180, 180), rz = uniform(rng, -180, 180);
  const Eigen::Vector3d centre(uniform(rng, -10, 10), uniform(rng, -10, 10), uniform(rng, -10, 10));
  const nlohmann::json steps = {{{"scale", array(scale)}}, {{"rotate_x", rx}}, {{"rotate_y", ry}},
                                {{"rotate_z", rz}}, {{"translate", array(centre)}}};
  const Transform m = parse_transform(steps);
  const ObjectRay r = benign_object_ray(shape, i % 2 == 0, rng);
  const Eigen::Matrix4d& f = m.world_from_object();
  const Eigen::Vector3d origin = f.topLeftCorner<3, 3>() * r.origin + f.topRightCorner<3, 1>();
  const Eigen::Vector3d direction = uniform(rng, 0.5, 2) * (f.topLeftCorner<3, 3>() * r.direction);
  nlohmann::ordered_json line;
  line["id"] = "benign-" + shape + "-" + std::to_string(i);
  line["shape"] = shape;
  if (shape == "mesh") line["mesh"] = shape_json(octahedron())["mesh"];
  line["transform"] = steps;
  line["ray"] = {{"origin", array(origin)}, {"direction", array(direction)}, {"t_min", 0.0}};
  return line;
}

}  // namespace

std::vector<std::string> suite_names() { return {"benign"}; }

Mesh octahedron() {
  std::vector<Eigen::Vector3d> vertices{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<Mesh::Face> faces;
  for (std::uint32_t sx = 0; sx < 2; ++sx) {
    for (std::uint32_t sy = 0; sy < 2; ++sy) {
      for (std::uint32_t sz = 0; sz < 2; ++sz) {
        // Vertices sx·X, sy·Y, sz·Z wind outward when an even number of signs are negative.
        const Mesh::Face face{sx, 2 + sy, 4 + sz};
        faces.push_back((sx + sy + sz) % 2 == 0 ? face : Mesh::Face{face[0], face[2], face[1]});
      }
    }
  }
  return Mesh(std::move(vertices), std::move(faces));
}

std::vector<nlohmann::ordered_json> suite_json(const std::string& family, const std::string& shape,
                                              std::size_t count, std::uint64_t seed) {
  if (family != "benign") throw std::invalid_argument("unknown suite \"" + family + "\"");
  const auto& names = shape_names();
  if (shape != "all" && std::find(names.begin(), names.end(), shape) == names.end()) {
    throw std::invalid_argument("unknown shape \"" + shape + "\"");
  }
  Rng rng(seed);
  std::vector<nlohmann::ordered_json> lines;
  lines.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    // With "all", shape k takes cases k, k + 7, ...: pairs of hit and miss alternate per shape.
    const std::string& s = shape == "all" ? names[i % names.size()] : shape;
    const std::size_t index = shape == "all" ? i / names.size() : i;
    lines.push_back(benign_case(s, index, rng));
  }
  return lines;
}

std::vector<Case> suite_cases(const std::string& family, const std::string& shape, std::size_t count,
                              std::uint64_t seed) {
  std::vector<Case> cases;
  cases.reserve(count);
  for (const auto& line : suite_json(family, shape, count, seed)) {
    cases.push_back(parse_case(nlohmann::json::parse(line.dump())));
  }
  return cases;
}

void write_suite(std::ostream& out, const std::string& family, const std::string& shape, std::size_t count,
                 std::uint64_t seed) {
  for (const auto& line : suite_json(family, shape, count, seed)) out << dump_line(line) << '\n';
}

}  // namespace rayform::cases
