#pragma once
// Triangle meshes through assimp, loaded once per distinct (resolved path, scale).
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

// Reads a mesh file into `out` (vertices multiplied by `scale`). Returns an empty string on
// success, or what went wrong.
std::string read_mesh(const std::string& path, double scale, MeshData& out);

class MeshCache {
 public:
  explicit MeshCache(std::vector<MeshData>& meshes) : meshes_(&meshes) {}
  // Index into the mesh list, loading the file on first use; -1 with `error` set on failure.
  int get(const std::string& resolved_path, double scale, std::string& error);
  const std::vector<MeshData>& meshes() const { return *meshes_; }

 private:
  std::vector<MeshData>* meshes_;
  std::map<std::pair<std::string, double>, int> index_;
  std::map<std::pair<std::string, double>, std::string> failed_;
};

// `relative` joined to `base_dir` unless it is absolute, lexically normalised. A
// "<builtin>/..." path (an embedded file) is returned as it is.
std::string resolve_path(const std::string& base_dir, const std::string& relative);

}  // namespace cmasim::loader
