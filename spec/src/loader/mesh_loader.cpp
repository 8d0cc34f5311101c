#include "loader/mesh_loader.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "loader/plain_obj.hpp"
#include "loader/ply_reader.hpp"
#include "loader/yaml_parse.hpp"

#include "cmasim/spec/embedded_files.hpp"

namespace cmasim::loader {

std::string resolve_path(const std::string& base_dir, const std::string& relative) {
  if (relative.starts_with(kBuiltinPrefix)) return relative;  // names an embedded file
  std::filesystem::path p(relative);
  if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
  return p.lexically_normal().string();
}

namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Counts `word` at the start of a line (after blanks), as OBJ's "v " and "f " lines.
struct LineCounts {
  std::size_t v = 0, f = 0, polygon_triangles = 0;
};

LineCounts count_obj(std::string_view t) {
  LineCounts c;
  std::size_t i = 0;
  while (i < t.size()) {
    while (i < t.size() && (t[i] == ' ' || t[i] == '\t')) ++i;
    const std::size_t start = i;
    std::size_t end = t.find('\n', i);
    if (end == std::string_view::npos) end = t.size();
    if (end - start >= 2 && t[start] == 'v' && (t[start + 1] == ' ' || t[start + 1] == '\t')) {
      ++c.v;
    } else if (end - start >= 2 && t[start] == 'f' &&
               (t[start + 1] == ' ' || t[start + 1] == '\t')) {
      ++c.f;
      std::size_t corners = 0;
      bool in_token = false;
      for (std::size_t k = start + 1; k < end; ++k) {
        const bool blank = t[k] == ' ' || t[k] == '\t' || t[k] == '\r';
        if (!blank && !in_token) ++corners;
        in_token = !blank;
      }
      if (corners >= 3) c.polygon_triangles += corners - 2;
    }
    i = end + 1;
  }
  return c;
}

std::size_t count_word(std::string_view t, std::string_view word) {
  std::size_t n = 0;
  for (std::size_t at = t.find(word); at != std::string_view::npos; at = t.find(word, at + 1)) ++n;
  return n;
}

}  // namespace

std::string check_mesh_file(const std::string& path, std::uint64_t size, std::string_view head,
                            std::string_view text) {
  const std::string ext = lower_extension(path);
  const std::string name = "mesh '" + path + "'";
  const auto too_many = [&](const char* what, std::uint64_t n, std::uint64_t limit) {
    return name + " declares " + std::to_string(n) + " " + what + ", more than the " +
           std::to_string(limit) + " allowed";
  };
  if (ext == ".stl") {
    const bool ascii =
        head.size() >= 5 && head.substr(0, 5) == "solid" &&
        count_word(text.substr(0, std::min<std::size_t>(text.size(), 4096)), "facet") > 0;
    if (!ascii) {
      if (size < 84) return name + " is a binary STL shorter than its 84-byte header";
      std::uint32_t n = 0;
      std::memcpy(&n, head.data() + 80, 4);  // little-endian, as STL is
      if (n > kMaxMeshTriangles) return too_many("triangles", n, kMaxMeshTriangles);
      if (size < 84 + 50ull * n)
        return name + " declares " + std::to_string(n) + " triangles but holds only " +
               std::to_string((size - 84) / 50);
      return {};
    }
    const std::size_t facets = count_word(text, "facet normal");
    if (facets > kMaxMeshTriangles) return too_many("triangles", facets, kMaxMeshTriangles);
    return {};
  }
  if (ext == ".obj") {
    const LineCounts c = count_obj(text);
    if (c.v > kMaxMeshVertices) return too_many("vertices", c.v, kMaxMeshVertices);
    if (c.polygon_triangles > kMaxMeshTriangles)
      return too_many("triangles", c.polygon_triangles, kMaxMeshTriangles);
    return {};
  }
  if (ext == ".ply") {
    // A vertex count above the limit is named as such (the strict header check refuses it too).
    if (const std::size_t at = text.substr(0, 65536).find("element vertex ");
        at != std::string_view::npos) {
      std::uint64_t n = 0;
      const std::string_view rest = text.substr(at + 15, 24);
      std::from_chars(rest.data(), rest.data() + rest.size(), n);
      if (n > kMaxMeshVertices) return too_many("vertices", n, kMaxMeshVertices);
    }
    PlyHeader h;
    if (std::string e = parse_ply_header(text, kMaxMeshVertices, h); !e.empty())
      return name + " has no valid PLY header: " + e;
    for (const PlyElement& e : h.elements)
      if (e.name == "face" && e.count > kMaxMeshTriangles)
        return too_many("faces", e.count, kMaxMeshTriangles);
    // A binary body holds at least every element's fixed-size properties (each list at least its
    // length): a header that claims more than the file holds is a lie.
    if (h.format != PlyHeader::Format::kAscii && size - h.body_offset < h.min_binary_body)
      return name + " declares more elements than its " + std::to_string(size) + " bytes can hold";
    return {};
  }
  if (ext == ".dae") {
    // Collada: every array states its count; their sum bounds what assimp allocates.
    std::uint64_t total = 0;
    for (std::size_t at = text.find("count=\""); at != std::string_view::npos;
         at = text.find("count=\"", at + 7)) {
      std::uint64_t n = 0;
      const char* b = text.data() + at + 7;
      const auto [p, ec] = std::from_chars(b, text.data() + text.size(), n);
      if (ec != std::errc() || n > 9 * kMaxMeshTriangles)
        return too_many("values", n, 9 * kMaxMeshTriangles);
      total += n;
      if (total > 30 * kMaxMeshTriangles) return too_many("values", total, 30 * kMaxMeshTriangles);
    }
    return {};
  }
  return name + ": unsupported mesh format '" + ext +
         "'; use OBJ, STL (ASCII or binary), PLY or Collada (.dae)";
}

namespace {

// Names, scales and bounds a mesh read unscaled. Refuses one without triangles or with a vertex
// that is not finite once scaled.
std::string finish_mesh(const std::string& path, double scale, MeshData& out) {
  if (out.triangles.empty() || out.vertices.empty()) return "mesh '" + path + "' has no triangles";
  out.path = path;
  out.scale = scale;
  for (Vec3& p : out.vertices) {
    p = scale * p;
    if (!p.allFinite()) return "mesh '" + path + "' has a non-finite vertex";
  }
  out.aabb_min = out.aabb_max = out.vertices.front();
  for (const Vec3& p : out.vertices) {
    out.aabb_min = out.aabb_min.cwiseMin(p);
    out.aabb_max = out.aabb_max.cwiseMax(p);
  }
  return {};
}

}  // namespace

std::string read_mesh(const std::string& path, double scale, MeshData& out) {
  // An embedded (shipped) mesh is read from the binary, through the same checks.
  // The plain OBJ files shipped are read without assimp (loader/plain_obj.hpp says why), to
  // the same result.
  if (const EmbeddedFile* builtin = find_builtin_file(path)) {
    if (lower_extension(path) == ".obj" && read_plain_obj(builtin->text, out))
      return finish_mesh(path, scale, out);
    return read_mesh_text(path, builtin->text, scale, out);
  }
  // Bounded before assimp allocates anything: the file's size, then its format's own counts.
  std::string error;
  std::uint64_t size = 0;
  if (!stat_regular_file(path, kMaxMeshFileBytes, size, error)) return "mesh file " + error;
  // A binary STL is judged by its 84-byte header and its size alone, before the rest is read
  // (a 2.1M-triangle file is refused without reading its 105 MB).
  if (lower_extension(path) == ".stl") {
    char head[84] = {};
    std::ifstream in(path, std::ios::binary);
    in.read(head, sizeof head);
    const std::string_view h(head, static_cast<std::size_t>(in.gcount()));
    if (h.substr(0, 5) != "solid")
      if (std::string e = check_mesh_file(path, size, h, h); !e.empty()) return e;
  }
  std::string text;
  if (!read_whole_file(path, kMaxMeshFileBytes, text, error)) return "mesh file " + error;
  return read_mesh_text(path, text, scale, out);
}

std::string read_mesh_text(const std::string& path, std::string_view text, double scale,
                           MeshData& out) {
  if (std::string e = check_mesh_file(path, text.size(), text, text); !e.empty()) return e;
  if (lower_extension(path) == ".ply") {
    if (std::string e = read_ply(text, out); !e.empty()) return "mesh '" + path + "' " + e;
    return finish_mesh(path, scale, out);
  }
  Assimp::Importer importer;
  // Points and lines are dropped; quads and polygons become triangles. The scale is applied
  // below rather than through aiProcess_GlobalScale, so it is exact for every format.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // The world is z up: keep a Collada file's own axes instead of turning Z_UP files Y-up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // From memory, so the file is read once and is the one checked; the extension names the format.
  // In two steps: the import, checked by ValidateDataStructure (a face with no index, an index
  // past the vertices), then the processing. In between, every mesh's primitive types are set
  // from its faces, and a face without vertices is refused: either makes Debian's assimp assert,
  // and abort, in Triangulate (found with a PLY face list of length 0, seed
  // tests/fuzz/mesh_seeds/ply_zero_index_face.ply; PLY is now read by loader/ply_reader.hpp,
  // and the guard stays for the formats assimp still reads).
  const aiScene* scene = importer.ReadFileFromMemory(
      text.data(), text.size(), aiProcess_ValidateDataStructure, lower_extension(path).c_str() + 1);
  if (scene != nullptr) {
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      aiMesh* mesh = scene->mMeshes[m];  // owned by the importer; not const data
      unsigned types = 0;
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const unsigned n = mesh->mFaces[f].mNumIndices;
        if (n == 0)
          return "cannot load mesh '" + path + "': face " + std::to_string(f) + " has no vertices";
        types |= n == 1   ? aiPrimitiveType_POINT
                 : n == 2 ? aiPrimitiveType_LINE
                 : n == 3 ? aiPrimitiveType_TRIANGLE
                          : aiPrimitiveType_POLYGON;
      }
      mesh->mPrimitiveTypes = types;
    }
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                         aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  }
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
  if (n_triangles > kMaxMeshTriangles) {
    return "mesh '" + path + "' has " + std::to_string(n_triangles) + " triangles, more than the " +
           std::to_string(kMaxMeshTriangles) + " allowed";
  }
  out.vertices.clear();
  out.triangles.clear();
  out.vertices.reserve(n_vertices);
  out.triangles.reserve(n_triangles);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const auto offset = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& a = mesh->mVertices[v];
      out.vertices.emplace_back(a.x, a.y, a.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.push_back(
          {offset + face.mIndices[0], offset + face.mIndices[1], offset + face.mIndices[2]});
    }
  }
  return finish_mesh(path, scale, out);
}

int MeshCache::add(const MeshData& mesh) {
  const auto key = std::make_pair(mesh.path, mesh.scale);
  if (auto it = index_.find(key); it != index_.end()) return it->second;
  meshes_->push_back(mesh);
  const int idx = static_cast<int>(meshes_->size()) - 1;
  index_[key] = idx;
  return idx;
}

int MeshCache::get(const std::string& resolved_path, double scale, std::string& error) {
  const auto key = std::make_pair(resolved_path, scale);
  if (auto it = index_.find(key); it != index_.end()) return it->second;
  if (auto it = failed_.find(key); it != failed_.end()) {
    error = it->second;
    return -1;
  }
  // The file is read once; each scale is a scaled copy of its vertices.
  auto raw = unscaled_.find(resolved_path);
  if (raw == unscaled_.end()) {
    if (auto bad = unreadable_.find(resolved_path); bad != unreadable_.end()) {
      error = bad->second;
      failed_[key] = error;
      return -1;
    }
    MeshData loaded;
    error = read_mesh(resolved_path, 1.0, loaded);
    if (!error.empty()) {
      unreadable_[resolved_path] = error;
      failed_[key] = error;
      return -1;
    }
    raw = unscaled_.emplace(resolved_path, std::move(loaded)).first;
  }
  MeshData mesh = raw->second;
  mesh.scale = scale;
  for (Vec3& p : mesh.vertices) {
    p *= scale;
    if (!p.allFinite()) {
      error =
          "mesh '" + resolved_path + "' has a non-finite vertex at scale " + std::to_string(scale);
      failed_[key] = error;
      return -1;
    }
  }
  mesh.aabb_min = scale * mesh.aabb_min;
  mesh.aabb_max = scale * mesh.aabb_max;
  meshes_->push_back(std::move(mesh));
  const int idx = static_cast<int>(meshes_->size()) - 1;
  index_[key] = idx;
  return idx;
}

}  // namespace cmasim::loader
