#include "render_still.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>

#include "cmasim/engine/simulation.hpp"
#include "cmasim/outdir/output_dir.hpp"
#include "cmasim/render/camera.hpp"
#include "cmasim/render/frame_recorder.hpp"
#include "cmasim/render/png_io.hpp"
#include "cmasim/render/renderer.hpp"
#include "commands.hpp"
#include "output_guard.hpp"

namespace cmasim::cli {

int render_still(const WorldSpec& spec, double at_s, const std::string& camera, int width,
                 int height, const std::string& out_png, bool force) {
  const auto ref = render::find_camera(spec, camera);
  if (!ref) {
    std::cerr << "cmasim: error: unknown camera '" << camera << "'; valid:";
    for (const std::string& n : render::camera_names(spec)) std::cerr << ' ' << n;
    std::cerr << '\n';
    return kExitBadInput;
  }
  const std::filesystem::path png(out_png);
  // A folder made for the still and left empty (the run diverged) goes again.
  const NewFolderGuard new_folder(png.parent_path().string());
  OutputDir dir;
  try {
    dir = OutputDir::open(png.parent_path().empty() ? "." : png.parent_path().string());
  } catch (const std::exception& e) {
    std::cerr << "cmasim: error: " << e.what() << '\n';
    return kExitBadInput;
  }
  const std::string name = png.filename().string();
  if (!is_safe_path_component(name) || name == "." || name == "..") {
    std::cerr << "cmasim: error: --out must name a file, got '" << out_png << "'\n";
    return kExitBadInput;
  }
  if (dir.exists(name) && !force) {
    std::cerr << "cmasim: error: " << already_holds_results(out_png) << '\n';
    return kExitBadInput;
  }
  try {
    // Step to T. Arriving at the goals does not end a still's run early: the picture is at T.
    Simulation sim(spec);
    // Bounded: at_s <= duration, whose step count the loader caps.
    const auto last_tick = static_cast<std::int64_t>(std::ceil(at_s * spec.physics.rate_hz)) + 1;
    while (sim.state().t < at_s - 0.5 / spec.physics.rate_hz && sim.state().tick < last_tick) {
      if (sim.step() == StepStatus::Diverged) {
        std::cerr << "cmasim: error: " << sim.failure() << '\n';
        return kExitFailure;
      }
    }
    // Drones drawn at least 5 px wide, as in frames: true size is a speck at room scale.
    render::Renderer renderer(spec, render::FrameRecorderOptions::visible_drones());
    const render::Camera cam =
        render::make_camera(spec, sim.state(), *ref, static_cast<double>(width) / height);
    renderer.render(sim.state(), cam, width, height);
    render::RgbaImage image;
    renderer.read_color(image);
    render::write_png(dir, name, image.width, image.height, image.rgba.data(), 1);
  } catch (const std::exception& e) {
    std::cerr << "cmasim: error: " << e.what() << '\n';
    return kExitFailure;
  }
  std::cout << out_png << ": " << spec.name << " at t = " << at_s << " s, camera " << camera << ", "
            << width << "x" << height << '\n';
  return kExitOk;
}

}  // namespace cmasim::cli
