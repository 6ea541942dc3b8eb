// The one Catch2 main shared by every test executable.
// Wide enough that no test name wraps (the longest is 121 characters): Catch2 2.13's console
// reporter wraps by bytes, and a failure under a long name with multi-byte characters (õ, ≤)
// threw std::out_of_range from its line wrapping, so the run aborted without the failure's
// expression and messages.
#define CATCH_CONFIG_CONSOLE_WIDTH 200
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
