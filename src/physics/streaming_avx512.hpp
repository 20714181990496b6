#pragma once
// The vector helpers of the AVX-512 form of streaming_row (streaming_row_avx512.cpp; docs/model.md
// 5.2), single precision on eight lanes: an inverse square root by a Newton step, an inline
// logarithm. Where this header defines SONODEM_STREAMING_AVX512, that form replaces the portable
// loop of streaming_wake_kernel.cpp: GCC 12 does not vectorise the portable loop (its
// if-conversion gives up on this body), which then runs scalar. Same formulas and masks in both;
// the test StreamingKernel.RowKernelMatchesPairForm covers whichever is compiled.
#if defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512VL__) && !defined(SONODEM_NO_AVX512)
#define SONODEM_STREAMING_AVX512 1
#include <immintrin.h>

#include <cstdint>
#include <initializer_list>

namespace sonodem::avx512 {

// Single precision, eight lanes (256-bit operations cost half a 512-bit one here).
// 1/sqrt(x) for positive normal x: the 14-bit estimate and one Newton step (28 bits).
inline __m256 rsqrt(__m256 x) {
  const __m256 y = _mm256_rsqrt14_ps(x);
  return _mm256_mul_ps(y, _mm256_fnmadd_ps(_mm256_mul_ps(x, _mm256_set1_ps(0.5f)), _mm256_mul_ps(y, y), _mm256_set1_ps(1.5f)));
}

// ln(x) for positive normal x: x = m 2^e with m in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s),
// s = (m - 1)/(m + 1), |s| <= 0.172, the odd series to s^9 (truncation below 1e-9 of ln m; the
// result is good to the float rounding of ln x, about 1e-7 of |ln x|).
inline __m256 log_positive(__m256 x) {
  __m256 e = _mm256_getexp_ps(x);
  __m256 m = _mm256_getmant_ps(x, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_zero);
  const __mmask8 big = _mm256_cmp_ps_mask(m, _mm256_set1_ps(1.41421356f), _CMP_GT_OQ);
  m = _mm256_mask_mul_ps(m, big, m, _mm256_set1_ps(0.5f));
  e = _mm256_mask_add_ps(e, big, e, _mm256_set1_ps(1.0f));
  const __m256 one = _mm256_set1_ps(1.0f), mp1 = _mm256_add_ps(m, one);
  __m256 r = _mm256_rcp14_ps(mp1);
  r = _mm256_mul_ps(r, _mm256_fnmadd_ps(mp1, r, _mm256_set1_ps(2.0f)));
  const __m256 s = _mm256_mul_ps(_mm256_sub_ps(m, one), r), s2 = _mm256_mul_ps(s, s);
  __m256 p = _mm256_set1_ps(1.0f / 9.0f);
  for (float k : {7.0f, 5.0f, 3.0f, 1.0f}) p = _mm256_fmadd_ps(p, s2, _mm256_set1_ps(1.0f / k));
  return _mm256_fmadd_ps(e, _mm256_set1_ps(0.69314718f), _mm256_mul_ps(_mm256_add_ps(s, s), p));
}

}  // namespace sonodem::avx512
#endif
