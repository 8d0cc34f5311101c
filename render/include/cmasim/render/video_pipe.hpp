#pragma once
// Raw RGBA frames piped into an ffmpeg process that encodes an H.264/MP4 (yuv420p) file.
// ffmpeg is spawned with posix_spawnp and an argv (no shell); its stderr goes to a log file.
// A broken pipe (ffmpeg died) becomes a RenderError, never a SIGPIPE.
#include <sys/types.h>
#include <cstdint>
#include <string>

#include "cmasim/outdir/output_dir.hpp"

namespace cmasim::render {

class VideoPipe {
 public:
  // Starts `ffmpeg` (looked up on PATH) writing `name` in `dir`. Width and height must be even.
  // Throws RenderError, e.g. when ffmpeg is not on PATH. ffmpeg never opens a path of its own:
  // cmasim creates `name.partial` and `log_name` (exclusively, no link followed) and hands
  // them over as file descriptors; close() renames the video to `name` once ffmpeg succeeded.
  VideoPipe(const std::string& ffmpeg, const OutputDir& dir, const std::string& name, int width,
            int height, double fps, const std::string& log_name);
  ~VideoPipe();  // closes and reaps the process if close() was not called
  VideoPipe(const VideoPipe&) = delete;
  VideoPipe& operator=(const VideoPipe&) = delete;

  // One frame, width * height * 4 bytes, rows top-down. Throws RenderError.
  void write_frame(const std::uint8_t* rgba);
  // Ends the stream and waits for ffmpeg. Throws RenderError if ffmpeg failed.
  void close();

 private:
  OutputDir dir_;
  std::string name_;
  std::string log_name_;
  std::string out_path_;  // for messages
  std::string log_path_;
  int width_;
  int height_;
  int fd_ = -1;
  pid_t pid_ = -1;
};

// True if `program` is found on PATH (or is a path to an executable file).
bool find_on_path(const std::string& program);

}  // namespace cmasim::render
