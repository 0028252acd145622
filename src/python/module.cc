// The `wingman._wingman` extension: Wingman's engagements, policies and replay
// writers for Python. The Python package (python/wingman) wraps these classes in
// the PettingZoo and Gymnasium APIs; everything that steps runs here, with the GIL
// released.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli/errors.h"
#include "cli/eval.h"
#include "cli/policy_spec.h"
#include "cli/simulate.h"
#include "config/config.h"
#include "io/recording_files.h"
#include "rl/agent_env.h"
#include "rl/duel_env.h"
#include "rl/model_file.h"
#include "rl/network_policy.h"
#include "sim/actions.h"
#include "sim/observation.h"
#include "sim/rng.h"
#include "sim/scenario.h"

namespace py = pybind11;

namespace wingman::python {
namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

const char* RoleText(std::optional<sim::Role> role) {
  if (!role) return nullptr;
  return *role == sim::Role::kBait ? "bait" : "pursuit";
}

sim::Role ParseRoleOption(const std::string& role) {
  if (role == "pursuit") return sim::Role::kPursuit;
  if (role == "bait") return sim::Role::kBait;
  throw std::invalid_argument("role " + role + ": expected pursuit or bait");
}

sim::Scenario ParseScenarioOption(const std::string& name) {
  try {
    return sim::ParseScenario(name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("scenario: ") + e.what());
  }
}

sim::ObservationPreset ParsePresetOption(const std::string& name) {
  try {
    return sim::ParseObservationPreset(name);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("observation: ") + e.what());
  }
}

/// The settings an environment runs with: defaults, then `config`, then `overrides`,
/// exactly as the wingman command resolves them. Shared by an environment's parts.
std::shared_ptr<const config::Settings> Settings(const std::filesystem::path& config,
                                                 const std::vector<std::string>& overrides) {
  return std::make_shared<const config::Settings>(cli::ResolveSettings(config, overrides));
}

/// Held while an object steps with the GIL released: a second Python thread that
/// steps the same object meanwhile gets an error instead of a data race.
class BusyGuard {
 public:
  explicit BusyGuard(std::mutex& m) : lock_(m, std::try_to_lock) {
    if (!lock_.owns_lock())
      throw std::runtime_error("the environment is stepping in another thread: step each environment from one thread");
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

/// One engagement with its settings (the model must outlive the environment).
class Env {
 public:
  Env(const std::string& scenario, const std::string& blue, double time_limit_s, std::optional<std::string> role,
      bool roles, bool record, const std::filesystem::path& config, const std::vector<std::string>& overrides,
      const std::string& observation)
      : blue_spec_(blue), settings_(Settings(config, overrides)) {
    rl::AgentEnvConfig c;
    c.scenario = ParseScenarioOption(scenario);
    c.time_limit_s = time_limit_s;
    if (role) c.fixed_role = ParseRoleOption(*role);
    c.roles = roles;
    c.record = record;
    c.preset = ParsePresetOption(observation);
    env_ = std::make_unique<rl::AgentEnv>(settings_->model, c, cli::MakePolicy(blue, role ? "opponent" : "blue"));
    actions_.assign(env_->possible_agents().size(), -1);
  }

  void Reset(std::uint64_t seed) {
    const BusyGuard busy(busy_);
    env_->Reset(seed);
  }
  int RedCount() const { return static_cast<int>(env_->possible_agents().size()); }
  std::vector<std::string> UavNames() const {
    std::vector<std::string> names;
    for (int i = 0; i < env_->engagement().uav_count(); ++i) names.push_back(env_->engagement().UavName(i));
    return names;
  }
  std::vector<int> Agents() const { return env_->agents(); }

  /// (n_red, width) float32: each red UAV's observation (zeros for one that does not act);
  /// width 13, 33 or 37 by the preset.
  py::array_t<float> Observations() const {
    const auto width = static_cast<py::ssize_t>(env_->observation_size());
    py::array_t<float> out({static_cast<py::ssize_t>(RedCount()), width});
    auto o = out.mutable_unchecked<2>();
    for (int r = 0; r < RedCount(); ++r) {
      const std::span<const float> obs = env_->observation(r);
      for (py::ssize_t j = 0; j < width; ++j) o(r, j) = obs[static_cast<std::size_t>(j)];
    }
    return out;
  }
  py::array_t<float> Observation(int id) const {
    const std::span<const float> obs = env_->observation(id);
    py::array_t<float> out(static_cast<py::ssize_t>(obs.size()));
    std::copy(obs.begin(), obs.end(), out.mutable_data());
    return out;
  }
  int ObservationSize() const { return static_cast<int>(env_->observation_size()); }
  py::object Role(int id) const {
    const char* r = RoleText(env_->role(id));
    return r ? py::object(py::str(r)) : py::object(py::none());
  }
  int Target(int id) const { return env_->target(id); }

  /// One decision: actions by red index (-1 for none). Returns (rewards, terminated, truncated, done).
  py::tuple Step(py::array_t<int, py::array::c_style | py::array::forcecast> actions) {
    if (actions.ndim() != 1 || actions.shape(0) != RedCount())
      throw std::invalid_argument(fmt::format("expected {} actions, got an array of shape ({})", RedCount(),
                                              actions.ndim() == 1 ? std::to_string(actions.shape(0)) : "..."));
    const BusyGuard busy(busy_);
    std::copy_n(actions.data(), RedCount(), actions_.begin());
    const rl::AgentEnv::StepResult* r = nullptr;
    {
      py::gil_scoped_release release;
      r = &env_->Step(actions_);
    }
    py::array_t<float> reward(RedCount());
    py::array_t<bool> terminated(RedCount());
    py::array_t<bool> truncated(RedCount());
    for (int k = 0; k < RedCount(); ++k) {
      reward.mutable_data()[k] = r->reward[k];
      terminated.mutable_data()[k] = r->terminated[k] != 0;
      truncated.mutable_data()[k] = r->truncated[k] != 0;
    }
    return py::make_tuple(reward, terminated, truncated, r->done);
  }

  /// The duel's step for one agent, as Gymnasium returns it: (obs, reward, terminated, truncated).
  py::tuple DuelStep(int action) {
    const BusyGuard busy(busy_);
    actions_[0] = action;
    const rl::AgentEnv::StepResult* r = nullptr;
    {
      py::gil_scoped_release release;
      r = &env_->Step(actions_);
    }
    // AgentEnv ends every episode with its agent terminated (a removal, either side) or truncated
    return py::make_tuple(Observation(0), r->reward[0], r->terminated[0] != 0, r->truncated[0] != 0);
  }

  /// The removals of the last step: (t_s, kind, by, target) with UAV ids (-1: none).
  std::vector<py::tuple> Events() const {
    std::vector<py::tuple> out;
    for (const sim::Event& e : env_->engagement().LastStepEvents())
      out.push_back(py::make_tuple(e.t_s, std::string(sim::EventKindName(e.kind)), e.by, e.target));
    return out;
  }

  /// The whole engagement for a centralised critic: (n_uav, 8) float32 of x/10 km,
  /// y/10 km, and the observation's scaling of z, v, gamma, psi; then team (0 red,
  /// 1 blue) and alive.
  py::array_t<float> State() const {
    const sim::Engagement& e = env_->engagement();
    py::array_t<float> out({e.uav_count(), 8});
    auto o = out.mutable_unchecked<2>();
    for (int i = 0; i < e.uav_count(); ++i) {
      const sim::UavState& s = e.uav(i).state;
      const std::array<float, 4> own = sim::ObserveOwnState(s, env_->model());
      o(i, 0) = static_cast<float>(s.x_m / 1e4);
      o(i, 1) = static_cast<float>(s.y_m / 1e4);
      for (int j = 0; j < 4; ++j) o(i, 2 + j) = own[j];
      o(i, 6) = static_cast<float>(e.uav(i).team);
      o(i, 7) = e.uav(i).alive ? 1.0f : 0.0f;
    }
    return out;
  }

  double TimeS() const { return env_->engagement().time_s(); }
  bool Done() const { return env_->done(); }
  std::string Outcome() const { return std::string(sim::OutcomeName(env_->engagement().outcome())); }
  std::uint64_t Seed() const { return env_->seed(); }
  std::string ScenarioName() const { return env_->config().scenario.Name(); }
  double TimeLimitS() const { return env_->config().time_limit_s; }

  /// summary.json, trajectory.csv, replay.acmi and replay.html of the episode so far into `dir`.
  void WriteReplay(const std::filesystem::path& dir, const std::string& red_name) const {
    if (!env_->config().record) throw std::logic_error("write_replay needs an environment made with record=True");
    const sim::Recording& rec = env_->recording();
    const io::ReplayInfo info{rec.scenario,
                              io::ReplayTitle(rec.scenario, red_name, blue_spec_, rec.seed, rec.time_limit_s), red_name,
                              blue_spec_};
    io::WriteRecordingFiles(dir, rec, env_->model(), info);
  }

 private:
  std::string blue_spec_;
  std::shared_ptr<const config::Settings> settings_;
  std::unique_ptr<rl::AgentEnv> env_;
  std::vector<int> actions_;
  std::mutex busy_;
};

/// N duels stepped in one call: same-step automatic reset, environment i's episodes
/// seeded seed + i, seed + i + N, seed + i + 2N, ... (every seed once).
class VectorDuel {
 public:
  VectorDuel(int num_envs, const std::string& role, const std::string& opponent, double time_limit_s,
             const std::filesystem::path& config, const std::vector<std::string>& overrides)
      : settings_(Settings(config, overrides)) {
    if (num_envs < 1 || num_envs > 4096)
      throw std::invalid_argument(fmt::format("num_envs {}: expected 1 to 4096", num_envs));
    rl::AgentEnvConfig c;
    c.time_limit_s = time_limit_s;
    c.fixed_role = ParseRoleOption(role);
    for (int i = 0; i < num_envs; ++i)
      envs_.push_back(std::make_unique<rl::AgentEnv>(settings_->model, c, cli::MakePolicy(opponent, "opponent")));
    episodes_.assign(num_envs, 0);
    actions_.assign(num_envs, 0);
  }

  int Size() const { return static_cast<int>(envs_.size()); }
  /// The first seed of a reset that continues the batch without replaying any seed:
  /// environment i's seeds are base + i mod N, so the next round starts past the
  /// environment that went furthest.
  std::uint64_t NextBaseSeed() const {
    const std::uint64_t rounds = *std::max_element(episodes_.begin(), episodes_.end());
    return base_seed_ + rounds * static_cast<std::uint64_t>(Size());
  }

  py::array_t<float> Reset(std::uint64_t seed) {
    const BusyGuard busy(busy_);
    base_seed_ = seed;
    for (int i = 0; i < Size(); ++i) {
      episodes_[i] = 0;
      StartEpisode(i);
    }
    py::array_t<float> obs({Size(), sim::kObservationSize});
    for (int i = 0; i < Size(); ++i) CopyObservation(i, obs.mutable_data() + i * sim::kObservationSize);
    return obs;
  }

  /// (obs, reward, terminated, truncated, final_obs, outcome, episode_seed): obs is
  /// the next episode's first observation where one ended; final_obs its last one.
  py::tuple Step(py::array_t<int, py::array::c_style | py::array::forcecast> actions) {
    if (actions.ndim() != 1 || actions.shape(0) != Size())
      throw std::invalid_argument(fmt::format("expected an array of {} actions", Size()));
    const BusyGuard busy(busy_);
    std::copy_n(actions.data(), Size(), actions_.begin());  // the caller's array may change once the GIL is released
    for (int i = 0; i < Size(); ++i)
      if (actions_[i] < 0 || actions_[i] >= sim::kActionCount)
        throw std::invalid_argument(fmt::format("environment {}: action {}, expected an integer in [0, {})", i,
                                                actions_[i], sim::kActionCount));
    const int n = Size();
    py::array_t<float> obs({n, sim::kObservationSize});
    py::array_t<float> final_obs({n, sim::kObservationSize});
    py::array_t<float> reward(n);
    py::array_t<bool> terminated(n);
    py::array_t<bool> truncated(n);
    py::array_t<std::int8_t> outcome(n);
    py::array_t<std::uint64_t> seeds(n);
    float* o = obs.mutable_data();
    float* f = final_obs.mutable_data();
    float* rw = reward.mutable_data();
    bool* te = terminated.mutable_data();
    bool* tr = truncated.mutable_data();
    std::int8_t* oc = outcome.mutable_data();
    std::uint64_t* sd = seeds.mutable_data();
    {
      py::gil_scoped_release release;
      for (int i = 0; i < n; ++i) {
        int action[1] = {actions_[i]};
        const rl::AgentEnv::StepResult& r = envs_[i]->Step(action);
        rw[i] = r.reward[0];
        tr[i] = r.truncated[0] != 0;
        te[i] = r.terminated[0] != 0;
        sd[i] = envs_[i]->seed();
        oc[i] = 0;
        std::fill_n(f + i * sim::kObservationSize, sim::kObservationSize, 0.0f);
        if (r.done) {
          oc[i] = static_cast<std::int8_t>(envs_[i]->engagement().outcome());
          CopyObservation(i, f + i * sim::kObservationSize);  // the ended episode's last one
          StartEpisode(i);
        }
        CopyObservation(i, o + i * sim::kObservationSize);
      }
    }
    return py::make_tuple(obs, reward, terminated, truncated, final_obs, outcome, seeds);
  }

 private:
  // environment i's k-th episode plays seed base + i + N k
  void StartEpisode(int i) {
    envs_[i]->Reset(base_seed_ + static_cast<std::uint64_t>(i) + episodes_[i] * static_cast<std::uint64_t>(Size()));
    ++episodes_[i];
  }
  void CopyObservation(int i, float* out) const {
    const std::span<const float> x = envs_[i]->observation(0);  // the paper's 13
    std::copy(x.begin(), x.end(), out);
  }

  std::shared_ptr<const config::Settings> settings_;
  std::vector<std::unique_ptr<rl::AgentEnv>> envs_;
  std::vector<std::uint64_t> episodes_;  // started since the last Reset, by environment
  std::uint64_t base_seed_ = 0;
  std::vector<int> actions_;
  std::mutex busy_;
};

/// A trained model as a callable: observations (n, 13) -> greedy actions (n,).
class Policy {
 public:
  explicit Policy(const std::filesystem::path& path) : net_(path, path.string()) {}
  py::array_t<std::int64_t> Act(FloatArray obs) {
    const std::vector<float> x = Rows(obs);
    std::vector<int> actions;
    {
      py::gil_scoped_release release;
      actions = net_.Act(x);
    }
    py::array_t<std::int64_t> out(static_cast<py::ssize_t>(actions.size()));
    std::copy(actions.begin(), actions.end(), out.mutable_data());
    return out;
  }
  py::array_t<float> QValues(FloatArray obs) {
    const std::vector<float> x = Rows(obs);
    std::vector<float> q;
    {
      py::gil_scoped_release release;
      q = net_.QValues(x);
    }
    py::array_t<float> out(
        {static_cast<py::ssize_t>(x.size() / net_.info().inputs), static_cast<py::ssize_t>(sim::kActionCount)});
    std::copy(q.begin(), q.end(), out.mutable_data());
    return out;
  }
  std::string Role() const { return net_.info().role; }
  std::vector<std::int64_t> Hidden() const { return net_.info().hidden; }

 private:
  std::vector<float> Rows(const FloatArray& obs) const {
    const std::int64_t width = net_.info().inputs;  // 13 for the paper preset, 33 extended
    if (obs.ndim() != 2 || obs.shape(1) != width)
      throw std::invalid_argument(fmt::format("observations: expected an array of shape (n, {})", width));
    const float* p = obs.data();
    std::vector<float> x(p, p + obs.size());
    for (float v : x)
      if (!std::isfinite(v)) throw std::invalid_argument("observations: expected finite numbers, got NaN or inf");
    return x;
  }
  rl::NetworkPolicy net_;
};

// `wingman eval`'s table for Python: one dict per (scenario, time limit) cell.
py::list Evaluate(const std::vector<std::string>& scenarios, const std::string& red, const std::string& blue,
                  const std::vector<double>& time_limits_s, int episodes, std::uint64_t seed, int jobs,
                  const std::filesystem::path& config, const std::vector<std::string>& overrides) {
  cli::EvalOptions o;
  o.scenarios = scenarios;
  o.red = red;
  o.blue = blue;
  o.time_limits_s = time_limits_s;
  o.episodes = episodes;
  o.seed = seed;
  o.jobs = jobs;
  o.progress = false;
  const config::Settings settings = cli::ResolveSettings(config, overrides);
  std::vector<cli::EvalRow> rows;
  {
    py::gil_scoped_release release;
    rows = cli::Evaluate(o, settings);
  }
  py::list out;
  for (const cli::EvalRow& r : rows) {
    py::dict row;
    row["scenario"] = r.scenario;
    row["time_limit_s"] = r.time_limit_s;
    row["episodes"] = r.episodes;
    row["win"] = r.win;
    row["standoff"] = r.standoff;
    row["lose"] = r.lose;
    row["mean_win_time_s"] = r.mean_win_time_s;
    row["mean_lose_time_s"] = r.mean_lose_time_s;
    row["red_survival"] = r.red_survival;
    row["mean_distance_m"] = r.mean_distance_m;
    row["shield_overrides"] =
        r.shield_decisions > 0
            ? py::cast(static_cast<double>(r.shield_overrides) / static_cast<double>(r.shield_decisions))
            : py::none();
    out.append(row);
  }
  return out;
}

}  // namespace
}  // namespace wingman::python

PYBIND11_MODULE(_wingman, m) {
  using namespace wingman;
  using namespace wingman::python;
  m.doc() = "Wingman's engagements, policies and replay writers (the C++ core of the wingman package)";
  py::register_exception<cli::UsageError>(m, "UsageError", PyExc_ValueError);
  py::register_exception<config::ConfigError>(m, "ConfigError", PyExc_ValueError);
  py::register_exception<rl::ModelError>(m, "ModelError", PyExc_ValueError);
  m.attr("OBSERVATION_SIZE") = sim::kObservationSize;
  m.attr("ACTION_COUNT") = sim::kActionCount;
  m.attr("OUTCOMES") = py::make_tuple(sim::OutcomeName(sim::Outcome::kOngoing), sim::OutcomeName(sim::Outcome::kWin),
                                      sim::OutcomeName(sim::Outcome::kStandoff), sim::OutcomeName(sim::Outcome::kLose));
  m.def("derive_seed", &sim::DeriveSeed, "The seed stream wingman derives from a seed and an index");
  m.def("evaluate", &Evaluate, "wingman eval's table: one dict per (scenario, time limit) cell", py::arg("scenarios"),
        py::arg("red"), py::arg("blue"), py::arg("time_limits_s"), py::arg("episodes"), py::arg("seed"),
        py::arg("jobs"), py::arg("config"), py::arg("overrides"));

  py::class_<Env>(m, "Env")
      .def(py::init<const std::string&, const std::string&, double, std::optional<std::string>, bool, bool,
                    const std::filesystem::path&, const std::vector<std::string>&, const std::string&>(),
           py::arg("scenario"), py::arg("blue"), py::arg("time_limit_s"), py::arg("role"), py::arg("roles"),
           py::arg("record"), py::arg("config"), py::arg("overrides"), py::arg("observation") = "paper")
      .def("reset", &Env::Reset)
      .def_property_readonly("red_count", &Env::RedCount)
      .def("uav_names", &Env::UavNames)
      .def("agents", &Env::Agents)
      .def("observations", &Env::Observations)
      .def("observation", &Env::Observation)
      .def_property_readonly("observation_size", &Env::ObservationSize)
      .def("role", &Env::Role)
      .def("target", &Env::Target)
      .def("step", &Env::Step)
      .def("duel_step", &Env::DuelStep)
      .def("events", &Env::Events)
      .def("state", &Env::State)
      .def_property_readonly("time_s", &Env::TimeS)
      .def_property_readonly("done", &Env::Done)
      .def_property_readonly("outcome", &Env::Outcome)
      .def_property_readonly("seed", &Env::Seed)
      .def_property_readonly("scenario", &Env::ScenarioName)
      .def_property_readonly("time_limit_s", &Env::TimeLimitS)
      .def("write_replay", &Env::WriteReplay, py::arg("dir"), py::arg("red_name"));

  py::class_<VectorDuel>(m, "VectorDuel")
      .def(py::init<int, const std::string&, const std::string&, double, const std::filesystem::path&,
                    const std::vector<std::string>&>(),
           py::arg("num_envs"), py::arg("role"), py::arg("opponent"), py::arg("time_limit_s"), py::arg("config"),
           py::arg("overrides"))
      .def_property_readonly("num_envs", &VectorDuel::Size)
      .def_property_readonly("next_base_seed", &VectorDuel::NextBaseSeed)
      .def("reset", &VectorDuel::Reset)
      .def("step", &VectorDuel::Step);

  py::class_<Policy>(m, "Policy")
      .def(py::init<const std::filesystem::path&>(), py::arg("path"))
      .def("act", &Policy::Act)
      .def("q_values", &Policy::QValues)
      .def_property_readonly("role", &Policy::Role)
      .def_property_readonly("hidden", &Policy::Hidden);
}
