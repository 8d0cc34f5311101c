#pragma once
// FrameRecorder: renders frames at `fps` frames per second of simulated time (frame k at the
// first step with t >= k / fps; several frames due at one step repeat it) for each chosen camera,
// writing DIR/frames/<camera>/000000.png ... or DIR/<camera>.mp4 through ffmpeg. PNG frames of
// an earlier run in DIR/frames/<camera>/ are removed first, so the folder holds this run's only;
// a video is DIR/<camera>.mp4.partial until ffmpeg has finished it.
//
// Set-up problems (unknown camera, no ffmpeg, odd video size, unwritable DIR) throw RenderError
// from the constructor. Problems while running (disk full, ffmpeg died) stop the recording and
// are reported by failed()/error(); they are never thrown through the simulation.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/render/camera.hpp"
#include "cmasim/render/renderer.hpp"
#include "cmasim/spec/observer.hpp"

namespace cmasim::render {

enum class FrameFormat : std::uint8_t { Png, Video };

struct FrameRecorderOptions {
  OutputDir out;              // where frames go, if valid (shared with the run's recorder)
  std::string out_dir = ".";  // else opened here
  std::vector<std::string> cameras{"overview"};
  FrameFormat format = FrameFormat::Png;
  int width = 0;     // 0: spec.render.width
  int height = 0;    // 0: spec.render.height
  double fps = 0.0;  // 0: spec.render.fps
  std::string ffmpeg = "ffmpeg";
  RenderOptions render = visible_drones();
  // Draws "t = 12.40 s" in the frame's top-left corner.
  bool time_stamp = false;
  // Called with every rendered frame of camera c (an index into `cameras`), on the simulation
  // thread (a frame repeated because several were due at one step is passed once).
  std::function<void(int c, double t, const RgbaImage& frame)> tap;

  static RenderOptions visible_drones() {
    RenderOptions o;
    o.min_drone_px = 5.0;
    return o;
  }
};

class FrameRecorder : public SimObserver {
 public:
  FrameRecorder(const WorldSpec& spec, const FrameRecorderOptions& options);
  ~FrameRecorder() override;

  void on_start(const WorldSpec& spec, const SimState& state) override;
  void on_step(const WorldSpec& spec, const SimState& state) override;
  // Closes the videos. Safe to call more than once (later calls do nothing).
  void on_finish(const WorldSpec& spec, const SimState& state, bool complete) override;

  // Frames written per camera so far.
  std::int64_t frame_count() const { return frames_; }
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  // Output paths, one per camera (a directory of PNGs or an .mp4 file).
  const std::vector<std::string>& outputs() const { return outputs_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void emit(const SimState& state, int copies);

  struct Output;
  const WorldSpec& spec_;
  FrameRecorderOptions options_;
  int width_ = 0;
  int height_ = 0;
  double fps_ = 30.0;
  std::int64_t frames_ = 0;
  bool finished_ = false;
  std::string error_;
  std::vector<std::string> outputs_;
  std::vector<CameraRef> cameras_;
  std::vector<std::unique_ptr<Output>> out_;
  std::unique_ptr<Renderer> renderer_;
  OutputDir out_dir_;
  RgbaImage frame_image_;  // the frame with its overlay, when there is one
};

}  // namespace cmasim::render
