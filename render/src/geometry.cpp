// Built-in shapes and MeshData conversion for the renderer.
#include "geometry.hpp"

#include <cmath>
#include <numbers>

namespace cmasim::render {
namespace {

void push(GpuMesh& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  m.vertices.insert(m.vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
}
std::uint32_t count(const GpuMesh& m) {
  return static_cast<std::uint32_t>(m.vertices.size() / 6);
}

}  // namespace

GpuMesh unit_sphere(int slices, int stacks) {
  GpuMesh m;
  for (int i = 0; i <= stacks; ++i) {
    const double th = std::numbers::pi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double ph = 2.0 * std::numbers::pi * j / slices;
      const Eigen::Vector3f p(static_cast<float>(std::sin(th) * std::cos(ph)),
                              static_cast<float>(std::sin(th) * std::sin(ph)),
                              static_cast<float>(std::cos(th)));
      push(m, p, p);
    }
  }
  const std::uint32_t row = static_cast<std::uint32_t>(slices + 1);
  for (int i = 0; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = i * row + j, b = a + row;
      if (i != 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
      if (i != stacks - 1) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
    }
  }
  return m;
}

GpuMesh unit_cube() {
  GpuMesh m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const std::uint32_t base = count(m);
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p = 0.5f * n;
        p[u] = (k == 1 || k == 2) ? 0.5f : -0.5f;
        p[v] = (k >= 2) ? 0.5f : -0.5f;
        push(m, p, n);
      }
      // Counter-clockwise seen from outside.
      if (sign > 0) {
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
      } else {
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
      }
    }
  }
  return m;
}

GpuMesh unit_cylinder(int slices) {
  GpuMesh m;
  for (int j = 0; j <= slices; ++j) {
    const double ph = 2.0 * std::numbers::pi * j / slices;
    const float c = static_cast<float>(std::cos(ph)), s = static_cast<float>(std::sin(ph));
    push(m, {c, s, -0.5f}, {c, s, 0.0f});
    push(m, {c, s, 0.5f}, {c, s, 0.0f});
  }
  for (int j = 0; j < slices; ++j) {
    const std::uint32_t a = 2 * j;
    m.indices.insert(m.indices.end(), {a, a + 2, a + 3, a, a + 3, a + 1});
  }
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap ? 0.5f : -0.5f;
    const Eigen::Vector3f n(0.0f, 0.0f, cap ? 1.0f : -1.0f);
    const std::uint32_t centre = count(m);
    push(m, {0.0f, 0.0f, z}, n);
    for (int j = 0; j <= slices; ++j) {
      const double ph = 2.0 * std::numbers::pi * j / slices;
      push(m, {static_cast<float>(std::cos(ph)), static_cast<float>(std::sin(ph)), z}, n);
    }
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = centre + 1 + j;
      if (cap) {
        m.indices.insert(m.indices.end(), {centre, a, a + 1});
      } else {
        m.indices.insert(m.indices.end(), {centre, a + 1, a});
      }
    }
  }
  return m;
}

GpuMesh from_mesh_data(const MeshData& mesh) {
  GpuMesh m;
  const std::size_t nv = mesh.vertices.size();
  auto valid = [nv](const std::array<std::uint32_t, 3>& t) {
    return t[0] < nv && t[1] < nv && t[2] < nv;
  };
  auto face_normal = [&mesh](const std::array<std::uint32_t, 3>& t) {
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                       .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    return n;  // length = twice the area: area-weighted when summed
  };
  if (mesh.triangles.size() <= kFlatShadingLimit) {
    m.vertices.reserve(mesh.triangles.size() * 18);
    m.indices.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles) {
      if (!valid(t)) continue;
      const Vec3 n = face_normal(t);
      const Eigen::Vector3f nf = (n.norm() > 0 ? n.normalized() : Vec3::UnitZ()).cast<float>();
      for (int k = 0; k < 3; ++k) {
        m.indices.push_back(count(m));
        push(m, mesh.vertices[t[k]].cast<float>(), nf);
      }
    }
    return m;
  }
  std::vector<Vec3> normals(nv, Vec3::Zero());
  for (const auto& t : mesh.triangles) {
    if (!valid(t)) continue;
    const Vec3 n = face_normal(t);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  m.vertices.reserve(nv * 6);
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3 n = normals[i].norm() > 0 ? normals[i].normalized() : Vec3::UnitZ();
    push(m, mesh.vertices[i].cast<float>(), n.cast<float>());
  }
  for (const auto& t : mesh.triangles) {
    if (valid(t)) m.indices.insert(m.indices.end(), {t[0], t[1], t[2]});
  }
  return m;
}

}  // namespace cmasim::render
