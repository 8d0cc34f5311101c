#include "loader/mesh_loader.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>

#include "cmasim/spec/embedded_files.hpp"

namespace cmasim::loader {

std::string resolve_path(const std::string& base_dir, const std::string& relative) {
  if (relative.starts_with(kBuiltinPrefix)) return relative;  // names an embedded file
  std::filesystem::path p(relative);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  return p.lexically_normal().string();
}

std::string read_mesh(const std::string& path, double scale, MeshData& out) {
  const EmbeddedFile* builtin = find_builtin_file(path);
  std::error_code ec;
  if (!builtin && !std::filesystem::is_regular_file(path, ec))
    return "mesh file '" + path + "' not found";
  Assimp::Importer importer;
  // Points and lines are dropped; quads and polygons become triangles. The scale is applied
  // below rather than through aiProcess_GlobalScale, so it is exact for every format.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // The world is z up: keep a Collada file's own axes instead of turning Z_UP files Y-up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const unsigned flags = aiProcess_Triangulate | aiProcess_PreTransformVertices |
                         aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;
  // An embedded mesh is read from memory; its extension tells assimp the format.
  const std::string ext = std::filesystem::path(path).extension().string();
  const std::string hint = ext.empty() ? std::string() : ext.substr(1);
  const aiScene* scene = builtin
                             ? importer.ReadFileFromMemory(
                                   builtin->text.data(), builtin->text.size(), flags, hint.c_str())
                             : importer.ReadFile(path, flags);
  if (scene == nullptr) {
    return "cannot load mesh '" + path + "': " + importer.GetErrorString();
  }
  std::size_t n_vertices = 0, n_triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    n_vertices += mesh->mNumVertices;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 3) ++n_triangles;
  }
  if (n_triangles == 0) return "mesh '" + path + "' has no triangles";
  if (n_triangles > kMaxMeshTriangles) {
    return "mesh '" + path + "' has " + std::to_string(n_triangles) + " triangles, more than the " +
           std::to_string(kMaxMeshTriangles) + " allowed";
  }
  out.path = path;
  out.scale = scale;
  out.vertices.clear();
  out.triangles.clear();
  out.vertices.reserve(n_vertices);
  out.triangles.reserve(n_triangles);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const auto offset = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& a = mesh->mVertices[v];
      const Vec3 p = scale * Vec3(a.x, a.y, a.z);
      if (!p.allFinite()) return "mesh '" + path + "' has a non-finite vertex";
      out.vertices.push_back(p);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.push_back(
          {offset + face.mIndices[0], offset + face.mIndices[1], offset + face.mIndices[2]});
    }
  }
  out.aabb_min = out.vertices.front();
  out.aabb_max = out.vertices.front();
  for (const Vec3& p : out.vertices) {
    out.aabb_min = out.aabb_min.cwiseMin(p);
    out.aabb_max = out.aabb_max.cwiseMax(p);
  }
  return {};
}

int MeshCache::get(const std::string& resolved_path, double scale, std::string& error) {
  const auto key = std::make_pair(resolved_path, scale);
  if (auto it = index_.find(key); it != index_.end()) return it->second;
  if (auto it = failed_.find(key); it != failed_.end()) {
    error = it->second;
    return -1;
  }
  MeshData mesh;
  error = read_mesh(resolved_path, scale, mesh);
  if (!error.empty()) {
    failed_[key] = error;
    return -1;
  }
  meshes_->push_back(std::move(mesh));
  const int idx = static_cast<int>(meshes_->size()) - 1;
  index_[key] = idx;
  return idx;
}

}  // namespace cmasim::loader
