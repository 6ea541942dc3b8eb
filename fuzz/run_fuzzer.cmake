# Runs a libFuzzer target for a fixed time on a scratch corpus seeded from the repository's.
# Arguments: -DFUZZER=<executable> -DSEEDS=<seed corpus dir> -DWORK=<scratch dir> -DSECONDS=<n>.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=20 -rss_limit_mb=4096 -print_final_stats=1
                        ${WORK} ${SEEDS}
                RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${FUZZER} found a failing input (exit ${status}); it is saved as crash-* in the working directory")
endif()
