# libFuzzer targets (Clang only): fuzz_kernel (bit patterns in the matrix and the ray),
# fuzz_suites (the suites' cases moved by ulps), fuzz_cases (bytes into `rayform eval`).
# CTest runs each for RAYFORM_FUZZ_SECONDS on a scratch corpus seeded from
# fuzz/corpus/<target>; label `fuzz`. A longer run by hand:
#   build-asan/bin/fuzz_kernel -max_total_time=600 fuzz/corpus/kernel
# 60: chosen when fuzz_kernel's slowest seed alone took 27.5–51 s under the sanitizers (Boost's
# cpp_rational in the exact fallback); on GMP's rationals it takes 0.14 s (run_fuzzer.cmake), so
# the 60 s now go to fuzzing, some thousands of inputs per target.
set(RAYFORM_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs under CTest")

function(rayform_add_fuzzer name corpus)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE rayform_build_settings)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${name}> -DSEEDS=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}-corpus -DSECONDS=${RAYFORM_FUZZ_SECONDS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  set_tests_properties(${name} PROPERTIES LABELS fuzz WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

if(TARGET rayform_cases)
  rayform_add_fuzzer(fuzz_kernel kernel fuzz_kernel.cpp)
  target_link_libraries(fuzz_kernel PRIVATE rayform_cases)
  rayform_add_fuzzer(fuzz_suites suites fuzz_suites.cpp)
  target_link_libraries(fuzz_suites PRIVATE rayform_cases)
  rayform_add_fuzzer(fuzz_cases cases fuzz_cases.cpp)
  target_link_libraries(fuzz_cases PRIVATE rayform_cases)
endif()
