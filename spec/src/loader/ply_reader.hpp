#pragma once
// PLY meshes without assimp.
//
// Why: assimp's PLY reader is the one that fuzzing keeps breaking. It looped for minutes on a
// garbled header, leaked on a malformed one, aborted on a face without indices, and read past its
// buffer on a binary body whose `end_header` line does not end where the body starts
// (tests/fuzz/mesh_seeds/ply_end_header_overread.ply). PLY is small enough to read exactly: a
// header of typed elements, then their instances, ASCII or binary of either byte order. This
// reads all of it (every element and property is parsed, so unknown ones are skipped by their
// sizes), checks every count and index against the bytes there are before anything is kept, and
// keeps the `vertex` element's x, y, z and the `face` element's `vertex_indices` (or
// `vertex_index`) lists.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim::loader {

enum class PlyScalar : std::uint8_t {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

struct PlyProperty {
  std::string name;
  PlyScalar type = PlyScalar::kFloat32;  // of the value, or of a list's items
  bool is_list = false;
  PlyScalar count_type = PlyScalar::kUint8;  // of a list's length
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  enum class Format : std::uint8_t { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
  Format format = Format::kAscii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // the byte after end_header's line break
  // The fewest bytes a binary body with these counts takes (every list empty).
  std::uint64_t min_binary_body = 0;
};

// The header must be in the first 64 KiB: "ply", one "format ... 1.0", comment and obj_info
// lines, "element NAME COUNT" lines (COUNT at most `max_count`) each followed by "property TYPE
// NAME" or "property list TYPE TYPE NAME" lines, then a line that is exactly "end_header".
// Lines end in LF or CR LF and hold printable ASCII only. Returns an empty string, or why not.
std::string parse_ply_header(std::string_view text, std::uint64_t max_count, PlyHeader& header);

// Reads a whole PLY file into `out` (unscaled; path and scale left to the caller): the vertices
// the faces use, in the order the file gives them, and each face of n >= 3 corners as n - 2
// triangles fanned from its first corner. Faces of one or two corners (points, lines) are
// dropped, as they were before; a face of none is an error. Returns an empty string, or why not.
std::string read_ply(std::string_view text, MeshData& out);

}  // namespace cmasim::loader
