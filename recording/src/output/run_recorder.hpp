#pragma once
// RunRecorder: the observer that keeps the per-drone and per-community metrics for summary.json
// and hands states to the TrajectoryWriter at the record rate (contacts at every step).
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cmasim/recording/run.hpp"
#include "cmasim/spec/observer.hpp"
#include "output/flight_metrics.hpp"
#include "output/proximity.hpp"
#include "output/trajectory_writer.hpp"

namespace cmasim {

class RunRecorder final : public SimObserver {
 public:
  // `out` invalid: keep metrics only and write no files; with `hash` the rows are still
  // formatted and hashed (RunResult's sha256 fields).
  // `sinks` get every recorded frame on the writer thread (RecordSink).
  RunRecorder(const WorldSpec& spec, const OutputDir& out, bool hash = false,
              bool writer_thread = true, std::vector<RecordSink*> sinks = {});

  void on_start(const WorldSpec& spec, const SimState& state) override;
  void on_step(const WorldSpec& spec, const SimState& state) override;

  // Writes what is left and renames the CSV files to their final names (a run that ended, even
  // by an interruption, leaves whole files). After a write error nothing is renamed: the files
  // keep their .partial names, as they do with `keep_partial` (another output failed). Returns
  // the first write error, empty if none.
  std::string finish(bool keep_partial = false);
  // After finish(true): the final names, unless a write failed (TrajectoryWriter::rename_files).
  std::string rename_files() { return writer_ ? writer_->rename_files() : std::string(); }
  // A CSV write failed: the run must stop (rows are being dropped).
  bool write_failed() const { return writer_ && writer_->failed(); }
  // Fills the metric parts of `result` (drones, communities, collisions, sha).
  void fill(RunResult& result, const SimState& state);

 private:
  void record_rows(const SimState& state);
  void sample_metrics(const SimState& state);
  void sample_flight(const SimState& state);

  const WorldSpec& spec_;
  std::unique_ptr<TrajectoryWriter> writer_;
  Proximity proximity_;
  std::int64_t records_done_ = 0;
  std::int64_t next_record_tick_ = 0;
  double metrics_rate_hz_;
  std::int64_t metrics_done_ = 0;
  std::int64_t next_metrics_tick_ = 0;
  std::vector<Vec3> last_p_W_;
  std::vector<DroneResult> drones_;
  std::vector<double> separation_, clearance_;
  std::vector<planner::PlanStatus> last_status_;
  std::vector<int> stall_events_;           // per drone
  std::vector<int> drone_obstacle_;         // per drone
  std::vector<int> community_drone_drone_;  // per community
  std::vector<int> community_drone_arena_;  // per community
  std::vector<double> order_sum_;           // per community
  std::vector<int> order_samples_;
  std::array<int, kContactKinds> collisions_{};  // by ContactKind
  // Flight quality (flight_metrics.hpp): velocity sampled at kFlightRateHz while in flight.
  double flight_rate_hz_;
  std::int64_t flight_done_ = 0;
  std::int64_t next_flight_tick_ = 0;
  std::vector<flight::DroneFlight> flight_;
  std::vector<std::uint32_t> plan_updates_;  // per drone, at the last step
  std::vector<Vec3> setpoint_;               // per drone, the setpoint before the last update
  std::vector<double> vmax_;                 // per drone, its community planner's speed limit
  std::vector<flight::FlockOrder> flock_;    // per community
  std::vector<int> flock_pairs_;             // per community, colliding pairs this sample
  std::vector<char> landed_;                 // per drone: reached or disarmed (out of flight)
  std::vector<Vec3> flock_v_;                // scratch: velocities of one community in flight
};

}  // namespace cmasim
