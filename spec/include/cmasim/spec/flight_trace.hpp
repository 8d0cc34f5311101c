#pragma once
// FlightTrace: the plain time series behind flight.png. recording/ fills it while observing a run
// (FlightSeries); render/ draws it (render/flight_plot.hpp). Plain data, so the two libraries
// share it without render depending on recording.
#include <cstdint>
#include <vector>

#include "cmasim/spec/sim_state.hpp"

namespace cmasim {

struct FlightPoint {
  float t;          // [s]
  float speed;      // |v| [m/s]
  float accel;      // |a| [m/s^2], the velocity's difference over the last interval (0 first)
  float clearance;  // [m], bounding sphere to nearest obstacle surface (< 0: overlap), however
                    // far; +inf only in a world without obstacles
};

// A contact that started, as the drone saw it: drone-obstacle, drone-drone (both drones get
// one) or drone-arena.
struct FlightContact {
  float t;  // [s]
  ContactKind kind;
};

struct FlightTrace {
  double interval_s = 0.05;                      // sample spacing [s] (doubles when a buffer fills)
  std::vector<std::vector<FlightPoint>> drones;  // drones[d]: drone d's samples, in time order
  // contacts[d]: drone d's contacts in time order, at most a bounded number per drone (the rest
  // are counted in contact_count but not kept).
  std::vector<std::vector<FlightContact>> contacts;
  std::int64_t contact_count[kContactKinds] = {};  // every contact seen, kept or not, by kind
};

}  // namespace cmasim
