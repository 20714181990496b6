#pragma once
// The periodic state of a sphere in the oscillating stream U = eps sin(t) (T0 = 1/omega, lengths
// in R, nu = 1/M2; docs/model.md 5.2) and its period average at fixed points, the streaming.
// The run starts from the unsteady Stokes solution at t = 0 (no linear start-up transient) and
// integrates whole periods until the period average changes by less than tol from one period to
// the next, relative to the largest mean |u| on each sphere r <= r_check (the "at each r" norm).
#include "streaming/mean_field.hpp"
#include "streaming/sphere_flow.hpp"

namespace sonodem::streaming {

struct StreamingParams {
  double eps = 1.0;            // W / (omega R)
  double m2 = 1.0;             // omega R^2 / nu
  GridParams grid;
  int steps_per_period = 400;
  int min_periods = 4;
  int max_periods = 200;
  double tol = 1e-3;           // per-period change of the mean, relative at each r
  double r_check = 100.0;      // [R] spheres on which convergence is measured
};

struct StreamingResult {
  MeanField mean;              // u_s in units of omega R
  int periods = 0;
  double last_change = 0.0;    // the convergence measure of the last period
  double force_amplitude = 0.0;  // max |F| / (6 pi eta R omega R) over the last period
};

StreamingResult solve_periodic_streaming(const StreamingParams& p);

// Largest relative difference between two mean fields on spheres r_min <= r <= r_max: for each r of a
// log grid, max over theta of |a - b| (both components) over max over theta of |b| (both
// components; |u_r| alone vanishes faster than |u_theta| at the wall).
double relative_difference_at_each_r(const MeanField& a, const MeanField& b, double r_min, double r_max);

}  // namespace sonodem::streaming
