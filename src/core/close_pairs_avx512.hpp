#pragma once
// AVX-512 form of the close-pair test of one row (close_pairs.cpp): eight entries at a time, each
// partner one 64-byte record {x, y, z, R, a_xc, a_xs, a_zc, a_zs}, loaded whole and transposed in
// registers (wake_avx512.hpp), the indices of the close entries compress-stored in list order.
// The same arithmetic as the portable loop in close_pairs.cpp: both gave the checkpoints of the
// earlier scalar loop byte for byte (333-particle volume, 1 s). The close-pair tests run whichever
// the build compiles (the kernel wherever -march=native has AVX-512).
#include "physics/wake_avx512.hpp"

#if defined(SONODEM_WAKE_AVX512) && defined(__AVX512VL__)
#define SONODEM_CLOSE_AVX512 1

namespace sonodem::avx512 {

// Entries kb .. ke-1 of row i (its record rec_i; positions, radii and amplitudes in m): writes the
// close ones' indices to hits (room for ke - kb + 8) and returns their count. Close: a2 > contact
// r^2 and d^2 < reach a2, with a2 the squared relative amplitude [m^2], r = R_i + R_j and d the
// mean separation [m]; contact and reach are the dimensionless factors of ClosePairs::select.
inline std::uint32_t close_row(const double* __restrict rec, const PackedEntries& e, const double* rec_i,
                               std::int64_t kb, std::int64_t ke, double contact, double reach,
                               std::uint32_t* __restrict hits) {
  const WakeRowConstants k(e);
  const __m512d xi = _mm512_set1_pd(rec_i[0]), yi = _mm512_set1_pd(rec_i[1]), zi = _mm512_set1_pd(rec_i[2]);
  const __m512d ri = _mm512_set1_pd(rec_i[3]);
  const __m512d a0 = _mm512_set1_pd(rec_i[4]), a1 = _mm512_set1_pd(rec_i[5]);
  const __m512d a2i = _mm512_set1_pd(rec_i[6]), a3 = _mm512_set1_pd(rec_i[7]);
  const __m512d vcontact = _mm512_set1_pd(contact), vreach = _mm512_set1_pd(reach);
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  std::uint32_t found = 0;
  for (std::int64_t q = kb; q < ke; q += 8) {
    __m512d r[8];
    for (int m = 0; m < 8; ++m) r[m] = _mm512_load_pd(rec + 8 * static_cast<std::size_t>(e.word[q + m] & e.index_mask));
    transpose8(r);  // x, y, z, R, then the four amplitudes
    const __m256i w32 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(e.word + q));
    const __m512i words = _mm512_cvtepu32_epi64(w32);
    const __m512d d0 = _mm512_sub_pd(a0, r[4]), d1 = _mm512_sub_pd(a1, r[5]);
    const __m512d d2 = _mm512_sub_pd(a2i, r[6]), d3 = _mm512_sub_pd(a3, r[7]);
    const __m512d a2 = _mm512_fmadd_pd(d3, d3, _mm512_fmadd_pd(d2, d2, _mm512_fmadd_pd(d1, d1, _mm512_mul_pd(d0, d0))));
    const __m512d rr = _mm512_add_pd(ri, r[3]);
    const __m512d dx = _mm512_sub_pd(_mm512_sub_pd(xi, r[0]), shifts(words, k.field_mask, k.at_x, k.table, e.shift_of, k.small));
    const __m512d dy = _mm512_sub_pd(_mm512_sub_pd(yi, r[1]), shifts(words, k.field_mask, k.at_y, k.table, e.shift_of, k.small));
    const __m512d dz = _mm512_sub_pd(_mm512_sub_pd(zi, r[2]), shifts(words, k.field_mask, k.at_z, k.table, e.shift_of, k.small));
    const __m512d d_2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dx, dx)));
    const __mmask8 valid = _mm512_cmplt_epi64_mask(lane, _mm512_set1_epi64(ke - q));
    const __mmask8 close = valid &
                           _mm512_cmp_pd_mask(a2, _mm512_mul_pd(_mm512_mul_pd(vcontact, rr), rr), _CMP_GT_OQ) &
                           _mm512_cmp_pd_mask(d_2, _mm512_mul_pd(vreach, a2), _CMP_LT_OQ);
    if (close == 0) continue;
    const __m256i index = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(q)), _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0));
    _mm256_mask_compressstoreu_epi32(hits + found, close, index);
    found += static_cast<std::uint32_t>(__builtin_popcount(close));
  }
  return found;
}

}  // namespace sonodem::avx512
#endif
