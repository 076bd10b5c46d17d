# Compiles tests/vectorise/update_beams_tu.cpp for one model and scalar with the
# examples' vectorising flags on the AVX2 baseline (x86-64-v3, what most users'
# machines have) and fails unless GCC's report says the loop of update_beams
# (beam_arrays.hpp) was vectorised.  No timing: the compiler's own report.
execute_process(
  COMMAND ${CXX} -std=c++17 -O3 -DNDEBUG -march=x86-64-v3 -fno-math-errno -fno-trapping-math
          -I${INCLUDE} -I${EIGEN} "-DDBM_EFFECTS=${EFFECTS}" -DDBM_SCALAR=${SCALAR} "-DDBM_LOOP=${LOOP}"
          -fopt-info-vec-optimized -c ${SOURCE} -o ${OUTPUT}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE report)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "compilation failed:\n${report}")
endif()
# Each loop of update_beams (LOOPS of them: 1 fused; staged: stage 1's two
# halves and the loads, plus, with damage, the openings, the mixed mode and the
# law, plus, with the run-time skip, its test and its short path) must be
# reported vectorised, at its own line.
string(REGEX MATCHALL "beam_arrays\\.hpp:[0-9]+:[0-9]+: optimized: loop vectorized" hits "${report}")
list(REMOVE_DUPLICATES hits)
list(LENGTH hits count)
if(count LESS LOOPS)
  message(FATAL_ERROR "update_beams<model<${EFFECTS}>, ${LOOP}, ${SCALAR}>: ${count} of its ${LOOPS} loops "
                      "vectorised (-march=x86-64-v3 -O3 -fno-math-errno -fno-trapping-math); the report:\n${report}")
endif()
message(STATUS "update_beams<model<${EFFECTS}>, ${LOOP}, ${SCALAR}>: ${hits}")
