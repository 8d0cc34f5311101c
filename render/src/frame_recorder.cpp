// FrameRecorder: frames at a fixed rate of simulated time, as PNG files or an ffmpeg video.
#include "cmasim/render/frame_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "cmasim/render/overlay.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "cmasim/render/video_pipe.hpp"

namespace cmasim::render {

struct FrameRecorder::Output {
  std::string name;
  OutputDir dir;                     // PNG: DIR/frames/<camera>
  std::unique_ptr<VideoPipe> video;  // Video: DIR/<camera>.mp4
};

namespace {

// Camera names become file names: keep them to a safe alphabet.
std::string file_stem(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    s.push_back(ok ? c : '_');
  }
  if (s.empty() || s == "." || s == "..") s = "camera";
  return s;
}

}  // namespace

FrameRecorder::FrameRecorder(const WorldSpec& spec, const FrameRecorderOptions& options)
    : spec_(spec), options_(options) {
  width_ = options.width > 0 ? options.width : spec.render.width;
  height_ = options.height > 0 ? options.height : spec.render.height;
  fps_ = options.fps > 0.0 ? options.fps : spec.render.fps;
  if (width_ <= 0 || height_ <= 0 || width_ > 16384 || height_ > 16384) {
    throw RenderError("bad frame size " + std::to_string(width_) + "x" + std::to_string(height_));
  }
  if (!(fps_ > 0.0) || !std::isfinite(fps_)) throw RenderError("frame rate must be positive");
  if (options.cameras.empty()) throw RenderError("no camera chosen");
  for (const std::string& name : options.cameras) {
    const auto ref = find_camera(spec, name);
    if (!ref) {
      std::string known;
      for (const std::string& n : camera_names(spec)) known += (known.empty() ? "" : ", ") + n;
      throw RenderError("unknown camera '" + name + "' (known: " + known + ")");
    }
    cameras_.push_back(*ref);
  }
  try {
    out_dir_ = options.out.valid() ? options.out : OutputDir::open(options.out_dir);
    std::vector<std::string> stems;
    for (const std::string& name : options.cameras) {
      auto out = std::make_unique<Output>();
      out->name = file_stem(name);
      if (std::find(stems.begin(), stems.end(), out->name) != stems.end())
        throw RenderError("camera '" + name + "' is chosen twice (or two cameras share the file " +
                          "name '" + out->name + "')");
      stems.push_back(out->name);
      if (options.format == FrameFormat::Png) {
        const OutputDir frames = out_dir_.subdir("frames");
        // Frames of an earlier, longer run must not sit beside this run's.
        frames.clear_subdir(out->name, ".png");
        frames.clear_subdir(out->name, ".png.tmp");
        out->dir = frames.subdir(out->name);
        outputs_.push_back(out->dir.path());
      } else {
        out->video = std::make_unique<VideoPipe>(options.ffmpeg, out_dir_, out->name + ".mp4",
                                                 width_, height_, fps_, out->name + ".ffmpeg.log");
        outputs_.push_back(out_dir_.display(out->name + ".mp4"));
      }
      out_.push_back(std::move(out));
    }
  } catch (const RenderError&) {
    throw;
  } catch (const std::exception& e) {
    throw RenderError(e.what());
  }
  renderer_ = std::make_unique<Renderer>(spec, options.render);
}

FrameRecorder::~FrameRecorder() = default;

void FrameRecorder::on_start(const WorldSpec& /*spec*/, const SimState& state) {
  renderer_->trails().clear();
  renderer_->trails().observe(state);
  frames_ = 0;
  emit(state, 1);
}

void FrameRecorder::on_step(const WorldSpec& /*spec*/, const SimState& state) {
  if (failed() || finished_) return;
  renderer_->trails().observe(state);
  // Frame k is due at the first step with t >= k / fps (tolerance: t = tick / rate rounding).
  int due = 0;
  while (state.t + 1e-9 >= static_cast<double>(frames_ + due) / fps_) ++due;
  if (due > 0) emit(state, due);
}

void FrameRecorder::emit(const SimState& state, int copies) {
  if (failed()) return;
  try {
    const double aspect = static_cast<double>(width_) / height_;
    for (std::size_t c = 0; c < cameras_.size(); ++c) {
      const Camera cam = make_camera(spec_, state, cameras_[c], aspect);
      renderer_->render(state, cam, width_, height_);
      const std::uint8_t* pixels = renderer_->color_data();
      if (options_.time_stamp || options_.tap) {
        // A copy to draw on and hand out (its buffer is reused from frame to frame).
        frame_image_.resize(width_, height_);
        std::memcpy(frame_image_.rgba.data(), pixels, frame_image_.rgba.size());
        if (options_.time_stamp) draw_time_stamp(frame_image_, state.t);
        if (options_.tap) options_.tap(static_cast<int>(c), state.t, frame_image_);
        pixels = frame_image_.rgba.data();
      }
      Output& out = *out_[c];
      for (int k = 0; k < copies; ++k) {
        if (out.video) {
          out.video->write_frame(pixels);
        } else {
          char name[32];
          std::snprintf(name, sizeof name, "%06lld.png", static_cast<long long>(frames_ + k));
          write_png(out.dir, name, width_, height_, pixels, 1);
        }
      }
    }
    frames_ += copies;
  } catch (const RenderError& e) {
    error_ = e.what();
  }
}

void FrameRecorder::on_finish(const WorldSpec& /*spec*/, const SimState& /*state*/,
                              bool /*complete*/) {
  if (finished_) return;
  finished_ = true;
  for (auto& out : out_) {
    if (!out->video) continue;
    try {
      out->video->close();
    } catch (const RenderError& e) {
      if (error_.empty()) error_ = e.what();
    }
  }
}

}  // namespace cmasim::render
