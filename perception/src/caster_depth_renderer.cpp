// The depth frames through the CPU ray caster (cmasim/perception/depth_caster.hpp): exact
// analytic shapes, no OpenGL, allocation-free after construction, one caster per DepthRenderer.
#include "cmasim/perception/depth_caster.hpp"
#include "cmasim/perception/depth_renderer.hpp"

namespace cmasim::perception {
namespace {

class CasterDepthRenderer final : public DepthRenderer {
 public:
  CasterDepthRenderer(const WorldSpec& spec, const Intrinsics& k) : caster_(spec, k) {}

  void render(const SimState& state, const Eigen::Isometry3d& T_WC, std::span<float> z_m) override {
    caster_.cast(state, T_WC, z_m);
  }

 private:
  DepthCaster caster_;
};

}  // namespace

std::unique_ptr<DepthRenderer> make_depth_renderer(const WorldSpec& spec, const Intrinsics& k) {
  return std::make_unique<CasterDepthRenderer>(spec, k);
}

}  // namespace cmasim::perception
