// The benign suite: random transformed spheres and rays aimed at them.
#include "suites.hpp"

#include <ostream>
#include <random>
#include <stdexcept>

namespace rayform::cases {

std::vector<std::string> suite_names() { return {"benign"}; }

std::vector<nlohmann::ordered_json> suite_json(const std::string& suite, std::size_t count,
                                              std::uint64_t seed) {
  if (suite != "benign") throw std::invalid_argument("unknown suite \"" + suite + "\"");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), degrees(-180, 180), log_scale(-2.302585, 2.302585);
  const auto random_vector = [&] { return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)); };
  const auto array = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  std::vector<nlohmann::ordered_json> lines;
  lines.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d scale(std::exp(log_scale(rng)), std::exp(log_scale(rng)), std::exp(log_scale(rng)));
    const double rx = degrees(rng), ry = degrees(rng), rz = degrees(rng);
    const Eigen::Vector3d centre = 10 * random_vector();
    const nlohmann::json steps = {{{"scale", array(scale)}}, {{"rotate_x", rx}}, {{"rotate_y", ry}},
                                  {{"rotate_z", rz}}, {{"translate", array(centre)}}};
    const Transform m = parse_transform(steps);
    const double size = scale.maxCoeff();
    const Eigen::Vector3d origin = centre + 10 * size * random_vector().normalized();
    const Eigen::Vector3d inside = 0.9 * random_vector().normalized();
    const Eigen::Vector3d target =
        i % 2 == 0 ? Eigen::Vector3d(m.world_from_object().topLeftCorner<3, 3>() * inside + centre)
                   : Eigen::Vector3d(centre + size * random_vector());
    nlohmann::ordered_json line;
    line["id"] = suite + "-" + std::to_string(i);
    line["shape"] = "sphere";
    line["transform"] = steps;
    line["ray"] = {{"origin", array(origin)}, {"direction", array(target - origin)}, {"t_min", 0.0}};
    lines.push_back(std::move(line));
  }
  return lines;
}

std::vector<Case> suite_cases(const std::string& suite, std::size_t count, std::uint64_t seed) {
  std::vector<Case> cases;
  cases.reserve(count);
  for (const auto& line : suite_json(suite, count, seed)) {
    cases.push_back(parse_case(nlohmann::json::parse(line.dump())));
  }
  return cases;
}

void write_suite(std::ostream& out, const std::string& suite, std::size_t count, std::uint64_t seed) {
  for (const auto& line : suite_json(suite, count, seed)) out << dump_line(line) << '\n';
}

}  // namespace rayform::cases
