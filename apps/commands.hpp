#pragma once
// The sub-commands of the sonodem program; each returns the process exit status.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sonodem {
class Comm;
struct CaseDef;
}

namespace sonodem::app {

struct CommonOptions {
  std::vector<std::string> sets;  // --set key=value, in order
  bool quiet = false;             // no progress line or timing table
  std::int64_t interrupt_at_step = -1;  // testing hook: act as if SIGINT came after this step
  Comm* comm = nullptr;                 // MPI_COMM_WORLD in the MPI build; nullptr: one process
  std::array<int, 3> bricks{0, 0, 0};   // --bricks PXxPYxPZ; zeros: chosen from the rank count
  std::string t_end;                    // resume --t-end: continue to this run.t_end [s] ("" the case's)
};

struct EnsembleOptions {
  std::filesystem::path case_file, dir;
  std::string seeds = "1";   // --seeds 1-16
  std::string sweep;         // --sweep key=v1,v2 ("" none)
  int groups = 0;            // --groups; 0: one group per rank (at most one per member)
  bool plot = true;
};

// One "sonodem: warning:" line on standard error per key the case sets but does not use
// (unused_keys), from the first rank only.
void warn_unused_keys(const CaseDef& def, const CommonOptions& opt);

int cmd_run(const std::filesystem::path& case_file, const std::filesystem::path& out_dir, const CommonOptions& opt);
int cmd_pairs(const std::filesystem::path& config, const std::filesystem::path& table,
              const std::filesystem::path& output, const CommonOptions& opt);
int cmd_validate(const std::filesystem::path& out_dir, const std::filesystem::path& case_file,
                 const std::filesystem::path& table, bool plots);
int cmd_keys();
int cmd_resume(const std::filesystem::path& dir, const CommonOptions& opt);
int cmd_plot(const std::filesystem::path& dir);
int cmd_streaming_table(const std::filesystem::path& output);
int cmd_streaming(const std::filesystem::path& config, const std::filesystem::path& points,
                  const std::filesystem::path& output, const std::filesystem::path& plot, const CommonOptions& opt);
int cmd_ensemble(const EnsembleOptions& e, const CommonOptions& opt);

// Where the repository's examples/ and scripts/ are (next to the binary's source tree).
std::filesystem::path source_dir();
// Runs a plotting script with /usr/bin/python3; returns its exit status.
int run_python(const std::filesystem::path& script, const std::vector<std::string>& args);

}  // namespace sonodem::app
