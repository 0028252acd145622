#include "cli/policy_spec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "cli/errors.h"
#include "sim/actions.h"
#include "sim/bracket.h"
#include "sim/engagement.h"
#include "sim/evasion.h"
#include "sim/matrix_game.h"
#include "test_support.h"

namespace wingman::cli {
namespace {

TEST(PolicySpec, ParsingReadsNoFiles) {
  const PolicySpec team = ParsePolicySpec("team:/p.pt,/b.pt+shield", "--red");
  EXPECT_EQ(team.kind, PolicyKind::kTeam);
  EXPECT_EQ(team.pursuit_model, "/p.pt");
  EXPECT_EQ(team.bait_model, "/b.pt");
  EXPECT_TRUE(team.shield);
  EXPECT_EQ(ParsePolicySpec("team", "--red").pursuit_model, "models/team-pursuit.pt");
  const PolicySpec bait = ParsePolicySpec("bait:/nonexistent.pt", "--red");
  EXPECT_EQ(bait.kind, PolicyKind::kBaitModel);
  EXPECT_EQ(bait.bait_model, "/nonexistent.pt");
  EXPECT_FALSE(bait.shield);
  EXPECT_EQ(ParsePolicySpec("team-no-roles:/q.pt", "--red").pursuit_model, "/q.pt");
  const PolicySpec lure = ParsePolicySpec("team-lure:/p.pt,/b.pt", "--red");
  EXPECT_EQ(lure.kind, PolicyKind::kTeamLure);
  EXPECT_EQ(lure.pursuit_model, "/p.pt");
  EXPECT_EQ(lure.bait_model, "/b.pt");
  const PolicySpec focus = ParsePolicySpec("team-focus+shield", "--red");
  EXPECT_EQ(focus.kind, PolicyKind::kTeamFocus);
  EXPECT_EQ(focus.pursuit_model, "models/team-pursuit.pt");
  EXPECT_TRUE(focus.bait_model.empty());
  EXPECT_TRUE(focus.shield);
  EXPECT_EQ(ParsePolicySpec("random", "--blue").kind, PolicyKind::kRandom);
  for (const char* bad : {"", "+shield", "matrix+shield", "pursuit:", "team:", "team:a,", "team-no-roles:", "team-lure:a", "team-focus:", "team-cover:a", "team-drag:",
                          "team-escort:", "team-bracket:", "team-extend:", "Matrix"})
    EXPECT_THROW(ParsePolicySpec(bad, "--red"), UsageError) << "'" << bad << "'";
}

TEST(PolicySpec, BuildsEveryNamedPolicy) {
  for (const char* spec : {"matrix", "straight", "circle", "random"}) EXPECT_EQ(MakePolicy(spec, "--red")->Name(), spec);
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
  EXPECT_EQ(MakePolicy("team-no-roles", "--red")->Name(), "team-no-roles");
  EXPECT_EQ(MakePolicy("team-lure", "--red")->Name(), "team-lure");
  EXPECT_EQ(MakePolicy("team-focus+shield", "--red")->Name(), "team-focus+shield");
  EXPECT_EQ(MakePolicy("team-cover+shield", "--red")->Name(), "team-cover+shield");
  EXPECT_EQ(MakePolicy("team-drag+shield", "--red")->Name(), "team-drag+shield");
  EXPECT_EQ(MakePolicy("team-escort", "--red")->Name(), "team-escort");
  EXPECT_EQ(MakePolicy("team-bracket:models/team-pursuit-shielded.pt+shield", "--red")->Name(),
            "team-bracket:models/team-pursuit-shielded.pt+shield");
  EXPECT_EQ(MakePolicy("team-extend:models/team-pursuit-shielded.pt+shield", "--red")->Name(),
            "team-extend:models/team-pursuit-shielded.pt+shield");
  EXPECT_EQ(MakePolicy("team:models/pursuit.pt,models/bait.pt", "--red")->Name(), "team:models/pursuit.pt,models/bait.pt");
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
  const Red2 table = red2("team"), lure = red2("team-lure"), focus = red2("team-focus"), nearest = red2("team-no-roles");
  std::filesystem::current_path(cwd);
  EXPECT_EQ(table.target, 4);
  EXPECT_EQ(table.role, sim::Role::kBait);
  EXPECT_EQ(lure.target, 3);
  EXPECT_EQ(lure.role, sim::Role::kBait);
  EXPECT_EQ(focus.target, 3);
  EXPECT_EQ(focus.role, sim::Role::kPursuit);
  EXPECT_EQ(nearest.target, 4);
  EXPECT_EQ(nearest.role, sim::Role::kPursuit);
}

TEST(PolicySpec, TeamCoverBaitsTheBlueOnARedsTail) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(WINGMAN_SOURCE_DIR);
  const sim::Model m;
  const sim::Engagement e(m, sim::Scenario{2, 2}, 300.0, testing::BlueOnRedZerosTailStart());
  auto decide = [&](const char* spec) {
    std::unique_ptr<sim::Policy> p = MakePolicy(spec, "--red");
    p->Reset(e, sim::Team::kRed, 1);
    std::vector<sim::Controls> controls(4);
    p->Decide(e, sim::Team::kRed, controls);
    return p;
  };
  const std::unique_ptr<sim::Policy> cover = decide("team-cover"), nearest = decide("team-no-roles");
  std::filesystem::current_path(cwd);
  EXPECT_EQ(cover->AssignedRole(0), sim::Role::kBait);
  EXPECT_EQ(cover->AssignedTarget(1), 2);  // red1 leaves blue3 to cover red0
  EXPECT_EQ(nearest->AssignedRole(0), sim::Role::kPursuit);
  EXPECT_EQ(nearest->AssignedTarget(1), 3);
}

TEST(PolicySpec, TeamDragAndTeamBracketFlyTheirManoeuvres) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(WINGMAN_SOURCE_DIR);
  const sim::Model m;
  auto fly = [&](const char* spec, const sim::Engagement& e, int id) {
    std::unique_ptr<sim::Policy> p = MakePolicy(spec, "--red");
    p->Reset(e, sim::Team::kRed, 1);
    std::vector<sim::Controls> controls(e.uav_count());
    p->Decide(e, sim::Team::kRed, controls);
    return std::make_pair(p->AssignedRole(id), controls[id]);
  };
  auto same = [](const sim::Controls& a, const sim::Controls& b) {
    return a.nx == b.nx && a.nz == b.nz && a.phi_rad == b.phi_rad;
  };
  // the threatened red drags: sim::Evasion's choice, not the bait network's (team-cover's, the same role here)
  const sim::Engagement tail(m, sim::Scenario{2, 2}, 300.0, testing::BlueOnRedZerosTailStart());
  const auto [drag_role, drag] = fly("team-drag", tail, 0);
  const auto [cover_role, cover] = fly("team-cover", tail, 0);
  sim::Evasion evasion;
  EXPECT_EQ(drag_role, sim::Role::kBait);
  EXPECT_EQ(cover_role, sim::Role::kBait);
  EXPECT_TRUE(same(drag, sim::ActionControls(sim::BestAction(evasion.Score(tail, 0)))));
  EXPECT_FALSE(same(drag, cover));  // so this start tells the drag from the bait network
  // the second red on a blue brackets it: sim::Bracket's best action round blue2 against red0
  const sim::Engagement two_on_one(m, sim::Scenario{2, 1}, 300.0,
                                   {testing::Level(0, -2000, 7000, 0), testing::Level(600, -2100, 7000, 0),
                                    testing::Level(0, 0, 7000, 0)});
  const auto [bracket_role, bracket] = fly("team-bracket", two_on_one, 1);
  const auto [pursuer_role, pursuer] = fly("team-no-roles", two_on_one, 1);
  std::filesystem::current_path(cwd);
  sim::Bracket rule;
  EXPECT_EQ(bracket_role, sim::Role::kBait);
  EXPECT_TRUE(same(bracket, sim::ActionControls(sim::BestAction(
                                rule.Score(two_on_one, 1, 2, 0, m.allocation.bracket_radius_m)))));
  EXPECT_EQ(pursuer_role, sim::Role::kPursuit);
  EXPECT_FALSE(same(bracket, pursuer));  // so this start tells the bracket from the pursuit network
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
  const auto [pursuer_role, pursuer] = fly("team-no-roles");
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
  EXPECT_EQ(MakePolicy("team-no-roles+shield", "--red")->Name(), "team-no-roles+shield");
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
  EXPECT_THROW(MakePolicy("team:only-one.pt", "--red"), UsageError);
  try {
    MakePolicy("team:/nonexistent/p.pt,/nonexistent/b.pt", "--red");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/p.pt"), std::string::npos) << e.what();
  }
  EXPECT_THROW(MakePolicy("team-no-roles:/nonexistent/p.pt", "--red"), std::exception);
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
