// The depth frames through the OSMesa renderer (render::Renderer::read_depth): one GL context
// per DepthRenderer.
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cmasim/perception/depth_renderer.hpp"
#include "cmasim/render/renderer.hpp"

namespace cmasim::perception {
namespace {

class GlDepthRenderer final : public DepthRenderer {
 public:
  GlDepthRenderer(const WorldSpec& spec, const Intrinsics& k) : k_(k), renderer_(spec, options()) {
    // The renderer's pinhole has its principal point at the image centre and square pixels.
    if (std::abs(k.cx - 0.5 * k.width) > 1e-9 || std::abs(k.cy - 0.5 * k.height) > 1e-9 ||
        std::abs(k.fx - k.fy) > 1e-9)
      throw std::invalid_argument("GlDepthRenderer: intrinsics the renderer cannot draw");
  }

  void render(const SimState& state, const Eigen::Isometry3d& T_WC, std::span<float> z_m) override {
    const Intrinsics& k = k_;
    if (z_m.size() != static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height))
      throw std::invalid_argument("GlDepthRenderer: output of the wrong size");
    render::Camera cam;
    cam.projection = render::Projection::Perspective;
    cam.eye_W = T_WC.translation();
    cam.target_W = cam.eye_W + T_WC.linear().col(2);
    cam.up_W = -T_WC.linear().col(1);
    cam.fov_y_deg = 2.0 * std::atan(0.5 * k.height / k.fy) * 180.0 / std::numbers::pi;
    cam.near_m = 0.5;
    cam.far_m = 4.5;
    renderer_.render(state, cam, k.width, k.height);
    renderer_.read_depth(depth_);
    std::copy(depth_.z_m.begin(), depth_.z_m.end(), z_m.begin());
  }

 private:
  static render::RenderOptions options() {
    render::RenderOptions o;
    o.arena = true;
    o.drones = true;
    o.trails = false;
    o.goals = false;
    o.min_drone_px = 0.0;  // true size
    return o;
  }
  Intrinsics k_;
  render::Renderer renderer_;
  render::DepthImage depth_;
};

}  // namespace

std::unique_ptr<DepthRenderer> make_depth_renderer(const WorldSpec& spec, const Intrinsics& k) {
  return std::make_unique<GlDepthRenderer>(spec, k);
}

}  // namespace cmasim::perception
