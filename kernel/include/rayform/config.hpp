// Compiler-specific attributes of the kernel, behind RAYFORM_ macros.
#pragma once

/// Forces inlining of the small functions on the per-ray path. GCC otherwise keeps the sphere's
/// root solver out of line (it is a template with several returns), and the call costs more
/// than the arithmetic it wraps.
#if defined(__GNUC__) || defined(__clang__)
#define RAYFORM_INLINE inline __attribute__((always_inline))
#else
#define RAYFORM_INLINE inline
#endif

/// The same for a lambda, written after its parameter list: `[&](int x) RAYFORM_INLINE_LAMBDA {`.
#if defined(__GNUC__) || defined(__clang__)
#define RAYFORM_INLINE_LAMBDA __attribute__((always_inline))
#else
#define RAYFORM_INLINE_LAMBDA
#endif

/// Tells the optimiser that `condition` holds, so that it folds the branches it decides: the
/// caller must make sure it does (undefined behaviour otherwise).
#if defined(__GNUC__) || defined(__clang__)
#define RAYFORM_ASSUME(condition)          \
  do {                                       \
    if (!(condition)) __builtin_unreachable(); \
  } while (false)
#else
#define RAYFORM_ASSUME(condition) ((void)0)
#endif
