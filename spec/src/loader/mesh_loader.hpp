#pragma once
// Triangle meshes, loaded once per distinct (resolved path, scale): PLY by cmasim's own reader
// (loader/ply_reader.hpp), the shipped OBJ files by loader/plain_obj.hpp, the rest through assimp.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

// Mesh files larger than this are refused from their size (a 2M-triangle binary STL is 100 MB).
inline constexpr std::uint64_t kMaxMeshFileBytes = 128ull << 20;
inline constexpr std::size_t kMaxMeshVertices = 3 * kMaxMeshTriangles;

// Checks a mesh file's declared sizes before assimp sees it: binary STL's triangle count against
// the limit and the file size, ASCII STL's facets, OBJ's vertex and face lines, PLY's element
// counts (and, binary, against the bytes there are), Collada's array counts. `head` is the
// file's start, `text` all of it. Only OBJ, STL, PLY and DAE are accepted: formats that pull in
// other files (glTF buffers) are not. Returns an empty string or the reason.
std::string check_mesh_file(const std::string& path, std::uint64_t size, std::string_view head,
                            std::string_view text);

// Reads a mesh file into `out` (vertices multiplied by `scale`). Returns an empty string on
// success, or what went wrong.
std::string read_mesh(const std::string& path, double scale, MeshData& out);
// The same from the file's bytes (`path` names it in messages; its extension is the format).
// The fuzz target calls this.
std::string read_mesh_text(const std::string& path, std::string_view text, double scale,
                           MeshData& out);

class MeshCache {
 public:
  explicit MeshCache(std::vector<MeshData>& meshes) : meshes_(&meshes) {}
  // Index into the mesh list, loading the file on first use; -1 with `error` set on failure.
  int get(const std::string& resolved_path, double scale, std::string& error);
  // Index of a mesh loaded elsewhere (mesh.path at mesh.scale), added on first use.
  int add(const MeshData& mesh);
  const std::vector<MeshData>& meshes() const { return *meshes_; }

 private:
  std::vector<MeshData>* meshes_;
  std::map<std::pair<std::string, double>, int> index_;
  std::map<std::pair<std::string, double>, std::string> failed_;
  std::map<std::string, MeshData> unscaled_;  // each file read once, whatever its scales
  std::map<std::string, std::string> unreadable_;
};

// `relative` joined to `base_dir` unless it is absolute, lexically normalised. A
// "<builtin>/..." path (an embedded file) is returned as it is.
std::string resolve_path(const std::string& base_dir, const std::string& relative);

}  // namespace cmasim::loader
