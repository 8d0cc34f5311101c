#pragma once
// The inside of a Sweep: the spec's YAML, the worlds' texts and the plan.
#include <optional>
#include <string>
#include <vector>

#include "cell_id.hpp"
#include "cmasim/spec/diagnostics.hpp"
#include "cmasim/spec/world_spec.hpp"
#include "cmasim/spec/world_tree.hpp"
#include "cmasim/spec/yaml.hpp"
#include "cmasim/sweep/sweep.hpp"

namespace cmasim::sweep {

struct WorldFile {
  std::string written;  // as in the spec
  std::string path;     // resolved against the spec's directory
  std::string base_dir;
  std::string text;
  SourceLoc loc;  // in the spec
};

struct Value {
  YAML::Node node;        // the spec's own node (its marks locate it in the spec)
  std::string canonical;  // how the value is written into sweep.csv and hashed
  SourceLoc loc;
};

struct Parameter {
  std::string path;                   // "planner.vmax"
  std::vector<std::string> segments;  // "planner", "vmax"
  SourceLoc loc;                      // of the first key that names it
};

// A cell: a value (or nothing) for each parameter.
struct Cell {
  std::vector<std::optional<Value>> values;  // indexed like parameters
  SourceLoc loc;                             // the grid, or the point
};

struct PlannedRun {
  RunInfo info;
  int world = 0, cell = 0;
};

// A world tree with a cell's values put in, and where each of the spec's nodes came from.
struct CellTree {
  YAML::Node root;
  std::vector<std::pair<YAML::Node, SourceLoc>> located;
  YamlNodeLocator locator() const;
};

struct Sweep::Impl {
  std::string spec_path;
  YAML::Node spec;
  std::vector<WorldFile> worlds;
  std::vector<Parameter> parameters;
  std::vector<std::string> parameter_names;
  std::vector<Cell> cells;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> metrics;
  std::vector<PlannedRun> runs;
  std::vector<std::string> cell_world_sha;  // [world * cells + cell]: the emitted world's hash
  std::string fingerprint;

  // Builds the tree of (world, cell); false with errors (a path that does not fit the world).
  bool build_tree(int world, int cell, CellTree& out, Diagnostics* diag) const;
  // Loads a run's world as `cmasim run` would (null with diagnostics if it does not load).
  std::unique_ptr<const WorldSpec> load_run(int index, Diagnostics& diag) const;
};

// Metrics that sweep.csv derives per run from summary.json (see docs/sweep.md).
inline constexpr const char* kDerivedMetrics[] = {"success",
                                                  "clean",
                                                  "contacts",
                                                  "time_to_goal",
                                                  "path_ratio",
                                                  "min_separation",
                                                  "min_clearance",
                                                  "order_parameter",
                                                  "drone_obstacle_contacts",
                                                  "drone_drone_contacts",
                                                  "drone_arena_contacts"};

}  // namespace cmasim::sweep
