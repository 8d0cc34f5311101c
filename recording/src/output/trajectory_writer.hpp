#pragma once
// TrajectoryWriter: writes trajectory.csv, obstacles.csv and events.csv on a writer thread.
// The simulation thread only copies each recorded state into one of a few preallocated frames
// and hands it over; formatting, hashing and file I/O happen on the writer thread. The bytes
// written are a pure function of the frames, so outputs stay deterministic. When the writer
// falls behind, the simulation waits for a free frame: memory stays bounded. The writer is woken
// once half the frames are ready (or 0.1 s of wall time has passed), not once per frame: a wake-up
// is a system call on the simulation thread, several per cent of a small world's tick.
// Without the thread (one job of a pool, whose other cores are busy with other jobs), each frame
// is written on the simulation thread as it is recorded: the same bytes, and no hand-over.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cmasim/recording/record_sink.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"
#include "output/output_file.hpp"

namespace cmasim {

class TrajectoryWriter {
 public:
  // An invalid `out` formats and hashes the rows without writing any file. Every frame is also
  // handed to each of `sinks` on the writer thread (after its CSV rows); finish() finishes them.
  // `threaded` false: no writer thread; add_frame writes on the caller's thread. Creating the
  // files may throw std::runtime_error; write errors later never throw (see failed()).
  TrajectoryWriter(const WorldSpec& spec, const OutputDir& out, std::vector<RecordSink*> sinks = {},
                   bool threaded = true);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  // Simulation thread: a contact that started at time t (written with the next frame).
  void add_event(double t, const ContactEvent& e);
  // Simulation thread: records every drone and obstacle of `state` as rows at state.t.
  void add_frame(const SimState& state);
  // Writes what is left and stops the thread. If every byte of every file was written, renames
  // them all to their final names; after any write error none is renamed (each keeps its
  // `.partial` name), nor with `keep_partial` (another output of the run failed: nothing of it
  // may look complete). Returns the first error, empty on success. Never throws.
  std::string finish(bool keep_partial = false);
  // After finish(true): gives the files their final names unless a write failed. Returns the
  // first error, empty on success. Never throws.
  std::string rename_files();
  // A write failed (disk full, I/O error): rows are dropped from then on. Cheap; any thread.
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  // SHA-256 of trajectory.csv's and obstacles.csv's bytes; after finish().
  std::string trajectory_sha256() { return trajectory_->sha256_hex(); }
  std::string obstacles_sha256() { return obstacles_->sha256_hex(); }

 private:
  using Event = TimedContact;
  struct Frame {
    bool has_rows = false;
    double t = 0.0;
    std::vector<DroneState> drones;
    std::vector<ObstacleState> obstacles;
    std::vector<Event> events;  // contacts since the previous frame
  };
  // 16 to 128 frames, as many as fit in kFrameMemory. The sinks (MCAP's JSON) make some frames
  // slow to write, and the simulation thread waits whenever every frame is taken: on the default
  // world with --mcap, 128 frames instead of 16 halved the export's cost (+10.5 % -> +6 % of the
  // run's wall time, make bench). A small world's frames are a few kB; a 1000-drone, 1000-sphere
  // world gets 16 frames of 400 kB.
  static constexpr std::size_t kFrameMemory = std::size_t{4} << 20;
  static constexpr std::size_t kMinFrames = 16, kMaxFrames = 128;
  static constexpr auto kMaxWakeInterval = std::chrono::milliseconds(100);

  void publish_current();           // hands frames_[current_] over and takes the next free one
  void write_inline();              // no writer thread: writes frames_[current_] and reuses it
  void run();                       // the writer thread
  void write(const Frame& f);       // CSV rows, then the sinks
  void write_rows(const Frame& f);  // the CSV rows

  const WorldSpec& spec_;
  int rotor_columns_ = 0;
  std::vector<std::string> community_field_;  // CSV-quoted community names
  std::unique_ptr<OutputFile> trajectory_, obstacles_, events_;
  std::vector<RecordSink*> sinks_;

  std::vector<Frame> frames_;
  int wake_batch_ = 1;  // ready frames that wake the writer
  std::chrono::steady_clock::time_point last_wake_;
  int current_ = 0;  // the frame the simulation thread is filling
  int ready_ = 0;    // frames handed over and not yet written
  int next_to_write_ = 0;
  bool stopping_ = false;
  std::string error_;
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::condition_variable frame_ready_, frame_free_;
  std::thread thread_;
  bool finished_ = false;
};

}  // namespace cmasim
