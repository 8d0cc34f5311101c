#include "cmasim/spec/names.hpp"

#include <cstdint>

namespace cmasim {
namespace {

// The code point starting at s[i] and its length in bytes; length 0 if the bytes there are not
// UTF-8 (a stray continuation byte, an overlong form, a surrogate, past U+10FFFF, truncated).
struct CodePoint {
  std::uint32_t value = 0;
  std::size_t length = 0;
};

CodePoint decode(std::string_view s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const unsigned char c = b(0);
  if (c < 0x80) return {c, 1};
  std::size_t n = 0;
  std::uint32_t v = 0, min = 0;
  if ((c & 0xe0) == 0xc0) {
    n = 2, v = c & 0x1fu, min = 0x80;
  } else if ((c & 0xf0) == 0xe0) {
    n = 3, v = c & 0x0fu, min = 0x800;
  } else if ((c & 0xf8) == 0xf0) {
    n = 4, v = c & 0x07u, min = 0x10000;
  } else {
    return {};
  }
  if (i + n > s.size()) return {};
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xc0) != 0x80) return {};
    v = (v << 6) | (b(k) & 0x3fu);
  }
  if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff)) return {};
  return {v, n};
}

// C0, DEL and C1 control characters (a terminal acts on them: ESC starts a sequence, and some
// terminals take U+009B as CSI), and the bidirectional controls that make text display in an
// order other than its bytes' (U+200E/F, U+202A-E, U+2066-9).
bool is_control(std::uint32_t v) {
  return v < 0x20 || (v >= 0x7f && v <= 0x9f) || v == 0x200e || v == 0x200f ||
         (v >= 0x202a && v <= 0x202e) || (v >= 0x2066 && v <= 0x2069);
}

std::string hex_byte(unsigned char c) {
  static constexpr char kHex[] = "0123456789abcdef";
  return std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
}

}  // namespace

std::string name_problem(std::string_view name) {
  if (name.empty()) return "it is empty";
  if (name.size() > kMaxNameBytes)
    return "it is " + std::to_string(name.size()) + " bytes long, more than " +
           std::to_string(kMaxNameBytes);
  if (name == "." || name == "..") return "it names a directory ('.' or '..')";
  for (std::size_t i = 0; i < name.size();) {
    const CodePoint cp = decode(name, i);
    const std::string at = " at byte " + std::to_string(i + 1);
    if (cp.length == 0)
      return "it is not UTF-8 (" + hex_byte(static_cast<unsigned char>(name[i])) + at + ")";
    if (cp.value == 0) return "it contains a NUL byte" + at;
    if (is_control(cp.value)) return "it contains a control character" + at;
    if (cp.value == '/') return "it contains '/'" + at;
    if (cp.value == '\\') return "it contains '\\'" + at;
    i += cp.length;
  }
  return {};
}

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const CodePoint cp = decode(text, i);
    if (cp.length == 0 || is_control(cp.value)) {
      const std::size_t n = cp.length == 0 ? 1 : cp.length;
      for (std::size_t k = 0; k < n; ++k) out += hex_byte(static_cast<unsigned char>(text[i + k]));
      i += n;
    } else {
      out.append(text.substr(i, cp.length));
      i += cp.length;
    }
  }
  return out;
}

}  // namespace cmasim
