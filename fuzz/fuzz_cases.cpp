// libFuzzer target: the JSON-lines case parser and every kernel mode behind `rayform eval`.
// Invariants, whatever the bytes: no crash, no exception out of eval_stream, exactly one output
// line per non-blank input line, and every output line valid JSON holding "hit" or "error".
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cases.hpp"
#include "variants.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_cases invariant broken: %s\n%s\n", what, detail.c_str());
  std::abort();
}

long non_blank_lines(const std::string& input) {
  std::istringstream in(input);
  std::string line;
  long count = 0;
  while (std::getline(in, line)) count += line.find_first_not_of(" \t\r") != std::string::npos;
  return count;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const long expected = non_blank_lines(input);
  for (const char* mode : {"fast", "accurate", "certified"}) {
    std::istringstream in(input);
    std::ostringstream out;
    rayform::cases::eval_stream(in, out, rayform::cases::line_writer(mode));
    std::istringstream lines(out.str());
    std::string line;
    long count = 0;
    while (std::getline(lines, line)) {
      ++count;
      const auto value = nlohmann::json::parse(line, nullptr, false);
      if (value.is_discarded() || !value.is_object()) fail("an output line is not a JSON object", line);
      if (!value.contains("hit") && !value.contains("error")) fail("an output line has neither hit nor error", line);
    }
    if (count != expected) fail("output lines differ from non-blank input lines", mode);
  }
  return 0;
}
