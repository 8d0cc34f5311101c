#include "output_estimate.hpp"

#include <sys/statvfs.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "cmasim/perception/kinect.hpp"
#include "run_job.hpp"

namespace cmasim {
namespace {

// Typical sizes, measured on worlds/default.yaml and the shipped sensor worlds (docs/cli.md).
constexpr double kDroneRowBytes = 210;         // a trajectory.csv row (4 rotors: 217)
constexpr double kObstacleRowBytes = 140;      // an obstacles.csv row (146)
constexpr double kTumRowBytes = 90;            // a tum/*.txt line, drone or obstacle (89)
constexpr double kPerceptionFrameBytes = 300;  // perception.csv rows of one depth frame
constexpr double kDepthBytesPerPixel = 0.25;   // a 16-bit depth PNG (640x480: 87 kB)
constexpr double kFrameBytesPerPixel = 0.1;    // a rendered RGB PNG (640x480: 35 kB)
constexpr double kVideoBytesPerPixel = 0.01;   // one H.264 frame of the MP4
constexpr double kFixedBytes = 100e3;          // paths.png, flight.png, summary.json (80 kB)
constexpr double kSceneObstacleBytes = 200;    // scene.json per obstacle
// run.mcap's size over the CSV files' for the same rows (JSON messages; default world: none
// 3289503 / 1203819 bytes, zstd 471583).
double mcap_factor(McapCompressionKind kind) {
  switch (kind) {
    case McapCompressionKind::None:
      return 2.8;
    case McapCompressionKind::Lz4:
      return 1.0;
    case McapCompressionKind::Zstd:
      return 0.4;
  }
  return 2.8;
}

// Frames at `rate` over the run: one at t = 0, then one per 1 / rate.
double frames_at(double duration, double rate) {
  return rate > 0.0 ? std::floor(duration * rate) + 1.0 : 0.0;
}

std::string human_bytes(double b) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (b >= 1000.0 && u < 6) b /= 1000.0, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g %s", b, units[u]);
  return buf;
}

}  // namespace

double OutputEstimate::total() const {
  double t = 0.0;
  for (const OutputPart& p : parts) t += p.bytes;
  return t;
}

std::string OutputEstimate::describe() const {
  std::string s = "about " + human_bytes(total()) + " (";
  bool first = true;
  for (const OutputPart& p : parts) {
    if (p.bytes < 1.0) continue;
    s += (first ? "" : ", ") + p.what + " " + human_bytes(p.bytes);
    first = false;
  }
  return s + ")";
}

OutputEstimate estimate_outputs(const WorldSpec& spec, const RunJobOptions& job) {
  OutputEstimate e;
  const double rows = frames_at(spec.duration, spec.record.rate_hz);
  const double drones = static_cast<double>(spec.drones.size());
  const double obstacles = static_cast<double>(spec.obstacles.size());
  const double csv = rows * (drones * kDroneRowBytes + obstacles * kObstacleRowBytes);
  e.parts.push_back({"trajectory.csv + obstacles.csv", csv});
  e.parts.push_back({"scene.json, plots, summary", kFixedBytes + obstacles * kSceneObstacleBytes});
  if (job.tum || spec.record.tum)
    e.parts.push_back({"tum/", rows * (drones + obstacles) * kTumRowBytes});

  double depth_frames = 0.0;
  for (const SensorSpec& s : spec.sensors) depth_frames += frames_at(spec.duration, s.rate_hz);
  const double depth_png = static_cast<double>(perception::kinect_v1::kWidth) *
                           perception::kinect_v1::kHeight * kDepthBytesPerPixel;
  if (!spec.sensors.empty())
    e.parts.push_back({"perception.csv", depth_frames * kPerceptionFrameBytes});
  const double depth = job.depth ? depth_frames * depth_png : 0.0;
  if (job.depth) e.parts.push_back({"depth/", depth});

  double images = 0.0;  // the camera frames as PNG (frames/, and run.mcap's image channels)
  if (job.frames || job.video) {
    const double cameras = job.cameras.empty() ? 1.0 : static_cast<double>(job.cameras.size());
    const double w = job.width > 0 ? job.width : spec.render.width;
    const double h = job.height > 0 ? job.height : spec.render.height;
    const double n = cameras * frames_at(spec.duration, job.fps > 0.0 ? job.fps : spec.render.fps);
    images = n * w * h * kFrameBytesPerPixel;
    if (job.frames) e.parts.push_back({"frames/", images});
    if (job.video) e.parts.push_back({"videos", n * w * h * kVideoBytesPerPixel});
  }
  if (job.mcap || spec.record.mcap) {
    const McapCompressionKind kind = job.mcap_compression.value_or(spec.record.mcap_compression);
    e.parts.push_back({"run.mcap", csv * mcap_factor(kind) + depth + images});
  }
  return e;
}

double free_bytes_for(const std::string& out) {
  std::error_code ec;
  std::filesystem::path p = out.empty() ? std::filesystem::path(".") : std::filesystem::path(out);
  // The folder may not exist yet: its nearest existing parent is where it will be made.
  for (int depth = 0; depth < 4096 && !std::filesystem::exists(p, ec); ++depth) {
    if (!p.has_parent_path() || p.parent_path() == p) {
      p = ".";
      break;
    }
    p = p.parent_path();
  }
  struct statvfs v {};
  // No blocks at all: a pseudo file system (/proc) that tells nothing; opening the folder will.
  if (::statvfs(p.c_str(), &v) != 0 || v.f_blocks == 0) return -1.0;
  return static_cast<double>(v.f_bavail) * static_cast<double>(v.f_frsize);
}

std::string check_output_size(const WorldSpec& spec, const RunJobOptions& job) {
  const OutputEstimate e = estimate_outputs(spec, job);
  const double total = e.total();
  const std::string hint =
      " (docs/cli.md, \"Output size\"; shorten 'duration', lower 'record.rate', the sensors' or "
      "the frame rate, or leave out --depth, --frames, --mcap)";
  if (total > kMaxProjectedOutputBytes)
    return "this run would write " + e.describe() + ", more than the " +
           human_bytes(kMaxProjectedOutputBytes) + " one run may write" + hint;
  const double free = job.space_check ? free_bytes_for(job.out) : -1.0;
  if (free >= 0.0 && total > free)
    return "this run would write " + e.describe() + ", more than the " + human_bytes(free) +
           " free on the file system of '" + job.out + "'" + hint;
  return {};
}

}  // namespace cmasim
