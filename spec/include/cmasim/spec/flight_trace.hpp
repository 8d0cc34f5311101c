#pragma once
// FlightTrace: the plain time series behind flight.png. recording/ fills it while observing a run
// (FlightSeries); render/ draws it (render/flight_plot.hpp). Plain data, so the two libraries
// share it without render depending on recording.
#include <vector>

namespace cmasim {

struct FlightPoint {
  float t;          // [s]
  float speed;      // |v| [m/s]
  float accel;      // |a| [m/s^2], the velocity's difference over the last interval (0 first)
  float clearance;  // [m], bounding sphere to nearest obstacle surface (< 0: overlap);
                    // +inf if none within clearance_range
};

struct FlightTrace {
  double interval_s = 0.05;                      // sample spacing [s] (doubles when a buffer fills)
  double clearance_range = 5.0;                  // clearances beyond this read +inf [m]
  std::vector<std::vector<FlightPoint>> drones;  // drones[d]: drone d's samples, in time order
};

}  // namespace cmasim
