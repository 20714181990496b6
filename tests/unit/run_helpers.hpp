#pragma once
// Shared by the configuration and volume tests: the message of a ConfigError, and the check that
// a volume run interrupted twice and resumed ends with the files of an uninterrupted run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "cases/volume_run.hpp"
#include "io/case_def.hpp"

namespace sonodem::test {

// The ConfigError message that f throws ("" when it throws none).
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

inline std::string file_text(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs def whole and, in another directory, interrupted after steps first and second (as after
// SIGINT) and resumed; the outputs and the final checkpoint must be identical. The directories are
// per process: /tmp is shared with other checkouts' test runs. Returns the whole run's directory.
inline std::filesystem::path expect_resume_equals_uninterrupted(const CaseDef& def, std::int64_t first,
                                                                std::int64_t second, const std::string& name) {
  const std::filesystem::path base =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  EXPECT_EQ(run_volume(def, {base / "full", true, -1}), 0);
  EXPECT_EQ(run_volume(def, {base / "cut", true, first}), 130);
  EXPECT_EQ(resume_volume(def, {base / "cut", true, second}), 130);
  EXPECT_EQ(resume_volume(def, {base / "cut", true, -1}), 0);
  for (const char* f : {"timeseries.csv", "size_distribution.csv", "checkpoint.bin"})
    EXPECT_EQ(file_text(base / "full" / f), file_text(base / "cut" / f)) << f;
  return base / "full";
}

}  // namespace sonodem::test
