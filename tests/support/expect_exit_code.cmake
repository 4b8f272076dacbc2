# cmake -DEXPECTED=N -P expect_exit_code.cmake COMMAND [ARG...]: runs the
# command and fails unless it exits with N (CTest itself can only ask for
# zero, or for any non-zero code with WILL_FAIL).
set(command)
set(i 0)
while(i LESS CMAKE_ARGC)
  if(started)
    list(APPEND command "${CMAKE_ARGV${i}}")
  elseif("${CMAKE_ARGV${i}}" STREQUAL "-P")
    math(EXPR i "${i} + 1")  # the script's own path
    set(started TRUE)
  endif()
  math(EXPR i "${i} + 1")
endwhile()
execute_process(COMMAND ${command} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT "${code}" STREQUAL "${EXPECTED}")
  message(FATAL_ERROR "expected exit code ${EXPECTED}, got ${code}: ${command}")
endif()
message("exit code ${code}, as expected")
