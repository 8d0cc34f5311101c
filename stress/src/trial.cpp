#include "cmasim/stress/trial.hpp"

#include <chrono>
#include <cmath>

#include "cmasim/recording/run.hpp"

namespace cmasim::stress {
namespace {

using nlohmann::json;

json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
double number_from(const json& j) {
  return j.is_null() ? NAN : j.get<double>();
}

}  // namespace

bool TrialResult::passed() const {
  for (std::int64_t n : violations)
    if (n > 0) return false;
  return outcome == "completed";
}

TrialResult run_trial(const WorldSpec& spec, int index, const InvariantLimits& limits, bool rerun,
                      const std::atomic<bool>* stop) {
  const auto wall_start = std::chrono::steady_clock::now();
  TrialResult r;
  r.index = index;
  r.seed = spec.seed;
  r.world = spec.name;
  r.obstacles = static_cast<int>(spec.obstacles.size());
  r.drones = static_cast<int>(spec.drones.size());
  for (const CommunitySpec& c : spec.communities) r.planners.emplace_back(planner_name(c));
  r.conservative = InvariantChecker::conserves_obstacle_energy(spec);
  r.physics_rate_hz = spec.physics.rate_hz;
  r.duration = spec.duration;

  InvariantChecker checker(limits);
  RunOptions options;
  options.hash_without_files = true;
  options.writer_thread = false;  // a trial is one job of the campaign's pool: one core
  options.stop = stop;
  options.inspectors.push_back(&checker);
  options.simulation.track_static_impulse = true;  // the momentum invariant needs it
  const RunResult run = run_world(spec, options);
  r.steps = run.steps;
  r.sim_time = run.sim_time;
  for (int k = 0; k < kContactKinds; ++k) r.contacts[k] = run.collisions[k];
  r.trajectory_sha256 = run.trajectory_sha256;
  r.obstacles_sha256 = run.obstacles_sha256;
  switch (run.outcome) {
    case RunOutcome::Completed:
      r.outcome = "completed";
      break;
    case RunOutcome::Interrupted:
      r.outcome = "interrupted";
      break;
    case RunOutcome::Diverged:
    case RunOutcome::RecordingFailed:  // no files are written; kept for completeness
      r.outcome = to_string(run.outcome);
      r.failure = run.failure;
      break;
  }

  // Determinism: the same world from scratch must give the same bytes.
  if (rerun && run.outcome != RunOutcome::Interrupted) {
    r.rerun = true;
    RunOptions again;
    again.hash_without_files = true;
    again.writer_thread = false;
    again.stop = stop;
    const RunResult second = run_world(spec, again);
    if (second.outcome != RunOutcome::Interrupted &&
        (second.trajectory_sha256 != run.trajectory_sha256 ||
         second.obstacles_sha256 != run.obstacles_sha256)) {
      Violation v;
      v.kind = Invariant::Nondeterminism;
      v.tick = second.steps;
      v.t = second.sim_time;
      v.body = "the whole world";
      v.message = "nondeterminism: a rerun gave trajectory " + second.trajectory_sha256 +
                  " / obstacles " + second.obstacles_sha256 + " instead of " +
                  run.trajectory_sha256 + " / " + run.obstacles_sha256;
      checker.add(std::move(v));
    }
  }
  r.violations = checker.counts();
  r.first_violations = checker.first_violations();
  r.margins = checker.margins();
  r.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

json to_json(const TrialResult& r) {
  json contacts;
  for (int k = 0; k < kContactKinds; ++k) contacts[kContactKeys[k]] = r.contacts[k];
  json violations = json::object();
  for (int k = 0; k < kInvariantCount; ++k)
    if (r.violations[k] > 0)
      violations[std::string(to_string(static_cast<Invariant>(k)))] = r.violations[k];
  json first = json::array();
  for (const Violation& v : r.first_violations) {
    first.push_back({{"kind", std::string(to_string(v.kind))},
                     {"tick", v.tick},
                     {"t", v.t},
                     {"body", v.body},
                     {"value", number(v.value)},
                     {"limit", number(v.limit)},
                     {"message", v.message}});
  }
  return {{"index", r.index},
          {"seed", r.seed},
          {"world", r.world},
          {"obstacles", r.obstacles},
          {"drones", r.drones},
          {"planners", r.planners},
          {"conservative", r.conservative},
          {"physics_rate", r.physics_rate_hz},
          {"duration", r.duration},
          {"outcome", r.outcome},
          {"failure", r.failure},
          {"passed", r.passed()},
          {"steps", r.steps},
          {"sim_time", r.sim_time},
          {"contacts", contacts},
          {"violations", violations},
          {"first_violations", first},
          {"margins",
           {{"max_depth", r.margins.max_depth},
            {"max_outside", r.margins.max_outside},
            {"max_energy_drift", r.margins.max_energy_drift},
            {"max_momentum_residual", r.margins.max_momentum_residual},
            {"max_setpoint_ratio", r.margins.max_setpoint_ratio}}},
          {"trajectory_sha256", r.trajectory_sha256},
          {"obstacles_sha256", r.obstacles_sha256},
          {"rerun", r.rerun},
          {"wall_time", r.wall_time}};
}

TrialResult trial_from_json(const json& j) {
  TrialResult r;
  r.index = j.at("index").get<int>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.world = j.at("world").get<std::string>();
  r.obstacles = j.at("obstacles").get<int>();
  r.drones = j.at("drones").get<int>();
  r.planners = j.at("planners").get<std::vector<std::string>>();
  r.conservative = j.at("conservative").get<bool>();
  r.physics_rate_hz = j.at("physics_rate").get<double>();
  r.duration = j.at("duration").get<double>();
  r.outcome = j.at("outcome").get<std::string>();
  r.failure = j.at("failure").get<std::string>();
  r.steps = j.at("steps").get<std::int64_t>();
  r.sim_time = j.at("sim_time").get<double>();
  for (int k = 0; k < kContactKinds; ++k)
    r.contacts[k] = j.at("contacts").at(kContactKeys[k]).get<int>();
  for (int k = 0; k < kInvariantCount; ++k) {
    const std::string name(to_string(static_cast<Invariant>(k)));
    const json& v = j.at("violations");
    if (v.contains(name)) r.violations[k] = v.at(name).get<std::int64_t>();
  }
  for (const json& f : j.at("first_violations")) {
    Violation v;
    const std::string kind = f.at("kind").get<std::string>();
    for (int k = 0; k < kInvariantCount; ++k)
      if (to_string(static_cast<Invariant>(k)) == kind) v.kind = static_cast<Invariant>(k);
    v.tick = f.at("tick").get<std::int64_t>();
    v.t = f.at("t").get<double>();
    v.body = f.at("body").get<std::string>();
    v.value = number_from(f.at("value"));
    v.limit = number_from(f.at("limit"));
    v.message = f.at("message").get<std::string>();
    r.first_violations.push_back(std::move(v));
  }
  const json& m = j.at("margins");
  r.margins.max_depth = m.at("max_depth").get<double>();
  r.margins.max_outside = m.at("max_outside").get<double>();
  r.margins.max_energy_drift = m.at("max_energy_drift").get<double>();
  r.margins.max_momentum_residual = m.at("max_momentum_residual").get<double>();
  r.margins.max_setpoint_ratio = m.at("max_setpoint_ratio").get<double>();
  r.trajectory_sha256 = j.at("trajectory_sha256").get<std::string>();
  r.obstacles_sha256 = j.at("obstacles_sha256").get<std::string>();
  r.rerun = j.at("rerun").get<bool>();
  r.wall_time = j.at("wall_time").get<double>();
  return r;
}

}  // namespace cmasim::stress
