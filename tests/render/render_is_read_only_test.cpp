// Rendering observes a run; it never changes what is simulated.
#include <gtest/gtest.h>

#include <filesystem>

#include "cmasim/recording/run.hpp"
#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/render/paths_plot.hpp"
#include "cmasim/spec/world_loader.hpp"

namespace cmasim {
namespace {

TEST(Rendering, TrajectoryHashIsTheSameWithAndWithoutFrames) {
  Diagnostics diag;
  LoadOptions load;
  load.duration = 1.0;
  const auto spec =
      load_world_text(default_world_text(), kDefaultWorldName, CMASIM_SOURCE_DIR, load, diag);
  ASSERT_TRUE(spec);
  const auto dir = std::filesystem::path(::testing::TempDir());
  RunOptions plain;
  plain.out_dir = (dir / "cmasim_plain").string();
  std::filesystem::remove_all(plain.out_dir);
  const RunResult a = run_world(*spec, plain);

  RunOptions rendered;
  rendered.out_dir = (dir / "cmasim_rendered").string();
  std::filesystem::remove_all(rendered.out_dir);
  std::filesystem::create_directories(rendered.out_dir);
  render::FrameRecorderOptions fo;
  fo.out_dir = rendered.out_dir;
  fo.cameras = {"overview", "top"};
  fo.width = 160;
  fo.height = 120;
  render::FrameRecorder frames(*spec, fo);
  render::PathRecorder paths;
  rendered.observers = {&frames, &paths};
  const RunResult b = run_world(*spec, rendered);

  EXPECT_EQ(frames.frame_count(), 31);  // 1 s at 30 fps, t = 0 included
  EXPECT_FALSE(a.trajectory_sha256.empty());
  EXPECT_EQ(a.trajectory_sha256, b.trajectory_sha256);
}

}  // namespace
}  // namespace cmasim
