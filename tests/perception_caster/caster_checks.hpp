#pragma once
// Shared by the caster tests: one-shot casts and whole-image comparison against a reference.
#include <functional>
#include <string>
#include <vector>

#include "cmasim/perception/depth_caster.hpp"
#include "reference.hpp"

namespace cmasim::perception::test {

std::vector<float> cast_once(const WorldSpec& spec, const SimState& state,
                             const Eigen::Isometry3d& T_WC, const Intrinsics& k,
                             const DepthCasterOptions& options = {});

// Every pixel against ref(d_C), the reference hit of the ray through its centre. A pixel agrees
// when both read 0, or both are hits within rel_tol * Z (float rounding is 6e-8). A pixel that
// disagrees is excused only if the reference ray passes within excuse_m of an edge or outline.
struct ImageCheck {
  int hits = 0;            // pixels where the reference hits something
  int excused = 0;         // disagreeing pixels within excuse_m of an edge
  int wrong = 0;           // disagreeing pixels that are not
  double worst_rel = 0.0;  // largest |dZ| / Z over the agreeing hits
  std::string first_wrong;
};
ImageCheck check_image(const std::vector<float>& z, const Intrinsics& k,
                       const std::function<RefHit(const Eigen::Vector3d&)>& ref,
                       double rel_tol = 5e-7, double excuse_m = 1e-6);

}  // namespace cmasim::perception::test
