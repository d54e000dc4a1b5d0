#pragma once

// GCC 12 reports -W(maybe-)uninitialized inside its own AVX-512 intrinsic headers when
// Eigen's packet code is inlined with -march=native (the `__m256d __Y = __Y;` idiom of
// _mm256_undefined_pd, a known false positive). The warning is attributed to the
// intrinsic header's lines, so silencing it while those headers are first read hides
// only that case; it works only if every file reaches Eigen through this header (the
// first inclusion counts), so the package includes <Eigen/Core> nowhere else.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wunused-variable"  // Eigen 3.4 AVX PacketMath.h, with -I instead of -isystem
#endif
#include <Eigen/Core>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
