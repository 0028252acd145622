#include "config/config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace wingman::config {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Config, DefaultsAreThePaperAndBriefValues) {
  const Settings s;
  EXPECT_EQ(s.model.interception.range_m, 800.0);
  EXPECT_NEAR(s.model.interception.antenna_train_max_rad, 5.0 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(s.model.airspace.altitude_min_m, 1000.0);
  EXPECT_EQ(s.model.airspace.altitude_max_m, 13000.0);
  EXPECT_EQ(s.model.pursuit.d_opt_m, 800.0);
  EXPECT_EQ(s.model.bait.d_opt_m, 1500.0);
  EXPECT_EQ(s.model.init.box_x_m, 20000.0);
  EXPECT_EQ(s.model.init.vacuum_x_m, 4000.0);
}

TEST(Config, FileOverlaysDefaultsWithDegreesConverted) {
  Settings s;
  ApplyToml(s, R"(
[flight]
substep_s = 0.05
pitch_limit_deg = 60
[reward.pursuit]
w_angle = 0.5
)",
            "test.toml");
  EXPECT_EQ(s.model.flight.substep_s, 0.05);
  EXPECT_NEAR(s.model.flight.pitch_limit_rad, M_PI / 3.0, 1e-15);
  EXPECT_EQ(s.model.pursuit.w_angle, 0.5);
  EXPECT_EQ(s.model.pursuit.w_distance, 0.3);  // untouched keys keep their defaults
}

TEST(Config, UnknownKeyNamesFileKeyAndTheChoices) {
  Settings s;
  const std::string e = ErrorOf([&] { ApplyToml(s, "[flight]\ngravity = 9.8\n", "my.toml"); });
  EXPECT_TRUE(Contains(e, "my.toml")) << e;
  EXPECT_TRUE(Contains(e, "'flight.gravity'")) << e;
  EXPECT_TRUE(Contains(e, "gravity_mps2")) << e;
  const std::string section = ErrorOf([&] { ApplyToml(s, "[flihgt]\ngravity_mps2 = 9.8\n", "my.toml"); });
  EXPECT_TRUE(Contains(section, "sections")) << section;
  EXPECT_TRUE(Contains(section, "flight")) << section;
}

TEST(Config, WrongTypeNamesTheExpectedType) {
  Settings s;
  const std::string e = ErrorOf([&] { ApplyToml(s, "[flight]\nsubstep_s = \"fast\"\n", "t.toml"); });
  EXPECT_TRUE(Contains(e, "t.toml: key 'flight.substep_s' has the wrong type: expected a number")) << e;
  const std::string b = ErrorOf([&] { ApplyToml(s, "[flight]\nsubstep_s = true\n", "t.toml"); });
  EXPECT_TRUE(Contains(b, "expected a number")) << b;
}

TEST(Config, OutOfRangeNamesTheBounds) {
  Settings s;
  const std::string e = ErrorOf([&] { ApplyToml(s, "[flight]\nsubstep_s = -1\n", "t.toml"); });
  EXPECT_TRUE(Contains(e, "'flight.substep_s' = -1 is out of range: expected 0.001 <= value <= 1")) << e;
}

TEST(Config, IntegersAreAcceptedForNumbers) {
  Settings s;
  ApplyToml(s, "[interception]\nrange_m = 900\n", "t.toml");
  EXPECT_EQ(s.model.interception.range_m, 900.0);
}

TEST(Config, InvalidTomlNamesTheLine) {
  Settings s;
  const std::string e = ErrorOf([&] { ApplyToml(s, "[flight]\n\nsubstep_s = = 3\n", "bad.toml"); });
  EXPECT_TRUE(Contains(e, "bad.toml:3")) << e;
  EXPECT_TRUE(Contains(e, "not valid TOML")) << e;
}

TEST(Config, OverridesSetAnyKey) {
  Settings s;
  ApplyOverride(s, "matrix_game.d0_m=1500");
  EXPECT_EQ(s.model.matrix_game.d0_m, 1500.0);
  ApplyOverride(s, "interception.aspect_max_deg=60");
  EXPECT_NEAR(s.model.interception.aspect_max_rad, M_PI / 3.0, 1e-15);
}

TEST(Config, BadOverridesAreClear) {
  Settings s;
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "flight.substep_s"); }), "expected section.key=value"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "flight.substep_s=abc"); }),
                       "--set flight.substep_s=abc: key 'flight.substep_s' = 'abc': expected a number"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "flight.substep_s=0.1x"); }), "expected a number"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "nope.key=1"); }), "is unknown"));
  EXPECT_TRUE(
      Contains(ErrorOf([&] { ApplyOverride(s, "flight.speed_min_mps=400"); }), "speed_min_mps < speed_max_mps"));
}

TEST(Config, RelationsAreValidated) {
  Settings s;
  ApplyToml(s, "[airspace]\naltitude_min_m = 9000\naltitude_max_m = 8000\n", "t.toml");
  const std::string e = ErrorOf([&] { Validate(s, "t.toml"); });
  EXPECT_TRUE(Contains(e, "t.toml: keys airspace.altitude_min_m, airspace.altitude_max_m")) << e;
}

TEST(Config, Bf16OperandsNeedOneDnn) {
  Settings s;
  ApplyToml(s, "[learner]\nprecision = \"bf16\"\n", "t.toml");
  EXPECT_EQ(s.learner.precision, Precision::kBf16);
  Validate(s, "t.toml");  // on oneDNN, the default
  s.learner.gemm = Gemm::kBlas;
  const std::string e = ErrorOf([&] { Validate(s, "t.toml"); });
  EXPECT_TRUE(Contains(e, "t.toml: keys learner.precision, learner.gemm: expected gemm = \"onednn\"")) << e;
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "learner.precision=fp16"); }), "fp32")) << "the choices";
}

TEST(Config, MultiScenariosAreValidatedAsTheyAreRead) {
  Settings s;
  const std::string e = ErrorOf([&] { ApplyToml(s, "[schedule]\nmulti_scenarios = \"2v2,3x2\"\n", "t.toml"); });
  EXPECT_TRUE(Contains(e, "t.toml: key 'schedule.multi_scenarios': unknown scenario '3x2'")) << e;
}

TEST(Config, TypedSettingsAreParsedOnceAndWrittenBackAsRead) {
  Settings s;
  ApplyToml(s,
            "[learner]\nalgorithm = \"double_dqn\"\nhidden = \"64,32\"\nobservation = "
            "\"extended\"\n[schedule]\nmulti_scenarios = \"3v1,2v2\"\n",
            "t.toml");
  EXPECT_EQ(s.learner.algorithm, Algorithm::kDoubleDqn);
  EXPECT_EQ(s.learner.hidden, (std::vector<std::int64_t>{64, 32}));
  EXPECT_EQ(s.learner.observation, sim::ObservationPreset::kExtended);
  ASSERT_EQ(s.schedule.multi_scenarios.size(), 2u);
  EXPECT_EQ(s.schedule.multi_scenarios[0].red_count, 3);
  EXPECT_EQ(s.schedule.multi_scenarios[1].blue_count, 2);
  const std::string toml = ToToml(s);
  EXPECT_TRUE(Contains(toml, "algorithm = \"double_dqn\"")) << toml;
  EXPECT_TRUE(Contains(toml, "hidden = \"64,32\"")) << toml;
  EXPECT_TRUE(Contains(toml, "observation = \"extended\"")) << toml;
  EXPECT_TRUE(Contains(toml, "multi_scenarios = \"3v1,2v2\"")) << toml;
  Settings back;
  ApplyToml(back, toml, "written");
  EXPECT_EQ(ToToml(back), toml);
  const std::string e = ErrorOf([&] { ApplyOverride(s, "learner.hidden=64,0"); });
  EXPECT_TRUE(Contains(e, "--set learner.hidden=64,0: key 'learner.hidden': hidden layer widths '64,0'")) << e;
  EXPECT_EQ(s.learner.hidden, (std::vector<std::int64_t>{64, 32}));  // a refused value changes nothing
  ApplyOverride(s, "schedule.self_play_models=models/a.pt, models/b.pt");
  EXPECT_EQ(s.schedule.self_play_models, (std::vector<std::string>{"models/a.pt", "models/b.pt"}));
  EXPECT_TRUE(Contains(ToToml(s), "self_play_models = \"models/a.pt,models/b.pt\"")) << ToToml(s);
  const std::string l = ErrorOf([&] { ApplyOverride(s, "schedule.self_play_models=a.pt,,b.pt"); });
  EXPECT_TRUE(Contains(l, "key 'schedule.self_play_models': an empty entry in 'a.pt,,b.pt'")) << l;
  const std::string o = ErrorOf([&] { ApplyOverride(s, "learner.observation=full"); });
  EXPECT_TRUE(Contains(o, "learner.observation")) << o;
  EXPECT_TRUE(Contains(o, "paper")) << o;
}

TEST(Config, MissingFileIsClear) {
  const std::string e = ErrorOf([] { LoadSettings("/nonexistent/x.toml"); });
  EXPECT_TRUE(Contains(e, "/nonexistent/x.toml: no such config file")) << e;
}

TEST(Config, OnlySmallRegularFilesAreRead) {
  // /dev/zero would fill memory and a FIFO block: neither is opened
  EXPECT_TRUE(Contains(ErrorOf([] { LoadSettings("/dev/zero"); }), "/dev/zero: not a regular file"));
  EXPECT_TRUE(Contains(ErrorOf([] { LoadSettings("/tmp"); }), "/tmp: not a regular file"));
  const std::filesystem::path big =
      std::filesystem::temp_directory_path() / ("wingman_big_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(big);
    out << std::string(kMaxConfigBytes + 1, '#');
  }
  EXPECT_TRUE(Contains(ErrorOf([&] { LoadSettings(big); }), "too large for a config file"));
  std::filesystem::remove(big);
}

TEST(Config, OverridesTakeBaseTenIntegersAndDecimalNumbersOnly) {
  Settings s;
  ApplyOverride(s, "learner.batch_size=010");
  EXPECT_EQ(s.learner.batch_size, 10);
  EXPECT_TRUE(
      Contains(ErrorOf([&] { ApplyOverride(s, "learner.batch_size=0x10"); }), "expected an integer in base 10"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "learner.batch_size=1e3"); }), "expected an integer in base 10"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "flight.substep_s=0x1p-3"); }), "expected a number"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "flight.substep_s= 0.05"); }), "expected a number"));
  EXPECT_TRUE(Contains(ErrorOf([&] { ApplyOverride(s, "flight.substep_s=inf"); }), "expected a number"));
  ApplyOverride(s, "flight.substep_s=5e-2");
  EXPECT_DOUBLE_EQ(s.model.flight.substep_s, 0.05);
}

TEST(Config, SwitchesAreBooleans) {
  Settings s;
  ApplyOverride(s, "outcome.interceptions_only=true");
  ApplyOverride(s, "matrix_game.plain=true");
  ApplyToml(s, "[interception]\nat_decisions_only = true\n[shield]\nteammates = false\n", "inline");
  EXPECT_TRUE(s.model.outcome.interceptions_only);
  EXPECT_TRUE(s.model.matrix_game.plain);
  EXPECT_TRUE(s.model.interception.at_decisions_only);
  EXPECT_FALSE(s.model.shield.teammates);
  EXPECT_THROW(ApplyOverride(s, "matrix_game.plain=1"), ConfigError);
  EXPECT_THROW(ApplyToml(s, "[outcome]\ninterceptions_only = \"yes\"\n", "inline"), ConfigError);
  EXPECT_THROW(ApplyOverride(s, "shield.depth=3"), ConfigError);
}

TEST(Config, EffectiveTomlRoundTrips) {
  Settings s;
  ApplyOverride(s, "flight.pitch_limit_deg=70");
  ApplyOverride(s, "reward.bait.alpha0_deg=45");
  const std::string text = ToToml(s);
  Settings back;
  ApplyToml(back, text, "roundtrip");
  EXPECT_NEAR(back.model.flight.pitch_limit_rad, s.model.flight.pitch_limit_rad, 1e-12);
  EXPECT_NEAR(back.model.bait.alpha0_rad, s.model.bait.alpha0_rad, 1e-12);
  EXPECT_EQ(ToToml(back), text);
  for (const Field& f : Fields()) EXPECT_TRUE(Contains(text, f.key.substr(f.key.rfind('.') + 1) + " = ")) << f.key;
}

TEST(Config, ShippedPresetsLoadAndDefaultMatchesTheBuiltIns) {
  const std::filesystem::path dir = std::filesystem::path(WINGMAN_SOURCE_DIR) / "configs";
  ASSERT_TRUE(std::filesystem::exists(dir / "default.toml"));
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(LoadSettings(entry.path()));
  }
  EXPECT_EQ(ToToml(LoadSettings(dir / "default.toml")), ToToml(Settings{}));
  // and it is the built-ins as `wingman config` writes them, every key named (a key
  // added without regenerating it would read its default and pass the line above)
  std::ifstream in(dir / "default.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, ToToml(Settings{})) << "regenerate it: build/wingman config > configs/default.toml";
}

TEST(Config, ARemovedKeyReadsOnlyAtTheValueThisBuildFlies) {
  // an older build's settings dump (a checkpoint's, a recipe step's) names every key it had
  Settings s;
  EXPECT_NO_THROW(ApplyToml(s, "[allocation]\nthreat_range_m = 2000.0\nbracket_angle_deg = 120\n", "old.toml"));
  EXPECT_EQ(ToToml(s), ToToml(Settings{}));
  const std::string other = ErrorOf([&] { ApplyToml(s, "[allocation]\nthreat_range_m = 1500.0\n", "old.toml"); });
  EXPECT_EQ(other,
            "old.toml: key 'allocation.threat_range_m' was removed (team-cover, team-drag and team-escort were "
            "removed; docs/experiments/): it reads only at 2000, the value this build flies");
  const std::string set = ErrorOf([&] { ApplyOverride(s, "allocation.bracket_radius_m=1500"); });
  EXPECT_EQ(set,
            "--set allocation.bracket_radius_m=1500: key 'allocation.bracket_radius_m' was removed (team-bracket "
            "was removed; docs/experiments/)");
  // and the file the built-ins are written to names it no more
  EXPECT_FALSE(Contains(ToToml(Settings{}), "threat_range_m"));
}

TEST(Config, TheOldRoleSwitchesReadAsTheirValueOfMultiRoles) {
  // an older build's dump names both switches; true is the value it became, false the default
  Settings fixed, none, reallocated;
  ApplyToml(fixed, "[schedule]\nmulti_reallocate_roles = false\nmulti_no_roles = false\n", "old.toml");
  EXPECT_EQ(fixed.schedule.multi_roles, MultiRoles::kFixed);
  ApplyToml(none, "[schedule]\nmulti_reallocate_roles = false\nmulti_no_roles = true\n", "old.toml");
  EXPECT_EQ(none.schedule.multi_roles, MultiRoles::kNone);
  ApplyToml(reallocated, "[schedule]\nmulti_reallocate_roles = true\nmulti_no_roles = false\n", "old.toml");
  EXPECT_EQ(reallocated.schedule.multi_roles, MultiRoles::kReallocated);
  Settings s;
  EXPECT_EQ(ErrorOf([&] { ApplyToml(s, "[schedule]\nmulti_no_roles = 1\n", "old.toml"); }),
            "old.toml: key 'schedule.multi_no_roles' has the wrong type: expected true or false (it is now "
            "schedule.multi_roles = \"none\")");
  EXPECT_EQ(ErrorOf([&] { ApplyOverride(s, "schedule.multi_no_roles=true"); }),
            "--set schedule.multi_no_roles=true: key 'schedule.multi_no_roles' was replaced by schedule.multi_roles "
            "(true is --set schedule.multi_roles=none)");
  EXPECT_EQ(ErrorOf([&] { ApplyOverride(s, "schedule.multi_roles=paper"); }).find("--set schedule.multi_roles=paper"),
            0u);
  ApplyOverride(s, "schedule.multi_roles=reallocated");
  EXPECT_EQ(s.schedule.multi_roles, MultiRoles::kReallocated);
  EXPECT_TRUE(Contains(ToToml(Settings{}), "multi_roles = \"fixed\""));
  EXPECT_FALSE(Contains(ToToml(Settings{}), "multi_no_roles"));
}

}  // namespace
}  // namespace wingman::config
