#include "loader/ply_reader.hpp"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace cmasim::loader {

namespace {

constexpr std::size_t kMaxHeaderBytes = 65536;

bool parse_scalar(std::string_view w, PlyScalar& t) {
  if (w == "char" || w == "int8")
    t = PlyScalar::kInt8;
  else if (w == "uchar" || w == "uint8")
    t = PlyScalar::kUint8;
  else if (w == "short" || w == "int16")
    t = PlyScalar::kInt16;
  else if (w == "ushort" || w == "uint16")
    t = PlyScalar::kUint16;
  else if (w == "int" || w == "int32")
    t = PlyScalar::kInt32;
  else if (w == "uint" || w == "uint32")
    t = PlyScalar::kUint32;
  else if (w == "float" || w == "float32")
    t = PlyScalar::kFloat32;
  else if (w == "double" || w == "float64")
    t = PlyScalar::kFloat64;
  else
    return false;
  return true;
}

std::uint64_t scalar_bytes(PlyScalar t) {
  switch (t) {
    case PlyScalar::kInt8:
    case PlyScalar::kUint8:
      return 1;
    case PlyScalar::kInt16:
    case PlyScalar::kUint16:
      return 2;
    case PlyScalar::kInt32:
    case PlyScalar::kUint32:
    case PlyScalar::kFloat32:
      return 4;
    case PlyScalar::kFloat64:
      return 8;
  }
  return 0;
}

bool is_integer(PlyScalar t) {
  return t != PlyScalar::kFloat32 && t != PlyScalar::kFloat64;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> w;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) w.push_back(line.substr(start, i - start));
  }
  return w;
}

// One value after another from the body, in the header's format.
class BodyReader {
 public:
  BodyReader(std::string_view body, PlyHeader::Format format) : body_(body), format_(format) {}

  // Reads one value of type `t` into `v`; false at the end of the body or, in ASCII, on a token
  // that is not a number of that type.
  bool read(PlyScalar t, double& v) {
    if (format_ == PlyHeader::Format::kAscii) return read_ascii(t, v);
    const std::uint64_t n = scalar_bytes(t);
    if (body_.size() - at_ < n) return false;
    unsigned char b[8];
    std::memcpy(b, body_.data() + at_, n);
    at_ += n;
    const bool little = format_ == PlyHeader::Format::kBinaryLittleEndian;
    if (little != (std::endian::native == std::endian::little))
      for (std::uint64_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    v = decode(t, b);
    return true;
  }

  // The fewest bytes `n` more values of type `t` take: bounds a list's length before it is read.
  bool room_for(std::uint64_t n, PlyScalar t) const {
    const std::uint64_t each = format_ == PlyHeader::Format::kAscii ? 2 : scalar_bytes(t);
    return n <= (body_.size() - at_) / each;
  }

 private:
  static double decode(PlyScalar t, const unsigned char* b) {
    switch (t) {
      case PlyScalar::kInt8:
        return static_cast<std::int8_t>(b[0]);
      case PlyScalar::kUint8:
        return b[0];
      case PlyScalar::kInt16:
        return as<std::int16_t>(b);
      case PlyScalar::kUint16:
        return as<std::uint16_t>(b);
      case PlyScalar::kInt32:
        return as<std::int32_t>(b);
      case PlyScalar::kUint32:
        return as<std::uint32_t>(b);
      case PlyScalar::kFloat32:
        return as<float>(b);
      case PlyScalar::kFloat64:
        return as<double>(b);
    }
    return 0.0;
  }
  template <class T>
  static double as(const unsigned char* b) {
    T x;
    std::memcpy(&x, b, sizeof x);
    return static_cast<double>(x);
  }

  bool read_ascii(PlyScalar t, double& v) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (at_ < body_.size() && blank(body_[at_])) ++at_;
    const std::size_t start = at_;
    while (at_ < body_.size() && !blank(body_[at_])) ++at_;
    if (at_ == start) return false;
    const char* b = body_.data() + start;
    const char* e = body_.data() + at_;
    const auto [p, ec] = std::from_chars(b, e, v);
    if (ec != std::errc() || p != e) return false;
    return !is_integer(t) || v == std::floor(v);
  }

  std::string_view body_;
  PlyHeader::Format format_;
  std::size_t at_ = 0;
};

// Where the face and vertex data of interest sit among an element's properties.
struct VertexLayout {
  int x = -1, y = -1, z = -1;
};

}  // namespace

std::string parse_ply_header(std::string_view text, std::uint64_t max_count, PlyHeader& header) {
  header = PlyHeader{};
  bool format_seen = false, ended = false;
  std::size_t at = 0;
  for (int n = 0; at < text.size() && at < kMaxHeaderBytes; ++n) {
    const std::size_t lf = text.find('\n', at);
    if (lf == std::string_view::npos) break;
    std::string_view line = text.substr(at, lf - at);
    at = lf + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
        if (c != '\t') return "line " + std::to_string(n + 1) + " of the header is not text";
      }
    const std::vector<std::string_view> w = words(line);
    const std::string where = "line " + std::to_string(n + 1) + " of the header";
    if (n == 0) {
      if (w.size() != 1 || w[0] != "ply") return "the first line is not 'ply'";
      continue;
    }
    if (w.empty()) return where + " is empty";
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      if (w.size() != 1) return where + " has more than 'end_header'";
      header.body_offset = at;
      ended = true;
      break;
    }
    if (w[0] == "format") {
      if (format_seen) return where + " is a second 'format'";
      if (w.size() != 3 || w[2] != "1.0") return where + " is not 'format TYPE 1.0'";
      if (w[1] == "ascii")
        header.format = PlyHeader::Format::kAscii;
      else if (w[1] == "binary_little_endian")
        header.format = PlyHeader::Format::kBinaryLittleEndian;
      else if (w[1] == "binary_big_endian")
        header.format = PlyHeader::Format::kBinaryBigEndian;
      else
        return where + " names an unknown format";
      format_seen = true;
    } else if (w[0] == "element") {
      PlyElement e;
      if (w.size() != 3) return where + " is not 'element NAME COUNT'";
      const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || p != w[2].data() + w[2].size())
        return where + " has a count that is not a whole number";
      if (e.count > max_count)
        return where + " declares " + std::string(w[2]) + " " + std::string(w[1]) +
               " elements, more than the " + std::to_string(max_count) + " allowed";
      e.name = std::string(w[1]);
      for (const PlyElement& other : header.elements)
        if (other.name == e.name) return where + " repeats element '" + e.name + "'";
      header.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (header.elements.empty()) return where + " is a property outside any element";
      PlyProperty prop;
      if (w.size() == 3 && parse_scalar(w[1], prop.type)) {
        prop.name = std::string(w[2]);
      } else if (w.size() == 5 && w[1] == "list" && parse_scalar(w[2], prop.count_type) &&
                 is_integer(prop.count_type) && parse_scalar(w[3], prop.type)) {
        prop.is_list = true;
        prop.name = std::string(w[4]);
      } else {
        return where + " is not 'property TYPE NAME' or 'property list INTTYPE TYPE NAME'";
      }
      header.elements.back().properties.push_back(std::move(prop));
    } else {
      return where + " is not a PLY header line";
    }
  }
  if (!ended) return "no 'end_header' line in the first 64 KiB";
  if (!format_seen) return "no 'format' line";
  for (const PlyElement& e : header.elements) {
    std::uint64_t bytes = 0;
    for (const PlyProperty& p : e.properties)
      bytes += scalar_bytes(p.is_list ? p.count_type : p.type);
    header.min_binary_body += e.count * bytes;  // at most 6e6 * 64 KiB: no overflow
  }
  return {};
}

std::string read_ply(std::string_view text, MeshData& out) {
  PlyHeader h;
  if (std::string e = parse_ply_header(text, 3 * kMaxMeshTriangles, h); !e.empty())
    return "has no valid PLY header: " + e;
  const std::string_view body = text.substr(h.body_offset);
  if (h.format != PlyHeader::Format::kAscii && body.size() < h.min_binary_body)
    return "holds " + std::to_string(body.size()) + " bytes after its header, fewer than the " +
           std::to_string(h.min_binary_body) + " its element counts need";
  BodyReader in(body, h.format);

  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::uint64_t vertex_count = 0;
  bool have_vertices = false;
  for (const PlyElement& e : h.elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    VertexLayout xyz;
    int indices = -1;
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const PlyProperty& p = e.properties[i];
      const int k = static_cast<int>(i);
      if (is_vertex && !p.is_list) {
        if (p.name == "x") xyz.x = k;
        if (p.name == "y") xyz.y = k;
        if (p.name == "z") xyz.z = k;
      }
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        indices = k;
    }
    if (is_vertex) {
      if (xyz.x < 0 || xyz.y < 0 || xyz.z < 0)
        return "has a vertex element without x, y and z properties";
      if (is_face) return "has an element named both vertex and face";
      // Every vertex takes at least two bytes per property in ASCII: bounded before reserving.
      if (!in.room_for(e.count * e.properties.size(), PlyScalar::kUint8))
        return "declares " + std::to_string(e.count) + " vertices, more than its body holds";
      vertices.reserve(e.count);
      vertex_count = e.count;
      have_vertices = true;
    }
    if (is_face && indices >= 0 && !is_integer(e.properties[indices].type))
      return "has face indices of a floating-point type";
    if (e.properties.empty()) continue;  // nothing to read, however many it declares
    for (std::uint64_t i = 0; i < e.count; ++i) {
      Vec3 p = Vec3::Zero();
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& prop = e.properties[k];
        const auto what = [&] { return e.name + " " + std::to_string(i); };
        double v = 0.0;
        if (!prop.is_list) {
          if (!in.read(prop.type, v))
            return "ends or is malformed in " + what() + " (property '" + prop.name + "')";
          const int kk = static_cast<int>(k);
          if (kk == xyz.x) p.x() = v;
          if (kk == xyz.y) p.y() = v;
          if (kk == xyz.z) p.z() = v;
          continue;
        }
        double length = 0.0;
        if (!in.read(prop.count_type, length) || length < 0)
          return "ends or is malformed in " + what() + " (the length of list '" + prop.name + "')";
        const auto n = static_cast<std::uint64_t>(length);
        if (!in.room_for(n, prop.type))
          return "has a list '" + prop.name + "' of " + std::to_string(n) + " values in " + what() +
                 ", longer than the rest of the file";
        const bool keep = static_cast<int>(k) == indices;
        if (keep && n == 0) return "has a face without vertices (face " + std::to_string(i) + ")";
        if (keep && n >= 3 && triangles.size() + (n - 2) > kMaxMeshTriangles)
          return "has more than the " + std::to_string(kMaxMeshTriangles) + " triangles allowed";
        std::uint32_t first = 0, previous = 0;
        for (std::uint64_t j = 0; j < n; ++j) {
          if (!in.read(prop.type, v))
            return "ends or is malformed in " + what() + " (list '" + prop.name + "')";
          if (!keep) continue;
          if (v < 0 || v >= static_cast<double>(3 * kMaxMeshTriangles))
            return "has a vertex index out of range in face " + std::to_string(i);
          const auto index = static_cast<std::uint32_t>(v);
          if (j == 0) first = index;
          if (j >= 2 && n >= 3) triangles.push_back({first, previous, index});
          previous = index;
        }
      }
      if (is_vertex) {
        if (!p.allFinite()) return "has a non-finite vertex (vertex " + std::to_string(i) + ")";
        vertices.push_back(p);
      }
    }
  }
  if (!have_vertices) return "has no vertex element";
  // The vertices the triangles use, in file order: what assimp's JoinIdenticalVertices kept.
  std::vector<std::uint32_t> remap(vertex_count, std::numeric_limits<std::uint32_t>::max());
  for (const auto& t : triangles)
    for (const std::uint32_t v : t) {
      if (v >= vertex_count)
        return "has a face index " + std::to_string(v) + " past its " +
               std::to_string(vertex_count) + " vertices";
      remap[v] = 0;
    }
  out.vertices.clear();
  out.triangles.clear();
  for (std::uint64_t v = 0; v < vertex_count; ++v)
    if (remap[v] == 0) {
      remap[v] = static_cast<std::uint32_t>(out.vertices.size());
      out.vertices.push_back(vertices[v]);
    }
  out.triangles.reserve(triangles.size());
  for (const auto& t : triangles) out.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  return {};
}

}  // namespace cmasim::loader
