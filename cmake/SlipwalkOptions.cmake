# Options and compiler flags of slipwalk's own targets.

option(SLIPWALK_WERROR "Treat warnings on slipwalk's own targets as errors" ${PROJECT_IS_TOP_LEVEL})
option(SLIPWALK_NATIVE "Compile for this machine's CPU (-march=native)" ON)

# Flags for every slipwalk target. (-ffp-contract=off, which bit-identity needs, comes with
# slipwalk::core, so that consumers of the package have it too.)
function(slipwalk_target_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(SLIPWALK_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SLIPWALK_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
    # GCC 12's own AVX-512 intrinsics (_mm512_undefined_pd and the extracts built on it,
    # inlined from Eigen) trip its -W(maybe-)uninitialized: GCC bug 105593, fixed in GCC 13.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized -Wno-uninitialized)
    endif()
  endif()
endfunction()
