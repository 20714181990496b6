// docs/model.md 5.2: the shipped streaming table (interpolation error against the reference) and
// the streaming-wake effect (fore-aft symmetry of u_s, the first-order part, the case key).
#include <gtest/gtest.h>

#include <iostream>
#include <numbers>

#include "helpers.hpp"
#include "physics/streaming_wake.hpp"
#include "streaming_helpers.hpp"

using namespace sonodem;
using namespace sonodem::streaming;

namespace {
const StreamingTable& table() { return *default_streaming_table(); }
}  // namespace

// The reference case (eps = 16.6, M2 = 6.6e-3) lies inside a cell: this is the interpolation
// error (bilinear in ln eps, ln M2 at fixed r/delta) plus the table's own resolution.
TEST(StreamingTable, InterpolationErrorAgainstReference) {
  const test::StreamingReference ref(SONODEM_SOURCE_DIR "/tests/data/streaming_reference.csv");
  const StreamingParams p = ref.params();
  ASSERT_TRUE(table().covers(p.eps, p.m2));
  const NormalisedStreaming ns(table().modes_at(p.eps, p.m2), table().eta_min(), table().eta_step());
  const double delta = std::sqrt(2.0 / p.m2), w_re = 2.0 * p.eps * p.eps * p.m2;  // [R], [omega R]
  const auto field = [&](double r, double mu) {
    const PolarVelocity v = ns.at(r / delta, mu);
    return PolarVelocity{w_re * v.u_r, w_re * v.u_theta};
  };
  for (const auto& [r_um, err] : ref.errors_at_each_r(field))
    EXPECT_LT(err, r_um <= 200.0 ? 0.025 : 0.05) << "r = " << r_um << " um";
}

TEST(StreamingTable, SaveLoadRoundTripAndRange) {
  const auto path = std::filesystem::temp_directory_path() / "sonodem_streaming_table_roundtrip.csv";
  table().save(path);
  const StreamingTable t = StreamingTable::load(path);
  EXPECT_EQ((t.modes_at(10.0, 3e-3) - table().modes_at(10.0, 3e-3)).cwiseAbs().maxCoeff() <
                1e-4 * table().modes_at(10.0, 3e-3).cwiseAbs().maxCoeff(),
            true);
  EXPECT_FALSE(t.covers(1.0, 3e-3));   // eps below the table
  EXPECT_FALSE(t.covers(200.0, 0.09)); // Re = 36: not computed
  EXPECT_THROW(t.modes_at(1000.0, 1e-3), std::out_of_range);
  std::filesystem::remove(path);
}

namespace {
// The Table 1 sphere at 1 kHz, U0 = 0.44 m/s.
StreamingSource table1_source() {
  AcousticParams a;
  a.frequency_hz = 1000.0;
  a.u0_m_s = 0.44;
  const Gas air;
  return make_streaming_source(4e-6, 2400.0, air, AcousticField(a, air), table());
}
}  // namespace

TEST(StreamingWake, MeanPartIsForeAftSymmetricAndMatchesReferenceScale) {
  const StreamingSource s = table1_source();
  EXPECT_NEAR(std::abs(s.slip), 0.416413, 1e-5);  // the reference's W_m_s
  for (const Vec3 r : {Vec3{100e-6, 0, 0}, Vec3{60e-6, 40e-6, -20e-6}, Vec3{10e-6, 0, 150e-6}}) {
    const Vec3 a = streaming_wake_velocity(r, s, 0.3, false), b = streaming_wake_velocity(-1.0 * r, s, 0.3, false);
    EXPECT_LT(norm(a + b), 1e-12 * norm(a));  // u_s(-r) = -u_s(r)
  }
  // On the axis at 100 um the reference gives u_r = -2.985 mm/s (inflow).
  const Vec3 w = streaming_wake_velocity({100e-6, 0, 0}, s, 0.0, false);
  EXPECT_NEAR(w.x * 1e3, -2.985, 0.03 * 2.985);
  EXPECT_NEAR(w.y, 0.0, 1e-15);
}

TEST(StreamingWake, FirstOrderPartOscillatesAndAveragesOut) {
  const StreamingSource s = table1_source();
  const Vec3 r{30e-6, 20e-6, 0};
  Vec3 mean;
  double peak = 0.0;
  const int n = 64;
  for (int k = 0; k < n; ++k) {
    const double ph = 2.0 * std::numbers::pi * k / n;
    const Vec3 u1 = streaming_wake_velocity(r, s, ph, true) - streaming_wake_velocity(r, s, ph, false);
    mean += u1 / n;
    peak = std::max(peak, norm(u1));
    // Half a period later the oscillating part has reversed.
    const Vec3 v1 = streaming_wake_velocity(r, s, ph + std::numbers::pi, true) -
                    streaming_wake_velocity(r, s, ph + std::numbers::pi, false);
    EXPECT_LT(norm(u1 + v1), 1e-9 * peak + 1e-18);
  }
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(norm(mean), 1e-12 * peak);
}

TEST(StreamingUnsteadyStokes, CombinedDisturbanceMatchesSeparate) {
  const UnsteadyStokes s(0.01, {1.0, 0.0});
  for (double r : {1.0, 3.0, 40.0}) {
    std::complex<double> d, d_r;
    s.disturbance_and_derivative(r, d, d_r);
    EXPECT_LT(std::abs(d - s.disturbance(r)), 1e-12 * (std::abs(d) + 1.0));
    EXPECT_LT(std::abs(d_r - s.disturbance_r(r)), 1e-12 * (std::abs(d_r) + 1.0));
  }
}

// The Cartesian wake of the mean part, read back in polar components, is the table's field at
// every angle (u_theta carries its sin(theta); the Cartesian form must not add another).
TEST(StreamingWake, MeanPartPolarComponentsEqualTheTable) {
  const StreamingSource s = table1_source();
  for (double theta_deg : {10.0, 30.0, 45.0, 60.0, 80.0, 100.0, 135.0}) {
    const double th = theta_deg * std::numbers::pi / 180.0, rr = 90e-6;
    const Vec3 e_r{std::cos(th), 0.0, std::sin(th)}, e_t{-std::sin(th), 0.0, std::cos(th)};
    const Vec3 w = streaming_wake_velocity(rr * e_r, s, 0.0, false);
    const PolarVelocity m = s.mean.at(rr / s.delta_m, std::cos(th));
    const double scale = s.w_re_m_s * (std::abs(m.u_r) + std::abs(m.u_theta));
    EXPECT_NEAR(dot(w, e_r), s.w_re_m_s * m.u_r, 1e-12 * scale) << theta_deg;
    EXPECT_NEAR(dot(w, e_t), s.w_re_m_s * m.u_theta, 1e-12 * scale) << theta_deg;
  }
}

namespace {
// Source terms of the pair kernel for source s at phase omega t, with the mean rows given.
StreamingSourceTerms terms_of(const StreamingSource& s, const MeanRows* rows, double omega_t) {
  const double q = s.radius_m / s.delta_m;
  const std::complex<double> amp = s.slip * std::exp(std::complex<double>(0.0, -omega_t));
  const std::complex<double> alpha = amp * s.first.a() * (q * q * q), beta = amp * s.first.b() * (q * q);
  return {rows, s.w_re_m_s, alpha.real(), beta.real(), beta.imag()};
}
}  // namespace

// The universal first-order functions: the table against the closed form (absolute error against
// their rho -> 0 value 1/(1 - i), |.| = 0.71, which the dipole term alpha matches), and the limit.
TEST(StreamingKernel, FirstOrderTableMatchesClosedForm) {
  const FirstOrderTable& t = FirstOrderTable::instance();
  for (double rho : {1e-5, 3e-3, 0.07, 0.5, 1.0, 2.3, 7.0, 19.0}) {
    std::complex<double> t1, t2;
    t.at(std::log(rho), t1, t2);
    EXPECT_LT(std::abs(t1 - FirstOrderTable::t1_exact(rho)), 2e-5) << rho;
    EXPECT_LT(std::abs(t2 - FirstOrderTable::t2_exact(rho)), 2e-5) << rho;
  }
  EXPECT_LT(std::abs(FirstOrderTable::t1_exact(1e-7) - std::complex<double>(0.5, 0.5)), 1e-6);
  EXPECT_LT(std::abs(FirstOrderTable::t2_exact(1e-7) - std::complex<double>(0.5, 0.5)), 1e-6);
}

// The pair kernel against the reference form streaming_wake_velocity, both parts, all around the
// source, from the sphere's surface to beyond the mean field's end; then a radius off its bin's
// centre (the class error, |ln R - ln R_c| = kRadiusBin / 2 at most).
TEST(StreamingKernel, PairKernelMatchesReferenceForm) {
  const StreamingSource s = table1_source();
  const MeanRows rows = make_mean_rows(s.mean, table().eta_min(), table().eta_step());
  double worst = 0.0;
  for (double r_um : {4.5, 9.0, 30.0, 90.0, 200.0, 700.0, 2000.0})
    for (double theta_deg : {0.0, 20.0, 70.0, 90.0, 150.0})
      for (double omega_t : {0.0, 1.1, 4.0}) {
        const double th = theta_deg * std::numbers::pi / 180.0;
        const Vec3 r = r_um * 1e-6 * Vec3{std::cos(th), 0.6 * std::sin(th), 0.8 * std::sin(th)};
        const Vec3 ref = streaming_wake_velocity(r, s, omega_t, true), mean_ref = streaming_wake_velocity(r, s, omega_t, false);
        const Vec3 got = streaming_pair_velocity(r, terms_of(s, &rows, omega_t), 1.0 / s.delta_m, true);
        const Vec3 mean = streaming_pair_velocity(r, terms_of(s, &rows, omega_t), 1.0 / s.delta_m, false);
        EXPECT_LT(norm(mean - mean_ref), 1e-9 * norm(mean_ref) + 1e-18) << r_um << " " << theta_deg;
        worst = std::max(worst, norm(got - ref) / norm(ref));
      }
  EXPECT_LT(worst, 1e-4);  // the first-order table's linear interpolation
  // The class of a radius 0.25 % off the table1 sphere is built at the sphere's own radius.
  AcousticParams a;
  a.frequency_hz = 1000.0;
  a.u0_m_s = 0.44;
  const Gas air;
  const StreamingSource off = make_streaming_source(4e-6 * std::exp(0.5 * kRadiusBin), 2400.0, air, AcousticField(a, air), table());
  double class_error = 0.0, scale = 0.0;
  for (double r_um : {9.0, 30.0, 90.0, 200.0, 700.0})
    for (double theta_deg : {0.0, 45.0, 90.0}) {
      const double th = theta_deg * std::numbers::pi / 180.0;
      const Vec3 r = r_um * 1e-6 * Vec3{std::cos(th), std::sin(th), 0.0};
      const Vec3 ref = streaming_wake_velocity(r, off, 0.0, false);
      const Vec3 got = streaming_pair_velocity(r, terms_of(off, &rows, 0.0), 1.0 / off.delta_m, false);
      class_error = std::max(class_error, norm(got - ref));
      scale = std::max(scale, norm(ref));
    }
  EXPECT_LT(class_error, 2e-3 * scale);
  std::cout << "class error at half a bin: " << class_error / scale << " of the largest |u_s|\n";
}

// The vectorised row kernel against the scalar pair form, partner by partner and over a whole
// list of mixed distances (with the cutoff masking some), both parts. The row kernel reads the
// mean field from single-precision cubic rows (append_cubic_rows) and, in its AVX-512 form,
// computes the field in single precision: a pair agrees to about 1e-5 of its own magnitude (u_s:
// 8.6e-6, set by eta in single precision; with u1 1.4e-5, near the sphere where u1's terms cancel),
// against the class error of 2e-3 and the first-order table's 1e-4 (PairKernelMatchesReferenceForm).
TEST(StreamingKernel, RowKernelMatchesPairForm) {
  const StreamingSource s = table1_source();
  const MeanRows rows = make_mean_rows(s.mean, table().eta_min(), table().eta_step());
  ASSERT_EQ(rows.modes, kRowModes);
  CubicPool pool(static_cast<std::size_t>(kCubicFloats * rows.rows), 0.0f);  // the zero class first, as the effect lays it out
  append_cubic_rows(rows, pool);
  ASSERT_EQ(reinterpret_cast<std::uintptr_t>(pool.data()) % 64, 0u);
  const std::size_t n = 157;  // several of the AVX-512 kernel's chunks of 64 partners, the last one partial
  std::vector<double> x(n), y(n), z(n);
  // Packed entries (core/neighbours.hpp): index in the low 24 bits, 2 bits of image per axis with
  // a bias of 1, so that field 1 is the zero shift.
  const std::uint32_t zero_image = (1u << 24) | (1u << 26) | (1u << 28);
  const double shift_of[8] = {-1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 0.0, 0.0};
  std::vector<double> storage(8 * n + 8);  // records, 64-byte aligned as the effect lays them out
  double* rec = storage.data() + (8 - (reinterpret_cast<std::uintptr_t>(storage.data()) / 8) % 8) % 8;
  std::vector<std::uint32_t> partner(n + 8, zero_image);
  const StreamingSourceTerms t = terms_of(s, &rows, 0.7);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = 5e-6 * std::pow(1.13, static_cast<double>(k % 50)), th = 0.37 * static_cast<double>(k);  // some beyond r_c
    x[k] = r * std::cos(th); y[k] = r * std::sin(th) * 0.6; z[k] = r * std::sin(th) * 0.8;
    const double fields[8] = {x[k], y[k], z[k], static_cast<double>(kCubicFloats * rows.rows), t.w_re_m_s, t.alpha_re, t.beta_re, t.beta_im};
    std::copy(fields, fields + 8, rec + 8 * k);
    partner[k] = static_cast<std::uint32_t>(k) | zero_image;
  }
  const double rc = 1.2e-3;
  for (bool first : {false, true}) {
    const PackedEntries entries{partner.data(), (1u << 24) - 1u, 3u, 24, 2, shift_of};
    StreamingRowData d{entries, rec, pool.data(), rows.rows, rows.eta_min,
                       1.0 / rows.h, rows.h, first ? &FirstOrderTable::instance() : nullptr, 1.0 / s.delta_m, rc * rc};
    Vec3 ref;
    double magnitude = 0.0, worst = 0.0;
    std::uint64_t ref_count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const auto q = static_cast<std::int64_t>(k);
      double wk[3];
      const std::uint64_t one = streaming_row(d, 0.0, 0.0, 0.0, q, q + 1, wk);
      const Vec3 r{-x[k], -y[k], -z[k]};
      const bool inside = dot(r, r) <= rc * rc;
      EXPECT_EQ(one, inside ? 1u : 0u) << k;
      const Vec3 u = inside ? streaming_pair_velocity(r, t, 1.0 / s.delta_m, first) : Vec3{};
      const double error = norm(Vec3{wk[0], wk[1], wk[2]} - u);
      EXPECT_LE(error, (first ? 3e-5 : 2e-5) * norm(u)) << first << " partner " << k;
      if (norm(u) > 0.0) worst = std::max(worst, error / norm(u));
      ref += u;
      magnitude += norm(u);
      ref_count += inside ? 1u : 0u;
    }
    double w[3];
    const std::uint64_t count = streaming_row(d, 0.0, 0.0, 0.0, 0, static_cast<std::int64_t>(n), w);
    EXPECT_EQ(count, ref_count);
    EXPECT_LT(norm(Vec3{w[0], w[1], w[2]} - ref), 2e-6 * magnitude) << first;
    std::cout << (first ? "u_s + u1" : "u_s") << ": worst pair " << worst << " of its magnitude\n";
  }
}
