#include "rl/team_policy.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "rl/model_io.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "test_support.h"

namespace wingman::rl {
namespace {

namespace fs = std::filesystem;

// Table I makes red1 (behind blue3) pursue and red0 (facing blue2 far off) bait
sim::Engagement TwoVersusTwo(const sim::Model& m) {
  return sim::Engagement(m, sim::Scenario{2, 2}, 300.0, testing::TwoVersusTwoStart());
}

// Two small random networks saved as a pursuit and a bait model.
struct Models {
  fs::path dir, pursuit, bait;
  Models() {
    dir = fs::temp_directory_path() / ("wingman_team_policy_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    pursuit = dir / "pursuit.pt";
    bait = dir / "bait.pt";
    torch::manual_seed(1);
    SaveModel(QNetwork(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount), "pursuit", pursuit);
    torch::manual_seed(2);
    SaveModel(QNetwork(sim::kObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount), "bait", bait);
  }
  ~Models() { fs::remove_all(dir); }
};

TEST(TeamPolicy, EachUavFliesItsRolesNetworkAgainstItsAssignedTarget) {
  const Models models;
  const sim::Model m;
  // 2v2: red1 sits behind blue3 (pursues it); red0 baits blue2
  const sim::Engagement e = TwoVersusTwo(m);
  TeamPolicy team(models.pursuit, models.bait, team::AllocationMode::kTableI, "team-paper");
  team.Reset(e, sim::Team::kRed, 1);
  std::vector<sim::Controls> controls(4);
  team.Decide(e, sim::Team::kRed, controls);
  const team::Assignment& a = team.assignment();
  ASSERT_EQ(a.role[0], sim::Role::kBait);
  ASSERT_EQ(a.role[1], sim::Role::kPursuit);
  NetworkPolicy pursuit(models.pursuit, "p"), bait(models.bait, "b");
  auto expected = [&](NetworkPolicy& net, int id) {
    const sim::Observation o = sim::Observe(e.uav(id).state, e.uav(a.target[id]).state, m);
    return sim::ActionControls(net.Act(std::vector<float>(o.begin(), o.end()))[0]);
  };
  EXPECT_EQ(team.AssignedTarget(0), a.target[0]);  // what the tracks plot reads
  EXPECT_EQ(team.AssignedTarget(1), a.target[1]);
  EXPECT_EQ(team.AssignedTarget(7), -1);
  const sim::Controls c0 = expected(bait, 0), c1 = expected(pursuit, 1);
  EXPECT_EQ(controls[0].nz, c0.nz);
  EXPECT_EQ(controls[0].phi_rad, c0.phi_rad);
  EXPECT_EQ(controls[0].nx, c0.nx);
  EXPECT_EQ(controls[1].nz, c1.nz);
  EXPECT_EQ(controls[1].phi_rad, c1.phi_rad);
  EXPECT_EQ(controls[1].nx, c1.nx);
}

TEST(TeamPolicy, EachNetworkObservesItsOwnPreset) {
  const Models models;
  torch::manual_seed(3);
  const fs::path extended = models.dir / "extended.pt";
  SaveModel(QNetwork(sim::kExtendedObservationSize, std::vector<std::int64_t>{16}, sim::kActionCount), "pursuit",
            extended);
  const sim::Model m;
  const sim::Engagement e = TwoVersusTwo(m);
  TeamPolicy team(extended, models.bait, team::AllocationMode::kTableI,
                  "team-paper");  // an extended pursuer beside a paper bait
  team.Reset(e, sim::Team::kRed, 1);
  std::vector<sim::Controls> controls(4);
  team.Decide(e, sim::Team::kRed, controls);
  const team::Assignment& a = team.assignment();
  ASSERT_EQ(a.role[1], sim::Role::kPursuit);
  NetworkPolicy pursuit(extended, "p");
  EXPECT_EQ(pursuit.preset(), sim::ObservationPreset::kExtended);
  std::vector<float> o(sim::kExtendedObservationSize);
  sim::ObserveInto(e, 1, a.target[1], sim::ObservationPreset::kExtended, o);
  const sim::Controls c1 = sim::ActionControls(pursuit.Act(o)[0]);
  EXPECT_EQ(controls[1].nz, c1.nz);
  EXPECT_EQ(controls[1].phi_rad, c1.phi_rad);
  EXPECT_EQ(controls[1].nx, c1.nx);
}

TEST(TeamPolicy, TableISendsTheBaitToItsOwnTargetAndNoRolesSendNone) {
  const Models models;
  const sim::Model m;
  // as above: red1 pursues blue3, and Table I sends the bait red0 to blue2
  const sim::Engagement e = TwoVersusTwo(m);
  auto assign = [&](team::AllocationMode mode, const fs::path& bait) {
    TeamPolicy team(models.pursuit, bait, mode, "team");
    team.Reset(e, sim::Team::kRed, 1);
    std::vector<sim::Controls> controls(4);
    team.Decide(e, sim::Team::kRed, controls);
    return team.assignment();
  };
  const team::Assignment table = assign(team::AllocationMode::kTableI, models.bait);
  EXPECT_EQ(table.role[0], sim::Role::kBait);
  EXPECT_EQ(table.target[0], 2);
  const team::Assignment nearest = assign(team::AllocationMode::kNearestPursuit, "");
  EXPECT_EQ(nearest.role[0], sim::Role::kPursuit);
  EXPECT_EQ(nearest.baits, 0);
}

TEST(TeamPolicy, WrongRoleFilesAreClearErrors) {
  const Models models;
  EXPECT_THROW(TeamPolicy(models.bait, models.bait, team::AllocationMode::kTableI, "team-paper"), ModelError);
  EXPECT_THROW(TeamPolicy(models.pursuit, models.pursuit, team::AllocationMode::kTableI, "team-paper"), ModelError);
  EXPECT_THROW(TeamPolicy(models.dir / "missing.pt", models.bait, team::AllocationMode::kTableI, "team-paper"),
               ModelError);
  EXPECT_NO_THROW(TeamPolicy(models.pursuit, "", team::AllocationMode::kNearestPursuit, "team"));
  EXPECT_THROW(TeamPolicy(models.pursuit, "", team::AllocationMode::kTableI, "team-paper"), ModelError);
  // the free fighter flies a manoeuvre, not the bait network
  EXPECT_NO_THROW(TeamPolicy(models.pursuit, "", team::AllocationMode::kExtend, "team-extend"));
}

}  // namespace
}  // namespace wingman::rl
