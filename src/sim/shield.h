// A safety shield for any policy that ranks the 15 actions (e.g. a Q-network):
// before the policy's choice is flown, the matrix game's rollouts show which
// actions can end with the UAV removed whatever it does next, and the best
// remaining action is flown instead (beyond the paper; docs/MODEL.md §18).
//
// Worst case over the opponents' actions: an own action i is threatened by an
// opponent action j when (i, j) ends the decision period with this UAV intercepted
// or collided, or (depth 2) when from the states (i, j) lead to, every own action
// of the next period is threatened by some opponent action of that period.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "sim/engagement.h"
#include "sim/matrix_game.h"
#include "sim/policy.h"

namespace wingman::sim {

/// For each own action: how many (live opponent, opponent action) pairs threaten
/// it; leaving the airspace (or no longer being able to pull out) or colliding
/// with a teammate's chosen action counts as every pair, plus one.
using ThreatCounts = std::array<int, kActionCount>;

/// What the shield predicts of an action it refused, worst first: removal by an
/// opponent's interception (in the period, or at depth 2 whatever the UAV does
/// next), a crash (a collision, leaving the airspace), or only a margin (the
/// widened zone at the look-ahead's end, or the airspace's margin).
enum class ThreatKind { kNone, kMargin, kCrash, kIntercepted };

class SafetyShield {
 public:
  /// Computes the rollouts of every live UAV for the decision at hand (once per team decision).
  void Prepare(const Engagement& engagement);
  /// The threat counts of UAV `id`'s actions; Prepare must have seen this state.
  /// `chosen` holds, by UAV id, the actions teammates already chose (-1: none yet).
  ThreatCounts Threats(const Engagement& engagement, int id, std::span<const int> chosen = {});
  /// The action to fly: among the actions with the fewest threats (none, when any
  /// is safe), the one `preference` ranks highest (the lowest index on ties).
  static int Choose(std::span<const float> preference, const ThreatCounts& threats);
  /// The action UAV `id` flies: Choose over its threats and `preference`, except
  /// that with ShieldParams::matrix_game_when_unsafe, when no action is safe, the
  /// matrix game's scores against every live opponent rank the least threatened.
  /// It searches the actions in `preference`'s order and stops at the first safe
  /// one (each unsafe one at its first threat), counting every threat only when
  /// none is safe: the same decision as Choose(preference, Threats(...)).
  int Decide(const Engagement& engagement, int id, std::span<const float> preference, std::span<const int> chosen = {});
  /// What the shield predicts for UAV `id` flying `action` (the worst threat of
  /// any opponent action, as Threats counts them; kNone: safe). Prepare must have
  /// seen this state; used where the shield teaches (a refused proposal's lesson).
  ThreatKind Kind(const Engagement& engagement, int id, int action, std::span<const int> chosen = {});
  /// Decide's decisions and overrides (its choice other than the preference's
  /// first, the lowest index on ties) since the last ResetTally.
  const ShieldTally& tally() const { return tally_; }
  void ResetTally() { tally_ = {}; }

 private:
  // whether own action i against opponent k's action j leads to a state from
  // which every own action of the next period is threatened
  // (`with_margin` false: the margin zone is no threat)
  bool Doomed(int id, int i, int k, int j, bool with_margin = true);
  // whether Threats would count no threat for own action i: the search's test,
  // stopping at the first threat it finds
  bool Safe(const Engagement& engagement, int id, int i, std::span<const int> chosen);
  // the safe action `preference` ranks highest (the lowest index on ties), or -1
  // when none is safe or `preference` holds a NaN (which has no rank)
  int FirstSafeByPreference(const Engagement& engagement, int id, std::span<const float> preference,
                            std::span<const int> chosen);
  // whether own action i collides with a teammate's chosen action (ShieldParams::teammates)
  bool HitsTeammate(const Engagement& engagement, int id, int i, std::span<const int> chosen) const;
  // whether from rollouts.End(action) the UAV can level off inside the airspace's margin
  // (ShieldParams::airspace_margin_m)
  bool LevelsInside(const ActionRollouts& rollouts, int action) const;
  // whether the look-ahead's last period, own action i against opp action j, threatens
  bool LastPeriodThreat(const ActionRollouts& own, int i, const ActionRollouts& opp, int j,
                        bool with_margin = true) const;
  // LastPeriodThreat of own action i against every opponent action: bit j for action j
  unsigned LastPeriodThreats(const ActionRollouts& own, int i, const ActionRollouts& opp,
                             bool with_margin = true) const;
  // whether any opponent action threatens own action i in the look-ahead's last period
  // (the scalar reference's proof, pair by pair)
  bool Threatened(const ActionRollouts& own, int i, const ActionRollouts& opp, bool with_margin);
  // the own actions that opponent action j threatens in the look-ahead's last period,
  // bit i for action i (a SIMD kernel's column)
  unsigned ThreatsToOwnActions(const ActionRollouts& own, const ActionRollouts& opp, int j, bool with_margin,
                               SimdKernel kernel) const;
  const ActionRollouts& Next(std::vector<ActionRollouts>& cache, std::vector<std::uint8_t>& ready, int slot,
                             const UavState& from);

  Model model_;  // the engagement's, with matrix_game.plain off: the shield always predicts collisions
  std::unique_ptr<MatrixGame> game_;
  std::unique_ptr<InterceptionTest> margin_;  // null: no margin
  const Model* source_model_ = nullptr;
  std::vector<ActionRollouts> rollouts_;  // by UAV id
  // depth 2: the next period's rollouts from each own action's end (by action) and
  // each opponent's (by id * 15 + action), computed when first needed
  std::vector<ActionRollouts> own_next_, opp_next_;
  std::vector<std::uint8_t> own_ready_, opp_ready_;
  int own_next_id_ = -1;  // whose own_next_ holds (Prepare forgets it)
  // own_next_ stays while the same UAV decides in the same state (a search, then the full count)
  void ForgetOwnNextUnlessFor(int id);
  // by own action: which next-period actions stay inside the airspace and its margin
  std::array<std::array<std::uint8_t, kActionCount>, kActionCount> own_next_open_{};
  int threat_hint_ = -1;                          // Threatened's: the opponent action that threatened last
  std::vector<PeriodEvent> events_;               // Safe's, by opponent id * 15 + opponent action
  std::vector<const ActionRollouts*> opponents_;  // Decide's, for the matrix game's scores
  ShieldTally tally_;
};

}  // namespace wingman::sim
