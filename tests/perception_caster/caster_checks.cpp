#include "caster_checks.hpp"

#include <cmath>
#include <sstream>

namespace cmasim::perception::test {

std::vector<float> cast_once(const WorldSpec& spec, const SimState& state,
                             const Eigen::Isometry3d& T_WC, const Intrinsics& k,
                             const DepthCasterOptions& options) {
  DepthCaster caster(spec, k, options);
  std::vector<float> z(caster.pixel_count());
  caster.cast(state, T_WC, z);
  return z;
}

ImageCheck check_image(const std::vector<float>& z, const Intrinsics& k,
                       const std::function<RefHit(const Eigen::Vector3d&)>& ref, double rel_tol,
                       double excuse_m) {
  ImageCheck c;
  for (int j = 0; j < k.height; ++j) {
    for (int i = 0; i < k.width; ++i) {
      const PixelPoint p = pixel_centre(i, j);
      const RefHit h = ref(ray_C(k, p.u, p.v));
      const double got = z[static_cast<std::size_t>(j) * k.width + i];
      if (h.z > 0.0) ++c.hits;
      bool ok = false;
      if (h.z == 0.0) {
        ok = got == 0.0;
      } else if (got > 0.0) {
        const double rel = std::abs(got - h.z) / h.z;
        ok = rel <= rel_tol;
        if (ok) c.worst_rel = std::max(c.worst_rel, rel);
      }
      if (ok) continue;
      if (h.margin < excuse_m) {
        ++c.excused;
        continue;
      }
      if (c.wrong++ == 0) {
        std::ostringstream s;
        s << "pixel (" << i << ", " << j << "): cast " << got << " m, reference " << h.z
          << " m (margin " << h.margin << " m)";
        c.first_wrong = s.str();
      }
    }
  }
  return c;
}

}  // namespace cmasim::perception::test
