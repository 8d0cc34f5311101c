#pragma once
// RecordSink: an extra output format fed by the recorder's writer thread (MCAP, TUM, ...).
// The simulation thread only copies each recorded state into a preallocated frame; the writer
// thread then writes the CSV rows and hands the same frame to every sink, in order. A sink
// therefore never runs on the simulation thread and never slows the tick, unless it falls so
// far behind that every frame is taken (then the simulation waits, and memory stays bounded).
#include <span>

#include "cmasim/spec/sim_state.hpp"

namespace cmasim {

// A contact that started during the physics step ending at t.
struct TimedContact {
  double t = 0.0;
  ContactEvent e{};
};

// One recorded frame: the state at t (when has_state), and the contacts that started since the
// previous frame (a last frame may hold contacts only).
struct RecordedFrame {
  bool has_state = false;
  double t = 0.0;
  std::span<const DroneState> drones;
  std::span<const ObstacleState> obstacles;
  std::span<const TimedContact> contacts;
};

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  // Writer thread, once per frame in time order. May throw (I/O): the run then fails.
  virtual void write(const RecordedFrame& frame) = 0;
  // After the last write (the writer thread has stopped): completes and renames the files. Also
  // called for an interrupted run, whose files then hold everything recorded.
  virtual void finish() = 0;
};

}  // namespace cmasim
