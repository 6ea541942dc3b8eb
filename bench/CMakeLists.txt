find_package(benchmark REQUIRED)

add_executable(bench_sphere bench_sphere.cpp)
target_link_libraries(bench_sphere PRIVATE rayform::kernel benchmark::benchmark_main rayform_build_settings)
