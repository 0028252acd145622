// The 13-number observation of a (UAV, target) pair (paper eq. 10), normalised,
// and the `extended` preset that adds the most threatening other opponent and
// the nearest teammate (beyond the paper; docs/MODEL.md §20).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/engagement.h"
#include "sim/model.h"
#include "sim/types.h"

namespace wingman::sim {

inline constexpr int kObservationSize = 13;
using Observation = std::array<float, kObservationSize>;

/// (z_U, v_U, gamma_U, psi_U, z_T, v_T, gamma_T, psi_T, alpha_U, alpha_T, d,
/// gamma_P, psi_P), each scaled to about [-1, 1]:
///   z      -> (z - mid) / half-height of the airspace    [-1, 1]
///   v      -> (v - mid) / half-range of the speed limits [-1, 1]
///   gamma  -> gamma / (pi/2)                             [-1, 1]
///   psi    -> psi / pi                                   (-1, 1]
///   alpha  -> 2 alpha / pi - 1                           [-1, 1]
///   d      -> d / 10 km - 1, clipped to 3 (d <= 40 km)   [-1, 3]
Observation Observe(const UavState& uav, const UavState& target, const Model& model);

/// One UAV's own part of the observation (z, v, gamma, psi scaled as above).
std::array<float, 4> ObserveOwnState(const UavState& uav, const Model& model);

/// What a network observes. kPaper: the 13 numbers above. kExtended: those 13,
/// then a block of 10 for the most threatening live opponent other than the
/// target, then one for the nearest live teammate; a block is (1, the other's
/// z, v, gamma, psi, then alpha_U, alpha_T, d, gamma_P, psi_P of this UAV looking
/// at it, scaled as above), all zeros when there is no such UAV. kProximity: the
/// extended 33, then for the same two UAVs (threat, then teammate) their distance
/// at close range and the rate at which it closes (ObserveProximity), because at
/// the 10 km scale a teammate 50 m away (-0.995) looks almost as one 1 km away
/// (-0.9). Each preset begins with the one before it. A model file's input width
/// says which preset it was trained on.
enum class ObservationPreset { kPaper, kExtended, kProximity };
inline constexpr int kObservationBlockSize = 10;
inline constexpr int kExtendedObservationSize = kObservationSize + 2 * kObservationBlockSize;
inline constexpr int kProximitySize = 2;  // per watched UAV
inline constexpr int kProximityObservationSize = kExtendedObservationSize + 2 * kProximitySize;
inline constexpr int kMaxObservationSize = kProximityObservationSize;
/// The distance below which the proximity numbers resolve, m.
inline constexpr double kProximityRange_m = 2000.0;

/// The proximity numbers of `u` watching `other`: 2 min(d / kProximityRange_m, 1) - 1 in
/// [-1, 1], and the closing speed -dd/dt / (2 speed_max) clipped to [-1, 1].
std::array<float, kProximitySize> ObserveProximity(const UavState& u, const UavState& other, const Model& model);

int ObservationSize(ObservationPreset preset);
const char* ObservationPresetName(ObservationPreset preset);
/// Every preset's name, narrowest first (each begins with the one before it): the choices a
/// setting offers.
std::vector<std::string> ObservationPresetNames();
/// "paper, extended or proximity", or with `with_sizes` "13 (paper), 33 (extended) or 37
/// (proximity)": the presets as an error message lists them.
std::string ObservationPresetList(bool with_sizes);
/// A preset's name; throws std::invalid_argument listing them.
ObservationPreset ParseObservationPreset(const std::string& name);
/// The preset `inputs` numbers wide, if any.
std::optional<ObservationPreset> PresetOfSize(std::int64_t inputs);

/// How much an opponent threatens a UAV, from the opponent's geometry on it
/// (`Relate(opponent, uav)`): d (2 - cos alpha), alpha its antenna train angle on
/// the UAV; the smaller, the greater the threat (a nose-on opponent counts at its
/// distance, a tail-on one at three times it).
double ThreatScore(const RelativeGeometry& opponent_on_uav);
/// The opponent the extended preset watches besides `target`: of the other live
/// opponents of `id`, the one with the smallest ThreatScore; -1 when there is none.
int MostThreateningOther(const Engagement& engagement, int id, int target);
/// The nearest live teammate of `id`, or -1.
int NearestTeammate(const Engagement& engagement, int id);

/// Writes ObservationSize(preset) numbers into `out`: UAV `id` observing
/// `target` (whose last state is used if it was just removed). Throws
/// std::invalid_argument if `out` is shorter.
void ObserveInto(const Engagement& engagement, int id, int target, ObservationPreset preset, std::span<float> out);

}  // namespace wingman::sim
