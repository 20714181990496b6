// docs/model.md section 2 and 11: SPL to U0, and the long-wavelength field.
#include <gtest/gtest.h>

#include "physics/acoustic_field.hpp"

using namespace sonodem;

TEST(AcousticField, SplToVelocityAmplitudeInAir) {
  const Gas air;
  EXPECT_NEAR(velocity_amplitude_from_spl(136.0, air), 0.432, 0.0005);
  EXPECT_NEAR(velocity_amplitude_from_spl(142.0, air), 0.862, 0.0005);
  EXPECT_NEAR(velocity_amplitude_from_spl(145.0, air), 1.218, 0.0005);
}

TEST(AcousticField, TravellingWavePhaseAtReferencePosition) {
  const Gas air;
  const double f = 1000.0, x0 = 0.05;
  const AcousticField field(AcousticParams{f, 0.5, WaveKind::travelling, x0}, air);
  const double omega = 2 * kPi * f, k = omega / air.sound_speed;
  for (double t : {0.0, 1.3e-4, 7.7e-4}) EXPECT_NEAR(field.velocity(t), 0.5 * std::sin(omega * t - k * x0), 1e-14);
}

TEST(AcousticField, StandingWaveAmplitudeFollowsCosine) {
  const Gas air;
  const double f = 1400.0, x0 = 0.03;
  const AcousticField field(AcousticParams{f, 1.0, WaveKind::standing, x0}, air);
  const double k = 2 * kPi * f / air.sound_speed;
  EXPECT_NEAR(field.amplitude(), std::cos(k * x0), 1e-14);
  EXPECT_NEAR(field.velocity(0.25 / f), std::cos(k * x0), 1e-12);
}

TEST(AcousticField, DisplacementIsTheIntegralOfVelocity) {
  const AcousticField field(AcousticParams{700.0, 0.44, WaveKind::travelling, 0.1}, Gas{});
  const double t0 = 3.1e-4, t1 = 9.7e-4;
  double sum = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) sum += field.velocity(t0 + (k + 0.5) * (t1 - t0) / n) * (t1 - t0) / n;
  EXPECT_NEAR(field.displacement(t0, t1), sum, 1e-12);
}
