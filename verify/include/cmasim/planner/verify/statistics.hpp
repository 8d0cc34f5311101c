#pragma once
// Aggregates of the study per obstacle count and planner: path length over the runs that
// arrived, deviation from A* and from the optimum per instance (both reached), success counts.
#include <vector>

#include "cmasim/planner/verify/methods.hpp"

namespace cmasim::planner::verify {

struct Range {
  int count = 0;
  double mean = 0.0, min = 0.0, max = 0.0;
  void add(double v);
  void finish();  // turns the running sum into the mean
};

struct Summary {
  int obstacles = 0;
  Method method = Method::AStar;
  int runs = 0;
  int reached = 0;
  int stalled = 0;       // ran out of time without arriving
  int with_contact = 0;  // runs that touched a grown obstacle
  Range length;          // [cm]
  Range vs_astar;        // (L - L_A*) / L_A* [%]
  Range vs_optimum;      // (L - L_opt) / L_opt [%]
};

// One Summary per (obstacle count, method), counts ascending, methods in kAllMethods order.
std::vector<Summary> summarize(const std::vector<InstanceResult>& results);

// The ordering property optimum <= Theta* <= A* on every instance, within `tolerance` [cm].
// Returns the number of instances that violate it.
int ordering_violations(const std::vector<InstanceResult>& results, double tolerance);

}  // namespace cmasim::planner::verify
