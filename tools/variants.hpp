// The named ways `rayform` can answer a case: kernel modes, baselines and (when built) the reference.
#pragma once

#include <string>
#include <vector>

#include "cases.hpp"

namespace rayform::cases {

/// Names accepted by --mode, in the order they are listed to users.
std::vector<std::string> variant_names();

/// The evaluator for a variant name; throws std::invalid_argument for an unknown one.
Evaluator evaluator(const std::string& name);

/// The result line of a variant: answer_json, and for "certified" also "t_lo", "t_hi" (for a
/// hit) and "exact_fallback".
LineWriter line_writer(const std::string& name);

}  // namespace rayform::cases
