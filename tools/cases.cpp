// Parsing and printing of the JSON-lines case format.
#include "cases.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>

namespace rayform::cases {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& message) { throw CaseError(message); }

double number(const json& value, const std::string& where) {
  if (!value.is_number()) fail(where + " must be a number, got " + value.type_name());
  const double x = value.get<double>();
  if (!std::isfinite(x)) fail(where + " is not finite (overflows double)");
  return x;
}

Eigen::Vector3d vector3(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) fail(where + " must be an array of 3 numbers");
  return {number(value[0], where + "[0]"), number(value[1], where + "[1]"),
          number(value[2], where + "[2]")};
}

const json& member(const json& object, const char* key, const std::string& where) {
  const auto found = object.find(key);
  if (found == object.end()) fail(where + " is missing \"" + key + "\"");
  return *found;
}

Transform parse_matrix(const json& rows) {
  if (!rows.is_array() || (rows.size() != 3 && rows.size() != 4)) {
    fail("transform.matrix must be 3 or 4 rows of 4 numbers");
  }
  Transform::Matrix m = Transform::Matrix::Identity();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = "transform.matrix[" + std::to_string(i) + "]";
    if (!rows[i].is_array() || rows[i].size() != 4) fail(where + " must be a row of 4 numbers");
    for (std::size_t j = 0; j < 4; ++j) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          number(rows[i][j], where + "[" + std::to_string(j) + "]");
    }
  }
  return Transform::from_matrix(m);
}

Transform parse_step(const json& step, const std::string& where) {
  if (!step.is_object() || step.size() != 1) fail(where + " must be an object with one key");
  const std::string& kind = step.begin().key();
  const json& argument = step.begin().value();
  if (kind == "translate") return Transform::translate(vector3(argument, where + ".translate"));
  if (kind == "scale") {
    if (argument.is_number()) {
      const double s = number(argument, where + ".scale");
      return Transform::scale({s, s, s});
    }
    return Transform::scale(vector3(argument, where + ".scale"));
  }
  if (kind == "rotate_x") return Transform::rotate_x_degrees(number(argument, where + ".rotate_x"));
  if (kind == "rotate_y") return Transform::rotate_y_degrees(number(argument, where + ".rotate_y"));
  if (kind == "rotate_z") return Transform::rotate_z_degrees(number(argument, where + ".rotate_z"));
  fail(where + ": unknown transform step \"" + kind +
       "\" (expected translate, scale, rotate_x, rotate_y, rotate_z)");
}

Ray parse_ray(const json& value) {
  if (!value.is_object()) fail("ray must be an object");
  for (const auto& item : value.items()) {
    const std::string& key = item.key();
    if (key != "origin" && key != "direction" && key != "t_min" && key != "t_max") {
      fail("ray has an unknown field \"" + key + "\" (expected origin, direction, t_min, t_max)");
    }
  }
  Ray ray;
  ray.origin = vector3(member(value, "origin", "ray"), "ray.origin");
  ray.direction = vector3(member(value, "direction", "ray"), "ray.direction");
  if (value.contains("t_min")) ray.t_min = number(value["t_min"], "ray.t_min");
  if (value.contains("t_max")) ray.t_max = number(value["t_max"], "ray.t_max");
  if (const auto error = ray_error(ray)) fail(*error);
  return ray;
}

/// An index of a mesh face: a non-negative integer that fits 32 bits.
std::uint32_t vertex_index(const json& value, const std::string& where) {
  if (!value.is_number_unsigned()) fail(where + " must be a non-negative integer vertex index");
  const std::uint64_t index = value.get<std::uint64_t>();
  if (index > 0xffffffffu) fail(where + " is out of range");
  return static_cast<std::uint32_t>(index);
}

Mesh parse_mesh(const json& value) {
  if (!value.is_object()) fail("mesh must be an object with \"vertices\" and \"faces\"");
  for (const auto& item : value.items()) {
    if (item.key() != "vertices" && item.key() != "faces") {
      fail("mesh has an unknown field \"" + item.key() + "\" (expected vertices, faces)");
    }
  }
  const json& vertices = member(value, "vertices", "mesh");
  const json& faces = member(value, "faces", "mesh");
  if (!vertices.is_array()) fail("mesh.vertices must be an array of [x,y,z]");
  if (!faces.is_array()) fail("mesh.faces must be an array of [i,j,k]");
  std::vector<Eigen::Vector3d> points;
  points.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    points.push_back(vector3(vertices[i], "mesh.vertices[" + std::to_string(i) + "]"));
  }
  std::vector<Mesh::Face> triangles;
  triangles.reserve(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::string where = "mesh.faces[" + std::to_string(f) + "]";
    if (!faces[f].is_array() || faces[f].size() != 3) fail(where + " must be an array of 3 vertex indices");
    triangles.push_back({vertex_index(faces[f][0], where + "[0]"), vertex_index(faces[f][1], where + "[1]"),
                         vertex_index(faces[f][2], where + "[2]")});
  }
  try {
    return Mesh(std::move(points), std::move(triangles));
  } catch (const InvalidMesh& error) {
    fail(std::string("invalid mesh: ") + error.what());
  }
}

AnyShape parse_shape(const json& value, const json& c) {
  if (!value.is_string()) fail("shape must be a string");
  const std::string& name = value.get_ref<const std::string&>();
  if (name != "mesh" && c.contains("mesh")) fail("\"mesh\" is given but the shape is \"" + name + "\"");
  if (name == "sphere") return Sphere{};
  if (name == "plane") return Plane{};
  if (name == "disk") return Disk{};
  if (name == "box") return Box{};
  if (name == "cylinder") return Cylinder{};
  if (name == "cone") return Cone{};
  if (name == "mesh") return parse_mesh(member(c, "mesh", "case with shape \"mesh\""));
  fail("unknown shape \"" + name + "\" (expected sphere, plane, disk, box, cylinder, cone, mesh)");
}

}  // namespace

Transform parse_transform(const json& value) {
  try {
    if (value.is_object()) {
      if (value.size() == 1 && value.contains("matrix")) return parse_matrix(value["matrix"]);
      fail("transform object must be {\"matrix\": [...]}; a list of steps is an array");
    }
    if (!value.is_array()) fail("transform must be an array of steps or {\"matrix\": ...}");
    Transform result;
    for (std::size_t i = 0; i < value.size(); ++i) {
      result = parse_step(value[i], "transform[" + std::to_string(i) + "]") * result;
    }
    return result;
  } catch (const InvalidTransform& error) {
    fail(std::string("invalid transform: ") + error.what());
  }
}

Case parse_case(const json& value) {
  if (!value.is_object()) fail("a case must be a JSON object");
  Case result;
  result.id = value.contains("id") ? value["id"] : json();
  result.shape = parse_shape(member(value, "shape", "case"), value);
  result.transform = parse_transform(member(value, "transform", "case"));
  result.ray = parse_ray(member(value, "ray", "case"));
  return result;
}

const std::vector<std::string>& shape_names() {
  static const std::vector<std::string> names{Sphere::name, Plane::name,  Disk::name, Box::name,
                                              Cylinder::name, Cone::name, Mesh::name};
  return names;
}

std::string shape_name(const AnyShape& shape) {
  return std::visit([](const auto& s) { return std::string(s.name); }, shape);
}

nlohmann::ordered_json shape_json(const AnyShape& shape) {
  nlohmann::ordered_json out;
  out["shape"] = shape_name(shape);
  if (const auto* mesh = std::get_if<Mesh>(&shape)) {
    auto& vertices = out["mesh"]["vertices"] = nlohmann::ordered_json::array();
    for (const Eigen::Vector3d& v : mesh->vertices()) vertices.push_back({v.x(), v.y(), v.z()});
    auto& faces = out["mesh"]["faces"] = nlohmann::ordered_json::array();
    for (const Mesh::Face& f : mesh->faces()) faces.push_back({f[0], f[1], f[2]});
  }
  return out;
}

nlohmann::ordered_json answer_json(const json& id, const std::optional<Hit>& hit) {
  nlohmann::ordered_json out;
  out["id"] = id;
  out["hit"] = hit.has_value();
  if (hit) {
    out["t"] = hit->t;
    out["point"] = {hit->point.x(), hit->point.y(), hit->point.z()};
    out["normal"] = {hit->normal.x(), hit->normal.y(), hit->normal.z()};
  }
  return out;
}

std::string dump_line(const nlohmann::ordered_json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

namespace {

/// Deepest nesting of arrays and objects in a JSON text, brackets inside strings not counted;
/// stops counting past `limit`. nlohmann's parser and destructor recurse per level, so a line
/// nested 10⁵ deep would overflow the stack: such lines are refused before parsing.
int nesting_depth(const std::string& text, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char ch : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (ch == '\\') {
        escaped = true;
      } else if (ch == '"') {
        in_string = false;
      }
    } else if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (ch == ']' || ch == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

std::variant<Case, nlohmann::ordered_json> read_case(const std::string& line, long line_number) {
  json id;
  if (nesting_depth(line, k_max_nesting) > k_max_nesting) {
    return nlohmann::ordered_json{
        {"id", id}, {"line", line_number},
        {"error", "JSON nested deeper than " + std::to_string(k_max_nesting) + " levels (a case needs 4)"}};
  }
  try {
    const json value = json::parse(line);
    if (value.is_object() && value.contains("id")) id = value["id"];
    return parse_case(value);
  } catch (const json::exception& error) {
    return nlohmann::ordered_json{{"id", id}, {"line", line_number},
                                  {"error", std::string("not valid JSON: ") + error.what()}};
  } catch (const CaseError& error) {
    return nlohmann::ordered_json{{"id", id}, {"line", line_number}, {"error", error.what()}};
  }
}

void for_each_case(std::istream& in, const std::function<void(const Case&, long)>& on_case,
                   const std::function<void(const nlohmann::ordered_json&)>& on_refused) {
  long line_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto parsed = read_case(line, line_number);
    if (auto* c = std::get_if<Case>(&parsed)) {
      on_case(*c, line_number);
    } else {
      on_refused(std::get<nlohmann::ordered_json>(parsed));
    }
  }
}

long eval_stream(std::istream& in, std::ostream& out, const LineWriter& write) {
  long refused = 0;
  const auto refuse = [&](const nlohmann::ordered_json& error) {
    ++refused;
    out << dump_line(error) << '\n';
  };
  for_each_case(
      in,
      [&](const Case& c, long line_number) {
        try {
          out << dump_line(write(c)) << '\n';
        } catch (const CaseError& error) {
          refuse({{"id", c.id}, {"line", line_number}, {"error", error.what()}});
        }
      },
      refuse);
  return refused;
}

long eval_stream(std::istream& in, std::ostream& out, const Evaluator& evaluate) {
  return eval_stream(in, out, LineWriter([&](const Case& c) { return answer_json(c.id, evaluate(c)); }));
}

}  // namespace rayform::cases
