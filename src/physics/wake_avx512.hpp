#pragma once
// AVX-512 row kernel of the wake (docs/model.md section 5), used where the compiler targets AVX-512F
// and DQ. Each source is one 64-byte record {x, y, z, e_Ux, e_Uy, e_Uz, k, A0}: eight partners are
// eight aligned loads and an 8x8 transpose in registers instead of eight gathers, and exp is
// evaluated inline (no call that spills every vector register). Same formulas and masking as
// the portable loop in wake.cpp; the test Wake.GatherKernelMatchesReferenceForm covers both.
#if defined(__AVX512F__) && defined(__AVX512DQ__) && !defined(SONODEM_NO_AVX512)
#define SONODEM_WAKE_AVX512 1
#include <immintrin.h>

#include <cstdint>

#include "core/neighbours.hpp"

namespace sonodem::avx512 {

// exp(x) for -700 <= x <= 0: 2^n P(r), r = x - n ln 2 (Cody-Waite), P the degree-12 Taylor
// polynomial; relative error below 4e-16 on the whole range (checked against std::exp).
inline __m512d exp_nonpositive(__m512d x) {
  x = _mm512_max_pd(x, _mm512_set1_pd(-700.0));
  const __m512d n = _mm512_roundscale_pd(_mm512_mul_pd(x, _mm512_set1_pd(1.4426950408889634)),
                                         _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512d r = _mm512_fnmadd_pd(n, _mm512_set1_pd(0.6931471803691238), x);
  r = _mm512_fnmadd_pd(n, _mm512_set1_pd(1.9082149292705877e-10), r);
  static constexpr double c[] = {1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0, 1.0 / 362880.0,
                                 1.0 / 40320.0,     1.0 / 5040.0,     1.0 / 720.0,     1.0 / 120.0,
                                 1.0 / 24.0,        1.0 / 6.0,        0.5,             1.0,
                                 1.0};
  __m512d p = _mm512_set1_pd(c[0]);
  for (int k = 1; k < 13; ++k) p = _mm512_fmadd_pd(p, r, _mm512_set1_pd(c[k]));
  const __m512i bits = _mm512_slli_epi64(_mm512_add_epi64(_mm512_cvtpd_epi64(n), _mm512_set1_epi64(1023)), 52);
  return _mm512_mul_pd(p, _mm512_castsi512_pd(bits));
}

// Transposes 8 records of 8 doubles (r[k] = record k) into 8 vectors of one field each.
inline void transpose8(__m512d r[8]) {
  __m512d t[8], u[8];
  for (int k = 0; k < 4; ++k) {
    t[2 * k] = _mm512_unpacklo_pd(r[2 * k], r[2 * k + 1]);
    t[2 * k + 1] = _mm512_unpackhi_pd(r[2 * k], r[2 * k + 1]);
  }
  // u[0]: fields 0,4 of rows 0-3; u[1]: 2,6; u[2]: 1,5; u[3]: 3,7; u[4..7] the same for rows 4-7.
  for (int h = 0; h < 2; ++h) {
    u[4 * h + 0] = _mm512_shuffle_f64x2(t[4 * h + 0], t[4 * h + 2], 0x88);
    u[4 * h + 1] = _mm512_shuffle_f64x2(t[4 * h + 0], t[4 * h + 2], 0xdd);
    u[4 * h + 2] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], 0x88);
    u[4 * h + 3] = _mm512_shuffle_f64x2(t[4 * h + 1], t[4 * h + 3], 0xdd);
  }
  r[0] = _mm512_shuffle_f64x2(u[0], u[4], 0x88);
  r[4] = _mm512_shuffle_f64x2(u[0], u[4], 0xdd);
  r[2] = _mm512_shuffle_f64x2(u[1], u[5], 0x88);
  r[6] = _mm512_shuffle_f64x2(u[1], u[5], 0xdd);
  r[1] = _mm512_shuffle_f64x2(u[2], u[6], 0x88);
  r[5] = _mm512_shuffle_f64x2(u[2], u[6], 0xdd);
  r[3] = _mm512_shuffle_f64x2(u[3], u[7], 0x88);
  r[7] = _mm512_shuffle_f64x2(u[3], u[7], 0xdd);
}

// The image shifts of 8 packed entries along one axis [m]: a lookup in the list's table of shifts,
// so that they are the very doubles (image L) the builder computed; a permutation within one
// register for images within 3 box edges, else a gather from the table (tiny boxes only).
inline __m512d shifts(__m512i words, __m512i field_mask, __m128i at, __m512d table8, const double* table, bool small) {
  const __m512i field = _mm512_and_si512(_mm512_srl_epi64(words, at), field_mask);
  return small ? _mm512_permutexvar_pd(field, table8) : _mm512_i64gather_pd(field, table, 8);
}

// What the first pass of wake_row leaves for the second, for eight partners.
struct alignas(64) WakeBatch {
  double dx[8], dy[8], dz[8];     // r = x_i - x_j [m]
  double ex[8], ey[8], ez[8];     // e_U of the source
  double kr[8], a[8], c[8];       // k r, k r (1 - c), c = cos(angle between r and e_U)
  double inv_r[8], a0[8], k[8];   // 1/r [1/m] (0 outside), A0 (0 outside) [m^3/s], k [1/m]
};
inline constexpr int kWakeChunk = 8;  // batches per pass: 64 partners, 6 KB (stays in L1)

// What the first pass needs of the list's packing, set once per row.
struct WakeRowConstants {
  __m512d table;  // the list's shifts [m]
  __m512i field_mask;
  __m128i at_x, at_y, at_z;
  bool small;
  explicit WakeRowConstants(const PackedEntries& e)
      : table(_mm512_loadu_pd(e.shift_of)), field_mask(_mm512_set1_epi64(e.field_mask)),
        at_x(_mm_cvtsi32_si128(e.image_shift)), at_y(_mm_cvtsi32_si128(e.image_shift + e.image_bits)),
        at_z(_mm_cvtsi32_si128(e.image_shift + 2 * e.image_bits)), small(e.image_bits <= 3) {}
};

// Pass one for partners q .. q+7: geometry up to the exponent. Returns the lanes inside r_c.
inline __mmask8 wake_geometry(const double* __restrict rec, const PackedEntries& e, const WakeRowConstants& k,
                              __m512d vxi, __m512d vyi, __m512d vzi, std::int64_t q, std::int64_t ke, __m512d vrc2,
                              WakeBatch& b) {
  const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
  const __m512d table = k.table;
  const bool small = k.small;
  const __m512i field_mask = k.field_mask;
  const __m128i at_x = k.at_x, at_y = k.at_y, at_z = k.at_z;
  __m512d r[8];
  for (int k = 0; k < 8; ++k) r[k] = _mm512_load_pd(rec + 8 * static_cast<std::size_t>(e.word[q + k] & e.index_mask));
  transpose8(r);  // r[0..7] = x, y, z, e_Ux, e_Uy, e_Uz, k, A0
  const __m512i words = _mm512_cvtepu32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(e.word + q)));
  const __m512d dx = _mm512_sub_pd(_mm512_sub_pd(vxi, r[0]), shifts(words, field_mask, at_x, table, e.shift_of, small));
  const __m512d dy = _mm512_sub_pd(_mm512_sub_pd(vyi, r[1]), shifts(words, field_mask, at_y, table, e.shift_of, small));
  const __m512d dz = _mm512_sub_pd(_mm512_sub_pd(vzi, r[2]), shifts(words, field_mask, at_z, table, e.shift_of, small));
  const __m512d r2 = _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dz, dz)));
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const __mmask8 valid = _mm512_cmplt_epi64_mask(lane, _mm512_set1_epi64(ke - q));
  const __mmask8 inside = valid & _mm512_cmp_pd_mask(r2, vrc2, _CMP_LE_OQ) & _mm512_cmp_pd_mask(r[7], zero, _CMP_NEQ_OQ);
  if (inside == 0) return inside;
  const __m512d rr = _mm512_sqrt_pd(r2);
  const __m512d inv_r = _mm512_maskz_div_pd(inside, one, rr);
  const __m512d c = _mm512_mul_pd(_mm512_fmadd_pd(dx, r[3], _mm512_fmadd_pd(dy, r[4], _mm512_mul_pd(dz, r[5]))), inv_r);
  const __m512d kr = _mm512_mul_pd(r[6], rr);
  _mm512_store_pd(b.dx, dx); _mm512_store_pd(b.dy, dy); _mm512_store_pd(b.dz, dz);
  _mm512_store_pd(b.ex, r[3]); _mm512_store_pd(b.ey, r[4]); _mm512_store_pd(b.ez, r[5]);
  _mm512_store_pd(b.kr, kr); _mm512_store_pd(b.a, _mm512_mul_pd(kr, _mm512_sub_pd(one, c))); _mm512_store_pd(b.c, c);
  _mm512_store_pd(b.inv_r, inv_r); _mm512_store_pd(b.a0, _mm512_maskz_mov_pd(inside, r[7])); _mm512_store_pd(b.k, r[6]);
  return inside;
}

// Pass two for one batch: the wake of its partners, added to w (lanes outside have a0 = 0).
inline void wake_field(const WakeBatch& b, double sigma, __m512d w[3]) {
  const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
  const __m512d a = _mm512_load_pd(b.a), c = _mm512_load_pd(b.c), kr = _mm512_load_pd(b.kr);
  const __m512d inv_r = _mm512_load_pd(b.inv_r), a0 = _mm512_load_pd(b.a0);
  const __m512d e = exp_nonpositive(_mm512_sub_pd(zero, a));
  // 1 - E: the series to a^5 below a = 1e-3, where 1 - E would lose digits.
  __m512d series = _mm512_set1_pd(1.0 / 120.0);
  series = _mm512_fnmadd_pd(a, series, _mm512_set1_pd(1.0 / 24.0));
  series = _mm512_fnmadd_pd(a, series, _mm512_set1_pd(1.0 / 6.0));
  series = _mm512_fnmadd_pd(a, series, _mm512_set1_pd(0.5));
  series = _mm512_mul_pd(a, _mm512_fnmadd_pd(a, series, one));
  const __mmask8 small = _mm512_cmp_pd_mask(a, _mm512_set1_pd(1e-3), _CMP_LT_OQ);
  const __m512d one_minus_e = _mm512_mask_blend_pd(small, _mm512_sub_pd(one, e), series);
  const __m512d w_r = _mm512_mul_pd(_mm512_mul_pd(a0, _mm512_mul_pd(inv_r, inv_r)),
                                    _mm512_fnmadd_pd(_mm512_mul_pd(e, kr), _mm512_add_pd(one, c), one_minus_e));
  const __m512d w_t = _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(sigma), a0),
                                    _mm512_mul_pd(_mm512_mul_pd(_mm512_load_pd(b.k), e), inv_r));
  const __m512d radial = _mm512_mul_pd(_mm512_fmadd_pd(w_t, c, w_r), inv_r);
  w[0] = _mm512_add_pd(w[0], _mm512_fnmadd_pd(w_t, _mm512_load_pd(b.ex), _mm512_mul_pd(radial, _mm512_load_pd(b.dx))));
  w[1] = _mm512_add_pd(w[1], _mm512_fnmadd_pd(w_t, _mm512_load_pd(b.ey), _mm512_mul_pd(radial, _mm512_load_pd(b.dy))));
  w[2] = _mm512_add_pd(w[2], _mm512_fnmadd_pd(w_t, _mm512_load_pd(b.ez), _mm512_mul_pd(radial, _mm512_load_pd(b.dz))));
}

// Wake at particle (xi, yi, zi) from entries kb .. ke-1; reads up to 7 entries of padding past ke.
// Two passes over chunks of the row (geometry, then the field), so that the long chain of one
// batch (transpose, square root, division, exponential) overlaps with the next batches'.
inline std::uint64_t wake_row(const double* __restrict rec, const PackedEntries& e, double xi, double yi, double zi,
                              std::int64_t kb, std::int64_t ke, double rc2, double sigma, double* w) {
  const __m512d vxi = _mm512_set1_pd(xi), vyi = _mm512_set1_pd(yi), vzi = _mm512_set1_pd(zi), vrc2 = _mm512_set1_pd(rc2);
  __m512d sum[3] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
  std::uint64_t count = 0;
  const WakeRowConstants constants(e);
  WakeBatch batch[kWakeChunk];
  __mmask8 inside[kWakeChunk];
  for (std::int64_t q0 = kb; q0 < ke; q0 += 8 * kWakeChunk) {
    int batches = 0;
    for (std::int64_t q = q0; q < ke && batches < kWakeChunk; q += 8, ++batches)
      inside[batches] = wake_geometry(rec, e, constants, vxi, vyi, vzi, q, ke, vrc2, batch[batches]);
    for (int j = 0; j < batches; ++j) {
      if (inside[j] == 0) continue;
      wake_field(batch[j], sigma, sum);
      count += static_cast<std::uint64_t>(__builtin_popcount(inside[j]));
    }
  }
  w[0] = _mm512_reduce_add_pd(sum[0]);
  w[1] = _mm512_reduce_add_pd(sum[1]);
  w[2] = _mm512_reduce_add_pd(sum[2]);
  return count;
}

}  // namespace sonodem::avx512
#endif
