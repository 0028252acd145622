// Either side: a policy flies blue as it flies red. A start flown with P as red and
// Q as blue, then with the sides swapped (Q as red from blue's starts, P as blue
// from red's), gives the mirrored episode: every UAV's state at every decision and
// the outcome seen from the other side.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/policy_spec.h"
#include "sim/engagement.h"
#include "sim/policy.h"
#include "test_support.h"

namespace wingman::cli {
namespace {

using testing::Level;

struct Flight {
  std::vector<std::vector<sim::UavState>> states;  // by decision, by UAV id
  sim::Outcome outcome = sim::Outcome::kOngoing;
};

Flight Fly(const std::string& red_spec, const std::string& blue_spec, int reds, int blues,
           const std::vector<sim::UavState>& starts) {
  const sim::Model model;
  sim::Engagement e(model, sim::Scenario{reds, blues}, 120.0, starts);
  const std::unique_ptr<sim::Policy> red = MakePolicy(red_spec, "--red"), blue = MakePolicy(blue_spec, "--blue");
  Flight f;
  f.outcome = sim::RunEngagement(e, *red, *blue, 3, [&](const sim::Engagement& now) {
    std::vector<sim::UavState> row;
    for (int id = 0; id < now.uav_count(); ++id) row.push_back(now.uav(id).state);
    f.states.push_back(row);
  });
  return f;
}

sim::Outcome Mirrored(sim::Outcome o) {
  return o == sim::Outcome::kWin ? sim::Outcome::kLose : o == sim::Outcome::kLose ? sim::Outcome::kWin : o;
}

bool Same(const sim::UavState& a, const sim::UavState& b) {
  return a.x_m == b.x_m && a.y_m == b.y_m && a.z_m == b.z_m && a.v_mps == b.v_mps && a.gamma_rad == b.gamma_rad &&
         a.psi_rad == b.psi_rad;
}

// A close 2v2 whose blues start where the reds would if the sides were swapped.
std::vector<sim::UavState> Reds() { return {Level(0, 0, 7000, 0.3), Level(1200, -400, 7400, 0.1)}; }
std::vector<sim::UavState> Blues() { return {Level(600, 5000, 6800, 3.0), Level(-900, 5600, 7100, 3.4)}; }

// The scripted targets that draw (circle's radius, random's manoeuvres) take the
// seed of the side they fly, so they are left out: the rest are deterministic.
TEST(EitherSide, SwappingTheSidesMirrorsTheEpisodeForEveryPolicyKind) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(WINGMAN_SOURCE_DIR);  // the shipped models' default paths
#ifdef WINGMAN_WITH_TORCH
  const std::vector<std::string> specs = {"matrix",      "straight",   "pursuit:models/pursuit.pt", "team",
                                          "team+shield", "team-paper", "team-extend+shield"};
  const std::vector<std::string> opponents = {"matrix", "team+shield"};
#else  // the model-flown specs need LibTorch
  const std::vector<std::string> specs = {"matrix", "straight"};
  const std::vector<std::string> opponents = {"matrix", "straight"};
#endif
  for (const std::string& p : specs) {
    for (const std::string& q : opponents) {
      if (p == q) continue;
      for (int n : {1, 2}) {
        std::vector<sim::UavState> reds = Reds(), blues = Blues();
        reds.resize(n);
        blues.resize(n);
        std::vector<sim::UavState> forward = reds, swapped = blues;
        forward.insert(forward.end(), blues.begin(), blues.end());
        swapped.insert(swapped.end(), reds.begin(), reds.end());
        const Flight a = Fly(p, q, n, n, forward), b = Fly(q, p, n, n, swapped);
        SCOPED_TRACE(p + " vs " + q + " at " + std::to_string(n) + "v" + std::to_string(n));
        EXPECT_EQ(b.outcome, Mirrored(a.outcome));
        ASSERT_EQ(a.states.size(), b.states.size());
        ASSERT_GT(a.states.size(), 5u);
        bool same = true;
        for (std::size_t t = 0; t < a.states.size() && same; ++t)
          for (int id = 0; id < 2 * n && same; ++id) same = Same(a.states[t][id], b.states[t][(id + n) % (2 * n)]);
        EXPECT_TRUE(same);
      }
    }
  }
  std::filesystem::current_path(cwd);
}

}  // namespace
}  // namespace wingman::cli
