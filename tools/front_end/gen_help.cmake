# Writes OUT: the output of `FULL --help` as a C++ raw string literal.
execute_process(COMMAND ${FULL} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FULL} --help failed (${rc})")
endif()
file(WRITE ${OUT} "R\"pathwarp_help(${help})pathwarp_help\"\n")
