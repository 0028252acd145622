#include "sim/observation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/geometry.h"

namespace wingman::sim {

namespace {
constexpr double kDistanceScale_m = 10000.0;
constexpr double kDistanceClip = 3.0;
}  // namespace

std::array<float, 4> ObserveOwnState(const UavState& u, const Model& model) {
  const double z_mid = 0.5 * (model.airspace.altitude_max_m + model.airspace.altitude_min_m);
  const double z_half = 0.5 * (model.airspace.altitude_max_m - model.airspace.altitude_min_m);
  const double v_mid = 0.5 * (model.flight.speed_max_mps + model.flight.speed_min_mps);
  const double v_half = 0.5 * (model.flight.speed_max_mps - model.flight.speed_min_mps);
  return {static_cast<float>((u.z_m - z_mid) / z_half), static_cast<float>((u.v_mps - v_mid) / v_half),
          static_cast<float>(u.gamma_rad / (std::numbers::pi / 2.0)), static_cast<float>(u.psi_rad / std::numbers::pi)};
}

namespace {

// The other UAV's own state, then `u` looking at it: the paper's last 9 numbers.
void ObserveOther(const UavState& u, const UavState& t, const Model& model, float* out) {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  constexpr double kPi = std::numbers::pi;
  const RelativeGeometry g = Relate(u, t);
  const std::array<float, 4> other = ObserveOwnState(t, model);
  std::copy(other.begin(), other.end(), out);
  const double relative[5] = {
      g.antenna_train_rad / kHalfPi - 1.0,
      g.aspect_rad / kHalfPi - 1.0,
      std::min(g.distance_m / kDistanceScale_m - 1.0, kDistanceClip),
      g.los_pitch_rad / kHalfPi,
      g.los_yaw_rad / kPi,
  };
  for (int i = 0; i < 5; ++i) out[4 + i] = static_cast<float>(relative[i]);
}

// One extended block: presence, then ObserveOther; zeros without a UAV.
void ObserveBlock(const Engagement& e, int id, int other, float* out) {
  std::fill_n(out, kObservationBlockSize, 0.0f);
  if (other < 0) return;
  out[0] = 1.0f;
  ObserveOther(e.uav(id).state, e.uav(other).state, e.model(), out + 1);
}

}  // namespace

Observation Observe(const UavState& u, const UavState& t, const Model& model) {
  Observation obs;
  const std::array<float, 4> own = ObserveOwnState(u, model);
  std::copy(own.begin(), own.end(), obs.begin());
  ObserveOther(u, t, model, obs.data() + 4);
  return obs;
}

namespace {
constexpr ObservationPreset kPresets[] = {ObservationPreset::kPaper, ObservationPreset::kExtended,
                                          ObservationPreset::kProximity};
}  // namespace

int ObservationSize(ObservationPreset preset) {
  switch (preset) {
    case ObservationPreset::kPaper:
      return kObservationSize;
    case ObservationPreset::kExtended:
      return kExtendedObservationSize;
    case ObservationPreset::kProximity:
      return kProximityObservationSize;
  }
  return kObservationSize;
}

const char* ObservationPresetName(ObservationPreset preset) {
  switch (preset) {
    case ObservationPreset::kPaper:
      return "paper";
    case ObservationPreset::kExtended:
      return "extended";
    case ObservationPreset::kProximity:
      return "proximity";
  }
  return "paper";
}

std::vector<std::string> ObservationPresetNames() {
  std::vector<std::string> names;
  for (ObservationPreset p : kPresets) names.emplace_back(ObservationPresetName(p));
  return names;
}

std::string ObservationPresetList(bool with_sizes) {
  std::string list;
  const std::size_t n = std::size(kPresets);
  for (std::size_t k = 0; k < n; ++k) {
    list += k == 0 ? "" : k + 1 == n ? " or " : ", ";
    const std::string name = ObservationPresetName(kPresets[k]);
    list += with_sizes ? std::to_string(ObservationSize(kPresets[k])) + " (" + name + ")" : name;
  }
  return list;
}

ObservationPreset ParseObservationPreset(const std::string& name) {
  for (ObservationPreset p : kPresets)
    if (name == ObservationPresetName(p)) return p;
  throw std::invalid_argument("unknown observation preset '" + name + "' (expected " + ObservationPresetList(false) +
                              ")");
}

std::optional<ObservationPreset> PresetOfSize(std::int64_t inputs) {
  for (ObservationPreset p : kPresets)
    if (inputs == ObservationSize(p)) return p;
  return std::nullopt;
}

std::array<float, kProximitySize> ObserveProximity(const UavState& u, const UavState& other, const Model& model) {
  const Vec3 los = LineOfSight(u, other);
  const double d = std::sqrt(Dot(los, los));
  const Vec3 vu = Velocity(u), vo = Velocity(other);
  const Vec3 relative{vo.x - vu.x, vo.y - vu.y, vo.z - vu.z};
  const double range_rate = d > 0.0 ? Dot(relative, los) / d : 0.0;
  return {static_cast<float>(2.0 * std::min(d / kProximityRange_m, 1.0) - 1.0),
          static_cast<float>(std::clamp(-range_rate / (2.0 * model.flight.speed_max_mps), -1.0, 1.0))};
}

double ThreatScore(const RelativeGeometry& g) { return g.distance_m * (2.0 - std::cos(g.antenna_train_rad)); }

int MostThreateningOther(const Engagement& e, int id, int target) {
  int best = -1;
  double best_score = 0.0;
  for (int k = 0; k < e.uav_count(); ++k) {
    if (k == target || !e.uav(k).alive || e.uav(k).team == e.uav(id).team) continue;
    const double score = ThreatScore(Relate(e.uav(k).state, e.uav(id).state));
    if (best < 0 || score < best_score) {
      best_score = score;
      best = k;
    }
  }
  return best;
}

int NearestTeammate(const Engagement& e, int id) {
  int best = -1;
  double best_d = 0.0;
  for (int k = 0; k < e.uav_count(); ++k) {
    if (k == id || !e.uav(k).alive || e.uav(k).team != e.uav(id).team) continue;
    const double d = Relate(e.uav(id).state, e.uav(k).state).distance_m;
    if (best < 0 || d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

void ObserveInto(const Engagement& e, int id, int target, ObservationPreset preset, std::span<float> out) {
  if (static_cast<int>(out.size()) < ObservationSize(preset))
    throw std::invalid_argument("ObserveInto: room for " + std::to_string(out.size()) + " numbers, expected " +
                                std::to_string(ObservationSize(preset)));
  const Observation paper = Observe(e.uav(id).state, e.uav(target).state, e.model());
  std::copy(paper.begin(), paper.end(), out.begin());
  if (preset == ObservationPreset::kPaper) return;
  const int watched[2] = {MostThreateningOther(e, id, target), NearestTeammate(e, id)};
  for (int k = 0; k < 2; ++k)
    ObserveBlock(e, id, watched[k], out.data() + kObservationSize + k * kObservationBlockSize);
  if (preset == ObservationPreset::kExtended) return;
  for (int k = 0; k < 2; ++k) {
    float* near = out.data() + kExtendedObservationSize + k * kProximitySize;
    std::fill_n(near, kProximitySize, 0.0f);
    if (watched[k] < 0) continue;
    const std::array<float, kProximitySize> p = ObserveProximity(e.uav(id).state, e.uav(watched[k]).state, e.model());
    std::copy(p.begin(), p.end(), near);
  }
}

}  // namespace wingman::sim
