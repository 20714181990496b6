// docs/model.md 5.2: the AVX-512 form of streaming_row (streaming_wake_kernel.hpp), eight partners
// per vector, in two passes over chunks of a row. One pass over a batch of eight would be a chain
// of about 250 cycles (record transpose, square root, logarithm, table index, two table rows,
// transposes, Hermite, Legendre) longer than the out-of-order window, so that batches did not
// overlap: pass one computes the geometry and the table positions of a chunk of batches (short,
// independent iterations), pass two the table rows and the field (likewise).
#include "physics/streaming_wake_kernel.hpp"
#include "physics/streaming_avx512.hpp"
#include "physics/wake_avx512.hpp"

#ifdef SONODEM_STREAMING_AVX512
#include <cmath>
#include <initializer_list>

namespace sonodem {

namespace {

// What pass one leaves for pass two, for eight partners.
struct alignas(64) Batch {
  double dx[8], dy[8], dz[8];  // r = x_i - x_j [m]
  double inv_rr[8], mu[8];     // 1/|r| [1/m], cos theta
  double s[8], scale[8];       // Hermite fraction in the mean table, W Re / rho^2 (0 outside it)
  double sf[8], inv3[8];       // fraction in the first-order table, 1/rho^3
  double a[8], b_r[8], b_i[8];  // Re alpha, Re beta, Im beta [m/s]
  std::int64_t row_at[8], first_at[8];  // offsets of row k in the pool, of node kf in the first-order table
  __mmask8 inside;
};
constexpr int kChunk = 8;  // batches per pass: 64 partners, 7 KB (stays in L1)

struct Constants {
  __m512d rc2, ln_inv_delta, delta, eta_min, inv_h, h, top, f_low, f_inv, f_top;
  __m512d shift_table;
  __m512i field_mask;
  __m128i at_x, at_y, at_z;
  bool small;
};

inline __m512d c(double v) { return _mm512_set1_pd(v); }

// Pass one for partners q .. q+7 (row end ke): geometry, masks, table positions.
inline void geometry(const StreamingRowData& d, const Constants& k, double xi, double yi, double zi, std::int64_t q,
                     std::int64_t ke, Batch& b) {
  using namespace avx512;
  const PackedEntries& pe = d.entries;
  __m512d src[8];  // the eight sources' records (StreamingRowData::records), one field per vector
  for (int l = 0; l < 8; ++l) src[l] = _mm512_load_pd(d.records + 8 * static_cast<std::size_t>(pe.word[q + l] & pe.index_mask));
  transpose8(src);
  const __m512i words = _mm512_cvtepu32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(pe.word + q)));
  const __m512d dx = _mm512_sub_pd(_mm512_sub_pd(c(xi), src[0]), shifts(words, k.field_mask, k.at_x, k.shift_table, pe.shift_of, k.small));
  const __m512d dy = _mm512_sub_pd(_mm512_sub_pd(c(yi), src[1]), shifts(words, k.field_mask, k.at_y, k.shift_table, pe.shift_of, k.small));
  const __m512d dz = _mm512_sub_pd(_mm512_sub_pd(c(zi), src[2]), shifts(words, k.field_mask, k.at_z, k.shift_table, pe.shift_of, k.small));
  __m512d r2 = _mm512_fmadd_pd(dx, dx, _mm512_fmadd_pd(dy, dy, _mm512_mul_pd(dz, dz)));
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const __mmask8 inside = _mm512_cmp_epi64_mask(_mm512_add_epi64(_mm512_set1_epi64(q), lane), _mm512_set1_epi64(ke), _MM_CMPINT_LT) &
                          _mm512_cmp_pd_mask(r2, k.rc2, _CMP_LE_OQ) & _mm512_cmp_pd_mask(r2, _mm512_setzero_pd(), _CMP_GT_OQ);
  b.inside = inside;
  if (inside == 0) return;
  r2 = _mm512_mask_blend_pd(inside, c(1.0), r2);
  // eta = ln(r/delta) = ln(r^2)/2 + ln(1/delta): beside the square root, not after it.
  const __m512d eta = _mm512_fmadd_pd(log_positive(r2), c(0.5), k.ln_inv_delta);
  const __m512d inv_rr = rsqrt(r2);
  const __m512d inv_rho = _mm512_mul_pd(inv_rr, k.delta), inv_rho2 = _mm512_mul_pd(inv_rho, inv_rho);
  // Mean part: row k of the source's class and the fraction towards row k + 1.
  const __m512d x = _mm512_mul_pd(_mm512_sub_pd(eta, k.eta_min), k.inv_h);
  const __mmask8 in_mean = inside & _mm512_cmp_pd_mask(x, _mm512_setzero_pd(), _CMP_GE_OQ) & _mm512_cmp_pd_mask(x, k.top, _CMP_LT_OQ);
  const __m512d xc = _mm512_maskz_mov_pd(in_mean, x);
  const __m512i row = _mm512_cvttpd_epi64(xc);
  _mm512_store_si512(b.row_at, _mm512_add_epi64(_mm512_cvttpd_epi64(src[3]), _mm512_slli_epi64(row, 3)));
  _mm512_store_pd(b.s, _mm512_sub_pd(xc, _mm512_cvtepi64_pd(row)));
  _mm512_store_pd(b.scale, _mm512_maskz_mul_pd(in_mean, src[4], inv_rho2));
  // First-order part: node kf (clamped: the rho -> 0 limit below the table, ~0 above).
  const __m512d xf = _mm512_min_pd(_mm512_max_pd(_mm512_mul_pd(_mm512_sub_pd(eta, k.f_low), k.f_inv), _mm512_setzero_pd()), k.f_top);
  const __m512i kf = _mm512_cvttpd_epi64(xf);
  _mm512_store_si512(b.first_at, _mm512_slli_epi64(kf, 2));
  _mm512_store_pd(b.sf, _mm512_sub_pd(xf, _mm512_cvtepi64_pd(kf)));
  _mm512_store_pd(b.inv3, _mm512_mul_pd(inv_rho2, inv_rho));
  _mm512_store_pd(b.dx, dx); _mm512_store_pd(b.dy, dy); _mm512_store_pd(b.dz, dz);
  _mm512_store_pd(b.inv_rr, inv_rr);
  _mm512_store_pd(b.mu, _mm512_mul_pd(dx, inv_rr));
  _mm512_store_pd(b.a, src[5]); _mm512_store_pd(b.b_r, src[6]); _mm512_store_pd(b.b_i, src[7]);
}

// Pass two for one batch: the table rows, u_s (+ u1), added to w where inside.
inline void field(const StreamingRowData& d, const Constants& k, const double* ft, const Batch& b, __m512d w[3]) {
  using namespace avx512;
  const __m512d one = c(1.0), zero = _mm512_setzero_pd(), h = k.h;
  // Mean part: cubic Hermite between rows k and k + 1 of the source's class (16 consecutive values).
  __m512d r0[8], r1[8];
  for (int l = 0; l < 8; ++l) { r0[l] = _mm512_loadu_pd(d.pool + b.row_at[l]); r1[l] = _mm512_loadu_pd(d.pool + b.row_at[l] + 8); }
  transpose8(r0);
  transpose8(r1);
  const __m512d s = _mm512_load_pd(b.s), s2 = _mm512_mul_pd(s, s), s3 = _mm512_mul_pd(s2, s);
  const __m512d h00 = _mm512_fmadd_pd(c(2.0), s3, _mm512_fmadd_pd(c(-3.0), s2, one));
  const __m512d h10 = _mm512_mul_pd(_mm512_fmadd_pd(c(-2.0), s2, _mm512_add_pd(s3, s)), h);
  const __m512d h01 = _mm512_fmadd_pd(c(-2.0), s3, _mm512_mul_pd(c(3.0), s2));
  const __m512d h11 = _mm512_mul_pd(_mm512_sub_pd(s3, s2), h);
  const __m512d d00 = _mm512_mul_pd(_mm512_fmsub_pd(c(6.0), s2, _mm512_mul_pd(c(6.0), s)), k.inv_h);
  const __m512d d10 = _mm512_fmadd_pd(c(3.0), s2, _mm512_fmadd_pd(c(-4.0), s, one));
  const __m512d d11 = _mm512_fmsub_pd(c(3.0), s2, _mm512_add_pd(s, s));
  __m512d g[kRowModes], gd[kRowModes];
  for (int e = 0; e < kRowModes; ++e) {
    const __m512d g0 = r0[e], q0 = r0[kRowModes + e], g1 = r1[e], q1 = r1[kRowModes + e];
    g[e] = _mm512_fmadd_pd(h00, g0, _mm512_fmadd_pd(h10, q0, _mm512_fmadd_pd(h01, g1, _mm512_mul_pd(h11, q1))));
    gd[e] = _mm512_fmadd_pd(d00, _mm512_sub_pd(g0, g1), _mm512_fmadd_pd(d10, q0, _mm512_mul_pd(d11, q1)));
  }
  const __m512d mu = _mm512_load_pd(b.mu), m = _mm512_mul_pd(mu, mu);
  const auto poly = [&](std::initializer_list<double> coeffs) {  // Horner in m, highest first
    __m512d p = zero;
    for (double a : coeffs) p = _mm512_fmadd_pd(p, m, c(a));
    return p;
  };
  const __m512d p2 = poly({1.5, -0.5}), p4 = poly({35.0 / 8, -30.0 / 8, 3.0 / 8});
  const __m512d p6 = poly({231.0 / 16, -315.0 / 16, 105.0 / 16, -5.0 / 16});
  const __m512d p8 = poly({6435.0 / 128, -12012.0 / 128, 6930.0 / 128, -1260.0 / 128, 35.0 / 128});
  const __m512d dp2 = _mm512_mul_pd(c(3.0), mu), dp4 = _mm512_mul_pd(mu, poly({17.5, -7.5}));
  const __m512d dp6 = _mm512_mul_pd(mu, poly({693.0 / 8, -630.0 / 8, 105.0 / 8}));
  const __m512d dp8 = _mm512_mul_pd(mu, poly({6435.0 / 16, -9009.0 / 16, 3465.0 / 16, -315.0 / 16}));
  const __m512d sr = _mm512_fmadd_pd(_mm512_mul_pd(c(6.0), g[0]), p2,
                     _mm512_fmadd_pd(_mm512_mul_pd(c(20.0), g[1]), p4,
                     _mm512_fmadd_pd(_mm512_mul_pd(c(42.0), g[2]), p6, _mm512_mul_pd(_mm512_mul_pd(c(72.0), g[3]), p8))));
  const __m512d st = _mm512_fmadd_pd(gd[0], dp2, _mm512_fmadd_pd(gd[1], dp4, _mm512_fmadd_pd(gd[2], dp6, _mm512_mul_pd(gd[3], dp8))));
  const __m512d scale = _mm512_load_pd(b.scale);
  __m512d u_r = _mm512_mul_pd(scale, sr), v = _mm512_mul_pd(_mm512_sub_pd(zero, scale), st);
  if (d.first != nullptr) {  // first-order part: T1, T2 linear in eta between nodes kf and kf + 1
    __m512d t[8];
    for (int l = 0; l < 8; ++l) t[l] = _mm512_loadu_pd(ft + b.first_at[l]);
    transpose8(t);
    const __m512d sf = _mm512_load_pd(b.sf), uf = _mm512_sub_pd(one, sf);
    for (int e = 0; e < 4; ++e) t[e] = _mm512_fmadd_pd(uf, t[e], _mm512_mul_pd(sf, t[4 + e]));
    const __m512d a = _mm512_load_pd(b.a), b_r = _mm512_load_pd(b.b_r), b_i = _mm512_load_pd(b.b_i);
    const __m512d inv3 = _mm512_load_pd(b.inv3);
    const __m512d c1 = _mm512_fnmadd_pd(b_i, t[1], _mm512_fmadd_pd(b_r, t[0], a));
    const __m512d c2 = _mm512_fnmadd_pd(b_i, t[3], _mm512_fmadd_pd(b_r, t[2], a));
    u_r = _mm512_fmadd_pd(_mm512_mul_pd(_mm512_add_pd(mu, mu), c1), inv3, u_r);
    v = _mm512_fmadd_pd(c2, inv3, v);
  }
  const __m512d dx = _mm512_load_pd(b.dx), dy = _mm512_load_pd(b.dy), dz = _mm512_load_pd(b.dz);
  const __m512d radial = _mm512_mul_pd(_mm512_fmadd_pd(v, mu, u_r), _mm512_load_pd(b.inv_rr));
  w[0] = _mm512_mask_add_pd(w[0], b.inside, w[0], _mm512_fmsub_pd(radial, dx, v));
  w[1] = _mm512_mask_add_pd(w[1], b.inside, w[1], _mm512_mul_pd(radial, dy));
  w[2] = _mm512_mask_add_pd(w[2], b.inside, w[2], _mm512_mul_pd(radial, dz));
}

}  // namespace

// Explicit P_n, P_n' (n = 2, 4, 6, 8, in m = mu^2); masks for the cutoff, the mean field's range
// and the row's end.
std::uint64_t streaming_row(const StreamingRowData& d, double xi, double yi, double zi, std::int64_t kb, std::int64_t ke,
                            double* w) {
  static_assert(kRowModes == 4, "the explicit Legendre polynomials are for n = 2, 4, 6, 8");
  const FirstOrderTable& first = d.first != nullptr ? *d.first : FirstOrderTable::instance();
  const PackedEntries& pe = d.entries;
  const Constants k{c(d.rc2 > 0.0 ? d.rc2 : 1e300), c(std::log(d.inv_delta)), c(1.0 / d.inv_delta), c(d.eta_min), c(d.inv_h), c(d.h),
                    c(static_cast<double>(d.rows - 1)), c(FirstOrderTable::kEtaLow), c(1.0 / FirstOrderTable::kStep),
                    c(static_cast<double>(first.nodes() - 1) - 1e-9), _mm512_loadu_pd(pe.shift_of),
                    _mm512_set1_epi64(pe.field_mask), _mm_cvtsi32_si128(pe.image_shift),
                    _mm_cvtsi32_si128(pe.image_shift + pe.image_bits), _mm_cvtsi32_si128(pe.image_shift + 2 * pe.image_bits),
                    pe.image_bits <= 3};
  Batch batch[kChunk];
  __m512d sum[3] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
  std::uint64_t count = 0;
  for (std::int64_t q0 = kb; q0 < ke; q0 += 8 * kChunk) {
    int batches = 0;
    for (std::int64_t q = q0; q < ke && batches < kChunk; q += 8) geometry(d, k, xi, yi, zi, q, ke, batch[batches++]);
    for (int j = 0; j < batches; ++j) {
      if (batch[j].inside == 0) continue;
      field(d, k, first.values(), batch[j], sum);
      count += static_cast<std::uint64_t>(__builtin_popcount(batch[j].inside));
    }
  }
  w[0] = _mm512_reduce_add_pd(sum[0]); w[1] = _mm512_reduce_add_pd(sum[1]); w[2] = _mm512_reduce_add_pd(sum[2]);
  return count;
}

}  // namespace sonodem
#endif
