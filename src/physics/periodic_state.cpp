#include "physics/periodic_state.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

namespace sonodem {

namespace {
// Sums c0 + sum_h (a_h cos(h x) + b_h sin(h x)) by the angle-addition recurrence.
double series(const std::vector<double>& c, double x) {
  const double c1 = std::cos(x), s1 = std::sin(x);
  double ch = 1.0, sh = 0.0, sum = c[0];
  for (std::size_t k = 1; k + 1 < c.size(); k += 2) {
    const double cn = ch * c1 - sh * s1;
    sh = sh * c1 + ch * s1;
    ch = cn;
    sum += c[k] * ch + c[k + 1] * sh;
  }
  return sum;
}
// 1/h for the harmonics: the sums below multiply by it and divide by omega once. With a division per
// term, displacement_at and relative_swing took 8.5 and 4.2 % of a 333-particle averaged run (perf):
// the contact search samples two displacements per candidate pair and sample, and bounds the swing
// of every candidate at every step.
constexpr int kInverses = 65;
constexpr std::array<double, kInverses> kInverse = [] {
  std::array<double, kInverses> a{};
  for (int h = 1; h < kInverses; ++h) a[h] = 1.0 / h;
  return a;
}();
double inverse(int h) { return h < kInverses ? kInverse[h] : 1.0 / h; }

// omega times the integral over [0, t] of the two series less their means:
// sum_h (a_h sin(h x) + b_h (1 - cos(h x))) / h, from c1 = cos x and s1 = sin x (x and z share the
// recurrence).
void series_integrals(const std::vector<double>& cx, const std::vector<double>& cz, double c1, double s1,
                      double& sum_x, double& sum_z) {
  double ch = 1.0, sh = 0.0;
  sum_x = 0.0;
  sum_z = 0.0;
  const std::size_t terms = std::max(cx.size(), cz.size());
  int h = 1;
  for (std::size_t k = 1; k + 1 < terms; k += 2, ++h) {
    const double cn = ch * c1 - sh * s1;
    sh = sh * c1 + ch * s1;
    ch = cn;
    const double inv_h = inverse(h);
    if (k + 1 < cx.size()) sum_x += (cx[k] * sh + cx[k + 1] * (1.0 - ch)) * inv_h;
    if (k + 1 < cz.size()) sum_z += (cz[k] * sh + cz[k + 1] * (1.0 - ch)) * inv_h;
  }
}
}  // namespace

void PeriodicState::velocity(double t, double& vx, double& vz) const {
  const double x = omega * t;
  vx = series(cx, x);
  vz = series(cz, x);
}

void PeriodicState::displacement(double t, double& xi_x, double& xi_z) const {
  const double x = omega * t;
  displacement_at(std::cos(x), std::sin(x), xi_x, xi_z);
}

void PeriodicState::displacement_at(double cos_x, double sin_x, double& xi_x, double& xi_z) const {
  // The lab x velocity is v_int_x + q_p u_ac: the imposed part only changes the first harmonic.
  double sum_x, sum_z;
  series_integrals(cx, cz, cos_x, sin_x, sum_x, sum_z);
  const double inv_omega = 1.0 / omega;
  xi_x = (sum_x + lab_shift_a1 * sin_x + lab_shift_b1 * (1.0 - cos_x)) * inv_omega;
  xi_z = sum_z * inv_omega;
}

namespace {
// |(x, y)| without std::hypot, whose care for overflow is slow (the contact search calls these
// bounds for every candidate pair and step: 6 % of a 333-particle volume run); amplitudes of
// velocities [m/s] and displacements [m] are far from where the squares over- or underflow.
double magnitude(double x, double y) { return std::sqrt(x * x + y * y); }
}  // namespace

double relative_swing(const PeriodicState& a, const PeriodicState& b) {
  // xi(t) = X(t) - X(0) with X = sum_h (da_h sin(h x) - db_h cos(h x)) / (h omega): |X(t)| is at
  // most the sum of the harmonic amplitudes, per component.
  double bound[2] = {0.0, 0.0}, start[2] = {0.0, 0.0};
  const std::vector<double>* ca[2] = {&a.cx, &a.cz};
  const std::vector<double>* cb[2] = {&b.cx, &b.cz};
  for (int c = 0; c < 2; ++c) {
    const std::size_t terms = std::min(ca[c]->size(), cb[c]->size());
    int h = 1;
    for (std::size_t k = 1; k + 1 < terms; k += 2, ++h) {
      double da = (*ca[c])[k] - (*cb[c])[k], db = (*ca[c])[k + 1] - (*cb[c])[k + 1];
      if (c == 0 && h == 1) { da += a.lab_shift_a1 - b.lab_shift_a1; db += a.lab_shift_b1 - b.lab_shift_b1; }
      bound[c] += magnitude(da, db) * inverse(h);  // all over omega, below
      start[c] += db * inverse(h);
    }
  }
  return magnitude(bound[0] + std::abs(start[0]), bound[1] + std::abs(start[1])) / a.omega;
}

double relative_speed_bound(const PeriodicState& a, const PeriodicState& b) {
  // d/dt of (da sin(h x) - db cos(h x)) / (h omega) is da cos(h x) + db sin(h x): amplitude
  // hypot(da, db) per harmonic and component (a series shorter than the other counts as zero).
  double bound[2] = {0.0, 0.0};
  const std::vector<double>* ca[2] = {&a.cx, &a.cz};
  const std::vector<double>* cb[2] = {&b.cx, &b.cz};
  for (int c = 0; c < 2; ++c) {
    const std::size_t terms = std::max(ca[c]->size(), cb[c]->size());
    auto coef = [](const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : 0.0; };
    for (std::size_t k = 1; k + 1 < terms; k += 2) {
      double da = coef(*ca[c], k) - coef(*cb[c], k), db = coef(*ca[c], k + 1) - coef(*cb[c], k + 1);
      if (c == 0 && k == 1) { da += a.lab_shift_a1 - b.lab_shift_a1; db += a.lab_shift_b1 - b.lab_shift_b1; }
      bound[c] += magnitude(da, db);
    }
  }
  return magnitude(bound[0], bound[1]);
}

PeriodicStates::PeriodicStates(const PhysicsSet& ps, int harmonics, double class_width)
    : gas_(ps.gas), field_(ps.field), drag_(ps.drag), entrainment_(ps.entrainment), body_(ps.body),
      harmonics_(harmonics), class_width_(class_width) {}

double PeriodicStates::class_radius(double radius) const {
  if (class_width_ <= 0.0) return radius;
  return std::exp(std::round(std::log(radius) / class_width_) * class_width_);
}

double PeriodicStates::body_acceleration(double density) const {
  double a_z = 0.0;  // docs/model.md 3: -g + (rho_g / rho_p) g [m/s^2]
  if (body_.gravity) a_z -= body_.g;
  if (body_.buoyancy) a_z += gas_.density / density * body_.g;
  return a_z;
}

const PeriodicState& PeriodicStates::get(double radius, double density) {
  const double r = class_radius(radius);
  const Key key{std::bit_cast<std::uint64_t>(r), std::bit_cast<std::uint64_t>(density)};
  auto it = cache_.find(key);
  if (it == cache_.end()) it = cache_.emplace(key, compute(r, density)).first;
  return it->second;
}

// docs/model.md 4 and 9: the lone Stokes particle, exactly.
PeriodicState PeriodicStates::stokes(double radius, double density) const {
  PeriodicState s;
  s.omega = field_.omega();
  const double tau = relaxation_time(radius, density, gas_);
  const double wt = s.omega * tau, q = 1.0 / std::sqrt(1.0 + wt * wt);
  const double a = field_.amplitude(), phi = field_.phase() - std::atan(wt);
  const bool dynamic = entrainment_.mode == EntrainmentMode::dynamic;
  s.cx = {0.0, dynamic ? a * q * std::sin(phi) : 0.0, dynamic ? a * q * std::cos(phi) : 0.0};
  s.cz = {tau * body_acceleration(density), 0.0, 0.0};
  return s;
}

PeriodicState PeriodicStates::compute(double radius, double density) const {
  PeriodicState s = stokes(radius, density);
  const double omega = s.omega, a = field_.amplitude(), phi0 = field_.phase();
  const double qf = entrainment_.frame_factor(), target = entrainment_.target_factor();
  s.lab_shift_a1 = qf * a * std::sin(phi0);
  s.lab_shift_b1 = qf * a * std::cos(phi0);
  if (drag_.law == DragLaw::oseen) {
    // Integrate dv/dt = beta(|s|) (target u_ac - v) + a_b e_z from the Stokes state until it repeats;
    // over each sub-step beta is frozen at the midpoint (predicted) and the sinusoid is exact.
    const double mass = density * sphere_volume(radius), a_b = body_acceleration(density);
    constexpr int kSub = 512;
    const double period = 2.0 * kPi / omega, h = period / kSub;
    // sin and cos of the phase omega t + phi0 at each sub-step's start, midpoint and end: the same
    // in every period, so computed once (they were most of the cost of a state).
    struct Phase { double sin_x, cos_x; };
    std::vector<Phase> at(3 * kSub);
    for (int k = 0; k < kSub; ++k) {
      const double t = k * h;
      const double x[3] = {omega * t + phi0, omega * (t + 0.5 * h) + phi0, omega * (t + h) + phi0};
      for (int j = 0; j < 3; ++j) at[3 * k + j] = {std::sin(x[j]), std::cos(x[j])};
    }
    auto beta = [&](double vx, double vz, const Phase& ph) {
      const double sx = (1.0 - qf) * a * ph.sin_x - vx;
      return drag_.coefficient(radius, std::hypot(sx, vz)) / mass;
    };
    auto forced = [&](double b, const Phase& ph) {  // periodic particular solution of dv/dt = b (target u - v)
      return target * a * b / (b * b + omega * omega) * (b * ph.sin_x - omega * ph.cos_x);
    };
    auto advance = [&](double& vx, double& vz, const Phase& from, const Phase& to, double dt, double b) {
      const double e = std::exp(-b * dt), vz_inf = a_b / b;
      vx = forced(b, to) + (vx - forced(b, from)) * e;
      vz = vz_inf + (vz - vz_inf) * e;
    };
    double vx = s.cx[1], vz = s.cz[0];  // the Stokes state at t = 0 (cos coefficient a_1)
    std::vector<double> sx(kSub), sz(kSub);
    for (int period_count = 0; period_count < 2000; ++period_count) {
      const double vx0 = vx, vz0 = vz;
      for (int k = 0; k < kSub; ++k) {
        const Phase &start = at[3 * k], &mid = at[3 * k + 1], &end = at[3 * k + 2];
        sx[k] = vx; sz[k] = vz;
        double mx = vx, mz = vz;
        advance(mx, mz, start, mid, 0.5 * h, beta(vx, vz, start));
        advance(vx, vz, start, end, h, beta(mx, mz, mid));
      }
      const double change = std::hypot(vx - vx0, vz - vz0);
      if (period_count > 0 && change <= 1e-14 * (std::abs(a) + std::abs(vz)) + 1e-300) break;
    }
    // Project the last period on H harmonics (exact for the sampled trigonometric polynomial).
    s.cx.assign(2 * harmonics_ + 1, 0.0);
    s.cz.assign(2 * harmonics_ + 1, 0.0);
    for (int k = 0; k < kSub; ++k) {
      s.cx[0] += sx[k] / kSub;
      s.cz[0] += sz[k] / kSub;
      for (int hh = 1; hh <= harmonics_; ++hh) {
        const double x = 2.0 * kPi * hh * k / kSub, c = std::cos(x), sn = std::sin(x);
        s.cx[2 * hh - 1] += 2.0 * sx[k] * c / kSub; s.cx[2 * hh] += 2.0 * sx[k] * sn / kSub;
        s.cz[2 * hh - 1] += 2.0 * sz[k] * c / kSub; s.cz[2 * hh] += 2.0 * sz[k] * sn / kSub;
      }
    }
  }
  // Oscillation relative to the gas, for contact bounds and neighbour-list margins.
  const double ga = a * std::sin(phi0), gb = a * std::cos(phi0);
  for (int k = 0; k < 256; ++k) {
    const double t = (2.0 * kPi / omega) * k / 256.0, x = omega * t;
    double xx, xz;
    s.displacement(t, xx, xz);
    const double gas = (ga * std::sin(x) + gb * (1.0 - std::cos(x))) / omega;
    s.excursion = std::max(s.excursion, std::hypot(xx - gas, xz));
    s.half_gas_excursion = std::max(s.half_gas_excursion, std::hypot(xx - 0.5 * gas, xz));
  }
  return s;
}

}  // namespace sonodem
