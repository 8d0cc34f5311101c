#pragma once
// FlightSeries: the time series behind flight.png, gathered by observing a run: per drone, its
// speed, the magnitude of its acceleration and the distance from its bounding sphere to the
// nearest obstacle surface (however far), every `interval_s` of simulated time, and the time and
// kind of each contact it started. Memory is bounded like the
// paths plot's: when a drone's buffer is full, every other point is dropped and the interval
// doubles. Only the data (a FlightTrace); render/ draws it (render/flight_plot.hpp).
#include <memory>
#include <vector>

#include "cmasim/spec/flight_trace.hpp"
#include "cmasim/spec/observer.hpp"

namespace cmasim {

class Proximity;

class FlightSeries : public SimObserver {
 public:
  using Point = FlightPoint;

  explicit FlightSeries(double interval_s = 0.05, int max_points_per_drone = 4096,
                        double search_range = 5.0);
  ~FlightSeries() override;

  void on_start(const WorldSpec& spec, const SimState& state) override;
  void on_step(const WorldSpec& spec, const SimState& state) override;

  const FlightTrace& trace() const { return trace_; }
  int drones() const { return static_cast<int>(trace_.drones.size()); }
  const std::vector<Point>& series(int d) const {
    return trace_.drones[static_cast<std::size_t>(d)];
  }
  double interval_s() const { return trace_.interval_s; }

 private:
  void sample(const SimState& state);
  void add_contact(double t, const ContactEvent& e);
  FlightTrace trace_;
  int max_points_;
  double search_range_;           // the proximity grid's range; farther clearances are searched for
  std::size_t max_contacts_ = 0;  // per drone
  double next_t_ = 0.0;
  std::unique_ptr<Proximity> proximity_;
  std::vector<double> clearance_;
  std::vector<Vec3> last_v_;
  double last_t_ = 0.0;
};

}  // namespace cmasim
