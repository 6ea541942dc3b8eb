// The JSON-lines case format of `rayform eval`/`check`: parsing cases, printing answers.
#pragma once

#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "rayform/rayform.hpp"

namespace rayform::cases {

/// A case line that cannot be evaluated; the message says what is wrong and where.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The primitives the case format knows; one alternative per canonical shape.
using AnyShape = std::variant<Sphere, Plane, Disk, Box, Cylinder, Cone, Mesh>;

/// The case-format names of the shapes, in AnyShape's order.
const std::vector<std::string>& shape_names();

/// The name of a shape ("sphere", ..., "mesh").
std::string shape_name(const AnyShape& shape);

/// The JSON members that describe a shape in a case: {"shape": name} and, for a mesh,
/// "mesh": {"vertices": [...], "faces": [...]}.
nlohmann::ordered_json shape_json(const AnyShape& shape);

/// One parsed case: a primitive placed by a transform, and a world ray.
struct Case {
  nlohmann::json id;  ///< echoed back as given (string, number or null)
  AnyShape shape;
  Transform transform;
  Ray ray;
};

/// The transform of a case: a list of steps applied first to last ({"scale":[x,y,z]},
/// {"rotate_x":deg}, {"rotate_y":deg}, {"rotate_z":deg}, {"translate":[x,y,z]}) or
/// {"matrix":[[...],[...],[...]]} with the object-to-world rows. Throws CaseError.
Transform parse_transform(const nlohmann::json& value);

/// A whole case object (see docs/format.md). Throws CaseError.
Case parse_case(const nlohmann::json& value);

/// A variant's answer to one case: a hit or a miss. Throwing CaseError refuses the case.
using Evaluator = std::function<std::optional<Hit>(const Case&)>;

/// The result line of a case: {"id","hit":true,"t","point","normal"} or {"id","hit":false}.
nlohmann::ordered_json answer_json(const nlohmann::json& id, const std::optional<Hit>& hit);

/// A JSON value as one line; invalid UTF-8 in strings (e.g. echoed from bad input) is replaced,
/// never thrown on. Doubles print in shortest round-trip form.
std::string dump_line(const nlohmann::ordered_json& value);

/// Deepest nesting of arrays and objects accepted in a case line (a case itself needs 4; the
/// rest is room for structured ids).
inline constexpr int k_max_nesting = 64;

/// Parses one input line into a case, or gives the error line to print in its place.
std::variant<Case, nlohmann::ordered_json> read_case(const std::string& line, long line_number);

/// Reads `in` line by line, skipping blank lines: each case goes to `on_case` with its line
/// number, and each line that cannot be parsed goes to `on_refused` as its error line.
void for_each_case(std::istream& in, const std::function<void(const Case&, long)>& on_case,
                   const std::function<void(const nlohmann::ordered_json&)>& on_refused);

/// A variant's whole result line for one case (for modes that say more than answer_json).
using LineWriter = std::function<nlohmann::ordered_json(const Case&)>;

/// Evaluates every non-blank line of `in`, writing one result line per case, in order. A line
/// that cannot be evaluated gives {"id":..,"line":n,"error":"..."} and the run goes on.
/// Returns the number of refused lines.
long eval_stream(std::istream& in, std::ostream& out, const LineWriter& write);
long eval_stream(std::istream& in, std::ostream& out, const Evaluator& evaluate);

}  // namespace rayform::cases
