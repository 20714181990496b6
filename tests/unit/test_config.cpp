// Configuration: every kind of bad input gives one clear ConfigError naming the key, the value
// and what is accepted; `--set` parses by the key's declared type.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/config.hpp"
#include "run_helpers.hpp"

using namespace sonodem;
using sonodem::test::error_of;

namespace {
const std::string kExample = SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml";
const std::string kMinimal = "[acoustic]\nfrequency = 700\nu0 = 0.44\n";

std::string parse_error(const std::string& text) {
  return error_of([&] { validate(parse_case_text(text, "case.toml")); });
}
}  // namespace

TEST(Config, ExampleLoadsWithDocumentedValues) {
  const CaseDef def = load_case(kExample);
  EXPECT_TRUE(def.is_pair());
  EXPECT_DOUBLE_EQ(def.acoustic.frequency, 700.0);
  EXPECT_DOUBLE_EQ(*def.acoustic.u0, 0.44);
  EXPECT_FALSE(def.acoustic.spl.has_value());
  EXPECT_EQ(def.wake.tangential, "paper");
  EXPECT_EQ(def.integrator.steps_per_period, 250);
  EXPECT_DOUBLE_EQ(def.t_end(), 0.5);
}

TEST(Config, DefaultsOfAMinimalCase) {
  const CaseDef def = parse_case_text(kMinimal, "min.toml");
  EXPECT_EQ(def.wake.tangential, "paper");
  EXPECT_EQ(def.integrator.scheme, "exponential");
  EXPECT_EQ(def.drag.law, "oseen");
  EXPECT_FALSE(def.radiation_pressure.enabled);
  EXPECT_DOUBLE_EQ(def.t_end(), 0.5);
}

TEST(Config, UnknownKey) {
  const std::string e = parse_error(kMinimal + "[wake]\ntangental = \"paper\"\n");
  EXPECT_NE(e.find("case.toml:5: unknown key 'wake.tangental'"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'wake.tangential'"), std::string::npos) << e;
}

TEST(Config, WrongType) {
  const std::string e = parse_error(kMinimal + "[integrator]\nsteps_per_period = \"many\"\n");
  EXPECT_NE(e.find("integrator.steps_per_period = \"many\": expected an integer"), std::string::npos) << e;
  const std::string b = parse_error(kMinimal + "[wake]\nenabled = 1\n");
  EXPECT_NE(b.find("wake.enabled = 1: expected a boolean"), std::string::npos) << b;
  const std::string a = parse_error(kMinimal + "[pair]\nangle = [1, 2]\n");
  EXPECT_NE(a.find("pair.angle: expected a number, got a TOML array"), std::string::npos) << a;
}

TEST(Config, ValueOutOfRange) {
  const std::string e = parse_error("[acoustic]\nfrequency = -700\nu0 = 0.44\n");
  EXPECT_NE(e.find("acoustic.frequency = -700 is out of range: accepted [0.001, 1e+07] (Hz)"), std::string::npos) << e;
  const std::string q = parse_error(kMinimal + "[entrainment]\nmode = \"prescribed\"\nqp = 1.5\n");
  EXPECT_NE(q.find("entrainment.qp = 1.5 is out of range: accepted [0, 1]"), std::string::npos) << q;
  const std::string c = parse_error(kMinimal + "[wake]\ntangential = \"sideways\"\n");
  EXPECT_NE(c.find("wake.tangential = \"sideways\" is not accepted: choose one of \"paper\", \"oseen\""),
            std::string::npos) << c;
}

TEST(Config, SplAndU0BothOrNeither) {
  const std::string both = parse_error(kMinimal + "spl = 136\n");
  EXPECT_NE(both.find("acoustic.spl = 136 and acoustic.u0 = 0.44 are both given: give exactly one"), std::string::npos)
      << both;
  const std::string neither = parse_error("[acoustic]\nfrequency = 700\n");
  EXPECT_NE(neither.find("neither acoustic.spl nor acoustic.u0 is given"), std::string::npos) << neither;
}

TEST(Config, UnstableVerletStep) {
  // 0.05 um glass: tau = 7.3e-11 s, far below dt = T/250 at 700 Hz.
  const std::string e =
      parse_error(kMinimal + "[integrator]\nscheme = \"verlet\"\n[pair]\nradius_1 = 0.05e-6\n");
  EXPECT_NE(e.find("integrator.scheme = \"verlet\" with integrator.steps_per_period = 250"), std::string::npos) << e;
  EXPECT_NE(e.find("radius 5e-08 m"), std::string::npos) << e;
  EXPECT_NE(e.find("integrator.steps_per_period >="), std::string::npos) << e;
  // The exponential scheme takes the same step.
  EXPECT_EQ(parse_error(kMinimal + "[pair]\nradius_1 = 0.05e-6\n"), "");
}

TEST(Config, MissingFile) {
  const std::string e = error_of([] { load_case("/no/such/case.toml"); });
  EXPECT_NE(e.find("cannot open case file '/no/such/case.toml'"), std::string::npos) << e;
}

TEST(Config, InvalidToml) {
  const std::string e = parse_error("[acoustic\nfrequency = 700\n");
  EXPECT_NE(e.find("case.toml:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid TOML"), std::string::npos) << e;
}

TEST(Config, PrescribedNeedsQpAndPairGeometry) {
  EXPECT_NE(parse_error(kMinimal + "[entrainment]\nmode = \"prescribed\"\n").find("needs entrainment.qp"),
            std::string::npos);
  EXPECT_NE(parse_error(kMinimal + "[pair]\nseparation = 7e-6\n").find("would start in contact"), std::string::npos);
}

TEST(Config, SetParsesByDeclaredType) {
  CaseDef def = load_case(kExample, {"wake.tangential=oseen", "integrator.steps_per_period=500", "body.gravity=false",
                                     "acoustic.frequency=1.5e3", "entrainment.mode='prescribed'", "entrainment.qp=0.3"});
  EXPECT_EQ(def.wake.tangential, "oseen");
  EXPECT_EQ(def.integrator.steps_per_period, 500);
  EXPECT_FALSE(def.body.gravity);
  EXPECT_DOUBLE_EQ(def.acoustic.frequency, 1500.0);
  EXPECT_EQ(def.entrainment.mode, "prescribed");
  EXPECT_NE(error_of([&] { apply_override(def, "integrator.steps_per_period=2.5"); }).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(def, "body.gravity=yes"); }).find("expected true or false"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(def, "nokey=1"); }).find("unknown key 'nokey'"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_override(def, "acoustic.frequency"); }).find("expected key=value"), std::string::npos);
}

TEST(Config, EveryKeyIsDocumented) {
  std::ifstream docs(SONODEM_SOURCE_DIR "/docs/configuration.md");
  ASSERT_TRUE(docs.good());
  const std::string text((std::istreambuf_iterator<char>(docs)), std::istreambuf_iterator<char>());
  for (const auto& spec : case_schema()) {
    // (appended, not "`" + key: GCC 12 warns falsely, -Wrestrict, on a literal plus a string)
    std::string quoted(1, '`');
    quoted.append(spec.key).push_back('`');
    EXPECT_NE(text.find(quoted), std::string::npos) << spec.key;
  }
}

TEST(Config, EveryExampleLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(SONODEM_SOURCE_DIR "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_EQ(error_of([&] { load_case(entry.path()); }), "") << entry.path();
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(Config, EveryKeyAppearsInACommentedExample) {
  // Each key `section.name` must be written (or shown commented out) under [section] in at least
  // one example, so that every key has a commented example of its use.
  std::vector<std::string> texts;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(SONODEM_SOURCE_DIR "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    std::ifstream in(entry.path());
    texts.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  for (const auto& spec : case_schema()) {
    const std::string key(spec.key);
    std::string section(1, '[');
    section.append(key, 0, key.find('.')).push_back(']');
    const std::string name = key.substr(key.find('.') + 1);
    bool found = false;
    for (const auto& t : texts) {
      const auto s = t.find("\n" + section);
      if (s == std::string::npos) continue;
      const auto next = t.find("\n[", s + 1);
      const std::string body = t.substr(s, next == std::string::npos ? std::string::npos : next - s);
      found = found || body.find("\n" + name + " =") != std::string::npos || body.find("\n# " + name + " =") != std::string::npos;
    }
    EXPECT_TRUE(found) << key << " appears in no example";
  }
}

// Keys given for another scheme, case type or model are named (the command line warns), and the
// examples, also with the settings their comments recommend, set none.
TEST(Config, UnusedKeysAreNamedWithWhy) {
  const std::string volume = SONODEM_SOURCE_DIR "/examples/flyash/142dB_2664_a432.toml";
  const auto unused = unused_keys(load_case(volume, {"integrator.phase_points=8", "pair.radius_1=2e-6"}));
  ASSERT_EQ(unused.size(), 2u);
  EXPECT_NE(unused[0].find("integrator.phase_points = 8 has no effect: it applies to integrator.scheme = \"averaged\""),
            std::string::npos) << unused[0];
  EXPECT_NE(unused[1].find("pair.radius_1"), std::string::npos) << unused[1];
  const auto no_passes = unused_keys(load_case(volume, {"integrator.scheme=averaged", "integrator.corrections=0",
                                                        "integrator.corrector_reach=0.3"}));
  ASSERT_EQ(no_passes.size(), 1u);
  EXPECT_NE(no_passes[0].find("integrator.corrections = 0"), std::string::npos) << no_passes[0];
  EXPECT_EQ(unused_keys(load_case(volume, {"wake.enabled=false", "radiation_pressure.enabled=true",
                                           "wake.cutoff_factor=400"})), std::vector<std::string>{});
  const std::vector<std::string> recommended{
      "wake.tangential=oseen", "integrator.scheme=averaged", "integrator.predictor=history", "integrator.corrections=2",
      "integrator.span_max_periods=16", "integrator.span_tolerance=0.3", "integrator.phase_points=8",
      "integrator.close_pair_sweep=0.4", "integrator.corrector_reach=0.3"};
  for (const auto& entry : std::filesystem::recursive_directory_iterator(SONODEM_SOURCE_DIR "/examples")) {
    if (entry.path().extension() != ".toml") continue;
    const CaseDef def = load_case(entry.path());
    EXPECT_EQ(unused_keys(def), std::vector<std::string>{}) << entry.path();
    if (!def.is_pair()) {
      EXPECT_EQ(unused_keys(load_case(entry.path(), recommended)), std::vector<std::string>{}) << entry.path();
    }
  }
}
