# Whether std::experimental::simd computes what the lockstep lanes need, with this compiler and
# the flags of slipwalk's targets: a try-run of cmake/simd_check.cpp. Where it does not (or the
# header is missing), the core is built with SLIPWALK_SIMD=0: every walker then runs in a lane
# of its own, slower but with the same results. clang 14 with libstdc++ 12 and -march=native
# on AVX-512 is such a case: there `where(mask, pack) = x` does nothing.
function(slipwalk_check_simd result)
  if(CMAKE_CROSSCOMPILING)
    set(${result} ON PARENT_SCOPE) # nothing to run here; the header's presence decides
    return()
  endif()
  set(flags -ffp-contract=off)
  if(SLIPWALK_NATIVE)
    list(APPEND flags -march=native)
  endif()
  try_run(run_status compiles ${CMAKE_BINARY_DIR}/simd_check ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/simd_check.cpp
          COMPILE_DEFINITIONS ${flags} -O2
          CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON
          COMPILE_OUTPUT_VARIABLE compile_output)
  if(compiles AND run_status EQUAL 0)
    set(${result} ON PARENT_SCOPE)
  elseif(NOT compiles)
    message(STATUS "std::experimental::simd: not available with this compiler")
    set(${result} OFF PARENT_SCOPE)
  else()
    message(WARNING "std::experimental::simd computes wrong results with this compiler and flags "
                    "(${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${flags}): the lockstep runs "
                    "one lane per walker (SLIPWALK_SIMD=0); results are the same, the scan slower")
    set(${result} OFF PARENT_SCOPE)
  endif()
endfunction()
