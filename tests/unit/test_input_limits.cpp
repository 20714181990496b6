// Input limits (issue 7): every number is checked for what the program can do with it. Values
// beyond a double, step counts that overflow, a step longer than the run and pair-table rows are
// refused with the key (or row and column), the value and the accepted range; integral floats
// are integers.
#include <gtest/gtest.h>

#include <fstream>

#include "cases/pair_sweep.hpp"
#include "cases/volume.hpp"
#include "io/config.hpp"
#include "run_helpers.hpp"

using namespace sonodem;
using sonodem::test::error_of;

namespace {
const std::string kExample = SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml";
const std::string kVolume = SONODEM_SOURCE_DIR "/examples/flyash/145dB_333_a720.toml";

std::string set_error(const std::vector<std::string>& sets, const std::string& file = kExample) {
  return error_of([&] { load_case(file, sets); });
}
std::string text_error(const std::string& text) {
  return error_of([&] { validate(parse_case_text(text, "case.toml")); });
}
const std::string kMinimal = "[acoustic]\nfrequency = 700\nu0 = 0.44\n";
#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)
}  // namespace

TEST(InputLimits, LiteralsBeyondADoubleAreErrors) {
  EXPECT_HAS(set_error({"pair.angle=1e400"}), "--set pair.angle=1e400: the value is beyond the range of a double");
  EXPECT_HAS(set_error({"pair.angle=-1e-400"}), "beyond the range of a double");
  EXPECT_HAS(set_error({"pair.angle=nan"}), "pair.angle = nan is not a finite number: accepted [-180, 180]");
  EXPECT_HAS(set_error({"pair.angle=inf"}), "is not a finite number");
  EXPECT_HAS(text_error(kMinimal + "[pair]\nangle = 1e400\n"), "invalid TOML");
  EXPECT_HAS(text_error(kMinimal + "[pair]\nangle = 1e-400 # tiny\n"), "case.toml:5: pair.angle: the value is beyond");
  EXPECT_HAS(text_error(kMinimal + "[pair]\nangle = nan\n"), "not a finite number");
  EXPECT_EQ(text_error(kMinimal + "[pair]\nangle = 0.0\n"), "");  // a real zero stays a zero
  EXPECT_EQ(text_error(kMinimal + "[pair]\nangle = -0.0\n"), "");
}

TEST(InputLimits, IntegralFloatsAreIntegers) {
  EXPECT_EQ(load_case(kExample, {"integrator.steps_per_period=1e3"}).integrator.steps_per_period, 1000);
  EXPECT_EQ(load_case(kExample, {"integrator.steps_per_period=+300"}).integrator.steps_per_period, 300);
  EXPECT_EQ(parse_case_text(kMinimal + "[integrator]\nsteps_per_period = 250.0\n", "c").integrator.steps_per_period, 250);
  EXPECT_HAS(set_error({"integrator.steps_per_period=250.5"}), "integrator.steps_per_period = 250.5: expected an integer");
  EXPECT_HAS(set_error({"run.seed=1e30"}), "run.seed = 1e+30 is out of range: accepted [0, 9.2e+18]");
  EXPECT_HAS(set_error({"run.seed=9223372036854775808"}), "run.seed = 9.2233720");
  EXPECT_HAS(set_error({"volume.count=-1"}, kVolume), "volume.count = -1 is out of range: accepted [1, 5e+07]");
}

TEST(InputLimits, StepCountsAndStepLength) {
  // 1e20 s overflowed the step count and ran no step at all; now out of range.
  EXPECT_HAS(set_error({"run.t_end=1e20"}), "run.t_end = 1e+20 is out of range: accepted (0, 1e+09] (s)");
  const std::string many = set_error({"run.t_end=1e8"});
  EXPECT_HAS(many, "run.t_end = 1e+08 s needs 1.75e+13 time steps");
  EXPECT_HAS(many, "accepted at most 1e+10 steps, i.e. run.t_end <= 57142.9 s");
  // A step longer than the run (the pair was reported "not agglomerated" after one giant step).
  const std::string one = set_error({"acoustic.frequency=0.002"});
  EXPECT_HAS(one, "run.t_end = 0.5 s is shorter than one time step, dt = 1 / (acoustic.frequency 0.002 Hz");
  EXPECT_HAS(set_error({"acoustic.frequency=1e-300"}), "acoustic.frequency = 1e-300 is out of range: accepted [0.001");
  EXPECT_HAS(set_error({"run.t_end=1e-9"}), "accepted run.t_end >= 5.71429e-06 s");
  EXPECT_EQ(set_error({"run.t_end=5.8e-6"}), "");  // one step
}

TEST(InputLimits, OutputSizes) {
  EXPECT_HAS(set_error({"output.vtk_interval=1e-6"}, kVolume), "output.vtk_interval = 1e-06 s with run.t_end = 10 s would "
                                                               "write 1e+07 VTK snapshots; accepted at most 100000");
  EXPECT_HAS(set_error({"output.histogram_bins=10000", "output.histogram_interval=1e-5"}, kVolume),
             "size distribution rows");
  EXPECT_HAS(set_error({"output.trajectory_stride=1", "run.t_end=50000"}), "trajectory rows; accepted at most 1e+08");
}

TEST(InputLimits, VolumeNeighbourSearch) {
  // 1 Hz: the automatic skin 0.4 U0/omega is 78 box edges (the run used to exhaust memory).
  const CaseDef wide = load_case(kVolume, {"acoustic.frequency=1", "run.t_end=2"});
  EXPECT_HAS(error_of([&] { make_volume_simulation(wide); }), "is 78.11 box edges");
  const CaseDef dense = load_case(kVolume, {"volume.count=5000000", "run.t_end=0.01"});
  EXPECT_HAS(error_of([&] { check_volume_geometry(dense, volume_geometry(dense)); }), "the neighbour list would hold");
}

TEST(InputLimits, PairTableRowsNameRowAndColumn) {
  const CaseDef base = load_case(kExample);
  auto table_error = [&](const std::string& row) {
    CsvTable t{{"f_hz", "r_um", "theta_deg", "qp"}, {}};
    t.rows.push_back({"700", "142", "0", ""});
    std::vector<std::string> fields;
    std::string f;
    std::istringstream in(row);
    while (std::getline(in, f, ',')) fields.push_back(f);
    while (fields.size() < 4) fields.emplace_back();
    t.rows.push_back(fields);
    return error_of([&] { pair_cases_from_table(base, t, "rows.csv"); });
  };
  EXPECT_EQ(table_error("800,162,11,0.4"), "");
  EXPECT_HAS(table_error("1e400,142,0"), "rows.csv: data row 2, column f_hz = '1e400': beyond the range of a double");
  EXPECT_HAS(table_error("700,abc,0"), "rows.csv: data row 2, column r_um = 'abc' is not a number");
  EXPECT_HAS(table_error("700,142,nan"), "data row 2, column theta_deg = 'nan': pair.angle = nan is not a finite number");
  EXPECT_HAS(table_error("700,142,0,2"), "column qp = '2': entrainment.qp = 2 is out of range: accepted [0, 1]");
  EXPECT_HAS(table_error("700,5,0"), "data row 2 (f_hz = 700, r_um = 5, theta_deg = 0): pair.separation");
  EXPECT_HAS(table_error("0.002,142,0"), "data row 2 (f_hz = 0.002, r_um = 142, theta_deg = 0): run.t_end = 0.5 s is "
                                        "shorter than one time step");
}
