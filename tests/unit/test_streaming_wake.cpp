// docs/model.md 5.2: the shipped streaming table (interpolation error against the reference) and
// the streaming-wake effect (fore-aft symmetry of u_s, the first-order part, the case key).
#include <gtest/gtest.h>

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
