# The benchmarks read the benign suite through the tool's case library.
if(NOT TARGET rayform_cases)
  message(STATUS "rayform: benchmarks need RAYFORM_BUILD_TOOLS; skipped")
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(bench_sphere bench_sphere.cpp)
target_link_libraries(bench_sphere PRIVATE rayform_cases benchmark::benchmark_main rayform_build_settings)
