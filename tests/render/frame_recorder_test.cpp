#include <gtest/gtest.h>

#include <filesystem>

#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/render_error.hpp"
#include "cmasim/render/video_pipe.hpp"
#include "test_scenes.hpp"

namespace cmasim::render {
namespace {

namespace fs = std::filesystem;

// Steps a fake simulation at `rate_hz` for `duration_s`, moving the drones along +x.
void run(SimObserver& obs, const WorldSpec& w, double rate_hz, double duration_s) {
  SimState s = test::initial_state(w);
  obs.on_start(w, s);
  const auto ticks = static_cast<std::int64_t>(duration_s * rate_hz + 0.5);
  for (std::int64_t k = 1; k <= ticks; ++k) {
    s.tick = k;
    s.t = k / rate_hz;
    for (std::size_t d = 0; d < s.drones.size(); ++d) {
      s.drones[d].p_WB = w.drones[d].start_W + Vec3(0.5 * s.t, 0, 0);
    }
    obs.on_step(w, s);
  }
  obs.on_finish(w, s, true);
}

std::string fresh_dir(const std::string& name) {
  const std::string dir = testing::TempDir() + "/" + name;
  fs::remove_all(dir);
  return dir;
}

TEST(FrameRecorder, PngFramesAtTheFrameRateOfSimulatedTime) {
  const WorldSpec w = test::small_world();
  FrameRecorderOptions o;
  o.out_dir = fresh_dir("frames_png");
  o.cameras = {"top", "follow:beta"};
  o.width = 64;
  o.height = 48;
  o.fps = 30.0;
  FrameRecorder rec(w, o);
  run(rec, w, 240.0, 1.0);
  ASSERT_FALSE(rec.failed()) << rec.error();
  // Frames k = 0..30 (t = k / 30 <= 1 s).
  EXPECT_EQ(rec.frame_count(), 31);
  for (const char* cam : {"top", "follow_beta"}) {
    const fs::path dir = fs::path(o.out_dir) / "frames" / cam;
    EXPECT_TRUE(fs::exists(dir / "000000.png")) << cam;
    EXPECT_TRUE(fs::exists(dir / "000030.png")) << cam;
    EXPECT_FALSE(fs::exists(dir / "000031.png")) << cam;
    const RgbaImage img = read_png((dir / "000030.png").string());
    EXPECT_EQ(img.width, 64);
    EXPECT_EQ(img.height, 48);
  }
}

TEST(FrameRecorder, FramesFasterThanStepsRepeatTheStep) {
  const WorldSpec w = test::small_world();
  FrameRecorderOptions o;
  o.out_dir = fresh_dir("frames_fast");
  o.cameras = {"top"};
  o.width = 32;
  o.height = 24;
  o.fps = 50.0;
  FrameRecorder rec(w, o);
  run(rec, w, 20.0, 1.0);  // 20 steps in 1 s, 51 frames due
  EXPECT_EQ(rec.frame_count(), 51);
}

TEST(FrameRecorder, SetupErrorsThrow) {
  const WorldSpec w = test::small_world();
  FrameRecorderOptions o;
  o.out_dir = fresh_dir("frames_bad");
  o.width = 64;
  o.height = 48;
  o.cameras = {"no-such-camera"};
  EXPECT_THROW(FrameRecorder(w, o), RenderError);
  o.cameras = {"top"};
  o.format = FrameFormat::Video;
  o.ffmpeg = "cmasim-no-such-ffmpeg";
  try {
    FrameRecorder rec(w, o);
    ADD_FAILURE() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("not found on PATH"), std::string::npos) << e.what();
  }
  o.ffmpeg = "ffmpeg";
  o.width = 63;  // yuv420p needs even sizes
  EXPECT_THROW(FrameRecorder(w, o), RenderError);
}

TEST(FrameRecorder, DeadEncoderIsAnErrorNotASignal) {
  // `true` exits at once without reading: writes hit EPIPE, which must not kill the test.
  if (!find_on_path("true")) GTEST_SKIP() << "no `true` on PATH";
  const WorldSpec w = test::small_world();
  FrameRecorderOptions o;
  o.out_dir = fresh_dir("frames_epipe");
  o.cameras = {"top"};
  o.format = FrameFormat::Video;
  o.ffmpeg = "true";
  o.width = 128;
  o.height = 96;
  o.fps = 30.0;
  FrameRecorder rec(w, o);
  run(rec, w, 60.0, 2.0);  // 61 frames of 48 kB: far more than a pipe buffer
  EXPECT_TRUE(rec.failed());
  EXPECT_NE(rec.error().find("ffmpeg stopped reading"), std::string::npos) << rec.error();
}

TEST(FrameRecorder, VideoThroughFfmpeg) {
  if (!find_on_path("ffmpeg")) GTEST_SKIP() << "ffmpeg not installed";
  const WorldSpec w = test::small_world();
  FrameRecorderOptions o;
  o.out_dir = fresh_dir("frames_video");
  o.cameras = {"overview"};
  o.format = FrameFormat::Video;
  o.width = 64;
  o.height = 48;
  o.fps = 10.0;
  FrameRecorder rec(w, o);
  run(rec, w, 100.0, 1.0);
  ASSERT_FALSE(rec.failed()) << rec.error();
  EXPECT_EQ(rec.frame_count(), 11);
  const fs::path mp4 = fs::path(o.out_dir) / "overview.mp4";
  ASSERT_TRUE(fs::exists(mp4));
  EXPECT_GT(fs::file_size(mp4), 500u);
}

}  // namespace
}  // namespace cmasim::render
