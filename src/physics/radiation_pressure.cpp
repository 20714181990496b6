#include "physics/radiation_pressure.hpp"

#include <array>

#include "physics/radiation_viscous_kernel.hpp"

namespace sonodem {

using cd = std::complex<double>;

// docs/model.md 6.1: W / U0 = mu - 1 with mu = 1 / (1 - i omega tau) (dimensionless).
cd relative_oscillation(double omega_rad_s, double tau_s) {
  const cd mu = 1.0 / cd(1.0, -omega_rad_s * tau_s);
  return mu - 1.0;
}

RadiationMedium RadiationMedium::make(const Gas& gas, double omega) {
  return {omega, gas.density, gas.viscosity, omega / gas.sound_speed,
          std::sqrt(2.0 * gas.kinematic_viscosity() / omega)};
}

// --- 6.2 ---------------------------------------------------------------------------------------
double radiation_pressure_coupling(double gas_density, double r_m, double r_n, cd w_m, cd w_n) {
  const double mean_product = 0.5 * std::real(w_m * std::conj(w_n));  // <W_m . W_n> [m^2/s^2]
  return kPi * gas_density * r_m * r_m * r_m * r_n * r_n * r_n * mean_product;
}

// docs/model.md 6.2: F = (3K/r^4)[(5 cos^2 theta - 1) e_r - 2 cos theta e_x] [N], r [m], K [N m^4].
Vec3 radiation_pressure_force(const Vec3& r, double coupling_k) {
  const double rr = norm(r);
  const double c = r.x / rr;  // cos theta, theta from the acoustic axis e_x
  const double scale = 3.0 * coupling_k / (rr * rr * rr * rr);
  return scale * ((5.0 * c * c - 1.0) / rr * r - Vec3{2.0 * c, 0.0, 0.0});
}

cd InviscidRadiation::strength(double radius_m, cd w) const {
  return cd(0.0, -2.0 * kPi * medium.omega * medium.gas_density) * (radius_m * radius_m * radius_m) * w;
}

// 3 K = 3 Re(conj(D_m) D_n) / (8 pi omega^2 rho_g) with the inviscid strengths.
Vec3 InviscidRadiation::force(const Vec3& r, cd d_m, cd d_n) const {
  const double k3 = 3.0 * std::real(std::conj(d_m) * d_n) / (8.0 * kPi * medium.omega * medium.omega * medium.gas_density);
  return radiation_pressure_force(r, k3 / 3.0);
}

// --- 6.1 ---------------------------------------------------------------------------------------
namespace {
// Taylor coefficients of h - 1 and q - 1 (docs/model.md 6.1), index n = power of x:
// h: (1 - n + n(n-1)/3) / n!;  q: (1 - n + n(n-1)/2 - n(n-1)(n-2)/6) / n!.
constexpr int kTerms = 24;  // |x| < 1: the last term is below 1e-23
template <bool kQ>
constexpr std::array<double, kTerms> series_coefficients() {
  std::array<double, kTerms> a{};
  double factorial = 1.0;
  for (int n = 0; n < kTerms; ++n) {
    if (n > 0) factorial *= n;
    const double m = n;
    const double poly = kQ ? 1.0 - m + m * (m - 1.0) / 2.0 - m * (m - 1.0) * (m - 2.0) / 6.0
                           : 1.0 - m + m * (m - 1.0) / 3.0;
    a[n] = n == 0 ? 0.0 : poly / factorial;
  }
  return a;
}
constexpr auto kH = series_coefficients<false>();
constexpr auto kQ = series_coefficients<true>();

cd horner(const std::array<double, kTerms>& a, cd x) {
  cd sum = a[kTerms - 1];
  for (int n = kTerms - 2; n >= 0; --n) sum = sum * x + a[n];
  return sum;
}
}  // namespace

cd h_minus_one(cd x) {
  if (std::abs(x) < 1.0) return horner(kH, x);
  return std::exp(x) * (1.0 - x + x * x / 3.0) - 1.0;
}

cd q_minus_one(cd x) {
  if (std::abs(x) < 1.0) return horner(kQ, x);
  return std::exp(x) * (1.0 - x + x * x / 2.0 - x * x * x / 6.0) - 1.0;
}

cd ViscousRadiation::strength(double radius_m, cd w) const { return 6.0 * kPi * medium.viscosity * radius_m * w; }

// docs/model.md 6.1 with G_n = D_n, so that the D and G terms combine into differences of h - 1
// and q - 1 without cancellation. r = x_m - x_n [m]; D [N]; returns the force on m [N].
Vec3 ViscousRadiation::force(const Vec3& r, cd d_m, cd d_n) const {
  const double rr = norm(r);
  const double c = r.x / rr;
  const double ka_r = medium.k_acoustic * rr;
  const cd xa(0.0, ka_r);                                     // i k_a r
  const cd xv = cd(-1.0, 1.0) * (rr / medium.delta);          // i K r, K = (1 + i)/delta
  const cd z = std::conj(d_m) * d_n;                          // [N^2]
  const double a = 3.0 / (8.0 * kPi * medium.omega * medium.omega * medium.gas_density * rr * rr * rr * rr);
  const cd ha = h_minus_one(xa);
  const cd radial = (3.0 * c * c - 1.0) * (ha - h_minus_one(xv)) -
                    c * c * ka_r * ka_r / 3.0 * cd(1.0, -ka_r) * std::exp(xa);
  const double f_r = a * std::real(z * radial);
  const double p = a * std::real(z * (ha - q_minus_one(xv)));
  return (f_r + 2.0 * c * c * p) / rr * r - Vec3{2.0 * c * p, 0.0, 0.0};
}

// --- the neighbour loop --------------------------------------------------------------------------
template <class Evaluator>
void RadiationPressure<Evaluator>::accumulate(const EffectContext& ctx, EffectSums& sums) const {
  const Particles& p = ctx.particles;
  const std::size_t n = p.size();
  const double omega = ctx.field.omega(), amplitude = ctx.field.amplitude();  // [rad/s], [m/s]
  strength_.resize(n);
  for_each_source_parallel(ctx, [&](std::size_t j) {
    const cd w = amplitude * relative_oscillation(omega, relaxation_time(p.radius[j], p.density[j], ctx.gas));
    strength_[j] = eval_.strength(p.radius[j], w);
  });
  const double rc2 = cutoff_m_ > 0.0 ? cutoff_m_ * cutoff_m_ : 0.0;
  const NeighbourList& nl = ctx.neighbours;
  // The exact scalar form over one row; `only_below_m2` > 0 restricts it to r^2 below that.
  auto scalar_row = [&](std::size_t m, double only_below_m2, Vec3& f) -> std::uint64_t {
    std::uint64_t count = 0;
    nl.for_each_partner(m, [&](std::uint32_t j, const Vec3& shift) {
      const Vec3 r = p.position(m) - (p.position(j) + shift);
      const double r2 = dot(r, r);
      if ((rc2 > 0.0 && r2 > rc2) || (only_below_m2 > 0.0 && r2 >= only_below_m2) || r2 == 0.0) return;
      f += eval_.force(r, strength_[m], strength_[j]);
      ++count;
    });
    return count;
  };
  ViscousRowData kernel{};
  bool use_kernel = false;
  if constexpr (Evaluator::kRowKernel) {
    // The kernel's series in k_a r need k_a r_c < 0.1: true for any box far below the wavelength.
    use_kernel = rc2 > 0.0 && eval_.medium.k_acoustic * cutoff_m_ < 0.1 && n > NeighbourList::kPadding;
    if (use_kernel) {
      strength_re_.resize(n); strength_im_.resize(n);
      for_each_source_parallel(ctx, [&](std::size_t j) { strength_re_[j] = strength_[j].real(); strength_im_[j] = strength_[j].imag(); });
      kernel = {nl.packed(), p.x.data(), p.y.data(), p.z.data(),
                strength_re_.data(), strength_im_.data(), rc2, eval_.medium.delta,
                viscous_kernel_near_m(eval_.medium.delta), eval_.medium.k_acoustic,
                3.0 / (8.0 * kPi * eval_.medium.omega * eval_.medium.omega * eval_.medium.gas_density)};
    }
  }
  auto row = [&](std::size_t m) -> std::uint64_t {
    if (!ctx.evaluates(m)) return 0;
    Vec3 f;
    std::uint64_t count = 0;
    if (use_kernel && nl.end(m) - nl.begin(m) >= NeighbourList::kPadding) {
      const ViscousRowResult res = viscous_radiation_row(kernel, static_cast<std::uint32_t>(m), nl.begin(m), nl.end(m));
      f = {res.f[0], res.f[1], res.f[2]};
      count = res.evaluated;
      if (res.near > 0) count += scalar_row(m, kernel.near_m * kernel.near_m, f);
    } else {
      count = scalar_row(m, 0.0, f);
    }
    sums.fx[m] += f.x; sums.fy[m] += f.y; sums.fz[m] += f.z;
    return count;
  };
  std::uint64_t evaluated = 0;
  // Each m sums its own partners in list order: the result does not depend on the thread count.
  // Dynamic chunks: under MPI the rows this rank owns may be a part of the index range.
  if (n >= 256) {
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : evaluated)
    for (std::size_t m = 0; m < n; ++m) evaluated += row(m);
  } else {
    for (std::size_t m = 0; m < n; ++m) evaluated += row(m);
  }
  sums.pair_evaluations += evaluated;
}

template class RadiationPressure<ViscousRadiation>;
template class RadiationPressure<InviscidRadiation>;

std::unique_ptr<Effect> make_radiation_pressure(std::string_view model, const Gas& gas, double omega, double cutoff_m) {
  const RadiationMedium medium = RadiationMedium::make(gas, omega);
  if (model == ViscousRadiation::kName)
    return std::make_unique<RadiationPressure<ViscousRadiation>>(ViscousRadiation{medium}, cutoff_m);
  if (model == InviscidRadiation::kName)
    return std::make_unique<RadiationPressure<InviscidRadiation>>(InviscidRadiation{medium}, cutoff_m);
  return nullptr;
}

}  // namespace sonodem
