#pragma once

/**
 * @file
 * The x86 intrinsics, included before xsimd (cell/cell_model.h) and Eigen (coupling/smoothness.cc)
 * so that the compiler's defect below is silenced for the compiler's header alone.
 *
 * GCC 12's own <avx512fintrin.h> implements _mm512_undefined_pd() and its siblings as a
 * self-initialized local (`__m512d __Y = __Y;`). Under -march=native on an AVX-512 machine, every
 * xsimd or Eigen kernel that calls one (exp, rounding, shifts, horizontal sums) and is inlined into
 * musculus code makes -Wuninitialized / -Wmaybe-uninitialized report that local: a warning about
 * the compiler's header, not about musculus. The two warnings are off only for the lines of that
 * header, and only if this file is its first inclusion in the translation unit (else the warnings
 * show again, and MUSCULUS_WERROR fails the build); an uninitialized variable of musculus, even a
 * Batch read inside xsimd, is still reported.
 */
#if defined(__AVX512F__) && defined(__GNUC__) && !defined(__clang__)
#  pragma GCC diagnostic push
#  pragma GCC diagnostic ignored "-Wuninitialized"
#  pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#  include <immintrin.h>
#  pragma GCC diagnostic pop
#endif
