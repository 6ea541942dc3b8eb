# Checks the exit status contract of `rayform eval`: 0 when every line was evaluated, 1 when any
# line was refused, 2 for a usage error. Run as: cmake -DRAYFORM=... -DDATA=... -P this file.
function(expect_status expected)
  execute_process(COMMAND ${RAYFORM} ${ARGN} RESULT_VARIABLE status OUTPUT_QUIET ERROR_QUIET)
  if(NOT status EQUAL expected)
    message(FATAL_ERROR "rayform ${ARGN}: exit status ${status}, expected ${expected}")
  endif()
endfunction()

expect_status(0 eval ${DATA}/good.jsonl)
expect_status(1 eval ${DATA}/mixed.jsonl)
expect_status(2 eval ${DATA}/no-such-file.jsonl)
expect_status(2 eval --mode no-such-mode ${DATA}/good.jsonl)
expect_status(2 no-such-command)
expect_status(0 example)
