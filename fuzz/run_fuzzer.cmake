# Runs a libFuzzer target for a fixed time on a scratch corpus seeded from the repository's.
# Arguments: -DFUZZER=<executable> -DSEEDS=<seed corpus dir> -DWORK=<scratch dir> -DSECONDS=<n>.
# -timeout is per input and only catches hangs: the slowest known input, the seed
# corpus's slow-exact-huge-magnitudes (exact rationals on magnitudes near 10^231), takes 27.5 s
# under ASan, UBSan and libFuzzer's instrumentation on the project's Intel machine (it took
# under 20 s on the AMD one), so 120 s leaves it room on a slower host and still fails a hang.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=120 -rss_limit_mb=4096 -print_final_stats=1
                        ${WORK} ${SEEDS}
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${FUZZER} found a failing input (exit ${status}); it is saved as crash-* in the working directory")
endif()
