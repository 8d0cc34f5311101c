#include "loader/plain_obj.hpp"

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

namespace cmasim::loader {
namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// assimp's fast_atof table (fast_atof.h): 10^-n as double literals.
constexpr double kFastAtofTable[16] = {0.0,
                                       0.1,
                                       0.01,
                                       0.001,
                                       0.0001,
                                       0.00001,
                                       0.000001,
                                       0.0000001,
                                       0.00000001,
                                       0.000000001,
                                       0.0000000001,
                                       0.00000000001,
                                       0.000000000001,
                                       0.0000000000001,
                                       0.00000000000001,
                                       0.000000000000001};

// One coordinate, as assimp's fast_atoreal_move<float> reads "[-]digits[.digits]": the integer
// part converted to float, plus the fraction (at most 15 digits, as an integer times 10^-n in
// double) converted to float. Anything else (exponents, more digits) is refused.
bool read_coordinate(std::string_view& s, float& out) {
  std::size_t i = 0;
  const bool negative = i < s.size() && s[i] == '-';
  if (negative) ++i;
  std::uint64_t whole = 0;
  int whole_digits = 0;
  while (i < s.size() && is_digit(s[i])) {
    if (++whole_digits > 18) return false;
    whole = whole * 10 + static_cast<std::uint64_t>(s[i++] - '0');
  }
  float f = static_cast<float>(whole);
  if (i < s.size() && s[i] == '.') {
    ++i;
    std::uint64_t fraction = 0;
    int n = 0;
    while (i < s.size() && is_digit(s[i])) {
      if (++n > 15) return false;
      fraction = fraction * 10 + static_cast<std::uint64_t>(s[i++] - '0');
    }
    if (n == 0) return false;
    f += static_cast<float>(static_cast<double>(fraction) * kFastAtofTable[n]);
  } else if (whole_digits == 0) {
    return false;
  }
  if (i < s.size() && s[i] != ' ') return false;  // an exponent, a comma, ...
  out = negative ? -f : f;
  s.remove_prefix(i);
  return true;
}

bool read_index(std::string_view& s, std::uint32_t& out) {
  std::size_t i = 0;
  std::uint64_t v = 0;
  while (i < s.size() && is_digit(s[i])) {
    v = v * 10 + static_cast<std::uint64_t>(s[i++] - '0');
    if (v > 0xffffffffu) return false;
  }
  if (i == 0 || v == 0) return false;             // none, or OBJ's invalid index 0
  if (i < s.size() && s[i] != ' ') return false;  // "1/2/3" forms, negative indices
  out = static_cast<std::uint32_t>(v);
  s.remove_prefix(i);
  return true;
}

// The one space between fields: the shipped files' layout, and nothing looser (assimp reads a
// line that starts with a blank differently, for one).
bool skip_space(std::string_view& s) {
  if (s.empty() || s.front() != ' ') return false;
  s.remove_prefix(1);
  return true;
}

}  // namespace

bool read_plain_obj(std::string_view text, MeshData& out) {
  std::vector<std::array<float, 3>> positions;
  std::vector<std::array<std::uint32_t, 3>> faces;  // 1-based, as in the file
  while (!text.empty()) {
    const std::size_t eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    if (line.empty() || line.front() == '#') continue;
    if (line.starts_with("o ")) continue;  // the object's name: one object, one mesh
    if (line.starts_with("v ")) {
      line.remove_prefix(1);
      std::array<float, 3> p{};
      for (float& c : p)
        if (!skip_space(line) || !read_coordinate(line, c)) return false;
      if (!line.empty()) return false;  // a fourth (w) coordinate, a vertex colour
      positions.push_back(p);
    } else if (line.starts_with("f ")) {
      line.remove_prefix(1);
      std::array<std::uint32_t, 3> f{};
      for (std::uint32_t& v : f)
        if (!skip_space(line) || !read_index(line, v)) return false;
      if (!line.empty()) return false;  // a quad or polygon: assimp triangulates those
      faces.push_back(f);
    } else {
      return false;  // groups, materials, normals, texture coordinates, ...
    }
  }
  if (faces.empty() || faces.size() > kMaxMeshTriangles) return false;
  // One vertex per distinct position, numbered in the order the face corners first use it.
  std::map<std::array<std::uint32_t, 3>, std::uint32_t> index_of;  // by the floats' bits
  out.vertices.clear();
  out.triangles.clear();
  out.triangles.reserve(faces.size());
  for (const auto& f : faces) {
    std::array<std::uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      if (f[k] > positions.size()) return false;
      const std::array<float, 3>& p = positions[f[k] - 1];
      std::array<std::uint32_t, 3> key{};
      for (int c = 0; c < 3; ++c) key[c] = std::bit_cast<std::uint32_t>(p[c] + 0.0f);  // -0 is 0
      const auto [it, added] =
          index_of.emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
      if (added) out.vertices.emplace_back(p[0], p[1], p[2]);
      t[k] = it->second;
    }
    out.triangles.push_back(t);
  }
  out.scale = 1.0;
  out.aabb_min = out.vertices.front();
  out.aabb_max = out.vertices.front();
  for (const Vec3& p : out.vertices) {
    out.aabb_min = out.aabb_min.cwiseMin(p);
    out.aabb_max = out.aabb_max.cwiseMax(p);
  }
  return true;
}

}  // namespace cmasim::loader
