# Options and compiler flags of slipwalk's own targets.

option(SLIPWALK_WERROR "Treat warnings on slipwalk's own targets as errors" ON)
option(SLIPWALK_NATIVE "Compile for this machine's CPU (-march=native)" ON)

# Flags for every slipwalk target. -ffp-contract=off keeps a*b+c two roundings everywhere: GCC
# would otherwise fuse some of them into FMAs and not others, and the scalar walker and the
# lockstep batch of the scan must round alike to give bit-identical results.
function(slipwalk_target_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -ffp-contract=off)
  if(SLIPWALK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SLIPWALK_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
    # GCC 12's own AVX-512 intrinsics (_mm512_extractf64x4_pd, inlined from Eigen) trip its
    # -Wmaybe-uninitialized: GCC bug 105593, fixed in GCC 13.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()
