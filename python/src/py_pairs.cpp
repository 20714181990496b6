// Pair cases: one run with its trajectory, and batches of rows in parallel without the GIL.
#include "bindings.hpp"
#include "cases/pair_sweep.hpp"

namespace sonodem::py {

namespace {

// (agglomerated, t_agg_s, steps, final_separation_m, trajectory): the trajectory rows are
// t_s, x1, y1, z1, x2, y2, z2 [m], separation_m, angle_deg, as trajectory.csv of `sonodem run`.
pyb::tuple run_one(const CaseDef& def) {
  std::vector<double> rows;
  PairResult r;
  {
    pyb::gil_scoped_release release;
    r = run_pair(def, [&](const TrajectorySample& s) {
      rows.insert(rows.end(), {s.t, s.x1.x, s.x1.y, s.x1.z, s.x2.x, s.x2.y, s.x2.z, s.separation, s.angle_deg});
    });
  }
  constexpr std::size_t cols = 9;
  pyb::array_t<double> traj({rows.size() / cols, cols});
  std::copy(rows.begin(), rows.end(), traj.mutable_data());
  return pyb::make_tuple(r.agglomerated, r.t_agg_s, r.steps, r.final_separation_m, traj);
}

// The rows of a `sonodem pairs` table as text, and the result table as `sonodem pairs` writes it.
pyb::tuple run_table(const CaseDef& base, std::vector<std::string> header, std::vector<std::vector<std::string>> rows,
                     const std::string& source) {
  const CsvTable in{std::move(header), std::move(rows)};
  CsvTable out;
  {
    pyb::gil_scoped_release release;
    out = pair_results_table(in, run_pair_cases(pair_cases_from_table(base, in, source)));
  }
  return pyb::make_tuple(out.header, out.rows);
}

}  // namespace

void bind_pairs(pyb::module_& m) {
  m.def("run_pair", &run_one, pyb::arg("case"));
  m.def("pairs", &run_table, pyb::arg("case"), pyb::arg("header"), pyb::arg("rows"), pyb::arg("source"));
}

}  // namespace sonodem::py
