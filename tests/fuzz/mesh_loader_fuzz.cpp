// libFuzzer target for the mesh loader: the header checks (loader/mesh_loader.hpp) and assimp
// behind them. Any bytes must either load into a finite, indexed mesh or fail with a message;
// never crash, hang, leak or allocate beyond -rss_limit_mb (a header claiming 1e9 vertices
// must be refused, not reserved). The first byte picks the format, so one corpus covers OBJ,
// STL (ASCII and binary), PLY and Collada. Run it through tools/fuzz.sh; docs/fuzzing.md.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "loader/mesh_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kNames[] = {"fuzz.obj", "fuzz.stl", "fuzz.ply", "fuzz.dae"};
  const std::string name = kNames[data[0] % 4];
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  cmasim::MeshData mesh;
  const std::string error = cmasim::loader::read_mesh_text(name, text, 1.0, mesh);
  if (!error.empty()) return 0;
  if (mesh.triangles.empty() || mesh.vertices.empty()) {
    std::fprintf(stderr, "mesh_loader_fuzz: loaded without triangles\n");
    std::abort();
  }
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t)
      if (i >= mesh.vertices.size()) {
        std::fprintf(stderr, "mesh_loader_fuzz: index %u out of %zu vertices\n", i,
                     mesh.vertices.size());
        std::abort();
      }
  for (const cmasim::Vec3& p : mesh.vertices)
    if (!p.allFinite()) {
      std::fprintf(stderr, "mesh_loader_fuzz: non-finite vertex\n");
      std::abort();
    }
  return 0;
}
