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
