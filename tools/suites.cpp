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

/// A unit vector through (x, y, z + 2), x, y and z uniform in (−1, 1): the upper half-space's
/// directions, leaning toward +z.
Eigen::Vector3d upper_direction(Rng& rng) {
  const Eigen::Vector3d p = drawn_vector([&] { return uniform(rng, -1, 1); });
  return Eigen::Vector3d(p.x(), p.y(), p.z() + 2).normalized();
}

}  // namespace

/// By rejection from the cube [-0.9, 0.9]³.
Eigen::Vector3d interior_point(const std::string& shape, Rng& rng) {
  for (;;) {
    Eigen::Vector3d p = drawn_vector([&] { return uniform(rng, -0.9, 0.9); });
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
    const Eigen::Vector3d toward = unit_vector(rng);  // before the distance: GCC's order (drawn_vector)
    const Eigen::Vector3d origin = uniform(rng, 3, 30) * toward;
    return {origin, interior_point(shape, rng) - origin};
  }
  if (shape == "plane") {  // from above or below, pointing away by at least 0.1 rad
    const double side = uniform(rng, 0, 1) < 0.5 ? -1 : 1;
    Eigen::Vector3d d = unit_vector(rng);
    d.z() = side * std::max(std::abs(d.z()), 0.1);
    const double height = side * uniform(rng, 0.5, 3);  // z, y, x: GCC's order (drawn_vector)
    const double y = uniform(rng, -3, 3);
    return {Eigen::Vector3d(uniform(rng, -3, 3), y, height), d};
  }
  // The closest point of the line to the centre: 1.9 to 3 away, perpendicular to d.
  const Eigen::Vector3d d = unit_vector(rng);
  const Eigen::Vector3d across = d.cross(unit_vector(rng)).normalized();
  const Eigen::Vector3d closest = uniform(rng, 1.9, 3) * across;
  return {closest - uniform(rng, 3, 30) * d, d};
}

Eigen::Vector3d boundary_point(const std::string& shape, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> pick(0, 2);
  const double angle = 3.141592653589793 * unit(rng);
  const Eigen::Vector3d rim(std::cos(angle), std::sin(angle), 0);
  const double sign = unit(rng) < 0 ? -1 : 1;
  if (shape == "box") {
    const double z = unit(rng);  // before y: GCC's order (drawn_vector)
    Eigen::Vector3d p(sign, unit(rng) < 0 ? -1 : 1, z);  // an edge, or a corner
    if (pick(rng) == 0) p.z() = sign;
    std::swap(p[pick(rng)], p[2]);
    return p;
  }
  // A point of a cap's inner half-square, y drawn before x.
  const auto inner = [&] {
    const double y = 0.5 * unit(rng);
    return Eigen::Vector3d(0.5 * unit(rng), y, sign);
  };
  if (shape == "cylinder") return pick(rng) == 0 ? inner() : Eigen::Vector3d(rim.x(), rim.y(), sign);
  if (shape == "cone") {
    const int which = pick(rng);
    if (which == 0) return {0, 0, 1};
    if (which == 1) return {rim.x(), rim.y(), -1};
    const Eigen::Vector3d p = inner();
    return {p.x(), p.y(), -1};
  }
  if (shape == "disk") return rim;
  if (shape == "mesh") {  // a point of an octahedron edge, or a vertex when s = 1
    const double s = pick(rng) == 0 ? 1 : 0.5 * (unit(rng) + 1);
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    const int i = pick(rng), j = (i + 1) % 3;
    p[i] = sign * s;
    p[j] = (unit(rng) < 0 ? -1 : 1) * (1 - s);
    return p;
  }
  if (shape == "sphere") return upper_direction(rng);
  return {unit(rng), unit(rng), 0};  // plane
}

ObjectRay boundary_object_ray(const std::string& shape, Rng& rng) {
  std::uniform_real_distribution<double> unit(-1, 1);
  const Eigen::Vector3d target = boundary_point(shape, rng);
  const Eigen::Vector3d origin = 5 * upper_direction(rng);
  return {origin, target - origin};
}

ObjectRay grazing_object_ray(const std::string& shape, Rng& rng) {
  if (shape != "sphere" && shape != "cylinder") return boundary_object_ray(shape, rng);
  std::uniform_real_distribution<double> unit(-1, 1);
  Eigen::Vector3d p, n;
  if (shape == "sphere") {
    p = n = upper_direction(rng);
  } else {
    const double angle = 3.141592653589793 * unit(rng);
    n = {std::cos(angle), std::sin(angle), 0};
    p = n + Eigen::Vector3d(0, 0, 0.9 * unit(rng));
  }
  const Eigen::Vector3d d = n.unitOrthogonal();
  const double side = unit(rng) < 0 ? -1 : 1;
  const double offset = side * std::pow(10.0, -std::uniform_int_distribution<int>(1, 17)(rng));
  return {p + offset * n - 5 * d, d};
}

namespace {

/// An object-space ray along a direction with one or two components exactly ±0, on a dyadic
/// grid so that quarter turns, power-of-two scales and dyadic centres keep it exact. Hits
/// pass through a point at least 0.09 deep inside (an interior point rounded to 1/64); misses
/// keep a zeroed coordinate at 2 to 3 from the centre, outside the circumscribed ball, or for
/// the plane run parallel to it.
ObjectRay axis_object_ray(const std::string& shape, bool hit, Rng& rng) {
  const auto sign = [&] { return uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0; };
  const auto zero = [&] { return uniform(rng, 0, 1) < 0.5 ? 0.0 : -0.0; };
  Eigen::Vector3d d = drawn_vector(zero);
  const int along = std::uniform_int_distribution<int>(0, 2)(rng);
  const bool flat = shape == "plane" || shape == "disk";
  // Hits on the plane or disk need a z component; misses of the plane must have none.
  const int main_axis = flat ? (hit ? 2 : along % 2) : along;
  const auto component = [&] {  // the sign drawn before the magnitude
    const double s = sign();
    return s * std::uniform_int_distribution<int>(1, 4)(rng);
  };
  d[main_axis] = component();
  const int second = (main_axis + 1 + std::uniform_int_distribution<int>(0, 1)(rng)) % 3;
  if (uniform(rng, 0, 1) < 0.5 && !(flat && !hit && second == 2)) d[second] = component();
  const auto grid = [](const Eigen::Vector3d& x) { return Eigen::Vector3d((x * 64).array().round() / 64); };
  if (hit) {
    const Eigen::Vector3d target = grid(interior_point(shape, rng));
    return {target - std::uniform_int_distribution<int>(3, 30)(rng) * d, d};
  }
  Eigen::Vector3d origin = grid(drawn_vector([&] { return uniform(rng, -3, 3); }));
  int zeroed = 0;
  while (d[zeroed] != 0) ++zeroed;  // a line with the coordinate x_zeroed constant
  if (flat) zeroed = 2;
  const double side = sign();
  origin[zeroed] = side * (2 + std::uniform_int_distribution<int>(0, 64)(rng) / 64.0);
  return {origin, d};
}

/// A transform as a list of steps, M = Tr·Rz·Ry·Rx·Sc.
nlohmann::json seed_order_steps(const Eigen::Vector3d& scale, const Eigen::Vector3d& degrees, const Eigen::Vector3d& centre) {
  return {{{"scale", array(scale)}}, {{"rotate_x", degrees.x()}}, {{"rotate_y", degrees.y()}},
          {{"rotate_z", degrees.z()}}, {{"translate", array(centre)}}};
}

/// One case of a family (see suite_json) for one shape; `i` even and odd alternate where a
/// family has two sides (hit and miss, t_min = 0 and t_min > 0).
nlohmann::ordered_json family_case(const std::string& family, const std::string& shape, std::size_t i, Rng& rng) {
  const auto log_uniform = [&](double lo, double hi) { return std::exp(uniform(rng, std::log(lo), std::log(hi))); };
  Eigen::Vector3d scale = drawn_vector([&] { return log_uniform(0.1, 10); });
  Eigen::Vector3d degrees = drawn_vector([&] { return uniform(rng, -180, 180); });
  Eigen::Vector3d centre = drawn_vector([&] { return uniform(rng, -10, 10); });
  double t_min = 0;
  ObjectRay r;
  if (family == "benign") {
    r = benign_object_ray(shape, i % 2 == 0, rng);
  } else if (family == "grazing") {
    r = grazing_object_ray(shape, rng);
  } else if (family == "far") {
    r = benign_object_ray(shape, true, rng);
    const Eigen::Vector3d target = r.origin + r.direction;
    r.origin = r.origin.normalized() * std::pow(10.0, uniform(rng, 2, 12));
    r.direction = target - r.origin;
  } else if (family == "scale") {
    scale.setConstant(std::pow(10.0, uniform(rng, -8, 8)));
    centre *= scale.x();
    r = benign_object_ray(shape, i % 2 == 0, rng);
  } else if (family == "flat") {
    const double ratio = std::pow(10.0, uniform(rng, 0, 6));
    scale = {1, 1, 1};
    scale[static_cast<Eigen::Index>(i % 3)] = i % 2 == 0 ? 1 / ratio : ratio;
    r = benign_object_ray(shape, i % 2 == 0, rng);
  } else if (family == "surface") {
    // From a point of the surface (rounded into world space, so on it only to rounding), in
    // any direction; t_min = 0 or a small positive t_min that should skip the start point.
    const Eigen::Vector3d start = boundary_point(shape, rng);
    const Eigen::Vector3d direction = drawn_vector([&] { return uniform(rng, -1, 1); });
    r = {start, direction + Eigen::Vector3d(0, 0, 1e-3)};
    t_min = i % 2 == 0 ? 0.0 : 1e-6;
  } else if (family == "axis") {
    // Quarter turns, power-of-two scales, dyadic centres; directions with +0 and −0 components.
    for (int k = 0; k < 3; ++k) {
      scale[k] = std::ldexp(1.0, std::uniform_int_distribution<int>(-3, 3)(rng));
      degrees[k] = 90.0 * std::uniform_int_distribution<int>(0, 3)(rng);
      centre[k] = 0.25 * std::uniform_int_distribution<int>(-8, 8)(rng);
    }
    r = axis_object_ray(shape, i % 2 == 0, rng);
  } else if (family == "extreme") {
    // Objects and offsets near 10^±150, where squares of coordinates reach double's limits.
    const double size = std::pow(10.0, (i % 2 == 0 ? 1 : -1) * uniform(rng, 100, 150));
    scale *= size;
    centre *= size;
    r = benign_object_ray(shape, true, rng);
  } else {
    throw std::invalid_argument("unknown suite \"" + family + "\"");
  }
  const nlohmann::json steps = seed_order_steps(scale, degrees, centre);
  const Transform m = parse_transform(steps);
  const Eigen::Matrix4d& f = m.world_from_object();
  const Eigen::Vector3d origin = f.topLeftCorner<3, 3>() * r.origin + f.topRightCorner<3, 1>();
  Eigen::Vector3d direction = f.topLeftCorner<3, 3>() * r.direction;
  if (family != "axis") direction *= uniform(rng, 0.5, 2);
  nlohmann::ordered_json line;
  line["id"] = family + "-" + shape + "-" + std::to_string(i);
  line["shape"] = shape;
  if (shape == "mesh") line["mesh"] = shape_json(octahedron())["mesh"];
  line["transform"] = steps;
  line["ray"] = {{"origin", array(origin)}, {"direction", array(direction)}, {"t_min", t_min}};
  return line;
}

}  // namespace

std::vector<std::string> suite_names() {
  return {"benign", "grazing", "far", "scale", "flat", "surface", "axis", "extreme"};
}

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
  const auto families = suite_names();
  if (std::find(families.begin(), families.end(), family) == families.end()) {
    throw std::invalid_argument("unknown suite \"" + family + "\"");
  }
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
    lines.push_back(family_case(family, s, index, rng));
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
