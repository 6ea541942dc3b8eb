# Private build settings for the project's own targets: warnings (optionally as errors), strict
# floating point, and the CPU target. Third-party headers come in as SYSTEM and are not warned about.
add_library(rayform_build_settings INTERFACE)
target_compile_options(rayform_build_settings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wshadow
  $<$<BOOL:${RAYFORM_WERROR}>:-Werror>
  -ffp-contract=off
  # GCC 12 reports '__Y may be used uninitialized' inside its own AVX-512 intrinsic headers when
  # Eigen's reductions are inlined into our code (GCC bug 105593): a false positive we cannot fix.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(RAYFORM_NATIVE)
  target_compile_options(rayform_build_settings INTERFACE -march=native)
endif()
