// A minimal single-threaded two-particle loop over Table 1's rows: the same model (Oseen drag,
// paper-convention wake, gravity and buoyancy, exponential scheme, n = 250, dynamic entrainment)
// written as one flat loop with everything inlined. It is the yardstick for the cost of
// sonodem's general machinery in `sonodem pairs` (bench/compare_pairs.sh), not a second
// implementation to trust: the tests check sonodem, this only has to be fast and comparable.
// Usage: minimal_pair_loop TABLE.csv   (prints one t_agg_ms per row)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double eta = 1.83e-5, rho_g = 1.2041, nu = eta / rho_g, g = 9.81;
constexpr double R = 4e-6, rho = 2400.0, u0 = 0.44, sigma = -1.0;

struct P { double x, z, vx, vz; };

// Wake of source j (slip ux, uz) at separation (dx, dz), docs/model.md section 5, in the x-z plane.
void wake(double dx, double dz, double ux, double uz, double& wx, double& wz) {
  const double s = std::sqrt(ux * ux + uz * uz), r = std::sqrt(dx * dx + dz * dz);
  const double k = s / (2 * nu), a0 = 1.5 * nu * R * (1 + 3 * R * s / (8 * nu));
  const double ex = ux / s, ez = uz / s, c = (dx * ex + dz * ez) / r, kr = k * r, a = kr * (1 - c);
  const double e = std::exp(-a);
  const double wr = a0 / (r * r) * (-std::expm1(-a) - e * kr * (1 + c)), wt = sigma * a0 * k * e / r;
  wx = (wr + wt * c) * dx / r - wt * ex;
  wz = (wr + wt * c) * dz / r - wt * ez;
}

double run(double f, double r0, double theta_deg) {
  const double omega = 2 * kPi * f, dt = 1.0 / (f * 250), tau = 2 * rho * R * R / (9 * eta);
  const double m = rho * 4.0 / 3.0 * kPi * R * R * R, az = -g * (1 - rho_g / rho);
  const double wt = omega * tau, vx0 = -u0 * wt / (1 + wt * wt), vz0 = tau * az;
  const double th = theta_deg * kPi / 180;
  P p[2] = {{0, 0, vx0, vz0}, {r0 * std::cos(th), r0 * std::sin(th), vx0, vz0}};
  const auto steps = static_cast<long>(std::ceil(0.5 / dt - 1e-9));
  for (long n = 0; n < steps; ++n) {
    const double u = u0 * std::sin(omega * (n + 0.5) * dt);
    double w[2][2];
    wake(p[0].x - p[1].x, p[0].z - p[1].z, u - p[1].vx, -p[1].vz, w[0][0], w[0][1]);
    wake(p[1].x - p[0].x, p[1].z - p[0].z, u - p[0].vx, -p[0].vz, w[1][0], w[1][1]);
    const P start[2] = {p[0], p[1]};
    for (int i = 0; i < 2; ++i) {
      const double sx = u + w[i][0] - p[i].vx, sz = w[i][1] - p[i].vz;
      const double b = 6 * kPi * eta * R * (1 + 3 * R * std::sqrt(sx * sx + sz * sz) / (8 * nu)) / m;
      const double om = -std::expm1(-b * dt);
      const double vix = u + w[i][0], viz = w[i][1] + az / b;
      p[i].x += vix * dt + (p[i].vx - vix) * om / b;
      p[i].z += viz * dt + (p[i].vz - viz) * om / b;
      p[i].vx = vix + (p[i].vx - vix) * (1 - om);
      p[i].vz = viz + (p[i].vz - viz) * (1 - om);
    }
    // Closest approach along the step.
    const double d0x = start[1].x - start[0].x, d0z = start[1].z - start[0].z;
    const double ddx = (p[1].x - p[0].x) - d0x, ddz = (p[1].z - p[0].z) - d0z;
    const double dd = ddx * ddx + ddz * ddz;
    double s = dd > 0 ? -(d0x * ddx + d0z * ddz) / dd : 0;
    s = s < 0 ? 0 : (s > 1 ? 1 : s);
    const double cx = d0x + s * ddx, cz = d0z + s * ddz;
    if (cx * cx + cz * cz <= 4 * R * R) return (n + 1) * dt;
  }
  return NAN;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) { std::fprintf(stderr, "usage: minimal_pair_loop TABLE.csv\n"); return 2; }
  std::ifstream in(argv[1]);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  { std::stringstream ss(line); std::string h; while (std::getline(ss, h, ',')) head.push_back(h); }
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string v;
    double f = 0, r = 0, th = 0;
    for (std::size_t c = 0; std::getline(ss, v, ','); ++c) {
      if (head[c] == "f_hz") f = std::stod(v);
      if (head[c] == "r_um") r = std::stod(v) * 1e-6;
      if (head[c] == "theta_deg") th = std::stod(v);
    }
    std::printf("%.4f\n", run(f, r, th) * 1e3);
  }
}
