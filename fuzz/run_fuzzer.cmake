# Runs a libFuzzer target for a fixed time on a scratch corpus seeded from the repository's.
# Arguments: -DFUZZER=<executable> -DSEEDS=<seed corpus dir> -DWORK=<scratch dir> -DSECONDS=<n>.
# -timeout is per input and only catches hangs. The slowest known input, the seed corpus's
# slow-exact-huge-magnitudes (exact rationals on magnitudes near 10^231), took 27.5–51 s under
# ASan, UBSan and libFuzzer's instrumentation on the project's Intel machine while the exact
# fallback used Boost's header-only cpp_rational, which the sanitizers instrument; on GMP's
# rationals it takes 0.14 s. 120 s stays: it fails a hang and no real input comes near it.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=120 -rss_limit_mb=4096 -print_final_stats=1
                        ${WORK} ${SEEDS}
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${FUZZER} found a failing input (exit ${status}); it is saved as crash-* in the working directory")
endif()
