// Built-in, seeded case suites written in the JSON-lines case format.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "cases.hpp"

namespace rayform::cases {

/// Names of the suites `rayform generate` knows.
std::vector<std::string> suite_names();

/// `count` cases of the named suite, deterministic in `seed`, as JSON case objects.
/// benign: M = Tr·Rz·Ry·Rx·Sc with log-uniform scales in [0.1, 10], angles uniform in
/// (−180°, 180°), centres within 10 of the origin; rays from ten object sizes away, half aimed
/// inside the object (they hit), half at its bounding cube. Throws std::invalid_argument for an
/// unknown suite.
std::vector<nlohmann::ordered_json> suite_json(const std::string& suite, std::size_t count,
                                              std::uint64_t seed);

/// The same cases parsed, as the tests and benchmarks use them: exactly what
/// `rayform generate` writes.
std::vector<Case> suite_cases(const std::string& suite, std::size_t count, std::uint64_t seed);

/// Writes the cases of suite_json, one JSON line each.
void write_suite(std::ostream& out, const std::string& suite, std::size_t count, std::uint64_t seed);

}  // namespace rayform::cases
