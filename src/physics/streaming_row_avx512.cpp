// docs/model.md 5.2: the AVX-512 form of streaming_row (streaming_wake_kernel.hpp), in two passes
// over chunks of a row. One pass over a batch of eight would be a chain of about 250 cycles
// (record transpose, square root, logarithm, table index, table rows, transposes, cubic, Legendre)
// longer than the out-of-order window, so that batches did not overlap: pass one computes the
// geometry and the table positions of a chunk of batches (short, independent iterations), pass
// two the table rows and the field (likewise). The positions and the sums are double; from r^2 on
// the arithmetic is single precision (eight lanes in pass one, sixteen partners per vector in
// pass two): a pair's field to about 1e-5 of itself, far inside the table's own error
// (StreamingKernel.RowKernelMatchesPairForm), for half the vector work of the double form.
#include "physics/streaming_wake_kernel.hpp"
#include "physics/streaming_avx512.hpp"
#include "physics/wake_avx512.hpp"

#ifdef SONODEM_STREAMING_AVX512
#include <cmath>
#include <initializer_list>

namespace sonodem {

namespace {

// What pass one leaves for pass two, for eight partners: the geometry in double, what the field
// needs in single precision (pass two works on two batches, sixteen partners, at a time).
struct alignas(64) Batch {
  double dx[8], dy[8], dz[8];    // r = x_i - x_j [m]
  float inv_rr[8], mu[8];        // 1/|r| [1/m], cos theta
  float s[8], scale[8];          // fraction in the mean table's interval, W Re / rho^2 (0 outside it)
  float sf[8], inv3[8];          // fraction in the first-order table, 1/rho^3
  float a[8], b_r[8], b_i[8];    // Re alpha, Re beta, Im beta [m/s]
  std::int32_t row_at[8], first_at[8];  // offsets of interval k in the pool, of node kf in the first-order table
  __mmask8 inside;
};
constexpr int kChunk = 8;  // batches per pass: 64 partners, 5 KB (stays in L1)
const Batch kEmptyBatch{};  // pairs with an odd last batch: offsets 0, nothing inside

struct Constants {
  __m512d rc2, inv_delta2;
  __m256 inv_delta, eta_min, inv_h, top, f_low, f_inv, f_top;
  __m512d shift_table;
  __m512i field_mask;
  __m128i at_x, at_y, at_z;
  bool small;
};

inline __m512d c(double v) { return _mm512_set1_pd(v); }
inline __m512 cf(float v) { return _mm512_set1_ps(v); }
inline __m256 f8(double v) { return _mm256_set1_ps(static_cast<float>(v)); }
inline void store8(float* to, __m512d v) { _mm256_store_ps(to, _mm512_cvtpd_ps(v)); }
// Lanes 0-7 from batch A's field, 8-15 from batch B's.
inline __m512 pair16(const float* a, const float* b) {
  return _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_load_ps(a)), _mm256_load_ps(b), 1);
}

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
  // From here single precision, eight lanes: rho^2 = (r/delta)^2 (of order 1, so that its
  // logarithm is good to 3e-7 absolute: eta to far better than the tables' steps).
  const __m256 rho2 = _mm512_cvtpd_ps(_mm512_mul_pd(r2, k.inv_delta2));
  const __m256 inv_rho = rsqrt(rho2), inv_rho2 = _mm256_mul_ps(inv_rho, inv_rho);
  const __m256 inv_rr = _mm256_mul_ps(inv_rho, k.inv_delta);
  const __m256 eta = _mm256_mul_ps(log_positive(rho2), f8(0.5));  // ln rho
  // Mean part: interval k of the source's class and the fraction in it (lanes outside the
  // cutoff are masked at the end; here they only need a valid interval).
  const __m256 x = _mm256_mul_ps(_mm256_sub_ps(eta, k.eta_min), k.inv_h);
  const __m256 in_mean = _mm256_and_ps(_mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_GE_OQ), _mm256_cmp_ps(x, k.top, _CMP_LT_OQ));
  const __m256 xc = _mm256_and_ps(in_mean, x);
  const __m256i row = _mm256_cvttps_epi32(xc);
  _mm256_store_si256(reinterpret_cast<__m256i*>(b.row_at), _mm256_add_epi32(_mm512_cvttpd_epi32(src[3]), _mm256_slli_epi32(row, 4)));
  _mm256_store_ps(b.s, _mm256_sub_ps(xc, _mm256_cvtepi32_ps(row)));
  _mm256_store_ps(b.scale, _mm256_and_ps(in_mean, _mm256_mul_ps(_mm512_cvtpd_ps(src[4]), inv_rho2)));
  // First-order part: node kf (clamped: the rho -> 0 limit below the table, ~0 above).
  const __m256 xf = _mm256_min_ps(_mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(eta, k.f_low), k.f_inv), _mm256_setzero_ps()), k.f_top);
  const __m256i kf = _mm256_cvttps_epi32(xf);
  _mm256_store_si256(reinterpret_cast<__m256i*>(b.first_at), _mm256_slli_epi32(kf, 3));
  _mm256_store_ps(b.sf, _mm256_sub_ps(xf, _mm256_cvtepi32_ps(kf)));
  _mm256_store_ps(b.inv3, _mm256_mul_ps(inv_rho2, inv_rho));
  _mm512_store_pd(b.dx, dx); _mm512_store_pd(b.dy, dy); _mm512_store_pd(b.dz, dz);
  _mm256_store_ps(b.inv_rr, inv_rr);
  _mm256_store_ps(b.mu, _mm256_mul_ps(_mm512_cvtpd_ps(dx), inv_rr));
  store8(b.a, src[5]); store8(b.b_r, src[6]); store8(b.b_i, src[7]);
}

// Horner in m, highest coefficient first.
inline __m512 poly(__m512 m, std::initializer_list<float> coeffs) {
  const float* a = coeffs.begin();
  __m512 p = cf(*a);
  for (++a; a != coeffs.end(); ++a) p = _mm512_fmadd_ps(p, m, cf(*a));
  return p;
}

// q_n = -P_n'(mu) / (n (n + 1) h) = mu Q_n(mu^2), the coefficients of Q_n (highest first).
struct Derivatives {
  __m512 c2, c4[2], c6[3], c8[4];
  explicit Derivatives(double inv_h) {
    const auto scaled = [&](double v, int n) { return cf(static_cast<float>(-v * inv_h / (n * (n + 1.0)))); };
    c2 = scaled(3.0, 2);
    c4[0] = scaled(17.5, 4); c4[1] = scaled(-7.5, 4);
    c6[0] = scaled(693.0 / 8, 6); c6[1] = scaled(-630.0 / 8, 6); c6[2] = scaled(105.0 / 8, 6);
    c8[0] = scaled(6435.0 / 16, 8); c8[1] = scaled(-9009.0 / 16, 8); c8[2] = scaled(3465.0 / 16, 8); c8[3] = scaled(-315.0 / 16, 8);
  }
};

// 16 x 16 transpose of floats: r[l] holds partner l's 16 values, then r[f] holds value f of the
// 16 partners (four stages of 16 shuffles).
inline void transpose16(__m512 r[16]) {
  __m512 t[16], u[16];
  for (int k = 0; k < 8; ++k) { t[2 * k] = _mm512_unpacklo_ps(r[2 * k], r[2 * k + 1]); t[2 * k + 1] = _mm512_unpackhi_ps(r[2 * k], r[2 * k + 1]); }
  for (int g = 0; g < 4; ++g) {  // u[4g + c], lane L: column 4L + c of rows 4g .. 4g+3
    const __m512d t0 = _mm512_castps_pd(t[4 * g]), t1 = _mm512_castps_pd(t[4 * g + 1]);
    const __m512d t2 = _mm512_castps_pd(t[4 * g + 2]), t3 = _mm512_castps_pd(t[4 * g + 3]);
    u[4 * g] = _mm512_castpd_ps(_mm512_unpacklo_pd(t0, t2)); u[4 * g + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(t0, t2));
    u[4 * g + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(t1, t3)); u[4 * g + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(t1, t3));
  }
  for (int cc = 0; cc < 4; ++cc) {
    const __m512 v = _mm512_shuffle_f32x4(u[cc], u[4 + cc], 0x88), w = _mm512_shuffle_f32x4(u[cc], u[4 + cc], 0xdd);
    const __m512 v2 = _mm512_shuffle_f32x4(u[8 + cc], u[12 + cc], 0x88), w2 = _mm512_shuffle_f32x4(u[8 + cc], u[12 + cc], 0xdd);
    r[cc] = _mm512_shuffle_f32x4(v, v2, 0x88); r[8 + cc] = _mm512_shuffle_f32x4(v, v2, 0xdd);
    r[4 + cc] = _mm512_shuffle_f32x4(w, w2, 0x88); r[12 + cc] = _mm512_shuffle_f32x4(w, w2, 0xdd);
  }
}

// Within each 256-bit half, an 8 x 8 transpose of floats: z[l] holds partner l of batch A (low
// half) and of batch B (high half), 8 values each; then z[f] holds value f of the 16 partners.
inline void transpose8x2(__m512 z[8]) {
  __m512 t[8], u[8];
  for (int k = 0; k < 4; ++k) { t[2 * k] = _mm512_unpacklo_ps(z[2 * k], z[2 * k + 1]); t[2 * k + 1] = _mm512_unpackhi_ps(z[2 * k], z[2 * k + 1]); }
  for (int g = 0; g < 2; ++g) {  // u[4g + c], 128-bit lane L: column c (+4 in odd L) of rows 4g .. 4g+3
    const __m512d t0 = _mm512_castps_pd(t[4 * g]), t1 = _mm512_castps_pd(t[4 * g + 1]);
    const __m512d t2 = _mm512_castps_pd(t[4 * g + 2]), t3 = _mm512_castps_pd(t[4 * g + 3]);
    u[4 * g] = _mm512_castpd_ps(_mm512_unpacklo_pd(t0, t2)); u[4 * g + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(t0, t2));
    u[4 * g + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(t1, t3)); u[4 * g + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(t1, t3));
  }
  const __m512i even = _mm512_set_epi32(27, 26, 25, 24, 11, 10, 9, 8, 19, 18, 17, 16, 3, 2, 1, 0);
  const __m512i odd = _mm512_set_epi32(31, 30, 29, 28, 15, 14, 13, 12, 23, 22, 21, 20, 7, 6, 5, 4);
  for (int cc = 0; cc < 4; ++cc) {
    z[cc] = _mm512_permutex2var_ps(u[cc], even, u[4 + cc]);
    z[4 + cc] = _mm512_permutex2var_ps(u[cc], odd, u[4 + cc]);
  }
}

// Pass two for two batches: the table rows, u_s (+ u1) in single precision, added to w in double
// where inside.
inline void field(const StreamingRowData& d, const Derivatives& q, const float* ft, const Batch& A, const Batch& B, __m512d w[3]) {
  // Mean part: each mode's cubic in s (one 64-byte interval per partner) and its derivative.
  __m512 r[16];
  for (int l = 0; l < 8; ++l) { r[l] = _mm512_load_ps(d.pool + A.row_at[l]); r[8 + l] = _mm512_load_ps(d.pool + B.row_at[l]); }
  transpose16(r);
  const __m512 s = pair16(A.s, B.s);
  __m512 g[kRowModes], gd[kRowModes];
  for (int e = 0; e < kRowModes; ++e) {  // Horner's rule for the cubic and its derivative
    const __m512 b2 = _mm512_fmadd_ps(s, r[12 + e], r[8 + e]);
    const __m512 b1 = _mm512_fmadd_ps(s, b2, r[4 + e]), d1 = _mm512_fmadd_ps(s, r[12 + e], b2);
    g[e] = _mm512_fmadd_ps(s, b1, r[e]);
    gd[e] = _mm512_fmadd_ps(s, d1, b1);
  }
  const __m512 mu = pair16(A.mu, B.mu), m = _mm512_mul_ps(mu, mu);
  // The table holds n (n + 1) G_n (append_cubic_rows), so u_r / scale = sum of g_n P_n and
  // v / scale = sum of gd_n q_n, with q_n = -P_n' / (n (n + 1) h) (Derivatives).
  const __m512 p2 = poly(m, {1.5f, -0.5f}), p4 = poly(m, {35.0f / 8, -30.0f / 8, 3.0f / 8});
  const __m512 p6 = poly(m, {231.0f / 16, -315.0f / 16, 105.0f / 16, -5.0f / 16});
  const __m512 p8 = poly(m, {6435.0f / 128, -12012.0f / 128, 6930.0f / 128, -1260.0f / 128, 35.0f / 128});
  const __m512 q2 = _mm512_mul_ps(q.c2, mu), q4 = _mm512_mul_ps(mu, _mm512_fmadd_ps(q.c4[0], m, q.c4[1]));
  const __m512 q6 = _mm512_mul_ps(mu, _mm512_fmadd_ps(_mm512_fmadd_ps(q.c6[0], m, q.c6[1]), m, q.c6[2]));
  const __m512 q8 = _mm512_mul_ps(mu, _mm512_fmadd_ps(_mm512_fmadd_ps(_mm512_fmadd_ps(q.c8[0], m, q.c8[1]), m, q.c8[2]), m, q.c8[3]));
  const __m512 sr = _mm512_fmadd_ps(g[0], p2, _mm512_fmadd_ps(g[1], p4, _mm512_fmadd_ps(g[2], p6, _mm512_mul_ps(g[3], p8))));
  const __m512 st = _mm512_fmadd_ps(gd[0], q2, _mm512_fmadd_ps(gd[1], q4, _mm512_fmadd_ps(gd[2], q6, _mm512_mul_ps(gd[3], q8))));
  const __m512 scale = pair16(A.scale, B.scale);
  __m512 u_r = _mm512_mul_ps(scale, sr), v = _mm512_mul_ps(scale, st);
  if (d.first != nullptr) {  // first-order part: T1, T2 linear in eta between nodes kf and kf + 1
    __m512 t[8];
    for (int l = 0; l < 8; ++l)
      t[l] = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_load_ps(ft + A.first_at[l])), _mm256_load_ps(ft + B.first_at[l]), 1);
    transpose8x2(t);
    const __m512 sf = pair16(A.sf, B.sf);
    for (int e = 0; e < 4; ++e) t[e] = _mm512_fmadd_ps(sf, t[4 + e], t[e]);  // node kf and the step to kf + 1
    const __m512 a = pair16(A.a, B.a), b_r = pair16(A.b_r, B.b_r), b_i = pair16(A.b_i, B.b_i);
    const __m512 inv3 = pair16(A.inv3, B.inv3);
    const __m512 c1 = _mm512_fnmadd_ps(b_i, t[1], _mm512_fmadd_ps(b_r, t[0], a));
    const __m512 c2 = _mm512_fnmadd_ps(b_i, t[3], _mm512_fmadd_ps(b_r, t[2], a));
    u_r = _mm512_fmadd_ps(_mm512_mul_ps(_mm512_add_ps(mu, mu), c1), inv3, u_r);
    v = _mm512_fmadd_ps(c2, inv3, v);
  }
  const __m512 radial = _mm512_mul_ps(_mm512_fmadd_ps(v, mu, u_r), pair16(A.inv_rr, B.inv_rr));
  const auto add = [&](const Batch& b, __m256 radial8, __m256 v8) {
    const __m512d rd = _mm512_cvtps_pd(radial8), vd = _mm512_cvtps_pd(v8);
    w[0] = _mm512_mask_add_pd(w[0], b.inside, w[0], _mm512_fmsub_pd(rd, _mm512_load_pd(b.dx), vd));
    w[1] = _mm512_mask_add_pd(w[1], b.inside, w[1], _mm512_mul_pd(rd, _mm512_load_pd(b.dy)));
    w[2] = _mm512_mask_add_pd(w[2], b.inside, w[2], _mm512_mul_pd(rd, _mm512_load_pd(b.dz)));
  };
  add(A, _mm512_castps512_ps256(radial), _mm512_castps512_ps256(v));
  add(B, _mm512_extractf32x8_ps(radial, 1), _mm512_extractf32x8_ps(v, 1));
}

}  // namespace

// Explicit P_n, P_n' (n = 2, 4, 6, 8, in m = mu^2); masks for the cutoff, the mean field's range
// and the row's end.
std::uint64_t streaming_row(const StreamingRowData& d, double xi, double yi, double zi, std::int64_t kb, std::int64_t ke,
                            double* w) {
  static_assert(kRowModes == 4, "the explicit Legendre polynomials are for n = 2, 4, 6, 8");
  const FirstOrderTable& first = d.first != nullptr ? *d.first : FirstOrderTable::instance();
  const PackedEntries& pe = d.entries;
  // f_top: below the last node by more than a float's rounding there, so that kf + 1 exists.
  const Constants k{c(d.rc2 > 0.0 ? d.rc2 : 1e300), c(d.inv_delta * d.inv_delta), f8(d.inv_delta), f8(d.eta_min), f8(d.inv_h),
                    f8(static_cast<double>(d.rows - 1)), f8(FirstOrderTable::kEtaLow), f8(1.0 / FirstOrderTable::kStep),
                    f8(static_cast<double>(first.nodes() - 1) - 0.01), _mm512_loadu_pd(pe.shift_of),
                    _mm512_set1_epi64(pe.field_mask), _mm_cvtsi32_si128(pe.image_shift),
                    _mm_cvtsi32_si128(pe.image_shift + pe.image_bits), _mm_cvtsi32_si128(pe.image_shift + 2 * pe.image_bits),
                    pe.image_bits <= 3};
  const Derivatives derivatives(d.inv_h);
  Batch batch[kChunk];
  const Batch* full[kChunk + 1];
  __m512d sum[3] = {_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()};
  std::uint64_t count = 0;
  for (std::int64_t q0 = kb; q0 < ke; q0 += 8 * kChunk) {
    int batches = 0, n = 0;
    for (std::int64_t q = q0; q < ke && batches < kChunk; q += 8) geometry(d, k, xi, yi, zi, q, ke, batch[batches++]);
    for (int j = 0; j < batches; ++j)
      if (batch[j].inside != 0) {
        full[n++] = &batch[j];
        count += static_cast<std::uint64_t>(__builtin_popcount(batch[j].inside));
      }
    if (n % 2 != 0) full[n++] = &kEmptyBatch;
    for (int j = 0; j < n; j += 2) field(d, derivatives, first.values_float(), *full[j], *full[j + 1], sum);
  }
  w[0] = _mm512_reduce_add_pd(sum[0]); w[1] = _mm512_reduce_add_pd(sum[1]); w[2] = _mm512_reduce_add_pd(sum[2]);
  return count;
}

}  // namespace sonodem
#endif
