#pragma once
// Bytes of an input file shown in a message: at most `max` of them, every byte that is not
// printable ASCII (control bytes, ESC, DEL, NUL, UTF-8) as \xNN, so a hostile file cannot send
// escape sequences to the terminal through an error message.
#include <cstddef>
#include <string>
#include <string_view>

namespace cmasim::web {

inline std::string printable(std::string_view bytes, std::size_t max = 40) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < bytes.size() && i < max; ++i) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      s += "\\x";
      s += kHex[c >> 4];
      s += kHex[c & 15];
    }
  }
  if (bytes.size() > max) s += "...";
  return s;
}

}  // namespace cmasim::web
