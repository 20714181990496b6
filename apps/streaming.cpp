// `sonodem streaming-table`: builds the table of the mean streaming field (docs/streaming.md).
#include <fmt/format.h>

#include "apps/commands.hpp"
#include "streaming/streaming_table.hpp"

namespace sonodem::app {

namespace fs = std::filesystem;

int cmd_streaming_table(const fs::path& output) {
  using namespace sonodem::streaming;
  const TableSpec spec = default_table_spec();
  fmt::print("streaming table: {} eps x {} M2 nodes (Re = 2 eps M2 <= {}), {} modes, output {}\n", spec.eps.size(),
             spec.m2.size(), spec.max_re, spec.modes, output.string());
  const StreamingTable t = StreamingTable::build(spec, [](double eps, double m2, int periods, double change, double s) {
    fmt::print("  eps = {:7.3g}  M2 = {:8.2g}: {:3d} periods, last change {:.1e}, {:.1f} s\n", eps, m2, periods, change, s);
    std::fflush(stdout);
  });
  if (!output.parent_path().empty()) fs::create_directories(output.parent_path());
  t.save(output);
  fmt::print("wrote {} ({} bytes)\n", output.string(), fs::file_size(output));
  return 0;
}

}  // namespace sonodem::app

#include <numbers>

#include "cases/setup.hpp"
#include "io/config.hpp"
#include "io/csv.hpp"
#include "physics/streaming_wake.hpp"
#include "physics/wake.hpp"

namespace sonodem::app {

namespace {
struct Polar { double u_r, u_t; };

// Cartesian velocity at the point (r, theta) of the x-z plane, projected on e_r and e_theta.
Polar polar(const Vec3& w, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {w.x * c + w.z * s, -w.x * s + w.z * c};
}

// The quasi-steady wake of docs/model.md 5.1 averaged over one period at fixed points, with the
// lone-particle slip U(t) = Re(S exp(-i omega t)) e_x (64 phases).
Vec3 quasi_steady_mean(const Vec3& r, const StreamingSource& s, double radius_m, const Drag& drag, double sigma) {
  Vec3 sum;
  const int n = 64;
  for (int k = 0; k < n; ++k) {
    const double ph = 2.0 * std::numbers::pi * (k + 0.5) / n;
    const double u = std::real(s.slip * std::exp(std::complex<double>(0.0, -ph)));
    sum += wake_velocity(r, make_wake_source({u, 0.0, 0.0}, radius_m, drag), sigma) / n;
  }
  return sum;
}
}  // namespace

int cmd_streaming(const fs::path& config, const fs::path& points, const fs::path& output, const fs::path& plot,
                  const CommonOptions& opt) {
  const CaseDef def = load_case(config, opt.sets);
  if (!def.is_pair()) throw ConfigError(fmt::format("sonodem streaming needs a pair case; {} is not one", config.string()));
  const PhysicsSet ps = make_physics(def, 0.0);
  const double radius = def.pair.radius_1, sigma = tangential_sign(tangential_convention(def));
  const StreamingSource src = make_streaming_source(radius, def.pair.density_1, ps.gas, ps.field, *default_streaming_table());
  auto evaluate = [&](double r_um, double theta_deg, std::vector<std::string>& row) {
    const double th = theta_deg * std::numbers::pi / 180.0;
    const Vec3 r = r_um * 1e-6 * Vec3{std::cos(th), 0.0, std::sin(th)};
    const Polar m = polar(streaming_wake_velocity(r, src, 0.0, false), th);
    const Polar q = polar(quasi_steady_mean(r, src, radius, ps.drag, sigma), th);
    for (double v : {m.u_r, m.u_t, q.u_r, q.u_t}) row.push_back(fmt::format("{:.6g}", v * 1e3));
  };
  const std::vector<std::string> added = {"u_r_mm_s", "u_theta_mm_s", "u_r_quasi_steady_mm_s", "u_theta_quasi_steady_mm_s"};
  CsvTable in = read_csv(points);
  const int cr = in.column("r_um"), ct = in.column("theta_deg");
  if (cr < 0 || ct < 0) throw ConfigError(fmt::format("{}: needs columns r_um and theta_deg", points.string()));
  CsvTable out{in.header, {}};
  out.header.insert(out.header.end(), added.begin(), added.end());
  for (auto row : in.rows) {
    evaluate(std::stod(row[cr]), std::stod(row[ct]), row);
    out.rows.push_back(std::move(row));
  }
  write_csv(output, out);
  fmt::print("mean streaming field around particle 1 (R = {:.3g} um, W = {:.4g} m/s, delta = {:.4g} um): {}\n", radius * 1e6,
             std::abs(src.slip), src.delta_m * 1e6, output.string());
  if (plot.empty()) return 0;
  // A Cartesian grid over the upper half of the x-z plane (the field is axisymmetric).
  CsvTable grid{{"x_um", "z_um", "r_um", "theta_deg"}, {}};
  const double lim_um = 4.0 * src.delta_m * 1e6;
  const int nx = 121, nz = 61;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const double x = lim_um * (2.0 * i / (nx - 1) - 1.0), z = lim_um * k / (nz - 1);
      const double r = std::max(std::hypot(x, z), radius * 1e6), th = std::atan2(z, x) * 180.0 / std::numbers::pi;
      std::vector<std::string> row{fmt::format("{:.6g}", x), fmt::format("{:.6g}", z), fmt::format("{:.6g}", r),
                                   fmt::format("{:.6g}", th)};
      evaluate(r, th, row);
      grid.rows.push_back(std::move(row));
    }
  grid.header.insert(grid.header.end(), added.begin(), added.end());
  const fs::path grid_file = fs::path(plot).replace_extension(".grid.csv");
  write_csv(grid_file, grid);
  if (run_python(source_dir() / "scripts/plot_streaming.py", {grid_file.string(), plot.string(), fmt::format("{}", radius * 1e6),
                                                              fmt::format("{}", src.delta_m * 1e6)}) != 0) {
    fmt::print(stderr, "sonodem: error: plotting failed (needs /usr/bin/python3 with matplotlib)\n");
    return 1;
  }
  fmt::print("plot: {}\n", plot.string());
  return 0;
}

}  // namespace sonodem::app
