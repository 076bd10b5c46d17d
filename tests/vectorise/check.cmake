# Compiles tests/vectorise/update_beams_tu.cpp for one model and scalar with the
# examples' vectorising flags on the AVX2 baseline (x86-64-v3, what most users'
# machines have) and fails unless GCC's report says the loop of update_beams
# (beam_arrays.hpp) was vectorised.  No timing: the compiler's own report.
execute_process(
  COMMAND ${CXX} -std=c++17 -O3 -DNDEBUG -march=x86-64-v3 -fno-math-errno -fno-trapping-math
          -I${INCLUDE} -I${EIGEN} "-DDBM_EFFECTS=${EFFECTS}" -DDBM_SCALAR=${SCALAR}
          -fopt-info-vec-optimized -c ${SOURCE} -o ${OUTPUT}
  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE report)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "compilation failed:\n${report}")
endif()
string(REGEX MATCH "beam_arrays\\.hpp:[0-9]+:[0-9]+: optimized: loop vectorized using [0-9]+ byte vectors"
       hit "${report}")
if(NOT hit)
  message(FATAL_ERROR "the beam loop of update_beams<model<${EFFECTS}>, ${SCALAR}> was not vectorised "
                      "(-march=x86-64-v3 -O3 -fno-math-errno -fno-trapping-math); the report:\n${report}")
endif()
message(STATUS "update_beams<model<${EFFECTS}>, ${SCALAR}>: ${hit}")
