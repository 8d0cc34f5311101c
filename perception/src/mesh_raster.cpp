// Homogeneous rasterisation (Olano & Greer 1997): no clipping of the triangle itself. For the
// ray d = (a, b, 1) and a triangle v0 v1 v2 in C, the edge functions E_k(d) = (v_k x v_k+1) . d
// are affine in the pixel's (a, b); d passes through the triangle in front of the eye iff all
// three have the sign of det = v0 . (v1 x v2), and the Z-depth of the hit is det / (E0 + E1 + E2)
// (1/Z is affine in screen space: perspective-correct by construction, exact for the plane).
// The near plane only bounds the triangle's screen spans and rejects hits below near_m.
#include "mesh_raster.hpp"

#include "screen_rect.hpp"

namespace cmasim::perception::detail {
namespace {

void raster_triangle(const CastFrame& f, const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                     const Eigen::Vector3d& v2) {
  if (v0.z() < f.near_m && v1.z() < f.near_m && v2.z() < f.near_m) return;
  Eigen::Vector3d e0 = v0.cross(v1), e1 = v1.cross(v2), e2 = v2.cross(v0);
  const double det = v0.dot(e1);
  if (det == 0.0 || !std::isfinite(det)) return;  // its plane passes through the eye
  if (det < 0.0) {
    e0 = -e0;
    e1 = -e1;
    e2 = -e2;
  }
  const double abs_det = std::abs(det);
  const Eigen::Vector3d tri[3] = {v0, v1, v2};
  const PixelSpans rect = polygon_spans(f, tri, 3);
  const double near = f.near_m;
  const double a0 = e0.x(), a1 = e1.x(), a2 = e2.x();
  for (int j = rect.j0; j <= rect.j1; ++j) {
    const double b = f.ray_y[j];
    const double r0 = e0.y() * b + e0.z(), r1 = e1.y() * b + e1.z(), r2 = e2.y() * b + e2.z();
    float* z = f.z + static_cast<std::size_t>(j) * static_cast<std::size_t>(f.k.width);
    for (int i = rect.i0[j]; i <= rect.i1[j]; ++i) {
      const double a = f.ray_x[i];
      const double w0 = a0 * a + r0, w1 = a1 * a + r1, w2 = a2 * a + r2;
      const double sum = w0 + w1 + w2;
      const bool inside = w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0 && sum > 0.0;
      z[i] = merged(z[i], inside ? abs_det / sum : 0.0, near);
    }
  }
}

}  // namespace

void raster_mesh(const CastFrame& f, const MeshData& mesh, const Eigen::Isometry3d& T_CB,
                 Eigen::Vector3d* scratch_C) {
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t i = 0; i < nv; ++i) scratch_C[i] = T_CB * mesh.vertices[i];
  for (const auto& t : mesh.triangles) {
    if (t[0] >= nv || t[1] >= nv || t[2] >= nv) continue;
    raster_triangle(f, scratch_C[t[0]], scratch_C[t[1]], scratch_C[t[2]]);
  }
}

}  // namespace cmasim::perception::detail
