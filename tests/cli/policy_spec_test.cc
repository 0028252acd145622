#include "cli/policy_spec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "cli/errors.h"
#include "sim/actions.h"
#include "sim/engagement.h"
#include "sim/evasion.h"
#include "sim/matrix_game.h"
#include "test_support.h"

namespace wingman::cli {
namespace {

TEST(PolicySpec, ParsingReadsNoFiles) {
  const PolicySpec paper = ParsePolicySpec("team-paper:/p.pt,/b.pt+shield", "--red");
  EXPECT_EQ(paper.kind, PolicyKind::kTeamPaper);
  EXPECT_EQ(paper.pursuit_model, "/p.pt");
  EXPECT_EQ(paper.bait_model, "/b.pt");
  EXPECT_TRUE(paper.shield);
  EXPECT_EQ(ParsePolicySpec("team-paper", "--red").pursuit_model, "models/team-pursuit.pt");
  EXPECT_EQ(ParsePolicySpec("team-paper", "--red").bait_model, "models/team-bait.pt");
  const PolicySpec bait = ParsePolicySpec("bait:/nonexistent.pt", "--red");
  EXPECT_EQ(bait.kind, PolicyKind::kBaitModel);
  EXPECT_EQ(bait.bait_model, "/nonexistent.pt");
  EXPECT_FALSE(bait.shield);
  // the shortest spec flies the shipped team
  const PolicySpec team = ParsePolicySpec("team+shield", "--red");
  EXPECT_EQ(team.kind, PolicyKind::kTeam);
  EXPECT_EQ(team.pursuit_model, "models/team.pt");
  EXPECT_TRUE(team.bait_model.empty());
  EXPECT_TRUE(team.shield);
  EXPECT_EQ(ParsePolicySpec("team:/q.pt", "--red").pursuit_model, "/q.pt");
  EXPECT_EQ(ParsePolicySpec("team-extend", "--red").pursuit_model, "models/team.pt");
  // $WINGMAN_MODELS moves every bare spec's models (the Python package's own)
  ::setenv("WINGMAN_MODELS", "/opt/wm", 1);
  EXPECT_EQ(ParsePolicySpec("team", "--red").pursuit_model, "/opt/wm/team.pt");
  EXPECT_EQ(ParsePolicySpec("team-paper", "--red").bait_model, "/opt/wm/team-bait.pt");
  EXPECT_EQ(ParsePolicySpec("team:/q.pt", "--red").pursuit_model, "/q.pt");
  ::unsetenv("WINGMAN_MODELS");
  EXPECT_EQ(ParsePolicySpec("random", "--blue").kind, PolicyKind::kRandom);
  for (const char* bad : {"", "+shield", "matrix+shield", "pursuit:", "team:", "team:a,b",
                          "team-paper:", "team-paper:a", "team-paper:a,", "team-extend:", "Matrix"})
    EXPECT_THROW(ParsePolicySpec(bad, "--red"), UsageError) << "'" << bad << "'";
}

TEST(PolicySpec, AnOldNameSaysWhereItsPolicyWent) {
  const auto message = [](const char* spec) {
    try {
      ParsePolicySpec(spec, "--red");
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("team-no-roles:/q.pt+shield"),
            "unknown policy 'team-no-roles:/q.pt+shield' for --red: renamed: team[:PURSUIT] flies every red on its "
            "nearest live blue");
  for (const char* removed : {"team-lure", "team-focus", "team-cover", "team-drag", "team-escort", "team-bracket:x.pt"})
    EXPECT_NE(message(removed).find("removed: measured worse than team"), std::string::npos) << removed;
}

TEST(PolicySpec, BuildsEveryNamedPolicy) {
  for (const char* spec : {"matrix", "straight", "circle", "random"})
    EXPECT_EQ(MakePolicy(spec, "--red")->Name(), spec);
}

TEST(PolicySpec, UnknownSpecNamesTheOptionAndTheChoices) {
  try {
    MakePolicy("sprial", "--blue");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), std::string("unknown policy 'sprial' for --blue: expected ") + PolicySpecHelp());
  }
}

#ifdef WINGMAN_WITH_TORCH
TEST(PolicySpec, TeamSpecsLoadTheShippedModelsByDefault) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(WINGMAN_SOURCE_DIR);  // the defaults are relative to the repository root
  EXPECT_EQ(MakePolicy("team", "--red")->Name(), "team");
  EXPECT_EQ(MakePolicy("team-paper", "--red")->Name(), "team-paper");
  EXPECT_EQ(MakePolicy("team-extend+shield", "--red")->Name(), "team-extend+shield");
  EXPECT_EQ(MakePolicy("team-paper:models/pursuit.pt,models/bait.pt", "--red")->Name(),
            "team-paper:models/pursuit.pt,models/bait.pt");
  EXPECT_EQ(MakePolicy("pursuit:models/pursuit.pt", "--red")->Name(), "pursuit:models/pursuit.pt");
  std::filesystem::current_path(cwd);
}

TEST(PolicySpec, EachTeamSpecFliesItsOwnAllocation) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(WINGMAN_SOURCE_DIR);
  const sim::Model m;
  // 3v2: red0 and red1 close behind blue3; red2 far east, nearest to blue4
  const sim::Engagement e(m, sim::Scenario{3, 2}, 300.0, testing::ThreeVersusTwoStart());
  struct Red2 {
    int target;
    std::optional<sim::Role> role;
  };
  auto red2 = [&](const char* spec) {
    const std::unique_ptr<sim::Policy> p = MakePolicy(spec, "--red");
    p->Reset(e, sim::Team::kRed, 1);
    std::vector<sim::Controls> controls(5);
    p->Decide(e, sim::Team::kRed, controls);
    return Red2{p->AssignedTarget(2), p->AssignedRole(2)};
  };
  const Red2 table = red2("team-paper"), nearest = red2("team");
  std::filesystem::current_path(cwd);
  EXPECT_EQ(table.target, 4);
  EXPECT_EQ(table.role, sim::Role::kBait);
  EXPECT_EQ(nearest.target, 4);
  EXPECT_EQ(nearest.role, sim::Role::kPursuit);
}

TEST(PolicySpec, TeamExtendsFreeFighterFliesTheDrag) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(WINGMAN_SOURCE_DIR);
  const sim::Model m;
  // a slow 2-on-1: blue2 flies +y with red0 on its nose, red1 off its wing and a little behind
  const sim::Engagement slow(m, sim::Scenario{2, 1}, 300.0,
                             {testing::Level(0, 1000, 7000, 0, 120), testing::Level(600, -100, 7000, 0, 120),
                              testing::Level(0, 0, 7000, 0, 120)});
  auto fly = [&](const char* spec) {
    std::unique_ptr<sim::Policy> p = MakePolicy(spec, "--red");
    p->Reset(slow, sim::Team::kRed, 1);
    std::vector<sim::Controls> controls(slow.uav_count());
    p->Decide(slow, sim::Team::kRed, controls);
    return std::make_pair(p->AssignedRole(1), controls[1]);
  };
  const auto [free_role, free] = fly("team-extend");
  const auto [pursuer_role, pursuer] = fly("team");
  std::filesystem::current_path(cwd);
  auto same = [](const sim::Controls& a, const sim::Controls& b) {
    return a.nx == b.nx && a.nz == b.nz && a.phi_rad == b.phi_rad;
  };
  sim::Evasion evasion;
  EXPECT_EQ(free_role, sim::Role::kBait);
  EXPECT_TRUE(same(free, sim::ActionControls(sim::BestAction(evasion.Score(slow, 1)))));
  EXPECT_EQ(pursuer_role, sim::Role::kPursuit);
  EXPECT_FALSE(same(free, pursuer));  // so this start tells the free fighter from the pursuit network
}

TEST(PolicySpec, ModelFlownSpecsTakeTheShield) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(WINGMAN_SOURCE_DIR);
  EXPECT_EQ(MakePolicy("team+shield", "--red")->Name(), "team+shield");
  EXPECT_EQ(MakePolicy("team-paper+shield", "--red")->Name(), "team-paper+shield");
  EXPECT_EQ(MakePolicy("pursuit:models/pursuit.pt+shield", "--red")->Name(), "pursuit:models/pursuit.pt+shield");
  std::filesystem::current_path(cwd);
  try {
    MakePolicy("matrix+shield", "--red");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("+shield needs a model-flown spec"), std::string::npos) << e.what();
  }
}

TEST(PolicySpec, BadTeamSpecsAreClearErrors) {
  EXPECT_THROW(MakePolicy("team-paper:only-one.pt", "--red"), UsageError);
  try {
    MakePolicy("team-paper:/nonexistent/p.pt,/nonexistent/b.pt", "--red");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/p.pt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakePolicy("team:/nonexistent/p.pt", "--red"), std::exception);
}
#endif

}  // namespace
}  // namespace wingman::cli

namespace wingman::cli {
namespace {

TEST(PolicySpec, TheRegistryIsTheOneListOfPoliciesAndTheirHelp) {
  std::set<std::string_view> names;
  for (const PolicyEntry& entry : PolicyRegistry()) {
    EXPECT_TRUE(names.insert(entry.name).second) << "two entries named " << entry.name;
#ifdef WINGMAN_WITH_TORCH
    EXPECT_NE(std::string(PolicySpecHelp()).find(entry.usage), std::string::npos) << entry.usage;
#else
    EXPECT_EQ(std::string(PolicySpecHelp()).find(entry.usage) != std::string::npos, !entry.model_flown) << entry.usage;
#endif
    if (entry.argument == PolicyArgument::kNone) {
      EXPECT_EQ(ParsePolicySpec(entry.name, "--red").kind, entry.kind);
      EXPECT_THROW(ParsePolicySpec(std::string(entry.name) + ":x", "--red"), UsageError) << entry.name;
    }
    if (entry.argument == PolicyArgument::kRequired) {
      EXPECT_THROW(ParsePolicySpec(entry.name, "--red"), UsageError) << entry.name;
    }
    if (!entry.model_flown) {
      EXPECT_THROW(ParsePolicySpec(std::string(entry.name) + "+shield", "--red"), UsageError) << entry.name;
    }
  }
  EXPECT_TRUE(names.count("matrix") && names.count("team"));
}

}  // namespace
}  // namespace wingman::cli
