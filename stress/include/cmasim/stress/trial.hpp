#pragma once
// One stress trial: a world run headless under the InvariantChecker, optionally run twice to
// check that it reproduces bit for bit. The result is plain data with a JSON form, so trials
// can run in child processes and shard reports can be merged.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"
#include "cmasim/stress/invariants.hpp"

namespace cmasim::stress {

// JSON keys of the contact kinds, indexed by ContactKind (as in summary.json).
inline constexpr const char* kContactKeys[kContactKinds] = {
    "drone_obstacle", "drone_drone", "drone_arena", "obstacle_obstacle", "obstacle_arena"};

struct TrialResult {
  int index = 0;           // position in the campaign (or in the --replay list)
  std::uint64_t seed = 0;  // the world's seed
  std::string world;       // the world's name
  // What was simulated.
  int obstacles = 0;
  int drones = 0;
  std::vector<std::string> planners;  // one per community
  bool conservative = false;          // energy and momentum were checked
  double physics_rate_hz = 0.0;
  double duration = 0.0;  // requested [s]
  // What happened.
  std::string outcome;  // "completed", "diverged", "crashed", "timeout", "load_error"
  std::string failure;  // why, for anything but "completed"
  std::int64_t steps = 0;
  double sim_time = 0.0;                      // [s]
  std::array<int, kContactKinds> contacts{};  // by ContactKind
  std::array<std::int64_t, kInvariantCount> violations{};
  std::vector<Violation> first_violations;
  InvariantMargins margins;
  std::string trajectory_sha256, obstacles_sha256;
  bool rerun = false;      // was run twice; a mismatch is a Nondeterminism violation
  double wall_time = 0.0;  // [s]; timing only, never compared

  bool passed() const;
};

// Runs `spec` to its end under the checker; with `rerun`, runs it again from scratch and
// compares both hashes. Returns when done or when *stop becomes true (outcome "interrupted").
// A trial is one job of a campaign's pool and uses one thread (RunOptions::writer_thread off).
TrialResult run_trial(const WorldSpec& spec, int index, const InvariantLimits& limits, bool rerun,
                      const std::atomic<bool>* stop = nullptr);

nlohmann::json to_json(const TrialResult& r);
// Throws nlohmann::json::exception on malformed input.
TrialResult trial_from_json(const nlohmann::json& j);

}  // namespace cmasim::stress
