#pragma once
/// \file
/// SLIPWALK_INLINE: for the small functions of the per-step path. GCC's heuristics leave some of
/// them out of line once their arguments are packs of 16 lanes (128 bytes), and the calls then
/// pass every pack through memory; forced inline, the step stays in registers.
/// SLIPWALK_INLINE_LAMBDA, after a lambda's parameter list, does the same for a lambda.
#if defined(__GNUC__) || defined(__clang__)
#define SLIPWALK_INLINE [[gnu::always_inline]] inline
#define SLIPWALK_INLINE_LAMBDA __attribute__((always_inline))
#else
#define SLIPWALK_INLINE inline
#define SLIPWALK_INLINE_LAMBDA
#endif
