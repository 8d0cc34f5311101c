#include "run_job.hpp"

#include <filesystem>
#include <memory>

#include "cmasim/export/mcap_exporter.hpp"
#include "cmasim/export/scene_file.hpp"
#include "cmasim/export/tum_exporter.hpp"
#include "cmasim/recording/flight_series.hpp"
#include "cmasim/render/flight_plot.hpp"
#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/render/paths_plot.hpp"
#include "cmasim/render/png_io.hpp"

namespace cmasim {

bool holds_run_results(const std::string& dir) {
  for (const char* f : {"summary.json", "trajectory.csv", "trajectory.csv.partial"})
    if (std::filesystem::exists(std::filesystem::path(dir) / f)) return true;
  return false;
}

RunJobResult run_job(const WorldSpec& spec, const RunJobOptions& job) {
  const std::string& out = job.out;
  RunOptions options;
  options.out_dir = out;
  options.progress = job.progress;
  options.stop = job.stop;
  options.external_planner = job.external_planner;
  options.inspectors = job.inspectors;

  // Rendering observes the run; it never changes what is simulated.
  std::unique_ptr<render::FrameRecorder> frame_recorder;
  std::unique_ptr<exports::McapExporter> mcap;
  std::unique_ptr<exports::TumExporter> tum;
  render::PathRecorder paths;
  options.observers.push_back(&paths);
  FlightSeries flight;
  options.observers.push_back(&flight);
  try {
    std::filesystem::create_directories(out);
    // What the replay page (cmasim view) needs beside the CSV files: shapes, names, colours.
    exports::write_scene_file(out, spec);
    const std::vector<std::string> cameras =
        job.cameras.empty() ? std::vector<std::string>{"overview"} : job.cameras;
    if (job.mcap || spec.record.mcap) {
      exports::McapExportOptions mo;
      const McapCompressionKind kind = job.mcap_compression.value_or(spec.record.mcap_compression);
      mo.compression = kind == McapCompressionKind::None  ? exports::McapCompression::None
                       : kind == McapCompressionKind::Lz4 ? exports::McapCompression::Lz4
                                                          : exports::McapCompression::Zstd;
      if (job.frames || job.video) mo.cameras = cameras;
      mcap = std::make_unique<exports::McapExporter>(spec, out, mo);
      options.sinks.push_back(mcap.get());
    }
    if (job.tum || spec.record.tum) {
      tum = std::make_unique<exports::TumExporter>(spec, out);
      options.sinks.push_back(tum.get());
    }
    if (job.frames || job.video) {
      render::FrameRecorderOptions fo;
      fo.out_dir = out;
      fo.format = job.video ? render::FrameFormat::Video : render::FrameFormat::Png;
      fo.cameras = cameras;
      fo.time_stamp = job.time_stamp;
      if (mcap) {
        exports::McapExporter* m = mcap.get();
        fo.tap = [m](int c, double t, const render::RgbaImage& frame) {
          m->add_image(c, t, render::encode_png(frame.width, frame.height, frame.rgba.data(), 1));
        };
      }
      frame_recorder = std::make_unique<render::FrameRecorder>(spec, fo);
      options.observers.push_back(frame_recorder.get());
    }
    const render::FrameRecorder* fr = frame_recorder.get();
    options.summary_numbers.push_back(
        {"frames", [fr] { return fr ? static_cast<double>(fr->frame_count()) : 0.0; }});
    const double fps = spec.render.fps;
    options.summary_numbers.push_back({"render_fps", [fps] { return fps; }});
  } catch (const std::exception& e) {
    throw RunSetupError(e.what());
  }

  RunJobResult result;
  result.run = run_world(spec, options);
  render::write_paths_plot(out + "/paths.png", spec, paths);
  render::write_flight_plot(out + "/flight.png", spec, flight.trace());
  if (frame_recorder && frame_recorder->failed()) result.render_error = frame_recorder->error();
  return result;
}

}  // namespace cmasim
