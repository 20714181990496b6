// sonodem ensemble: independent volume runs across groups of ranks, one summary and one plot.
#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <tuple>

#include "apps/commands.hpp"
#include "cases/ensemble.hpp"
#include "cases/volume_run.hpp"
#include "io/config.hpp"
#include "parallel/comm.hpp"

namespace sonodem::app {

namespace fs = std::filesystem;


int cmd_ensemble(const EnsembleOptions& e, const CommonOptions& opt) {
  SerialComm serial;
  Comm& world = opt.comm ? *opt.comm : serial;
  const auto seeds = parse_seeds(e.seeds);
  std::string key;
  std::vector<std::string> values;
  if (!e.sweep.empty()) std::tie(key, values) = parse_sweep(e.sweep);
  const auto members = ensemble_members(seeds, key, values);
  // Check every member's case before any runs (the same on every rank).
  std::vector<CaseDef> defs;
  for (const EnsembleMember& m : members) {
    std::vector<std::string> sets = opt.sets;
    sets.push_back(fmt::format("run.seed={}", m.seed));
    if (!key.empty()) sets.push_back(fmt::format("{}={}", key, m.value));
    defs.push_back(load_case(e.case_file, sets));
    if (defs.back().is_pair())
      throw ConfigError(fmt::format("ensemble: '{}' is a pair case; ensembles run volume cases", e.case_file.string()));
  }
  warn_unused_keys(defs.front(), opt);  // the members differ in their seed and the swept key only
  const int ranks = world.size();
  const int groups = std::clamp(e.groups > 0 ? e.groups : ranks, 1, std::min<int>(ranks, static_cast<int>(members.size())));
  if (e.groups > ranks)
    throw ConfigError(fmt::format("--groups = {}: at most the rank count, {}", e.groups, ranks));
  const int color = world.rank() * groups / ranks;  // contiguous ranks form a group
  std::unique_ptr<Comm> group = world.split(color);
  if (world.root()) {
    fs::create_directories(e.dir);
    fmt::print("ensemble: {} members on {} rank(s) in {} group(s); outputs in {}\n", members.size(), ranks, groups,
               e.dir.string());
  }
  int status = 0;
  for (std::size_t k = static_cast<std::size_t>(color); k < members.size() && status == 0; k += groups) {
    VolumeRunOptions run{e.dir / members[k].dir, true, opt.interrupt_at_step, group.get(), {0, 0, 0}};
    if (group->root()) fmt::print("member {} (seed {}{}): ", members[k].dir.string(), members[k].seed,
                                  key.empty() ? "" : ", " + key + " = " + members[k].value);
    status = run_volume(defs[k], run);
  }
  status = world.max(status);
  if (!world.root()) return status;
  const std::size_t rows = write_ensemble_summary(e.dir, members);
  std::ofstream list(e.dir / "members.csv");
  list << "dir,seed,value\n";
  for (const auto& m : members) list << m.dir.string() << ',' << m.seed << ',' << m.value << '\n';
  fmt::print("summary: {} ({} rows)\n", (e.dir / "summary.csv").string(), rows);
  if (e.plot) {
    if (run_python(source_dir() / "scripts/plot_ensemble.py", {e.dir.string(), key}) != 0) {
      fmt::print(stderr, "sonodem: error: plotting failed (needs /usr/bin/python3 with matplotlib)\n");
      return status != 0 ? status : 1;
    }
    fmt::print("plot: {}\n", (e.dir / "ensemble.png").string());
  }
  return status;
}

}  // namespace sonodem::app
