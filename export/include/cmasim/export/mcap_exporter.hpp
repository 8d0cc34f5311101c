#pragma once
// McapExporter: DIR/run.mcap, for Foxglove and Lichtblick. A RecordSink, so every recorded frame
// is formatted and compressed on the recorder's writer thread, never on the simulation thread.
// JSON messages on these channels (docs/export.md lists them with their fields):
//   /tf                 foxglove.FrameTransforms  every frame: world -> drone_<i>, obstacle_<i>
//   /scene/obstacles    foxglove.SceneUpdate      every frame: the arena and the primitive
//                       obstacles posed in world; mesh obstacles (triangle lists, locked to
//                       obstacle_<i>) in the first frame and once per second of simulated time
//   /scene/drones       foxglove.SceneUpdate      first frame and once per second: each drone's
//                       model mesh in its community's colour, locked to drone_<i>
//   /drones/poses       foxglove.PosesInFrame     every frame: all drone poses in world
//   /drone_<i>/state    cmasim.DroneState         every frame: setpoint, velocity, rotor speeds,
//                       planner status (plottable)
//   /contacts           foxglove.Log              one per contact that started, at its time
//   /camera/<name>      foxglove.CompressedImage  PNG frames, with --frames or --video
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cmasim/export/mcap_writer.hpp"
#include "cmasim/recording/record_sink.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::exports {

class JsonOut;

struct McapExportOptions {
  McapCompression compression = McapCompression::Zstd;
  std::vector<std::string> cameras;        // image channels to create (camera names)
  std::vector<std::string> depth_sensors;  // depth image channels to create (sensor names)
  // How often the scene entities are repeated, so that a reader that seeks finds them [s].
  double keyframe_interval_s = 1.0;
  bool threaded = true;  // McapWriterOptions::threaded
};

class McapExporter final : public RecordSink {
 public:
  // Creates run.mcap.partial in `out` and writes the schemas and channels. Throws
  // std::runtime_error.
  McapExporter(const WorldSpec& spec, const OutputDir& out, const McapExportOptions& options);
  ~McapExporter() override;

  void write(const RecordedFrame& frame) override;  // writer thread
  void finish() override;                           // renames run.mcap.partial to run.mcap

  // Any thread (the frame recorder's): a rendered frame of camera `camera` (an index into
  // options.cameras) at time t, already PNG-encoded.
  void add_image(int camera, double t, const std::vector<std::uint8_t>& png);
  // Any thread (the depth sensors'): a depth frame of sensor `sensor` (an index into
  // options.depth_sensors) at time t, a 16-bit PNG in millimetres.
  void add_depth_image(int sensor, double t, const std::vector<std::uint8_t>& png);

  const std::string& path() const { return path_; }

 private:
  void write_state(const RecordedFrame& f, bool keyframe);
  void write_contact(const TimedContact& c);
  void add_png(std::uint16_t channel, const std::string& frame_id, double t,
               const std::vector<std::uint8_t>& png);  // mutex_ held

  const WorldSpec& spec_;
  McapExportOptions options_;
  std::string path_;
  std::mutex mutex_;  // the writer is fed by the writer thread and by the frame recorder
  std::unique_ptr<McapWriter> writer_;
  std::unique_ptr<JsonOut> json_, image_json_;
  std::uint16_t ch_tf_ = 0, ch_obstacles_ = 0, ch_drones_ = 0, ch_poses_ = 0, ch_contacts_ = 0;
  std::vector<std::uint16_t> ch_state_, ch_camera_, ch_depth_;
  std::vector<std::string> drone_mesh_json_;  // per drone: its model's triangle list
  std::string arena_tail_;                    // the arena entity after its timestamp
  std::vector<std::string> obstacle_text_;    // per obstacle: its entity after its timestamp
  std::vector<std::string> body_name_;        // per drone: "drone 3 (alpha)"
  double next_keyframe_t_ = 0.0;
  bool finished_ = false;
};

}  // namespace cmasim::exports
